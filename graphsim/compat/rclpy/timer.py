"""rclpy.timer."""

from graphsim.transport.guards import Rate
from graphsim.transport.timers import Timer

__all__ = ["Rate", "Timer"]
