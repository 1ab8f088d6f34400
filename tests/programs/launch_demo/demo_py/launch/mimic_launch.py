import launch
import launch_ros.actions


def generate_launch_description():
    return launch.LaunchDescription([
        launch.actions.DeclareLaunchArgument("greeting", default_value="hello"),
        launch_ros.actions.Node(package="demo_py", namespace="turtlesim1", executable="talker", name="sim",
                                parameters=[{"greeting": launch.substitutions.LaunchConfiguration("greeting")}]),
        launch_ros.actions.Node(package="demo_py", namespace="turtlesim1", executable="listener", name="ear",
                                remappings=[("/turtlesim1/chatter", "/turtlesim1/chatter")], output="screen"),
    ])
