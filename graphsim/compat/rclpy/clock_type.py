"""rclpy.clock_type."""

from graphsim.timebase import ClockType

__all__ = ["ClockType"]
