"""rclpy.timer."""

from graphsim.transport.guards import Rate
from graphsim.transport.timers import Timer, TimerInfo

__all__ = ["Rate", "Timer", "TimerInfo"]
