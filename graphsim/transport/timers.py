"""Layer 3: timers on the simulated clock (ROS2-BEHAVIOUR D1, D2).

The first call is due at creation + period. Each call moves the next due time
one period on; if that is still not after now, it jumps to the first grid
point after now, so missed ticks collapse into one late call and the grid is
kept. cancel() stops calls; reset() restarts from now (and un-cancels).
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

from mypy_extensions import mypyc_attr

from graphsim.errors import InvalidHandleError
from graphsim.kernel import Kernel, Wakeup
from graphsim.kernel_errors import InvalidArgumentError
from graphsim.stats import TimerStatistics
from graphsim.timebase import ClockType, Time
from graphsim.transport.entity import EntityHandle, Job, NodeEntity, Waker


class TimerInfo:
    """What a timer callback that takes one argument receives (rclpy's TimerInfo): when the call was due,
    and when it is made (later if the executor was busy)."""

    __slots__ = ("_actual", "_expected")

    def __init__(self, *, expected_call_time: int = 0, actual_call_time: int = 0,
                 clock_type: ClockType = ClockType.ROS_TIME) -> None:
        self._expected = Time(nanoseconds=expected_call_time, clock_type=clock_type)
        self._actual = Time(nanoseconds=actual_call_time, clock_type=clock_type)

    @property
    def expected_call_time(self) -> Time:
        return self._expected

    @property
    def actual_call_time(self) -> Time:
        return self._actual


def _wants_info(callback: Callable[..., Any]) -> bool:
    """Does the callback take a TimerInfo (a positional parameter without a default)?"""
    try:
        parameters = inspect.signature(callback).parameters.values()
    except (TypeError, ValueError):
        return False
    return any(p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) and p.default is p.empty for p in parameters)


def _no_callback() -> None:
    """A timer made with callback None (rclpy takes one): each of its calls fails, as rclpy's executor does."""
    raise TypeError("this timer was created with callback None, which is not callable")


@mypyc_attr(allow_interpreted_subclasses=True)
class Timer(NodeEntity):
    _destroy_with = "destroy_timer"
    __slots__ = ("_armed", "_cancelled", "_cost", "_destroyed", "_info", "_kernel", "_last", "_next", "_period",
                 "_waker", "callback", "calls", "clock")

    def __init__(
        self,
        kernel: Kernel,
        owner: Any,
        period_ns: int,
        callback: Callable[..., Any] | None,
        entity_id: str,
        *,
        callback_group: Any,
        autostart: bool = True,
        cost: int | Callable[[Any], int] = 0,
        clock: Any = None,
    ) -> None:
        # What the hot path reads first (compiled, attributes are laid out in the order they are first assigned).
        self.owner = owner
        self.owner_fqn = owner.fqn
        self.entity_id = entity_id
        self.callback_group = callback_group
        self.runs = 0
        self.busy_ns = 0
        self._armed: Wakeup | None = None  # the pending wake-up; an older one that fires is ignored
        self._cancelled = not autostart
        self._waker: Waker = owner._waker
        self._kernel = kernel
        self._next = kernel.now + period_ns
        self._period = period_ns
        self._last = kernel.now  # rcl counts from creation until the first call
        self.calls = 0
        self._cost = cost
        self._info = callback is not None and _wants_info(callback)  # rclpy hands such a callback a TimerInfo
        self.callback: Callable[..., Any] = callback if callback is not None else _no_callback
        self._destroyed = False
        self.clock = clock  # the rclpy Clock it was made on (every clock reads simulated time here)
        if autostart:
            self._arm()

    # -- rclpy surface ----------------------------------------------------------
    @property
    def timer_period_ns(self) -> int:
        return self._period

    @timer_period_ns.setter
    def timer_period_ns(self, value: int) -> None:
        """A new period, as rcl_timer_exchange_period sets it: the call already due stays when it is (and a
        cancelled timer stays cancelled); the calls after it step by the new period."""
        period = int(value)
        if period < 0:
            raise InvalidArgumentError(f"timer period must be >= 0 ns, got {period}")
        self._period = period

    def is_canceled(self) -> bool:
        return self._cancelled

    def cancel(self) -> None:
        self._cancelled = True
        self._armed = None

    def reset(self) -> None:
        if self._destroyed:
            raise InvalidHandleError(f"{self.entity_id} was destroyed; create a new timer")
        self._cancelled = False
        self._next = self._kernel.now + self._period
        self._arm()

    def is_ready(self, now: int | None = None) -> bool:
        if now is None:
            now = self._kernel.now
        return not self._cancelled and now >= self._next

    def time_until_next_call(self) -> int | None:
        """Nanoseconds until the next call (negative if overdue), None if cancelled."""
        if self._cancelled:
            return None
        return self._next - self._kernel.now

    def time_since_last_call(self) -> int:
        """Nanoseconds since the last call was taken, or since creation before the first (as rcl;
        reset() does not restart it)."""
        return self._kernel.now - self._last

    @property
    def next_call_ns(self) -> int:
        return self._next

    @property
    def cost(self) -> int | Callable[[Any], int]:
        """Its callback's cost: fixed ns, or a function drawing one (with a .distribution)."""
        return self._cost

    @property
    def handle(self) -> EntityHandle:
        return EntityHandle(self, lambda: self._destroyed)

    # -- executor side ------------------------------------------------------------
    def take(self) -> Job | None:
        now = self._kernel.now
        if self._cancelled or now < self._next:
            return None
        period = self._period
        due = self._next
        nxt = self._next + period
        if nxt <= now and period:
            nxt += ((now - nxt) // period + 1) * period
        elif not period:
            nxt = now
        self._next = nxt
        self._last = now
        self.calls += 1
        self._arm()
        cost = self._cost
        args = (TimerInfo(expected_call_time=due, actual_call_time=now),) if self._info else ()
        return self.callback, args, cost if cost.__class__ is int else cost(None)  # type: ignore[operator]

    def _arm(self) -> None:
        armed = self._armed
        if armed is not None and armed.callbacks is None:  # processed: the same Wakeup can wait again
            self._kernel.schedule_at(armed, self._next)
        else:
            self._armed = self._kernel.call_at(self._next, self._fire)

    def _fire(self, wakeup: object) -> None:
        if wakeup is self._armed and not self._cancelled:  # not superseded by a reset() or cancel()
            self._waker.executor.notify_last()  # nothing follows in this event

    def statistics(self) -> TimerStatistics:
        return TimerStatistics(node=self.owner_fqn, period_ns=self._period, calls=self.calls, busy_ns=self.busy_ns)

    def _destroy(self) -> None:
        self.cancel()
        self._destroyed = True
