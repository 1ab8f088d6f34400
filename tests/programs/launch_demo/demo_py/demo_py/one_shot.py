import sys

import rclpy


def main(args=None):
    rclpy.init(args=args)
    node = rclpy.create_node("one_shot")
    node.get_logger().info("done with my one job")
    node.destroy_node()
    rclpy.shutdown()
    return int(sys.argv[1]) if len(sys.argv) > 1 and sys.argv[1].isdigit() else 0
