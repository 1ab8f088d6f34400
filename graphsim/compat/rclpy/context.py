"""rclpy.context."""

from graphsim.compat.program import Context

__all__ = ["Context"]
