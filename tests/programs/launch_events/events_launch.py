from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, LogInfo, RegisterEventHandler
from launch.conditions import IfCondition
from launch.event_handlers import OnExecutionComplete, OnProcessExit, OnProcessIO, OnProcessStart, OnShutdown
from launch.events import Shutdown
from launch.substitutions import LaunchConfiguration, LocalSubstitution
from launch_ros.actions import Node


def generate_launch_description():
    chatty = Node(package='launch_events', executable='chatty', arguments=[LaunchConfiguration('code')])
    spinner = Node(package='launch_events', executable='spinner')
    return LaunchDescription([
        DeclareLaunchArgument('code', default_value='0'),
        DeclareLaunchArgument('stop', default_value='false'),
        chatty,
        spinner,
        RegisterEventHandler(OnProcessStart(on_start=lambda event, context: LogInfo(
            msg=f'started {event.name} pid {event.pid}'))),
        RegisterEventHandler(OnProcessIO(
            target_action=chatty,
            on_stdout=lambda event: LogInfo(msg=f'stdout {event.text.decode()!r}'),
            on_stderr=lambda event: LogInfo(msg=f'stderr {event.text.decode()!r}'))),
        RegisterEventHandler(OnProcessExit(target_action=chatty, on_exit=[
            LogInfo(msg=['chatty exited with ', LocalSubstitution('event.returncode')]),
            EmitEvent(event=Shutdown(reason='chatty is done'),
                      condition=IfCondition(LaunchConfiguration('stop'))),
        ])),
        RegisterEventHandler(OnExecutionComplete(target_action=chatty, on_completion=[LogInfo(msg='complete')])),
        RegisterEventHandler(OnShutdown(on_shutdown=[LogInfo(
            msg=['shutdown: ', LocalSubstitution('event.reason')])])),
    ])
