from launch import LaunchDescription
from launch.actions import ExecuteProcess, TimerAction
from launch_ros.actions import Node


def generate_launch_description():
    def ros2(at, *words):
        return TimerAction(period=at, actions=[ExecuteProcess(cmd=['ros2', *words])])
    return LaunchDescription([
        Node(package='lc', executable='lc'),
        ros2(0.5, 'lifecycle', 'nodes'),
        ros2(0.6, 'lifecycle', 'get', '/lc_talker'),
        ros2(0.7, 'lifecycle', 'list', '/lc_talker'),
        ros2(1.5, 'lifecycle', 'set', '/lc_talker', 'configure'),
        ros2(3.2, 'lifecycle', 'set', '/lc_talker', 'activate'),
        ros2(5.5, 'lifecycle', 'set', '/lc_talker', 'shutdown'),
        ros2(5.6, 'lifecycle', 'set', '/lc_talker', 'fly'),
    ])
