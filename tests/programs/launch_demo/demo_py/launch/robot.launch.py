import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import GroupAction, IncludeLaunchDescription, RegisterEventHandler
from launch.event_handlers import OnProcessExit, OnProcessStart
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import ThisLaunchFileDir
from launch_ros.actions import Node, PushRosNamespace, SetParameter


def generate_launch_description():
    share = get_package_share_directory("demo_py")
    first = Node(package="demo_py", executable="one_shot", name="one_shot", arguments=["3"])
    after = Node(package="demo_py", executable="listener", name="late_listener")
    return LaunchDescription([
        SetParameter(name="use_sim_time", value=False),
        GroupAction([
            PushRosNamespace("robot1"),
            Node(package="demo_py", executable="talker", name="talker",
                 parameters=[os.path.join(share, "config", "talker.yaml"), {"rate_hz": 4.0}]),
            Node(package="demo_py", executable="listener", name="listener"),
        ]),
        IncludeLaunchDescription(PythonLaunchDescriptionSource([ThisLaunchFileDir(), "/talk_listen_launch.py"]),
                                 launch_arguments={"rate_hz": "1.0"}.items()),
        first,
        RegisterEventHandler(OnProcessExit(target_action=first, on_exit=[after])),
        RegisterEventHandler(OnProcessStart(target_action=first, on_start=[])),
    ])
