"""rclpy.service."""

from graphsim.transport.services import Service

__all__ = ["Service"]
