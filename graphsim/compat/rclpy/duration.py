"""rclpy.duration."""

from graphsim.kernel import MAX_NS
from graphsim.timebase import Duration

# rmw's RMW_DURATION_INFINITE: the longest duration int64 nanoseconds hold.
Infinite = Duration(nanoseconds=MAX_NS)

__all__ = ["Duration", "Infinite"]
