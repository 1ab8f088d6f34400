"""demo_nodes_cpp parameter_blackboard: a node that takes any parameter set on it (undeclared ones too, and
every override it is started with), for other nodes to read and watch."""

import rclpy
from rcl_interfaces.srv import ListParameters
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

rclpy.init()
node = Node("parameter_blackboard", allow_undeclared_parameters=True,
            automatically_declare_parameters_from_overrides=True)
serving = len(node.list_parameters([], ListParameters.Request.DEPTH_RECURSIVE).names)
node.get_logger().info(f"Parameter blackboard node named '{node.get_fully_qualified_name()}' ready, and serving "
                       f"'{serving}' parameters already!")
try:
    rclpy.spin(node)
except (KeyboardInterrupt, ExternalShutdownException):
    pass
