"""rclpy.clock: every node's clock is the simulated clock (ROS2-BEHAVIOUR D3)."""

from __future__ import annotations

from graphsim.compat.program import current_program
from graphsim.compat.rclpy.clock_type import ClockType
from graphsim.timebase import Clock as _SimClock


class Clock(_SimClock):
    """Clock(clock_type=...) as user code makes it: still the program's simulated clock."""

    def __init__(self, *, clock_type: ClockType = ClockType.SYSTEM_TIME) -> None:
        super().__init__(current_program().world.kernel, int(clock_type))


class ROSClock(Clock):
    def __init__(self) -> None:
        super().__init__(clock_type=ClockType.ROS_TIME)


__all__ = ["Clock", "ClockType", "ROSClock"]
