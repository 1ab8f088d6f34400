from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, LogInfo, TimerAction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    rate = LaunchConfiguration("rate_hz")
    return LaunchDescription([
        DeclareLaunchArgument("rate_hz", default_value="2.0", description="how often the talker talks"),
        LogInfo(msg=["starting with rate ", rate]),
        Node(package="demo_py", executable="talker", name="talker", parameters=[{"rate_hz": rate}]),
        TimerAction(period=1.0, actions=[
            Node(package="demo_py", executable="listener", name="listener", remappings=[("chatter", "chatter")]),
        ]),
    ])
