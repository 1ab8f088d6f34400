"""turtlesim's multisim launch file: two simulators, in the namespaces turtlesim1 and turtlesim2."""

import launch
import launch_ros.actions


def generate_launch_description():
    return launch.LaunchDescription([
        launch_ros.actions.Node(namespace="turtlesim1", package="turtlesim", executable="turtlesim_node",
                                output="screen"),
        launch_ros.actions.Node(namespace="turtlesim2", package="turtlesim", executable="turtlesim_node",
                                output="screen"),
    ])
