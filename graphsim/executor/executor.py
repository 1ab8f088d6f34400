"""Layer 4: executors simulated in sim time.

An executor has `num_threads` workers. A worker takes the next ready entity
of the current wait cycle, runs its callback (the cost elapses first, then the
body), and comes back; when the cycle is used up it builds the next one with
the dispatch policy, and when nothing is ready it waits for a wake-up (a
delivery, a timer coming due, a callback group freed). In the World API a
worker is a state machine (_Worker) whose callbacks run on the kernel's
driver; a program spinning an executor runs them on its own thread. Only one
thing ever runs at a time, so runs are deterministic.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Coroutine, Sequence
from heapq import heappush
from types import CoroutineType
from typing import Any, Protocol

from greenlet import GreenletExit, getcurrent

from graphsim.errors import CallbackError, GraphsimError
from graphsim.kernel import (
    NORMAL,
    InvalidArgumentTypeError,
    Kernel,
    Signal,
    SimThread,
    Wakeup,
    current_thread,
    seconds_to_ns,
)
from graphsim.stats import ExecutorStatistics
from graphsim.transport.futures import Future

# Fixed instead of the CPU count so that a run is the same on every machine (C4).
DEFAULT_NUM_THREADS = 4

Job = tuple[Callable[..., Any], tuple[Any, ...], int]


class Dispatchable(Protocol):
    """An entity the executor can run: a timer, subscription, event queue, ..."""

    owner: Any
    entity_id: str
    callback_group: Any
    runs: int
    busy_ns: int

    def is_ready(self, now: int) -> bool: ...

    def take(self) -> Job | None: ...


class ExecutableNode(Protocol):
    """What an executor needs of a node (graphsim.node.Node provides it)."""

    @property
    def fqn(self) -> str: ...

    crashed: bool

    def _dispatch_order(self) -> tuple[Sequence[Dispatchable], Sequence[Dispatchable]]: ...

    def _entities_changed(self) -> None: ...

    def _callback_failed(self, entity: Dispatchable, exc: Exception) -> bool: ...

    def _attach_executor(self, executor: Executor | None) -> None: ...


class _NoGroup:
    """Tasks belong to no callback group: they may always start (as in rclpy)."""

    counts_only = False

    def can_execute(self, entity: Any = None) -> bool:
        return True

    def beginning_execution(self, entity: Any = None) -> None:
        pass

    def ending_execution(self, entity: Any = None) -> None:
        pass


NO_GROUP = _NoGroup()


class Task(Future):
    """Work the executor runs at the start of its next wait cycle; a Future of its return value."""

    def __init__(self, owner: Any, entity_id: str, fn: Callable[..., Any], args: tuple[Any, ...]) -> None:
        super().__init__()
        self.owner = owner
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
        if isinstance(value, CoroutineType):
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


class RclpyWaitSetOrder:
    """The dispatch order of ROS2-BEHAVIOUR C1 as rclpy (Jazzy) runs it, as a named policy.

    Ready tasks come first, the newest first, in a wait cycle of their own (see
    Executor._pick). Then per node, in the order nodes were added: timers,
    subscriptions, guard conditions, clients, services, then waitables (QoS
    events, action servers and clients), each in creation order. Every ready
    entity yields ONE callback per cycle, so two busy subscriptions alternate
    (round robin, not FIFO). rclpy keeps nodes in a set; graphsim fixes their
    order to executor add order.
    """

    name = "rclpy"

    def order(self, nodes: Sequence[ExecutableNode]) -> tuple[Dispatchable, ...]:
        """Every entity of the nodes, in the order a wait cycle looks at them (tasks come before all).

        The executor caches it until an entity or node comes or goes, and builds
        each cycle from it: the ready entities whose callback group lets them run.
        """
        order: list[Dispatchable] = []
        for node in nodes:
            waitables, entities = node._dispatch_order()
            order += entities
            order += waitables
        return tuple(order)


class _Worker:
    """A worker of a World-API executor, as a state machine that events resume.

    It takes the same steps, in the same order, as a thread looping over
    _next_ready() and _run_on(): pick an entity (or wait for a wake-up), let the
    cost elapse, run the body, then yield to work due at the same instant. It
    has no thread of its own: bodies run on the thread carrying the event loop,
    which a body that blocks (graphsim.sleep, call()) keeps while another
    carries the loop on (see Kernel). So a callback costs no thread switch.
    """

    __slots__ = ("_entity", "_executor", "_job", "_resume", "_t0", "_wakeup")

    def __init__(self, executor: Executor) -> None:
        self._executor = executor
        self._entity: Dispatchable | None = None  # whose cost is elapsing
        self._job: Job | None = None
        self._t0 = 0
        self._resume = self.resume
        self._wakeup = Wakeup([self._resume])  # it waits for one thing at a time, so one Wakeup does

    def resume(self, _: object = None) -> None:
        """Go on until it waits: for a cost to elapse, behind work due now, or idle for a wake-up."""
        ex = self._executor
        kernel = ex._kernel
        queue = kernel.queue
        soon = kernel.soon
        wakeup = self._wakeup
        entity = self._entity  # not None: the cost of this one has elapsed, its body runs now
        job = self._job
        t0 = self._t0
        self._entity = None
        while True:
            if entity is not None:  # its body, on this driver: the callback's thread while it runs
                thread = getcurrent()
                thread.executor = ex  # read by client.call() to detect a deadlock (E4)
                thread.entity = entity
                try:
                    ex._complete(entity, job, t0, False)  # type: ignore[arg-type]
                finally:
                    thread.executor = thread.entity = None  # a driver between callbacks runs none
                if soon or queue[0][0] <= kernel.now:  # Kernel.due_now(), inlined
                    # Others have work due now: let them go first (Kernel.schedule(wakeup, 0), inlined).
                    wakeup.callbacks = wakeup.reusable
                    soon.append((next(kernel.eid), wakeup))
                    return
            if ex._is_shutdown:  # (World-API executors have no ok() to ask)
                return
            only = ex._only
            if only is not None and not ex._cycle and not ex._tasks:
                # Executor._pick for an executor of one entity (the usual node): ready, or nothing is.
                entity = only if only.is_ready(kernel.now) and only.callback_group.can_execute(only) else None
            else:
                entity = ex._pick()
            if entity is None:  # idle: resumed by the next notify()
                if ex._idle_workers is None:
                    ex._idle_workers = [self._resume]
                else:
                    ex._idle_workers.append(self._resume)
                return
            job = ex._begin(entity)
            if job is None:
                entity = None
                if soon or queue[0][0] <= kernel.now:
                    kernel.schedule(wakeup, 0)
                    return
                continue
            t0 = kernel.now
            if job[2]:  # the cost elapses first, then the body runs
                self._entity = entity
                self._job = job
                self._t0 = t0
                wakeup.callbacks = wakeup.reusable  # Kernel.schedule(wakeup, cost), inlined
                heappush(queue, (t0 + job[2], NORMAL, next(kernel.eid), wakeup))
                return


def spin_timeout_ns(timeout_sec: float | None) -> int | None:
    """A spin timeout: None or negative waits for ever (rcl's rule), 0 does not wait."""
    if timeout_sec is None or timeout_sec < 0:
        return None
    return seconds_to_ns(timeout_sec, what="timeout_sec")


class Executor:
    """Runs the callbacks of its nodes in simulated time.

    In the World API (autostart=True) it has `num_threads` workers of its own
    from the moment a node is added, and a raising callback stops the run with
    a CallbackError. In the rclpy mirror (autostart=False) nothing runs until a
    program calls spin(), spin_once() or spin_until_future_complete(): the
    callbacks then run on that program's thread and exceptions propagate to it,
    as in rclpy (C2, C3, C5).
    """

    __slots__ = ("_autostart", "_cycle", "_deferred", "_idle_workers", "_is_shutdown", "_kernel", "_nodes",
                 "_num_threads", "_ok", "_only", "_order", "_policy", "_started", "_tasks", "_tasks_ran", "_wake_event",
                 "busy_ns", "callbacks", "name")

    def __init__(
        self,
        world: Any,
        *,
        num_threads: int = 1,
        name: str | None = None,
        dispatch: RclpyWaitSetOrder | None = None,
        autostart: bool = True,
        ok: Callable[[], bool] | None = None,
    ) -> None:
        kernel = world if isinstance(world, Kernel) else getattr(world, "kernel", None)
        if not isinstance(kernel, Kernel):
            raise InvalidArgumentTypeError(
                f"an executor needs the World it runs in, got {type(world).__name__}; pass world")
        if isinstance(num_threads, bool) or not isinstance(num_threads, int) or num_threads < 1:
            raise GraphsimError(f"num_threads must be an int >= 1, got {num_threads!r}")
        self.name = name or f"executor{kernel.next_id('executor')}"
        self._kernel = kernel
        self._num_threads = num_threads
        self._policy = dispatch or RclpyWaitSetOrder()
        self._nodes: list[ExecutableNode] = []
        self._cycle: deque[Dispatchable] = deque()
        self._wake_event: Signal | None = None  # what idle threads wait on (spinning programs)
        self._idle_workers: list[Callable[[Any], None]] | None = None  # idle _Workers' resume, World API
        self._autostart = autostart
        self._ok = ok
        self._started = False
        self._is_shutdown = False
        self._deferred: list[BaseException] = []  # worker errors a spinning caller re-raises (C5)
        self._tasks: list[Task] = []
        self._tasks_ran = False  # the last wait cycle was the tasks' turn (see _pick)
        self._order: Sequence[Dispatchable] | None = None  # the policy's scan order over the nodes' entities
        self._only: Dispatchable | None = None  # its one entity, when the order has just one
        self.callbacks = 0
        self.busy_ns = 0

    @property
    def num_threads(self) -> int:
        return self._num_threads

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
        if isinstance(callback, CoroutineType):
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
        self._order = None
        self._only = None

    def _forget_cycle_of(self, node: ExecutableNode) -> None:
        """A paused node's entities leave the wait cycle under way too."""
        self._cycle = deque(e for e in self._cycle if e.owner is not node)

    def get_nodes(self) -> list[ExecutableNode]:
        return list(self._nodes)

    # -- waking ------------------------------------------------------------------
    def notify(self) -> None:
        """Something may have become ready: wake idle workers."""
        idle = self._idle_workers
        if idle is not None:
            self._idle_workers = None
            self._kernel.trigger(idle)  # one event for all of them, as ev.succeed() would schedule
        ev = self._wake_event
        if ev is not None:
            self._wake_event = None  # the next thread to go idle waits on a new one
            ev.succeed()

    wake = notify

    def notify_last(self) -> None:
        """notify(), called as the very last thing an event does (a timer coming due).

        When nothing else is due at this instant, the wake-up notify() would
        schedule is the next event processed anyway, so one idle worker can
        resume at once instead: the same order, one event fewer per timer tick.
        """
        idle = self._idle_workers
        kernel = self._kernel
        if (idle is not None and len(idle) == 1 and self._wake_event is None and not kernel.soon
                and kernel.queue[0][0] > kernel.now):
            self._idle_workers = None
            idle[0](None)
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
            entity = self._next_ready()
            if entity is None:
                return  # shut down
            try:
                self._run_on(thread, entity, raw=True)
            except GreenletExit:
                raise
            except BaseException as exc:
                self._deferred.append(exc)
                self.notify()

    def _run_on(self, thread: SimThread, entity: Dispatchable, *, raw: bool) -> None:
        saved_executor = thread.executor
        saved_entity = thread.entity
        thread.executor = self  # read by client.call() to detect a deadlock (E4)
        thread.entity = entity
        try:
            self._execute(thread, entity, raw)
        finally:
            thread.executor = saved_executor
            thread.entity = saved_entity
        # Executors are parallel processes: if others have work due at this same
        # instant, let them run before this thread's next callback (fair interleaving).
        kernel = self._kernel
        if kernel.due_now():
            kernel.wait(thread, 0)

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

    def spin_once(self, timeout_sec: float | None = None) -> None:
        """Run at most one callback on the calling thread; None waits forever, 0 does not wait (C2)."""
        self._caller("spin_once")
        self._spin_once(spin_timeout_ns(timeout_sec))

    def _spin_once(self, timeout: int | None, until: Callable[[], bool] | None = None) -> None:
        """One wait (at most `timeout` ns, or until `until()` holds) and the callback it finds, on this thread."""
        thread = current_thread()
        assert thread is not None
        entity = self._next_ready(timeout, until)
        if entity is not None:
            self._run_on(thread, entity, raw=True)
        elif timeout == 0:
            thread.busy_poll()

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
            self.spin_once()

    def spin_until_future_complete(self, future: Future, timeout_sec: float | None = None) -> None:
        """Return when the future is done, at the timeout or at shutdown; raises nothing (C3)."""
        self._caller("spin_until_future_complete")
        kernel = self._kernel
        timeout = spin_timeout_ns(timeout_sec)
        deadline = None if timeout is None else kernel.now + timeout
        future._wake_when_done(lambda _: self.notify())
        def done() -> bool:
            return future._done

        while self._running() and not future._done:
            left = None if deadline is None else deadline - kernel.now
            if left is not None and left <= 0:
                return
            self._caller("spin_until_future_complete")
            self._spin_once(left, done)

    spin_once_until_future_complete = spin_until_future_complete

    def _next_ready(self, timeout_ns: int | None = None,
                    until: Callable[[], bool] | None = None) -> Dispatchable | None:
        """The next entity to run, waiting for one (at most timeout_ns, or until `until()` holds); None at
        shutdown, timeout or `until`."""
        kernel = self._kernel
        deadline = None if timeout_ns is None else kernel.now + timeout_ns
        while not self._is_shutdown and (self._ok is None or self._ok()):
            if until is not None and until():
                return None
            entity = self._pick()
            if entity is not None:
                return entity
            now = kernel.now
            if deadline is None:
                self._idle()
            elif deadline <= now:
                return None
            else:
                self._idle(deadline - now)
        return None

    def _pick(self) -> Dispatchable | None:
        """The next ready entity of this wait cycle, or of a new one (C1); None if nothing is ready."""
        now = self._kernel.now
        cycle = self._cycle
        while cycle:
            e = cycle.popleft()
            if e.is_ready(now) and e.callback_group.can_execute(e):
                return e
        # A new wait cycle: the first ready entity runs now, the others are looked at again in turn.
        if self._order is None:  # an entity or node came or went: scan in the new order
            self._order = self._policy.order(self._nodes)
            self._only = self._order[0] if len(self._order) == 1 else None
        shuffle = self._kernel.shuffle
        if shuffle is not None and len(self._nodes) > 1:
            # Schedule exploration: rclpy keeps an executor's nodes in a set, so their order in a wait
            # cycle is open; each cycle takes another (each node's own order, C1, is kept).
            self._order = self._policy.order(shuffle.sample(self._nodes, len(self._nodes)))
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
        first: Dispatchable | None = None
        for e in self._order:
            if e.is_ready(now) and e.callback_group.can_execute(e):
                if first is None:
                    first = e
                else:
                    cycle.append(e)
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

    def _execute(self, thread: SimThread, entity: Dispatchable, raw: bool) -> None:
        job = self._begin(entity)
        if job is None:
            return
        t0 = self._kernel.now
        if job[2]:
            self._kernel.wait(thread, job[2])  # the cost elapses first, then the body runs
        self._complete(entity, job, t0, raw)

    def _begin(self, entity: Dispatchable) -> Job | None:
        """Take the entity's work and enter its callback group; None if there was nothing to take."""
        job = entity.take()
        if job is None:
            return None
        group = entity.callback_group
        if group.counts_only:
            group.running += 1  # CallbackGroup.beginning_execution, without the call (hot path)
        else:
            group.beginning_execution(entity)
        kernel = self._kernel
        if kernel.tracing:
            kernel.sink([kernel.now, "callback_start", entity.owner.fqn, entity.entity_id, 0])  # emit(), inlined
        return job

    def _complete(self, entity: Dispatchable, job: Job, t0: int, raw: bool) -> None:
        """Run the callback's body (its cost has elapsed), leave the group, count it."""
        group = entity.callback_group
        try:
            result = job[0](*job[1])
            if result is not None and isinstance(result, CoroutineType):
                group = NO_GROUP  # the task holds and releases the group from now on
                self._start_async(entity, result)
        except Exception as exc:
            self._failed(entity, group, exc, raw)
            return
        if group.counts_only:
            group.running -= 1
        else:
            group.ending_execution(entity)
        kernel = self._kernel
        dt = kernel.now - t0
        entity.runs += 1
        entity.busy_ns += dt
        self.callbacks += 1
        self.busy_ns += dt
        if kernel.tracing:
            kernel.sink([kernel.now, "callback_end", entity.owner.fqn, entity.entity_id, 0])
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
                kernel.emit("callback_error", owner.fqn, entity.entity_id, "error", f"{type(exc).__name__}: {exc}")
            raise CallbackError(owner.fqn, entity.entity_id, kernel.now, exc) from exc
        self.notify()

    def statistics(self) -> ExecutorStatistics:
        return ExecutorStatistics(
            name=self.name,
            threads=self._num_threads,
            callbacks=self.callbacks,
            busy_ns=self.busy_ns,
            nodes=tuple(n.fqn for n in self._nodes),
        )


class SingleThreadedExecutor(Executor):
    __slots__ = ()

    def __init__(self, world: Any, *, name: str | None = None) -> None:
        super().__init__(world, num_threads=1, name=name)


class MultiThreadedExecutor(Executor):
    __slots__ = ()

    def __init__(self, world: Any, num_threads: int | None = None, *, name: str | None = None) -> None:
        super().__init__(world, num_threads=num_threads or DEFAULT_NUM_THREADS, name=name)
