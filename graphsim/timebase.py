"""Layer 2: Duration, Time and Clock as rclpy spells them, on integer nanoseconds."""

from __future__ import annotations

import math
from enum import IntEnum
from typing import TYPE_CHECKING, Any

from graphsim.kernel import MAX_NS, NS_PER_S
from graphsim.kernel_errors import InvalidArgumentError, InvalidArgumentTypeError

if TYPE_CHECKING:
    from graphsim.kernel import Kernel


class ClockType(IntEnum):
    """rcl's clock types; every one of them reads graphsim's simulated clock (ROS2-BEHAVIOUR D3)."""

    UNINITIALIZED = 0
    ROS_TIME = 1
    SYSTEM_TIME = 2
    STEADY_TIME = 3

    # rclpy's is a pybind11 enum, printed by name ("ClockType.ROS_TIME"); an IntEnum prints its number
    def __str__(self) -> str:
        return f"ClockType.{self.name}"

    def __format__(self, spec: str) -> str:
        return format(str(self), spec)


class TimeRangeError(InvalidArgumentError, OverflowError):
    """A Time or Duration past int64 nanoseconds (rclpy raises OverflowError there)."""


def _ns(seconds: float, nanoseconds: float, what: str) -> int:
    """seconds + nanoseconds as int nanoseconds; NaN, infinity and values past int64 are refused."""
    for value in (seconds, nanoseconds):
        if isinstance(value, float) and not math.isfinite(value):
            raise InvalidArgumentError(f"{what} must be finite, got {value!r}; use 0 for 'unspecified'")
    if abs(seconds) > 2 * MAX_NS / NS_PER_S:
        raise TimeRangeError(f"{what} of {seconds!r} s is outside int64 nanoseconds (about +-292 years)")
    ns = round(seconds * NS_PER_S) + int(nanoseconds)
    if not -MAX_NS - 1 <= ns <= MAX_NS:
        raise TimeRangeError(f"{what} of {ns} ns is outside int64 nanoseconds (about +-292 years)")
    return ns


class _OrderedByNanoseconds:
    """<, <=, >, >= on `nanoseconds`, against what `_ns_of` accepts (it raises TypeError for the rest)."""

    __slots__ = ()
    nanoseconds: int

    def _ns_of(self, other: object) -> int:
        raise NotImplementedError

    def __lt__(self, other: object) -> bool:
        return self.nanoseconds < self._ns_of(other)

    def __le__(self, other: object) -> bool:
        return self.nanoseconds <= self._ns_of(other)

    def __gt__(self, other: object) -> bool:
        return self.nanoseconds > self._ns_of(other)

    def __ge__(self, other: object) -> bool:
        return self.nanoseconds >= self._ns_of(other)


class Duration(_OrderedByNanoseconds):
    """A span of time; rclpy's Duration(seconds=..., nanoseconds=...). Negative spans are allowed."""

    __slots__ = ("nanoseconds",)

    def __init__(self, *, seconds: float = 0, nanoseconds: float = 0) -> None:
        self.nanoseconds = _ns(seconds, nanoseconds, "Duration")

    @classmethod
    def from_ns(cls, ns: int) -> Duration:
        return cls(nanoseconds=ns)

    # A Duration equals only a Duration; ordering against anything else is a TypeError (rclpy).
    def __eq__(self, other: object) -> bool:
        return isinstance(other, Duration) and other.nanoseconds == self.nanoseconds

    def __ne__(self, other: object) -> bool:
        return not self == other

    def _ns_of(self, other: object) -> int:
        if not isinstance(other, Duration):
            raise TypeError(f"cannot order a Duration and a {type(other).__name__}")
        return other.nanoseconds

    def __hash__(self) -> int:
        return hash(self.nanoseconds)

    def __repr__(self) -> str:
        return f"Duration(nanoseconds={self.nanoseconds})"

    def __str__(self) -> str:
        return "Infinite" if self.nanoseconds == MAX_NS else f"{self.nanoseconds} nanoseconds"

    def seconds(self) -> float:
        return self.nanoseconds / NS_PER_S

    def __add__(self, other: Duration) -> Duration:
        if not isinstance(other, Duration):
            return NotImplemented  # Duration + Time is Time.__radd__
        return Duration(nanoseconds=self.nanoseconds + other.nanoseconds)

    def __sub__(self, other: Duration) -> Duration:
        if not isinstance(other, Duration):
            return NotImplemented
        return Duration(nanoseconds=self.nanoseconds - other.nanoseconds)

    def to_msg(self) -> Any:
        from graphsim.msgs.builtin_interfaces import Duration as DurationMsg

        sec, nsec = divmod(self.nanoseconds, NS_PER_S)
        return DurationMsg(sec=sec, nanosec=nsec)

    @classmethod
    def from_msg(cls, msg: Any) -> Duration:
        return cls(nanoseconds=msg.sec * NS_PER_S + msg.nanosec)


def as_duration(value: Duration | float | int, *, what: str) -> Duration:
    """Accept a Duration or seconds; 0 means unspecified (infinite) in QoS."""
    if isinstance(value, Duration):
        d = value
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        d = Duration(seconds=value)
    else:
        raise InvalidArgumentTypeError(f"{what} must be a Duration or seconds, got {type(value).__name__} {value!r}")
    if d.nanoseconds < 0:
        raise InvalidArgumentError(f"{what} must not be negative, got {d.nanoseconds} ns; use 0 for 'unspecified'")
    return d


class Time(_OrderedByNanoseconds):
    """A point on a clock: rclpy's Time(seconds=, nanoseconds=, clock_type=), never negative.

    Times of different clock types do not compare or subtract (TypeError), as in rclpy.
    """

    __slots__ = ("clock_type", "nanoseconds")

    def __init__(self, *, seconds: float = 0, nanoseconds: float = 0,
                 clock_type: ClockType | int = ClockType.SYSTEM_TIME) -> None:
        if seconds < 0 or nanoseconds < 0:
            raise InvalidArgumentError(f"Time must not be negative, got seconds={seconds!r}, "
                                       f"nanoseconds={nanoseconds!r}")
        if isinstance(clock_type, bool) or not isinstance(clock_type, int) or clock_type not in _CLOCK_TYPES:
            raise InvalidArgumentTypeError(f"clock_type must be a ClockType, got {clock_type!r}")
        self.nanoseconds = _ns(seconds, nanoseconds, "Time")
        self.clock_type = _CLOCK_TYPES[clock_type]

    def seconds_nanoseconds(self) -> tuple[int, int]:
        return divmod(self.nanoseconds, NS_PER_S)

    def _same_clock(self, other: Time, doing: str) -> int:
        if self.clock_type != other.clock_type:
            raise TypeError(f"cannot {doing} times of different clock types ({self.clock_type.name}, "
                            f"{other.clock_type.name})")
        return other.nanoseconds

    def __sub__(self, other: Any) -> Any:
        if isinstance(other, Duration):
            if other.nanoseconds > self.nanoseconds:
                raise InvalidArgumentError(
                    f"subtraction leads to negative time: {self.nanoseconds / NS_PER_S:g} s - "
                    f"{other.nanoseconds / NS_PER_S:g} s; graphsim's clocks start at 0, as ROS time from a "
                    "simulator or a bag does, so 'now - D' is negative until D has passed: skip until then, or use "
                    "Time() (0; for tf2, the latest transform)")
            return Time(nanoseconds=self.nanoseconds - other.nanoseconds, clock_type=self.clock_type)
        if isinstance(other, Time):
            return Duration(nanoseconds=self.nanoseconds - self._same_clock(other, "subtract"))
        return NotImplemented

    def __add__(self, other: Duration) -> Time:
        if not isinstance(other, Duration):
            return NotImplemented
        return Time(nanoseconds=self.nanoseconds + other.nanoseconds, clock_type=self.clock_type)

    __radd__ = __add__

    def to_msg(self) -> Any:
        from graphsim.msgs.builtin_interfaces import Time as TimeMsg

        sec, nsec = divmod(self.nanoseconds, NS_PER_S)
        return TimeMsg(sec=sec, nanosec=nsec)

    @classmethod
    def from_msg(cls, msg: Any, clock_type: ClockType | int = ClockType.ROS_TIME) -> Time:
        return cls(nanoseconds=msg.sec * NS_PER_S + msg.nanosec, clock_type=clock_type)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Time):
            return False
        return self.nanoseconds == self._same_clock(other, "compare")

    def __ne__(self, other: object) -> bool:
        return not self == other

    def _ns_of(self, other: object) -> int:
        if not isinstance(other, Time):
            raise TypeError(f"cannot order a Time and a {type(other).__name__}")
        return self._same_clock(other, "compare")

    def __hash__(self) -> int:
        return hash((self.nanoseconds, self.clock_type))

    def __repr__(self) -> str:
        return f"Time(nanoseconds={self.nanoseconds}, clock_type={self.clock_type.name})"


_CLOCK_TYPES = {int(t): t for t in ClockType}


class Clock:
    """Every node's clock: the simulated clock (ROS2-BEHAVIOUR D3)."""

    __slots__ = ("_kernel", "clock_type")

    def __init__(self, kernel: Kernel, clock_type: ClockType | int = ClockType.ROS_TIME) -> None:
        self._kernel = kernel
        self.clock_type = ClockType(clock_type)

    def now(self) -> Time:
        return Time(nanoseconds=self._kernel.now, clock_type=self.clock_type)

    @property
    def ros_time_is_active(self) -> bool:
        """rclpy's ROSClock.ros_time_is_active (a node's clock is one): False, as a node's clock is the
        simulated clock and never follows /clock (D3); a TimeSource drives the clocks attached to it."""
        return False

    def sleep_for(self, rel_time: Duration) -> bool:
        self._kernel.sleep_ns(max(0, rel_time.nanoseconds))
        return True

    def sleep_until(self, until: Time) -> bool:
        self._kernel.sleep_ns(max(0, until.nanoseconds - self._kernel.now))
        return True
