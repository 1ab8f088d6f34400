"""Layer 3: guard conditions and Rate.

A guard condition is triggered by user code and dispatched like any entity
(C1 runs them after subscriptions). A Rate is built on a timer, as in rclpy,
so Rate.sleep() wakes only while an executor spins the node (pitfall I8).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from graphsim.errors import GraphsimError, SleepInterruptedError
from graphsim.kernel import Kernel, current_thread
from graphsim.transport.entity import EntityHandle, Job, NodeEntity


class GuardCondition(NodeEntity):
    _destroy_with = "destroy_guard_condition"

    def __init__(self, owner: Any, callback: Callable[[], Any] | None, entity_id: str, *,
                 callback_group: Any) -> None:
        self.owner = owner
        self.owner_fqn = owner.fqn
        self.callback = callback
        self.entity_id = entity_id
        self.callback_group = callback_group
        self.runs = 0
        self.busy_ns = 0
        self._triggered = False
        self._destroyed = False

    def _destroy(self) -> None:
        self._destroyed = True
        self._triggered = False

    def trigger(self) -> None:
        self._triggered = True
        self.owner._waker.executor.notify()

    def is_ready(self, now: int) -> bool:
        return self._triggered

    def take(self) -> Job | None:
        if not self._triggered:
            return None
        self._triggered = False
        return (self.callback or _nothing), (), 0

    @property
    def handle(self) -> EntityHandle:
        return EntityHandle(self, lambda: self._destroyed)


def _nothing() -> None:
    pass


class Rate:
    """rclpy's Rate: sleep() returns at the next tick of a timer of period 1/frequency."""

    def __init__(self, kernel: Kernel, timer: Any) -> None:
        self._kernel = kernel
        self._timer = timer
        self._fired = False
        self._waiters: list[Any] = []
        self._destroyed = False
        timer.callback = self._tick

    @property
    def timer(self) -> Any:
        """The timer it ticks on (one of its node's timers until destroy_rate)."""
        return self._timer

    def _tick(self) -> None:
        self._fired = True
        for ev in self._waiters:
            if not ev.triggered:
                ev.succeed()
        self._waiters.clear()

    def sleep(self) -> None:
        """Until the next tick; SleepInterruptedError if the rate is destroyed (or its context shut down)."""
        if self._destroyed:
            raise SleepInterruptedError("this Rate was destroyed (or its context shut down); create a new one "
                                        "with node.create_rate()")
        if current_thread() is None:
            raise GraphsimError("Rate.sleep() blocks in simulated time, so it must run in a program or callback")
        if not self._fired:
            ev = self._kernel.signal()
            self._waiters.append(ev)
            self._kernel.block(ev)
            if self._destroyed:
                raise SleepInterruptedError("the Rate was destroyed (or its context shut down) during sleep()")
        self._fired = False

    def destroy(self) -> None:
        """Stop ticking; a sleep() in progress wakes and raises."""
        if self._destroyed:
            return
        self._destroyed = True
        self._timer.cancel()
        waiters, self._waiters = self._waiters, []
        for ev in waiters:
            if not ev.triggered:
                ev.succeed()
