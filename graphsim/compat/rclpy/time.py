"""rclpy.time."""

from graphsim.timebase import Time

__all__ = ["Time"]
