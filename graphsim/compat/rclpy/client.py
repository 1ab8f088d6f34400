"""rclpy.client."""

from graphsim.transport.services import Client

__all__ = ["Client"]
