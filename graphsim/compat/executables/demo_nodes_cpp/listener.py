"""demo_nodes_cpp listener: logs each String heard on chatter."""

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from std_msgs.msg import String

rclpy.init()
node = Node("listener")
node.create_subscription(String, "chatter", lambda msg: node.get_logger().info(f"I heard: [{msg.data}]"), 10)
try:
    rclpy.spin(node)
except (KeyboardInterrupt, ExternalShutdownException):
    pass
