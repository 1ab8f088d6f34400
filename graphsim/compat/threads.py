"""Layer 7: threading for programs in a launch: Thread, Lock, RLock and Event in simulated time.

A program that spins in a background `threading.Thread`, or guards state with
a Lock, must not start real OS threads or block the one real thread. While a
launch is on, those created from simulated threads are simulated: a Thread is
a simulated thread of the same program, a contended Lock waits in simulated
time, Event.wait() too. Created elsewhere they are the real ones.
"""

from __future__ import annotations

import sys
import threading
import traceback
from collections import deque
from collections.abc import Callable
from typing import Any

import greenlet

from graphsim.errors import GraphsimError
from graphsim.kernel import SimThread, current_thread, seconds_to_ns

_REAL_THREAD = threading.Thread
_REAL_LOCK = threading.Lock
_REAL_RLOCK = threading.RLock
_REAL_EVENT = threading.Event


def _wait(ev: Any, timeout: float | None) -> bool:
    """Block the calling simulated thread on ev (at most timeout seconds); True if ev happened."""
    thread = current_thread()
    if thread is None:
        raise GraphsimError("a simulated lock or event can only wait inside a simulated thread; it was created in a "
                            "launch, so use it from the launched program")
    kernel = thread.kernel
    if timeout is None or timeout < 0:
        kernel.block(ev)
        return True
    kernel.block(kernel.env.any_of([ev, kernel.env.timeout(seconds_to_ns(timeout, what="timeout"))]))
    return bool(ev.triggered)


class SimLock:
    """A Lock whose waiting happens in simulated time (reentrant for RLock)."""

    def __init__(self, reentrant: bool = False) -> None:
        self._reentrant = reentrant
        self._owner: Any = None
        self._count = 0
        self._waiters: deque[tuple[Any, Any]] = deque()

    def _me(self) -> Any:
        return current_thread() or "outside"

    def acquire(self, blocking: bool = True, timeout: float = -1) -> bool:
        me = self._me()
        if self._owner is None:
            self._owner, self._count = me, 1
            return True
        if self._reentrant and self._owner is me:
            self._count += 1
            return True
        if not blocking:
            return False
        thread = current_thread()
        if thread is None:
            raise GraphsimError("this lock is held by a simulated thread; waiting for it outside one would hang")
        ev = thread.kernel.env.event()
        self._waiters.append((me, ev))
        got = _wait(ev, None if timeout < 0 else timeout)
        if not got:
            self._waiters = deque(w for w in self._waiters if w[1] is not ev)
        return got

    def release(self) -> None:
        if self._owner is None:
            raise RuntimeError("release unlocked lock")
        self._count -= 1
        if self._count:
            return
        self._owner = None
        if self._waiters:
            owner, ev = self._waiters.popleft()
            self._owner, self._count = owner, 1  # handed over in arrival order
            ev.succeed()

    def locked(self) -> bool:
        return self._owner is not None

    def __enter__(self) -> bool:
        return self.acquire()

    def __exit__(self, *exc: object) -> None:
        self.release()


def make_lock() -> Any:
    return SimLock() if current_thread() is not None else _REAL_LOCK()


def make_rlock() -> Any:
    return SimLock(reentrant=True) if current_thread() is not None else _REAL_RLOCK()


class SimEvent:
    def __init__(self) -> None:
        self._flag = False
        self._waiting: list[Any] = []

    def is_set(self) -> bool:
        return self._flag

    isSet = is_set

    def set(self) -> None:
        self._flag = True
        for ev in self._waiting:
            if not ev.triggered:
                ev.succeed()
        self._waiting.clear()

    def clear(self) -> None:
        self._flag = False

    def wait(self, timeout: float | None = None) -> bool:
        if self._flag:
            return True
        thread = current_thread()
        if thread is None:
            raise GraphsimError("Event.wait() on a simulated event must run in a simulated thread")
        ev = thread.kernel.env.event()
        self._waiting.append(ev)
        _wait(ev, timeout)
        return self._flag


def make_event() -> Any:
    return SimEvent() if current_thread() is not None else _REAL_EVENT()


class Thread(_REAL_THREAD):
    """threading.Thread: started from a simulated thread, it runs as one (same program)."""

    def start(self) -> None:
        creator = current_thread()
        if creator is None:
            super().start()
            return
        self._sim_done = creator.kernel.env.event()
        target: Callable[[], None] = self.run

        def body() -> None:
            try:
                target()
            except greenlet.GreenletExit:
                raise
            except BaseException:  # as Python's threading does: report it, the process goes on
                print(f"Exception in thread {self.name}:", file=sys.stderr)
                traceback.print_exc(file=sys.stderr)
            finally:
                if not self._sim_done.triggered:
                    self._sim_done.succeed()

        self._sim_thread: SimThread = creator.kernel.spawn(f"thread {self.name}", body)

    def join(self, timeout: float | None = None) -> None:
        done = getattr(self, "_sim_done", None)
        if done is None:
            super().join(timeout)
            return
        if not done.triggered:
            _wait(done, timeout)

    def is_alive(self) -> bool:
        done = getattr(self, "_sim_done", None)
        if done is None:
            return super().is_alive()
        return not done.triggered


PATCHES: dict[str, Any] = {"Thread": Thread, "Lock": make_lock, "RLock": make_rlock, "Event": make_event}
REAL: dict[str, Any] = {"Thread": _REAL_THREAD, "Lock": _REAL_LOCK, "RLock": _REAL_RLOCK, "Event": _REAL_EVENT}
