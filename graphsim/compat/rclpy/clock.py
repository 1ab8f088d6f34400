"""rclpy.clock: every clock reads the simulated clock (ROS2-BEHAVIOUR D3).

A ROSClock can be switched to ROS time (a TimeSource does it under use_sim_time): its time is then the
override set from /clock, which moves only when told, and time-jump callbacks run as in rcl: before and
after a jump larger than their threshold, and when ROS time is activated or deactivated.
"""

from __future__ import annotations

from collections.abc import Callable
from enum import IntEnum
from typing import Any

from graphsim.compat.program import current_program
from graphsim.compat.rclpy.clock_type import ClockType
from graphsim.compat.rclpy.exceptions import NotInitializedException
from graphsim.timebase import Clock as _SimClock
from graphsim.timebase import Duration, Time
from graphsim.transport.entity import EntityHandle


class ClockChange(IntEnum):
    """rcl_clock_change_t."""

    ROS_TIME_NO_CHANGE = 1
    ROS_TIME_ACTIVATED = 2
    ROS_TIME_DEACTIVATED = 3
    SYSTEM_TIME_NO_CHANGE = 4


class JumpThreshold:
    """When a jump callback runs: a forward jump of at least min_forward, a backward one of at least
    |min_backward|, or (on_clock_change) ROS time being switched on or off."""

    def __init__(self, *, min_forward: Duration | None, min_backward: Duration | None,
                 on_clock_change: bool = True) -> None:
        if min_forward is not None and min_forward.nanoseconds <= 0:
            raise ValueError("min_forward must be a positive duration, or None to disable")
        if min_backward is not None and min_backward.nanoseconds >= 0:
            raise ValueError("min_backward must be a negative duration, or None to disable")
        if min_forward is None and min_backward is None and not on_clock_change:
            raise ValueError("At least one jump threshold must be enabled: give min_forward, min_backward or "
                             "on_clock_change=True")
        self.min_forward = min_forward
        self.min_backward = min_backward
        self.on_clock_change = on_clock_change

    def exceeded(self, jump: TimeJump) -> bool:
        if jump.clock_change in (ClockChange.ROS_TIME_ACTIVATED, ClockChange.ROS_TIME_DEACTIVATED):
            return self.on_clock_change
        ns = jump.delta.nanoseconds
        return ((self.min_forward is not None and ns >= self.min_forward.nanoseconds)
                or (self.min_backward is not None and ns <= self.min_backward.nanoseconds))


class TimeJump:
    def __init__(self, clock_change: ClockChange, delta: Duration) -> None:
        self.clock_change = clock_change
        self.delta = delta


class JumpHandle:
    """A registered pair of jump callbacks; unregister() (or the end of a `with` block) removes it."""

    def __init__(self, *, clock: Clock, threshold: JumpThreshold, pre_callback: Callable[[], Any] | None,
                 post_callback: Callable[[TimeJump], Any] | None) -> None:
        if pre_callback is None and post_callback is None:
            raise ValueError("at least one of pre_callback and post_callback must be given")
        self._clock: Clock | None = clock
        self.threshold = threshold
        self.pre_callback = pre_callback
        self.post_callback = post_callback
        clock._jump_handles.append(self)

    def unregister(self) -> None:
        if self._clock is not None:
            self._clock._jump_handles.remove(self)
            self._clock = None

    def __enter__(self) -> JumpHandle:
        return self

    def __exit__(self, *exc: object) -> None:
        self.unregister()


class Clock(_SimClock):
    """Clock(clock_type=...) as user code makes it: the program's simulated clock."""

    def __new__(cls, *, clock_type: ClockType = ClockType.SYSTEM_TIME, _kernel: Any = None) -> Clock:
        # As rclpy's: Clock(clock_type=ROS_TIME) is a ROSClock.
        if clock_type == ClockType.ROS_TIME and cls is Clock:
            return super().__new__(ROSClock)
        return super().__new__(cls)

    def __init__(self, *, clock_type: ClockType = ClockType.SYSTEM_TIME, _kernel: Any = None) -> None:
        if not isinstance(clock_type, ClockType):
            raise TypeError(f"clock_type must be a ClockType, got {clock_type!r}")
        super().__init__(_kernel or current_program().world.kernel, int(clock_type))
        self._jump_handles: list[JumpHandle] = []
        self._sleepers: list[Any] = []  # simulated events woken when the time jumps or ROS time toggles
        self._toggles = 0  # times ROS time was switched on or off: a sleep across one returns False

    def __repr__(self) -> str:
        return f"Clock(clock_type={ClockType(self.clock_type).name})"

    @property
    def handle(self) -> EntityHandle:
        """rclpy's C handle of the clock: `with clock.handle:`, and what the C API's timers are made on."""
        return EntityHandle(self, lambda: False)

    def create_jump_callback(self, threshold: JumpThreshold, *, pre_callback: Callable[[], Any] | None = None,
                             post_callback: Callable[[TimeJump], Any] | None = None) -> JumpHandle:
        return JumpHandle(clock=self, threshold=threshold, pre_callback=pre_callback, post_callback=post_callback)

    def _jumped(self, jump: TimeJump, pre: bool) -> None:
        for handle in list(self._jump_handles):
            if handle.threshold.exceeded(jump):
                if pre and handle.pre_callback is not None:
                    handle.pre_callback()
                elif not pre and handle.post_callback is not None:
                    handle.post_callback(jump)
        if not pre:
            if jump.clock_change in (ClockChange.ROS_TIME_ACTIVATED, ClockChange.ROS_TIME_DEACTIVATED):
                self._toggles += 1
            sleepers, self._sleepers = self._sleepers, []
            for ev in sleepers:
                if not ev.triggered:
                    ev.succeed()

    def sleep_until(self, until: Time, context: Any = None) -> bool:
        """Sleep until this clock reaches `until`: True; False if the context shuts down first."""
        if not isinstance(until, Time):
            raise TypeError(f"until must be a Time, got {type(until).__name__}")
        if until.clock_type != self.clock_type:
            raise ValueError("until's clock type does not match this clock's type")
        if context is None:
            from graphsim.compat.rclpy import get_default_context

            context = get_default_context()
        if not context.ok():
            raise NotInitializedException()
        kernel = self._kernel
        toggles = self._toggles
        while context.ok():
            if self._toggles != toggles:
                return False  # ROS time was switched on or off meanwhile (rcl ends the sleep)
            now = self.now()
            if now.nanoseconds >= until.nanoseconds:
                return True
            ev = kernel.signal()
            self._sleepers.append(ev)

            def wake(ev: Any = ev) -> None:
                if not ev.triggered:
                    ev.succeed()

            context.on_shutdown(wake)
            try:
                if self._ros_time_active():
                    kernel.block(ev)  # ROS time moves only when set: wait for that (or shutdown)
                else:
                    kernel.block(ev, until.nanoseconds - now.nanoseconds)
            finally:
                context.forget_on_shutdown(wake)
                if ev in self._sleepers:
                    self._sleepers.remove(ev)
        return False

    def sleep_for(self, rel_time: Duration, context: Any = None) -> bool:
        if not isinstance(rel_time, Duration):
            raise TypeError(f"rel_time must be a Duration, got {type(rel_time).__name__}")
        if rel_time.nanoseconds <= 0:  # nothing to wait for (and no negative Time near the clock's start)
            return self.sleep_until(self.now(), context)
        return self.sleep_until(self.now() + rel_time, context)

    def _ros_time_active(self) -> bool:
        return False


class ROSClock(Clock):
    """The ROS-time clock: the simulated clock, or, with ROS time active, the time last set from /clock."""

    def __init__(self, *, clock_type: ClockType = ClockType.ROS_TIME, _kernel: Any = None) -> None:
        if clock_type != ClockType.ROS_TIME:
            raise ValueError(f"a ROSClock's clock type is ROS_TIME, got {clock_type!r}")
        super().__init__(clock_type=ClockType.ROS_TIME, _kernel=_kernel)
        self._active = False
        self._override = 0

    @property
    def ros_time_is_active(self) -> bool:
        return self._active

    def _ros_time_active(self) -> bool:
        return self._active

    def now(self) -> Time:
        if self._active:
            return Time(nanoseconds=self._override, clock_type=self.clock_type)
        return super().now()

    def _set_ros_time_is_active(self, enabled: bool) -> None:
        if enabled == self._active:
            return
        before = self.now()
        change = ClockChange.ROS_TIME_ACTIVATED if enabled else ClockChange.ROS_TIME_DEACTIVATED
        self._jumped(TimeJump(change, Duration()), pre=True)
        self._active = enabled
        self._jumped(TimeJump(change, Duration(nanoseconds=self.now().nanoseconds - before.nanoseconds)),
                     pre=False)

    def set_ros_time_override(self, time: Time) -> None:
        """The ROS time now (a TimeSource sets it from /clock); a jump while ROS time is active."""
        delta = time.nanoseconds - self._override
        if not self._active:
            self._override = time.nanoseconds
            return
        jump = TimeJump(ClockChange.ROS_TIME_NO_CHANGE, Duration(nanoseconds=delta))
        self._jumped(jump, pre=True)
        self._override = time.nanoseconds
        self._jumped(jump, pre=False)


__all__ = ["Clock", "ClockChange", "ClockType", "JumpHandle", "JumpThreshold", "ROSClock", "TimeJump"]
