"""Spins a node with a timer until the launch ends it."""
import rclpy

rclpy.init()
node = rclpy.create_node("spinner")
node.create_timer(0.5, lambda: None)
try:
    rclpy.spin(node)
except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
    pass
