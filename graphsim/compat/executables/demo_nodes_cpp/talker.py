"""demo_nodes_cpp talker: 'Hello World: N' on chatter every second, N from 1, KEEP_LAST(7)."""

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from std_msgs.msg import String


class Talker(Node):
    def __init__(self):
        super().__init__("talker")
        self.count = 1
        self.pub = self.create_publisher(String, "chatter", 7)
        self.create_timer(1.0, self.on_timer)

    def on_timer(self):
        msg = String(data=f"Hello World: {self.count}")
        self.count += 1
        self.get_logger().info(f"Publishing: '{msg.data}'")
        self.pub.publish(msg)


rclpy.init()
try:
    rclpy.spin(Talker())
except (KeyboardInterrupt, ExternalShutdownException):
    pass
