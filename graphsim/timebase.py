"""Layer 2: Duration, Time and Clock as rclpy spells them, on integer nanoseconds."""

from __future__ import annotations

import math
from functools import total_ordering
from typing import TYPE_CHECKING, Any

from graphsim.kernel import MAX_NS, NS_PER_S, InvalidArgumentError, InvalidArgumentTypeError

if TYPE_CHECKING:
    from graphsim.kernel import Kernel


def _ns(seconds: float, nanoseconds: int, what: str) -> int:
    """seconds + nanoseconds as int nanoseconds; NaN, infinity and values past int64 are refused."""
    if isinstance(seconds, float) and not math.isfinite(seconds):
        raise InvalidArgumentError(f"{what} seconds must be finite, got {seconds!r}; use 0 for 'unspecified'")
    if abs(seconds) > MAX_NS / NS_PER_S:
        raise InvalidArgumentError(f"{what} of {seconds!r} s is outside int64 nanoseconds (about +-292 years)")
    ns = round(seconds * NS_PER_S) + int(nanoseconds)
    if not -MAX_NS - 1 <= ns <= MAX_NS:
        raise InvalidArgumentError(f"{what} of {ns} ns is outside int64 nanoseconds (about +-292 years)")
    return ns


@total_ordering
class Duration:
    """A span of time; rclpy's Duration(seconds=..., nanoseconds=...)."""

    __slots__ = ("nanoseconds",)

    def __init__(self, *, seconds: float = 0, nanoseconds: int = 0) -> None:
        self.nanoseconds = _ns(seconds, nanoseconds, "Duration")

    @classmethod
    def from_ns(cls, ns: int) -> Duration:
        return cls(nanoseconds=ns)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Duration) and other.nanoseconds == self.nanoseconds

    def __lt__(self, other: Duration) -> bool:
        return self.nanoseconds < other.nanoseconds

    def __hash__(self) -> int:
        return hash(self.nanoseconds)

    def __repr__(self) -> str:
        return f"Duration(nanoseconds={self.nanoseconds})"

    def seconds(self) -> float:
        return self.nanoseconds / NS_PER_S

    def __add__(self, other: Duration) -> Duration:
        return Duration(nanoseconds=self.nanoseconds + other.nanoseconds)

    def __sub__(self, other: Duration) -> Duration:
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


@total_ordering
class Time:
    """A point on the simulated clock."""

    __slots__ = ("clock_type", "nanoseconds")

    def __init__(self, *, seconds: float = 0, nanoseconds: int = 0, clock_type: int = 1) -> None:
        self.nanoseconds = _ns(seconds, nanoseconds, "Time")
        self.clock_type = clock_type  # ROS_TIME

    def seconds_nanoseconds(self) -> tuple[int, int]:
        return divmod(self.nanoseconds, NS_PER_S)

    def __sub__(self, other: Any) -> Any:
        if isinstance(other, Duration):
            return Time(nanoseconds=self.nanoseconds - other.nanoseconds)
        return Duration(nanoseconds=self.nanoseconds - other.nanoseconds)

    def __add__(self, other: Duration) -> Time:
        return Time(nanoseconds=self.nanoseconds + other.nanoseconds)

    def to_msg(self) -> Any:
        from graphsim.msgs.builtin_interfaces import Time as TimeMsg

        sec, nsec = divmod(self.nanoseconds, NS_PER_S)
        return TimeMsg(sec=sec, nanosec=nsec)

    @classmethod
    def from_msg(cls, msg: Any, clock_type: int = 1) -> Time:
        return cls(nanoseconds=msg.sec * NS_PER_S + msg.nanosec, clock_type=clock_type)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Time) and other.nanoseconds == self.nanoseconds

    def __lt__(self, other: Time) -> bool:
        return self.nanoseconds < other.nanoseconds

    def __hash__(self) -> int:
        return hash(self.nanoseconds)

    def __repr__(self) -> str:
        return f"Time(nanoseconds={self.nanoseconds})"


class Clock:
    """Every node's clock: the simulated clock (ROS2-BEHAVIOUR D3)."""

    __slots__ = ("_kernel", "clock_type")

    def __init__(self, kernel: Kernel, clock_type: int = 1) -> None:
        self._kernel = kernel
        self.clock_type = clock_type

    def now(self) -> Time:
        return Time(nanoseconds=self._kernel.now, clock_type=self.clock_type)

    def sleep_for(self, rel_time: Duration) -> bool:
        self._kernel.sleep_ns(max(0, rel_time.nanoseconds))
        return True

    def sleep_until(self, until: Time) -> bool:
        self._kernel.sleep_ns(max(0, until.nanoseconds - self._kernel.now))
        return True
