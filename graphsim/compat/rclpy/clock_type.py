"""rclpy.clock_type."""

from enum import IntEnum


class ClockType(IntEnum):
    """rcl's clock types; every one of them reads graphsim's simulated clock (ROS2-BEHAVIOUR D3)."""

    UNINITIALIZED = 0
    ROS_TIME = 1
    SYSTEM_TIME = 2
    STEADY_TIME = 3


__all__ = ["ClockType"]
