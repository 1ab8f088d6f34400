"""rclpy.clock: every node's clock is the simulated clock (ROS2-BEHAVIOUR D3)."""

from enum import IntEnum

from graphsim.timebase import Clock


class ClockType(IntEnum):
    UNINITIALIZED = 0
    ROS_TIME = 1
    SYSTEM_TIME = 2
    STEADY_TIME = 3


ROSClock = Clock

__all__ = ["Clock", "ClockType", "ROSClock"]
