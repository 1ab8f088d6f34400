"""Layer 4: executors simulated in sim time.

An executor has `num_threads` workers. A worker takes the next ready entity
of the current wait cycle, runs its callback (the cost elapses first, then the
body), and comes back; when the cycle is used up its DispatchPolicy builds the
next one, and when nothing is ready it waits for a wake-up (a delivery, a
timer coming due, a callback group freed). Those steps are one generator,
Executor._steps, whatever carries them: in the World API a _Worker that
events resume (its callbacks run on the kernel's driver), in a program the
thread that spins. Only one thing ever runs at a time, so runs are
deterministic.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Coroutine, Generator, Sequence
from typing import Any, Final, NamedTuple, Protocol, TypeVar

from greenlet import GreenletExit, getcurrent
from mypy_extensions import mypyc_attr

from graphsim.errors import CallbackError, GraphsimError
from graphsim.eventkinds import CALLBACK_END, CALLBACK_ERROR, CALLBACK_START
from graphsim.executor.groups import CallbackGroup
from graphsim.kernel import Kernel, Running, Signal, Wakeup, current_thread, seconds_to_ns
from graphsim.kernel_errors import InvalidArgumentTypeError
from graphsim.simthread import SimThread
from graphsim.stats import ExecutorStatistics
from graphsim.transport.entity import Dispatchable, Job, Notifiable
from graphsim.transport.futures import Future

# Fixed instead of the CPU count so that a run is the same on every machine (C4).
DEFAULT_NUM_THREADS = 4

# What Executor._steps yields besides a wait in ns (0: behind the work due at this instant): nothing is ready.
IDLE: Final = -1
T = TypeVar("T")


class WaitSet(NamedTuple):
    """A node's entities by kind, each kind in creation order: what a DispatchPolicy orders."""

    timers: tuple[Dispatchable, ...] = ()
    subscriptions: tuple[Dispatchable, ...] = ()
    guard_conditions: tuple[Dispatchable, ...] = ()
    clients: tuple[Dispatchable, ...] = ()
    services: tuple[Dispatchable, ...] = ()
    waitables: tuple[Dispatchable, ...] = ()  # action servers and clients, then QoS event queues


class ExecutableNode(Protocol):
    """What an executor needs of a node (graphsim.node.Node provides it)."""

    @property
    def fqn(self) -> str: ...

    crashed: bool

    def wait_set(self) -> WaitSet: ...

    def _entities_changed(self) -> None: ...

    def _callback_failed(self, entity: Dispatchable, exc: Exception) -> bool: ...

    def _attach_executor(self, executor: Executor | None) -> None: ...


class _NoGroup(CallbackGroup):
    """Tasks belong to no callback group: they may always start (as in rclpy), and claim nothing."""

    __slots__ = ()

    def can_execute(self, entity: Any = None) -> bool:
        return True

    def beginning_execution(self, entity: Any = None) -> bool:
        return True

    def ending_execution(self, entity: Any = None) -> None:
        pass


NO_GROUP = _NoGroup()


class Task(Future, Dispatchable):
    """Work the executor runs at the start of its next wait cycle; a Future of its return value."""

    def __init__(self, owner: Any, entity_id: str, fn: Callable[..., Any], args: tuple[Any, ...]) -> None:
        super().__init__()
        self.owner = owner
        self.owner_fqn = owner.fqn
        self.entity_id = entity_id
        self.callback_group: Any = NO_GROUP
        self.runs = 0
        self.busy_ns = 0
        self._fn = fn
        self._args = args
        self._started = False
        self._executor: Executor | None = None

    def executing(self) -> bool:
        return self._started and not self._done

    @property
    def holds(self) -> tuple[Any, Any] | None:
        """(callback group, entity) it holds while unfinished: a plain task holds none."""
        return None

    def is_ready(self, now: int) -> bool:
        return not self._started and not getattr(self.owner, "crashed", False)

    def take(self) -> Job | None:
        if self._started:
            return None
        self._started = True
        return self._run, (), 0

    def _run(self) -> Any:
        try:
            value = self._fn(*self._args)
        except Exception as exc:
            self.set_exception(exc)
            raise
        if isinstance(value, Coroutine):
            # The work goes on as a coroutine (an async execute callback): the executor drives it,
            # and this task completes with it.
            return self._complete_after(value)
        self.set_result(value)
        return None

    async def _complete_after(self, coro: Coroutine[Any, Any, Any]) -> Any:
        try:
            value = await coro
        except Exception as exc:
            self.set_exception(exc)
            raise
        self.set_result(value)
        return value


class CoroutineTask(Task):
    """An `async def` callback in progress (C7).

    It holds its callback group until the coroutine ends; while it awaits an
    unfinished Future the worker is free, and the task is ready again once that
    Future completes (in-progress tasks run first in a wait cycle, C1).
    """

    def __init__(self, owner: Any, entity_id: str, coro: Coroutine[Any, Any, Any], group: Any,
                 entity: Any) -> None:
        super().__init__(owner, entity_id, self._step, ())
        self._coro = coro
        self._held_group = group
        self._held_entity = entity
        self._ready = False

    @property
    def holds(self) -> tuple[Any, Any] | None:
        """(callback group, entity) this unfinished async callback holds; None once it has ended."""
        return None if self._done else (self._held_group, self._held_entity)

    def is_ready(self, now: int) -> bool:
        return self._ready and not self._done and not getattr(self.owner, "crashed", False)

    def take(self) -> Job | None:
        if not self._ready or self._done:
            return None
        self._ready = False
        return self._step, (), 0

    def _step(self) -> None:
        try:
            awaited = self._coro.send(None)
        except StopIteration as stop:
            self._held_group.ending_execution(self._held_entity)
            self.set_result(stop.value)
            return
        except Exception as exc:
            self._held_group.ending_execution(self._held_entity)
            self.set_exception(exc)
            raise
        if isinstance(awaited, Future):
            awaited._wake_when_done(self._resume)  # at once if it is already done
        elif awaited is None:
            self._resume(None)  # a bare yield: continue in the next wait cycle
        else:
            self._held_group.ending_execution(self._held_entity)
            error = TypeError(
                f"an async callback of {self.entity_id} awaited {type(awaited).__name__}; in simulated time it can "
                "await rclpy Futures (call_async, send_goal_async, get_result_async, create_task), not asyncio")
            self.set_exception(error)
            raise error

    def _resume(self, _: object) -> None:
        self._ready = True
        if self._executor is not None:
            self._executor.notify()


class DispatchPolicy(Protocol):
    """How an executor builds each wait cycle: which ready entities run in it, in what order.

    Tasks (create_task, goals being executed) are not the policy's: as in
    rclpy they have a wait cycle of their own before the entities' (see
    Executor._pick). A policy may be shared by executors; it keeps no state.
    """

    @property
    def name(self) -> str:
        """What it is called (a class attribute will do)."""
        ...

    def scan_order(self, wait_sets: Sequence[WaitSet]) -> Sequence[Dispatchable]:
        """Every entity of the executor's nodes (their wait sets in node order), in the order a wait cycle
        looks at them. The executor keeps it until an entity or a node comes or goes."""
        ...

    def next_cycle(self, scan: Sequence[Dispatchable], now: int, cycle: deque[Dispatchable]) -> Dispatchable | None:
        """Build a new wait cycle from `scan` at time `now`: return the entity to run first and append the
        others, in the order they will run, to `cycle` (each is looked at again when its turn comes); None if
        none is ready."""
        ...


@mypyc_attr(allow_interpreted_subclasses=True)  # a policy of one's own may start from it
class RclpyWaitSetOrder:
    """The dispatch order of ROS2-BEHAVIOUR C1 as rclpy (Jazzy) runs it, as a named policy.

    Per node, in the order nodes were added: timers, subscriptions, guard
    conditions, clients, services, then waitables (action servers and
    clients, QoS events), each in creation order. Every entity ready when the
    cycle is built yields ONE callback in it, so two busy subscriptions
    alternate (round robin, not FIFO). rclpy keeps nodes in a set; graphsim
    fixes their order to executor add order.
    """

    __slots__ = ()  # no state: one instance is every executor's default (RCLPY_ORDER)

    @property
    def name(self) -> str:  # read-only: the instance is shared
        return "rclpy"

    def scan_order(self, wait_sets: Sequence[WaitSet]) -> tuple[Dispatchable, ...]:
        order: list[Dispatchable] = []
        for ws in wait_sets:
            order += ws.timers
            order += ws.subscriptions
            order += ws.guard_conditions
            order += ws.clients
            order += ws.services
            order += ws.waitables
        return tuple(order)

    def next_cycle(self, scan: Sequence[Dispatchable], now: int, cycle: deque[Dispatchable]) -> Dispatchable | None:
        return rclpy_next_cycle(scan, now, cycle)


# The default policy: it keeps no state, so every executor shares this one (and calls the function below
# directly: compiled, that is a C call, where a policy's method is a call by name with boxed arguments).
RCLPY_ORDER: Final = RclpyWaitSetOrder()


def rclpy_next_cycle(scan: Sequence[Dispatchable], now: int, cycle: deque[Dispatchable]) -> Dispatchable | None:
    """RclpyWaitSetOrder.next_cycle."""
    group: CallbackGroup
    if len(scan) == 1:  # the usual node, one entity: ready, or nothing is
        e = scan[0]
        if not e.is_ready(now):
            return None
        group = e.callback_group
        return e if group.can_execute(e) else None
    first: Dispatchable | None = None
    for e in scan:  # the ready ones whose callback group lets them start
        if e.is_ready(now) and (group := e.callback_group).can_execute(e):
            if first is None:
                first = e
            else:
                cycle.append(e)
    return first


class _Worker:
    """A worker of a World-API executor: carries the executor's steps on the event loop.

    It has no thread of its own: bodies run on the thread carrying the event
    loop, which a body that blocks (graphsim.sleep, call()) keeps while
    another carries the loop on (see Kernel). So a callback costs no thread
    switch. A wait the steps ask for is a Wakeup scheduled; idle, it waits for
    the executor's notify().
    """

    __slots__ = ("_executor", "_next_step", "_resume", "_wakeup")

    def __init__(self, executor: Executor) -> None:
        self._executor = executor
        # The steps' __next__, bound once (compiled, next() would look itself up by name on every call).
        self._next_step: Callable[[], int] = executor._steps(raw=False).__next__
        self._resume = self.resume
        self._wakeup = Wakeup([self._resume])  # it waits for one thing at a time, so one Wakeup does

    def resume(self, _: object = None) -> None:
        """Carry the steps on until they wait: for a cost to elapse, behind work due now, or idle."""
        try:
            ns = self._next_step()
        except StopIteration:  # shut down
            return
        ex = self._executor
        if ns == IDLE:  # resumed by the next notify()
            if ex._idle_worker is None:
                ex._idle_worker = self
            elif ex._idle_more is None:
                ex._idle_more = [self._resume]
            else:
                ex._idle_more.append(self._resume)
        else:
            ex._kernel.schedule(self._wakeup, ns)


def spin_timeout_ns(timeout_sec: float | None) -> int | None:
    """A spin timeout: None or negative waits for ever (rcl's rule), 0 does not wait."""
    if timeout_sec is None or timeout_sec < 0:
        return None
    return seconds_to_ns(timeout_sec, what="timeout_sec")


@mypyc_attr(allow_interpreted_subclasses=True)
class Executor(Notifiable):
    """Runs the callbacks of its nodes in simulated time.

    In the World API (autostart=True) it has `num_threads` workers of its own
    from the moment a node is added, and a raising callback stops the run with
    a CallbackError. In the rclpy mirror (autostart=False) nothing runs until a
    program calls spin(), spin_once() or spin_until_future_complete(): the
    callbacks then run on that program's thread and exceptions propagate to it,
    as in rclpy (C2, C3, C5).
    """

    __slots__ = ("_autostart", "_cycle", "_deferred", "_idle_more", "_idle_worker", "_is_shutdown", "_kernel", "_nodes",
                 "_num_threads", "_ok", "_policy", "_scan", "_started", "_tasks", "_tasks_ran", "_wait_key",
                 "_wake_event", "busy_ns", "callbacks", "name")

    def __init__(
        self,
        world: Any,
        *,
        num_threads: int = 1,
        name: str | None = None,
        dispatch: DispatchPolicy | None = None,
        autostart: bool = True,
        ok: Callable[[], bool] | None = None,
    ) -> None:
        kernel = world if isinstance(world, Kernel) else getattr(world, "kernel", None)
        if not isinstance(kernel, Kernel):
            raise InvalidArgumentTypeError(
                f"an executor needs the World it runs in, got {type(world).__name__}; pass world")
        if isinstance(num_threads, bool) or not isinstance(num_threads, int) or num_threads < 1:
            raise GraphsimError(f"num_threads must be an int >= 1, got {num_threads!r}")
        if dispatch is not None:
            missing = [m for m in ("scan_order", "next_cycle") if not callable(getattr(dispatch, m, None))]
            if missing or not isinstance(getattr(dispatch, "name", None), str):
                what = ", ".join(missing) if missing else "a str name"
                raise InvalidArgumentTypeError(
                    f"dispatch={dispatch!r} is not a DispatchPolicy: it lacks {what}; give it name, "
                    "scan_order(wait_sets) and next_cycle(scan, now, cycle) (see RclpyWaitSetOrder)")
        # What every callback reads comes first: compiled, attributes are laid out in the order they are
        # first assigned, so those share a cache line or two (in a large graph each line is a miss).
        self._kernel = kernel
        # Idle workers (World API), in the order they went idle: the first, and the resume of any others.
        # Kept apart so that waking the usual one allocates nothing (its own Wakeup is free while it idles).
        self._idle_worker: _Worker | None = None
        self._idle_more: list[Callable[[Any], None]] | None = None
        self._wake_event: Signal | None = None  # what idle threads wait on (spinning programs)
        self._is_shutdown = False
        self._ok = ok
        self._scan: Sequence[Dispatchable] | None = None  # the policy's scan order over the nodes' entities
        self._cycle: deque[Dispatchable] = deque()
        self._tasks: list[Task] = []
        self._tasks_ran = False  # the last wait cycle was the tasks' turn (see _pick)
        self._wait_key: object = None  # what the last spin call waited with (see _wait_with)
        self._num_threads = num_threads
        self.callbacks = 0
        self.busy_ns = 0
        self._policy: DispatchPolicy = dispatch or RCLPY_ORDER
        self.name = name or f"executor{kernel.next_id('executor')}"
        self._nodes: list[ExecutableNode] = []
        self._autostart = autostart
        self._started = False
        self._deferred: list[BaseException] = []  # worker errors a spinning caller re-raises (C5)

    @property
    def num_threads(self) -> int:
        return self._num_threads

    @property
    def tasks(self) -> list[Task]:
        """Its tasks not yet done (create_task, goals being executed), oldest first."""
        return [t for t in self._tasks if not t._done]

    @property
    def dispatch(self) -> DispatchPolicy:
        """The policy that builds its wait cycles."""
        return self._policy

    # -- the owner protocol, for tasks made with create_task() --------------------------
    @property
    def fqn(self) -> str:
        return self.name

    crashed = False

    def _callback_failed(self, entity: Any, exc: Exception) -> bool:
        return False

    # -- tasks ---------------------------------------------------------------------
    def create_task(self, callback: Callable[..., Any] | Coroutine[Any, Any, Any], *args: Any,
                    **kwargs: Any) -> Task:
        """Run callback(*args, **kwargs) (or a coroutine) at the start of the next wait cycle."""
        entity_id = f"task:{self._kernel.next_id('task')}"
        if isinstance(callback, Coroutine):
            task: Task = CoroutineTask(self, entity_id, callback, NO_GROUP, None)
            task._ready = True  # type: ignore[attr-defined]
            return self._add_task(task)
        if not callable(callback):
            raise InvalidArgumentTypeError(f"create_task needs a callable or a coroutine, got {callback!r}")
        func = callback
        fn = (lambda *a: func(*a, **kwargs)) if kwargs else func
        return self._add_task(Task(self, entity_id, fn, args))

    def task_for(self, owner: Any, entity_id: str, fn: Callable[..., Any], *args: Any) -> Task:
        """A task run on behalf of `owner` (a node): traced as its entity, crashed with it."""
        return self._add_task(Task(owner, entity_id, fn, args))

    def _add_task(self, task: Task) -> Task:
        task._executor = self
        self._tasks.append(task)
        if self._autostart:
            self._start()
        self.notify()
        return task

    # -- nodes -------------------------------------------------------------------
    def add_node(self, node: ExecutableNode) -> bool:
        if node in self._nodes:
            return False
        node._attach_executor(self)
        self._nodes.append(node)
        self._forget_order()
        if self._autostart:
            self._start()
        self.notify()
        return True

    def remove_node(self, node: ExecutableNode) -> None:
        if node in self._nodes:
            self._nodes.remove(node)
            node._attach_executor(None)
            self._forget_order()

    def _forget_order(self) -> None:
        """One of its nodes created or destroyed an entity."""
        self._scan = None

    def _forget_cycle_of(self, node: ExecutableNode) -> None:
        """A paused node's entities leave the wait cycle under way too (in place: a worker's steps hold
        this deque, and a new one would leave them building cycles no pick reads)."""
        cycle = self._cycle
        kept = [e for e in cycle if e.owner is not node]
        cycle.clear()
        cycle.extend(kept)

    def get_nodes(self) -> list[ExecutableNode]:
        return list(self._nodes)

    # -- waking ------------------------------------------------------------------
    def notify(self) -> None:
        """Something may have become ready: wake idle workers."""
        first = self._idle_worker
        if first is not None:
            self._idle_worker = None
            more = self._idle_more
            if more is None:
                self._kernel.schedule(first._wakeup, 0)  # behind what is due now, as ev.succeed() would be
            else:
                self._idle_more = None
                self._kernel.trigger([first._resume, *more])  # one event for all of them, as ev.succeed()
        ev = self._wake_event
        if ev is not None:
            self._wake_event = None  # the next thread to go idle waits on a new one
            ev.succeed()

    def wake(self) -> None:  # rclpy's Executor.wake(): let idle workers look again
        self.notify()

    def notify_last(self) -> None:
        """notify(), called as the very last thing an event does (a timer coming due).

        When nothing else is due at this instant, the wake-up notify() would
        schedule is the next event processed anyway, so one idle worker can
        resume at once instead: the same order, one event fewer per timer tick.
        """
        first = self._idle_worker
        if first is not None and self._idle_more is None and self._wake_event is None and not self._kernel.due_now():
            self._idle_worker = None
            first.resume()
        else:
            self.notify()

    def _idle(self, timeout_ns: int | None = None) -> None:
        ev = self._wake_event
        if ev is None:
            ev = self._wake_event = self._kernel.signal()
        self._kernel.block(ev, timeout_ns)

    def _running(self) -> bool:
        return not self._is_shutdown and (self._ok is None or self._ok())

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.shutdown()  # as rclpy's executors do at the end of a `with` block

    def shutdown(self, timeout_sec: float | None = None) -> bool:
        """Stop: idle workers return, spins end; nodes stay attached until removed."""
        self._is_shutdown = True
        self.notify()
        return True

    # -- workers (World API) and the rclpy spin family ------------------------------------
    def _start(self) -> None:
        if self._started:
            return
        self._started = True
        kernel = self._kernel
        for i in range(self._num_threads):
            if self._autostart:
                kernel.call_at(kernel.now, _Worker(self).resume)
            else:
                kernel.spawn(f"{self.name}/worker{i}", self._worker)

    def _worker(self) -> None:
        """A worker thread of a spinning program's multi-threaded executor (C5: errors go to the spinner)."""
        thread = current_thread()
        assert thread is not None
        while True:
            try:
                self._carry(thread, self._steps(raw=True))
                return  # shut down
            except GreenletExit:
                raise
            except BaseException as exc:
                self._deferred.append(exc)
                self.notify()

    # -- the one engine ------------------------------------------------------------
    def _steps(self, *, raw: bool, once: bool = False, deadline: int | None = None,
               until: Callable[[], bool] | None = None, picked: Dispatchable | None = None,
               pick_only: bool = False) -> Generator[int, None, Dispatchable | None]:
        """The steps of every worker: pick an entity of the wait cycle (idle until one is ready), take its
        work, let the cost elapse, run the body, let work due at the same instant go first; again while the
        executor runs.

        It yields the waits and its carrier does them: a number of ns (0:
        behind the work due now), or IDLE when nothing is ready, until
        notify() (or the deadline). Bodies run on whatever thread carries it.
        `raw`: a callback's exception propagates (a spinning program) instead
        of stopping the world or crashing the node. It returns None at
        shutdown, at the deadline or once `until()` holds; else, with `once`
        (spin_once), the entity it ran, with `pick_only` the entity it picked
        without running it, and with `picked` it runs that one first.
        """
        kernel = self._kernel
        ok = self._ok
        cycle = self._cycle
        policy = self._policy
        next_cycle = None if policy.__class__ is RclpyWaitSetOrder else policy.next_cycle  # None: the default's
        current = getcurrent  # a local: compiled, a module global is a lookup by name
        exploring = kernel.shuffle is not None
        entity = picked
        while True:
            while entity is None:
                if self._is_shutdown or (ok is not None and not ok()) or (until is not None and until()):
                    return None
                scan = self._scan
                if scan is None or cycle or self._tasks or exploring:
                    entity = self._pick()
                else:  # _pick() when there is only a new cycle to build (the usual case): the policy's
                    self._tasks_ran = False
                    entity = (rclpy_next_cycle(scan, kernel.now, cycle) if next_cycle is None
                              else next_cycle(scan, kernel.now, cycle))
                if entity is None:
                    if deadline is not None and kernel.now >= deadline:
                        return None
                    yield IDLE
                elif pick_only:
                    return entity
            job = self._begin(entity)
            if job is not None:
                t0 = kernel.now
                if job[2]:
                    yield job[2]  # the cost elapses first, then the body runs
                running: Running = current().running
                saved_executor = running.executor
                saved_entity = running.entity
                running.executor = self  # read by client.call() to detect a deadlock (E4)
                running.entity = entity
                try:
                    self._complete(entity, job, t0, raw)
                finally:
                    running.executor = saved_executor  # a driver between callbacks runs none
                    running.entity = saved_entity
            # Executors are parallel processes: if others have work due at this same
            # instant, let them run before this worker's next callback (fair interleaving).
            if kernel.others_due():
                yield 0
            if once:
                return entity
            entity = None

    def _carry(self, thread: SimThread, steps: Generator[int, None, T], deadline: int | None = None) -> T:
        """Carry steps on a simulated thread (a spinning program): its waits are the thread's; their result."""
        kernel = self._kernel
        next_step = steps.__next__
        try:
            ns = next_step()
            while True:
                if ns == IDLE:
                    self._idle(None if deadline is None else deadline - kernel.now)
                else:
                    kernel.wait(thread, ns)
                ns = next_step()
        except StopIteration as stop:
            result: T = stop.value
            return result

    def _run_on(self, thread: SimThread, entity: Dispatchable) -> None:
        """Run a picked entity (wait_for_ready_callbacks' handler) on the calling thread."""
        self._carry(thread, self._steps(raw=True, once=True, picked=entity))

    def _caller(self, what: str) -> SimThread:
        thread = current_thread()
        if thread is None:
            raise GraphsimError(
                f"executor.{what}() blocks in simulated time, so it must run inside a program or callback; "
                "in the World API use world.run(until=...)"
            )
        if self._deferred:
            raise self._deferred.pop(0)
        return thread

    def _wait_with(self, key: object) -> None:
        """A spin call that waits with `key` (its timeout, the future it waits for). rclpy keeps one
        generator of wait cycles while successive calls wait with the same arguments; a call with others
        starts a new one, which runs the ready tasks first, then waits afresh: so do we."""
        if key != self._wait_key:
            self._wait_key = key
            self._cycle.clear()
            self._tasks_ran = False

    def spin_once(self, timeout_sec: float | None = None) -> None:
        """Run at most one callback on the calling thread; None waits forever, 0 does not wait (C2)."""
        self._caller("spin_once")
        timeout = spin_timeout_ns(timeout_sec)
        self._wait_with(("once", timeout))
        self._spin_once(timeout)

    def _spin_once(self, timeout: int | None, until: Callable[[], bool] | None = None) -> Dispatchable | None:
        """One wait (at most `timeout` ns, or until `until()` holds) and the callback it finds, on this thread;
        the entity it ran, None if none."""
        thread = current_thread()
        assert thread is not None
        deadline = None if timeout is None else self._kernel.now + timeout
        ran = self._carry(thread, self._steps(raw=True, once=True, deadline=deadline, until=until), deadline)
        if ran is None and timeout == 0:
            thread.busy_poll()
        return ran

    def spin(self) -> None:
        """spin_once while ok(); a multi-threaded executor runs its workers meanwhile."""
        self._caller("spin")
        if self._num_threads > 1:
            self._start()
            while self._running():
                if self._deferred:
                    raise self._deferred.pop(0)
                self._idle()
            return
        while self._running():
            self.spin_once()  # the arguments of spin_once(): the same wait cycles go on

    def spin_until_future_complete(self, future: Future, timeout_sec: float | None = None) -> None:
        """Return when the future is done, at the timeout or at shutdown; raises nothing (C3)."""
        self._caller("spin_until_future_complete")
        kernel = self._kernel
        timeout = spin_timeout_ns(timeout_sec)
        deadline = None if timeout is None else kernel.now + timeout
        future._wake_when_done(lambda _: self.notify())
        def done() -> bool:
            return future._done

        # rclpy's arguments: the future's done, and with a timeout an object of this call's
        self._wait_with(("until", future, None if timeout is None else object()))
        while self._running() and not future._done:  # as rclpy's: a spin, then the deadline (a timeout 0 looks once)
            self._caller("spin_until_future_complete")
            self._spin_once(None if deadline is None else max(0, deadline - kernel.now), done)
            if deadline is not None and kernel.now >= deadline:
                return

    def spin_once_until_future_complete(self, future: Future, timeout_sec: float | None = None) -> None:
        self.spin_until_future_complete(future, timeout_sec)

    def _next_ready(self, timeout_ns: int | None = None,
                    until: Callable[[], bool] | None = None) -> Dispatchable | None:
        """On the calling thread: the next entity to run, waiting for one (at most timeout_ns, or until
        `until()` holds); None at shutdown, timeout or `until`."""
        thread = current_thread()
        assert thread is not None
        deadline = None if timeout_ns is None else self._kernel.now + timeout_ns
        return self._carry(thread, self._steps(raw=True, deadline=deadline, until=until, pick_only=True), deadline)

    def _pick(self) -> Dispatchable | None:
        """The next ready entity of this wait cycle, or of a new one (C1); None if nothing is ready."""
        now = self._kernel.now
        cycle = self._cycle
        while cycle:
            e = cycle.popleft()
            if e.is_ready(now) and e.callback_group.can_execute(e):
                return e
        # A new wait cycle: the first ready entity runs now, the others are looked at again in turn.
        scan = self._scan
        if scan is None:  # an entity or node came or went: scan in the new order
            scan = self._scan = self._policy.scan_order([n.wait_set() for n in self._nodes])
        shuffle = self._kernel.shuffle
        if shuffle is not None and len(self._nodes) > 1:
            # Schedule exploration: rclpy keeps an executor's nodes in a set, so their order in a wait
            # cycle is open; each cycle takes another (each node's own order, C1, is kept).
            scan = self._scan = self._policy.scan_order(
                [n.wait_set() for n in shuffle.sample(self._nodes, len(self._nodes))])
        # rclpy's loop: the ready tasks (the newest first), then a wait for entities whose readiness is read
        # after those tasks ran (a task's publish is seen by that wait), then tasks again.
        tasks_turn = not self._tasks_ran
        if self._tasks:
            self._tasks = [t for t in self._tasks if not t._done]
            if tasks_turn:
                task = self._ready_tasks(now)
                if task is not None:
                    return task
        self._tasks_ran = False
        policy = self._policy
        first = (rclpy_next_cycle(scan, now, cycle) if policy.__class__ is RclpyWaitSetOrder
                 else policy.next_cycle(scan, now, cycle))
        if first is None and self._tasks and not tasks_turn:
            return self._ready_tasks(now)  # no entity is ready: the tasks' turn comes round at once
        return first

    def _ready_tasks(self, now: int) -> Dispatchable | None:
        """A wait cycle of the ready tasks, the newest first: the first of them (the rest queued)."""
        first: Dispatchable | None = None
        for t in reversed(self._tasks):
            if t.is_ready(now):
                if first is None:
                    first = t
                else:
                    self._cycle.append(t)
        if first is not None:
            self._tasks_ran = True
        return first

    def _begin(self, entity: Dispatchable) -> Job | None:
        """Take the entity's work and enter its callback group; None if there was nothing to take."""
        job = entity.take()
        if job is None:
            return None
        group: CallbackGroup = entity.callback_group
        if group.counts_only:
            group.running += 1  # CallbackGroup.beginning_execution, without the call (hot path)
        else:
            hooks: Any = group  # a program's override may return anything: not read, so not checked
            hooks.beginning_execution(entity)
        kernel = self._kernel
        if kernel.tracing:
            kernel.sink([kernel.now, CALLBACK_START, entity.owner_fqn, entity.entity_id])  # .emit(), inlined
        return job

    def _complete(self, entity: Dispatchable, job: Job, t0: int, raw: bool) -> None:
        """Run the callback's body (its cost has elapsed), leave the group, count it."""
        group: CallbackGroup = entity.callback_group
        try:
            result = job[0](*job[1])
            if result is not None and isinstance(result, Coroutine):  # the ABC: compiled coroutines count too
                group = NO_GROUP  # the task holds and releases the group from now on
                self._start_async(entity, result)
        except Exception as exc:
            self._failed(entity, group, exc, raw)
            return
        if group.counts_only:
            group.running -= 1
        else:
            hooks: Any = group
            hooks.ending_execution(entity)
        kernel = self._kernel
        dt = kernel.now - t0
        entity.runs += 1
        entity.busy_ns += dt
        self.callbacks += 1
        self.busy_ns += dt
        if kernel.tracing:
            kernel.sink([kernel.now, CALLBACK_END, entity.owner_fqn, entity.entity_id])
        if self._num_threads > 1:
            self.notify()  # the group is free again: another worker may take its entities

    def _start_async(self, entity: Dispatchable, coro: Coroutine[Any, Any, Any]) -> None:
        """An async callback (C7): a task that keeps the entity's group until the coroutine ends; its
        first step runs now (and may raise)."""
        task = CoroutineTask(entity.owner, entity.entity_id, coro, entity.callback_group, entity)
        task._executor = self
        self._tasks.append(task)
        task._step()

    def _failed(self, entity: Dispatchable, group: Any, exc: Exception, raw: bool) -> None:
        """A callback raised: re-raise it (a spinning program), absorb it (a node that crashes), or stop."""
        group.ending_execution(entity)
        if raw:
            raise exc
        kernel = self._kernel
        owner = entity.owner
        if not owner._callback_failed(entity, exc):
            if kernel.tracing:
                CALLBACK_ERROR.emit(kernel, owner.fqn, entity.entity_id, f"{type(exc).__name__}: {exc}")
            error = CallbackError(owner.fqn, entity.entity_id, kernel.now, exc)
            error.__cause__ = exc  # `raise error from exc`, spelled out: compiled, raise-from drops it here
            raise error
        self.notify()

    def statistics(self) -> ExecutorStatistics:
        return ExecutorStatistics(
            name=self.name,
            threads=self._num_threads,
            callbacks=self.callbacks,
            busy_ns=self.busy_ns,
            nodes=tuple(n.fqn for n in self._nodes),
        )


@mypyc_attr(allow_interpreted_subclasses=True)
class SingleThreadedExecutor(Executor):
    """One thread runs every callback (C1's order)."""

    __slots__ = ()

    def __init__(self, world: Any, *, name: str | None = None, dispatch: DispatchPolicy | None = None) -> None:
        super().__init__(world, num_threads=1, name=name, dispatch=dispatch)


@mypyc_attr(allow_interpreted_subclasses=True)
class MultiThreadedExecutor(Executor):
    """num_threads threads take callbacks (DEFAULT_NUM_THREADS unless given), within their groups (C4)."""

    __slots__ = ()

    def __init__(self, world: Any, num_threads: int | None = None, *, name: str | None = None,
                 dispatch: DispatchPolicy | None = None) -> None:
        super().__init__(world, num_threads=num_threads or DEFAULT_NUM_THREADS, name=name, dispatch=dispatch)
