from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess, LogInfo
from launch.conditions import IfCondition, LaunchConfigurationEquals, LaunchConfigurationNotEquals
from launch.substitutions import (
    AndSubstitution,
    EqualsSubstitution,
    LaunchConfiguration,
    NotSubstitution,
    OrSubstitution,
    ThisLaunchFileDir,
)


def generate_launch_description():
    mode = LaunchConfiguration('mode')
    return LaunchDescription([
        DeclareLaunchArgument('mode', default_value='sim'),
        DeclareLaunchArgument('rate', default_value='10.0'),
        LogInfo(msg='sim mode', condition=LaunchConfigurationEquals('mode', 'sim')),
        LogInfo(msg='not real', condition=LaunchConfigurationNotEquals('mode', 'real')),
        LogInfo(msg='rate is 10', condition=IfCondition(EqualsSubstitution(LaunchConfiguration('rate'), '10'))),
        LogInfo(msg='and/or/not', condition=IfCondition(AndSubstitution(
            OrSubstitution('false', EqualsSubstitution(mode, 'sim')), NotSubstitution('false')))),
        ExecuteProcess(cmd=['python3', 'hello.py', 'a', 'b'], cwd=ThisLaunchFileDir(), output='screen'),
    ])
