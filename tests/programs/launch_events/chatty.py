"""Writes to stdout with and without flush, logs (stderr), and exits with the code it is given."""
import sys
import time

import rclpy

rclpy.init()
node = rclpy.create_node("chatty")
print("first", flush=True)
time.sleep(1.0)
node.get_logger().info("hello")
print("second")
print("third")
time.sleep(1.0)
node.destroy_node()
rclpy.shutdown()
sys.exit(int(sys.argv[1]) if len(sys.argv) > 1 else 0)
