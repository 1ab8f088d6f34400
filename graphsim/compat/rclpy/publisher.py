"""rclpy.publisher."""

from graphsim.transport.topics import Publisher

__all__ = ["Publisher"]
