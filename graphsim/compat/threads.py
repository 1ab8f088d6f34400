"""Layer 7: threading for programs in a launch, in simulated time.

A program that spins in a background `threading.Thread`, or guards state with
a Lock, must not start real OS threads or block the one real thread. While a
launch is on, those created from simulated threads are simulated: a Thread is
a simulated thread of the same program, a contended Lock waits in simulated
time, and so do Event.wait() and Condition.wait(). Created elsewhere they are
the real ones.

Python's own Semaphore, BoundedSemaphore, Barrier and queue.Queue (and its
kin) are built on Lock and Condition and read the clock through
threading._time and queue.time: with those three simulated, their timeouts
are simulated seconds too (q.get(timeout=2.0) gives up 2 simulated seconds
later), and a put() wakes a waiting get() at the put's simulated instant.
concurrent.futures' ThreadPoolExecutor builds on Thread, Lock and SimpleQueue,
so its workers are simulated threads; threading.Timer, which subclasses the
real Thread, is replaced by a simulated one. An asyncio event loop made in a
simulated thread gets a SimSelector: its waits are simulated seconds too.
"""

from __future__ import annotations

import asyncio
import concurrent.futures.thread as _futures_thread
import queue
import selectors
import sys
import threading
import time
import traceback
from collections import deque
from collections.abc import Callable
from typing import Any

import greenlet

from graphsim.errors import GraphsimError
from graphsim.kernel import current_thread, seconds_to_ns
from graphsim.simthread import SimThread

_REAL_THREAD = threading.Thread
_REAL_TIMER = threading.Timer
_REAL_DEFAULT_SELECTOR = selectors.DefaultSelector
_REAL_LOCK = threading.Lock
_REAL_RLOCK = threading.RLock
_REAL_EVENT = threading.Event
_REAL_CONDITION = threading.Condition
_REAL_SIMPLE_QUEUE = queue.SimpleQueue
_REAL_MONOTONIC = time.monotonic
_REAL_CURRENT_THREAD = threading.current_thread
_REAL_ENUMERATE = threading.enumerate
_REAL_ACTIVE_COUNT = threading.active_count
_REAL_THREADING_TIME = threading._time  # type: ignore[attr-defined]
_REAL_QUEUE_TIME = queue.time  # type: ignore[attr-defined]
# Every ThreadPoolExecutor.submit() holds this module-level lock while it starts a worker, which waits in
# simulated time: a real lock there would block the process when another program's thread submits meanwhile.
_REAL_POOLS_LOCK = _futures_thread._global_shutdown_lock  # type: ignore[attr-defined]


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
    kernel.block(ev, seconds_to_ns(timeout, what="timeout"))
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

    def _release_save(self) -> tuple[Any, int]:
        """Release it entirely, whatever the recursion count (Condition.wait)."""
        saved = (self._owner, self._count)
        self._count = 1
        self.release()
        return saved

    def _acquire_restore(self, saved: tuple[Any, int]) -> None:
        self.acquire()
        self._owner, self._count = saved

    def _is_owned(self) -> bool:
        return self._owner is not None and self._owner is self._me()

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
        ev = thread.kernel.signal()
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

    def _at_fork_reinit(self) -> None:
        """What a forked child does to its copy (modules hand it to os.register_at_fork): unlocked."""
        self._owner, self._count = None, 0
        self._waiters = deque()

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
        ev = thread.kernel.signal()
        self._waiting.append(ev)
        _wait(ev, timeout)
        return self._flag


def make_event() -> Any:
    return SimEvent() if current_thread() is not None else _REAL_EVENT()


class SimCondition:
    """threading.Condition in simulated time: wait() releases the lock until notify() or the timeout."""

    def __init__(self, lock: Any = None) -> None:
        self._lock = lock if lock is not None else SimLock(reentrant=True)  # Condition's default is an RLock
        self.acquire = self._lock.acquire
        self.release = self._lock.release
        self._waiters: deque[Any] = deque()

    def __enter__(self) -> bool:
        return bool(self._lock.__enter__())

    def __exit__(self, *exc: object) -> None:
        self._lock.__exit__(*exc)

    def _owned(self) -> bool:
        owned = getattr(self._lock, "_is_owned", None)
        return bool(owned()) if owned is not None else bool(self._lock.locked())

    def wait(self, timeout: float | None = None) -> bool:
        if not self._owned():
            raise RuntimeError("cannot wait on un-acquired lock")
        thread = current_thread()
        if thread is None:
            raise GraphsimError("Condition.wait() on a simulated condition must run in a simulated thread")
        ev = thread.kernel.signal()
        self._waiters.append(ev)
        saved: Any = self._lock._release_save() if hasattr(self._lock, "_release_save") else self._lock.release()
        try:
            got = _wait(ev, timeout)
        finally:
            if hasattr(self._lock, "_acquire_restore"):
                self._lock._acquire_restore(saved)
            else:
                self._lock.acquire()
        if not got and ev in self._waiters:
            self._waiters.remove(ev)
        return got

    def wait_for(self, predicate: Callable[[], Any], timeout: float | None = None) -> Any:
        result = predicate()
        if result:
            return result
        thread = current_thread()
        deadline = None
        if timeout is not None and thread is not None:
            deadline = thread.kernel.now + seconds_to_ns(max(0.0, timeout), what="timeout")
        while not result:
            left = None
            if deadline is not None and thread is not None:
                left = (deadline - thread.kernel.now) / 1e9
                if left <= 0:
                    break
            self.wait(left)
            result = predicate()
        return result

    def notify(self, n: int = 1) -> None:
        if not self._owned():
            raise RuntimeError("cannot notify on un-acquired lock")
        while n > 0 and self._waiters:
            ev = self._waiters.popleft()
            if not ev.triggered:
                ev.succeed()
                n -= 1

    def notify_all(self) -> None:
        self.notify(len(self._waiters))

    notifyAll = notify_all


def make_condition(lock: Any = None) -> Any:
    return SimCondition(lock) if current_thread() is not None or isinstance(lock, SimLock) else _REAL_CONDITION(lock)


def make_simple_queue() -> Any:
    """queue.SimpleQueue is C code that blocks the OS thread: in a simulated thread, Python's own version
    (built on a Semaphore, so simulated too)."""
    return queue._PySimpleQueue() if current_thread() is not None else _REAL_SIMPLE_QUEUE()  # type: ignore[attr-defined]


def _clock() -> float:
    """time.monotonic for threading and queue: simulated seconds in a simulated thread."""
    thread = current_thread()
    return _REAL_MONOTONIC() if thread is None else thread.kernel.now / 1e9


class Thread(_REAL_THREAD):
    """threading.Thread: started from a simulated thread, it runs as one (same program)."""

    def start(self) -> None:
        creator = current_thread()
        if creator is None:
            super().start()
            return
        self._sim_done = creator.kernel.signal()
        target: Callable[[], None] = self.run

        def body() -> None:
            try:
                target()
            except greenlet.GreenletExit:
                raise
            except BaseException as exc:  # as Python's threading does: report it, the process goes on
                from graphsim.compat.launcher import LaunchEnded

                if isinstance(exc, LaunchEnded):
                    return  # the launch's end woke it: the thread just ends
                print(f"Exception in thread {self.name}:", file=sys.stderr)
                traceback.print_exc(file=sys.stderr)
            finally:
                if not self._sim_done.triggered:
                    self._sim_done.succeed()

        self._sim_thread: SimThread = creator.kernel.spawn(f"thread {self.name}", body)
        self._sim_thread.view = self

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


def is_pool_worker(thread: Any) -> bool:
    """Is this a concurrent.futures ThreadPoolExecutor's worker?"""
    return thread in _futures_thread._threads_queues  # type: ignore[attr-defined]


def end_pool_worker(thread: Any) -> None:
    """The end of a program for a ThreadPoolExecutor's worker, as the end of its interpreter is: its pool
    shuts down and a None in its work queue lets the workers return once their current item is done
    (concurrent.futures' exit hook, for this one program's pools: its global flag would refuse every later
    launch's pools). Nothing for any other thread."""
    work_queue = _futures_thread._threads_queues.get(thread)  # type: ignore[attr-defined]
    if work_queue is None:
        return
    pool = thread._args[0]()  # the worker's weak reference to its pool
    if pool is not None:
        pool._shutdown = True
    work_queue.put(None)


class Timer(Thread):
    """threading.Timer: a thread that calls `function` after `interval` seconds unless cancel()ed first.
    Python's own subclasses the real Thread, so it would start an OS thread; this one is simulated, and
    waits simulated seconds."""

    def __init__(self, interval: float, function: Callable[..., Any], args: Any = None,
                 kwargs: dict[str, Any] | None = None) -> None:
        super().__init__()
        self.interval = interval
        self.function = function
        self.args = args if args is not None else []
        self.kwargs = kwargs if kwargs is not None else {}
        self.finished = threading.Event()

    def cancel(self) -> None:
        """Stop it, if it has not called its function yet."""
        self.finished.set()

    def run(self) -> None:
        self.finished.wait(self.interval)
        if not self.finished.is_set():
            self.function(*self.args, **self.kwargs)
        self.finished.set()


class _ThreadView(_REAL_THREAD):
    """What threading.current_thread() and enumerate() show for a simulated thread no Thread() started:
    a program's MainThread, an executor's pool threads (ThreadPoolExecutor-K_N)."""

    def __init__(self, sim: SimThread, name: str) -> None:
        super().__init__(name=name, daemon=name != "MainThread")
        self._sim = sim

    def is_alive(self) -> bool:
        return not self._sim.dead

    def join(self, timeout: float | None = None) -> None:
        raise RuntimeError("graphsim: this simulated thread was not started with threading.Thread; it cannot be "
                           "joined")


def _view(sim: SimThread) -> Any:
    if sim.view is None:
        program = sim.program
        main = program is not None and getattr(program, "thread", None) is sim
        sim.view = _ThreadView(sim, "MainThread" if main else sim.name)
    return sim.view


def sim_current_thread() -> Any:
    """threading.current_thread(): the simulated thread's Thread in a launch, else the real one."""
    sim = current_thread()
    return _REAL_CURRENT_THREAD() if sim is None else _view(sim)


def sim_enumerate() -> list[Any]:
    """threading.enumerate(): the live threads of the calling program (a process sees only its own)."""
    sim = current_thread()
    if sim is None:
        return _REAL_ENUMERATE()
    return [_view(t) for t in sim.kernel.threads if t.program is sim.program and not t.dead and not t.driving]


def sim_active_count() -> int:
    return len(sim_enumerate())


# How often an idle asyncio loop (nothing scheduled) looks at its file descriptors, in simulated ns: another
# thread's call_soon_threadsafe writes to one, which no simulated event announces.
IDLE_LOOP_POLL_NS = 1_000_000


class SimSelector(selectors.BaseSelector):
    """The selector of an asyncio event loop made in a simulated thread: it holds the loop's file
    descriptors in a real selector, polls them without blocking, and waits in simulated time instead
    (`await asyncio.sleep(0.5)` is half a simulated second). A loop with nothing scheduled looks again
    every IDLE_LOOP_POLL_NS, so what another thread hands it arrives up to that much later."""

    def __init__(self) -> None:
        self._real = _REAL_DEFAULT_SELECTOR()

    def register(self, fileobj: Any, events: int, data: Any = None) -> selectors.SelectorKey:
        return self._real.register(fileobj, events, data)

    def unregister(self, fileobj: Any) -> selectors.SelectorKey:
        return self._real.unregister(fileobj)

    def modify(self, fileobj: Any, events: int, data: Any = None) -> selectors.SelectorKey:
        return self._real.modify(fileobj, events, data)

    def get_map(self) -> Any:
        return self._real.get_map()

    def close(self) -> None:
        self._real.close()

    def select(self, timeout: float | None = None) -> list[tuple[selectors.SelectorKey, int]]:
        thread = current_thread()
        if thread is None:  # used outside the simulation after all: the real wait
            return self._real.select(timeout)
        ready = self._real.select(0)
        if ready or (timeout is not None and timeout <= 0):
            return ready
        if timeout is not None:
            thread.kernel.sleep_ns(max(1, seconds_to_ns(timeout, what="an asyncio wait")))
            return self._real.select(0)
        while not ready:
            thread.kernel.sleep_ns(IDLE_LOOP_POLL_NS)
            ready = self._real.select(0)
        return ready


def make_selector() -> Any:
    return SimSelector() if current_thread() is not None else _REAL_DEFAULT_SELECTOR()


# asyncio keeps one running loop per OS thread, and simulated threads share the caller's: without a slot of
# their own, a program's asyncio.run() in a notebook (whose kernel's loop is running) would refuse to start,
# and a loop running in one simulated thread would be "running" in all of them. The slot is an attribute of
# the greenlet (a switch is frequent: no weak dictionary).
_get_running_loop = asyncio._get_running_loop
_set_running_loop = asyncio._set_running_loop


def swap_running_loop(event: str, args: Any) -> None:
    """greenlet's switch hook: keep the leaving greenlet's running loop, give the arriving one its own."""
    if event == "switch" or event == "throw":
        origin, target = args
        running = _get_running_loop()
        if running is not None or getattr(origin, "_asyncio_running_loop", None) is not None:
            origin._asyncio_running_loop = running
        _set_running_loop(getattr(target, "_asyncio_running_loop", None))


# (module, attribute) -> simulated / real. threading's Semaphore, BoundedSemaphore and Barrier build on its
# Condition, Lock and _time; queue's classes on threading's Lock and Condition and queue.time.
PATCHES: dict[tuple[Any, str], Any] = {
    (threading, "Thread"): Thread, (threading, "Timer"): Timer, (threading, "Lock"): make_lock,
    (threading, "RLock"): make_rlock,
    (threading, "Event"): make_event, (threading, "Condition"): make_condition, (threading, "_time"): _clock,
    (queue, "time"): _clock, (queue, "SimpleQueue"): make_simple_queue,
    (threading, "current_thread"): sim_current_thread, (threading, "enumerate"): sim_enumerate,
    (threading, "active_count"): sim_active_count, (selectors, "DefaultSelector"): make_selector,
}
REAL: dict[tuple[Any, str], Any] = {
    (threading, "Thread"): _REAL_THREAD, (threading, "Timer"): _REAL_TIMER, (threading, "Lock"): _REAL_LOCK,
    (threading, "RLock"): _REAL_RLOCK,
    (threading, "Event"): _REAL_EVENT, (threading, "Condition"): _REAL_CONDITION,
    (threading, "_time"): _REAL_THREADING_TIME, (queue, "time"): _REAL_QUEUE_TIME,
    (queue, "SimpleQueue"): _REAL_SIMPLE_QUEUE, (threading, "current_thread"): _REAL_CURRENT_THREAD,
    (threading, "enumerate"): _REAL_ENUMERATE, (threading, "active_count"): _REAL_ACTIVE_COUNT,
    (selectors, "DefaultSelector"): _REAL_DEFAULT_SELECTOR,
    (_futures_thread, "_global_shutdown_lock"): _REAL_POOLS_LOCK,
}


def session_patches() -> dict[tuple[Any, str], Any]:
    """PATCHES, and what each mirror session needs new: the pools' lock, which no earlier launch can have
    left held by a thread that is gone."""
    return {**PATCHES, (_futures_thread, "_global_shutdown_lock"): SimLock()}
