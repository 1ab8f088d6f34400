"""rclpy.duration."""

from graphsim.timebase import Duration

__all__ = ["Duration"]
