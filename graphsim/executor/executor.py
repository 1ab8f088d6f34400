"""Layer 4: executors simulated in sim time.

An executor has `num_threads` workers, each a simulated thread (a greenlet
the kernel resumes). A worker takes the next ready entity of the current wait
cycle, runs its callback (the cost elapses first, then the body), and comes
back; when the cycle is used up it builds the next one with the dispatch
policy, and when nothing is ready it waits for a wake-up (a delivery, a timer
coming due, a callback group freed). Only one worker ever runs at a time, so
runs are deterministic.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence
from typing import Any, Protocol

import simpy

from graphsim.errors import CallbackError, GraphsimError
from graphsim.kernel import Kernel, current_thread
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

    def _waitables(self) -> Sequence[Dispatchable]: ...

    def _dispatch_lists(self) -> Sequence[Sequence[Dispatchable]]: ...

    def _callback_failed(self, entity: Dispatchable, exc: Exception) -> bool: ...

    def _attach_executor(self, executor: Executor | None) -> None: ...


class _NoGroup:
    """Tasks belong to no callback group: they may always start (as in rclpy)."""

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

    def executing(self) -> bool:
        return self._started and not self.done()

    def is_ready(self, now: int) -> bool:
        return not self._started and not getattr(self.owner, "crashed", False)

    def take(self) -> Job | None:
        if self._started:
            return None
        self._started = True
        return self._run, (), 0

    def _run(self) -> None:
        try:
            value = self._fn(*self._args)
        except Exception as exc:
            self.set_exception(exc)
            raise
        self.set_result(value)


class RclpyWaitSetOrder:
    """The dispatch order of ROS2-BEHAVIOUR C1, as a named policy.

    One wait cycle: tasks not yet started, oldest first; then ready waitables
    (QoS events, action servers and clients) of all nodes; then per node, in
    the order nodes were added:
    timers, subscriptions, guard conditions, clients, services, each in
    creation order. Every ready entity yields ONE callback per cycle, so two
    busy subscriptions alternate (round robin, not FIFO). rclpy keeps nodes in
    a set; graphsim fixes their order to executor add order.
    """

    name = "rclpy"

    def collect(self, nodes: Sequence[ExecutableNode], now: int, tasks: Sequence[Task] = ()) -> list[Dispatchable]:
        ready: list[Dispatchable] = [t for t in tasks if t.is_ready(now)]
        for node in nodes:
            for w in node._waitables():
                if w.is_ready(now) and w.callback_group.can_execute(w):
                    ready.append(w)
        for node in nodes:
            for entities in node._dispatch_lists():
                for e in entities:
                    if e.is_ready(now) and e.callback_group.can_execute(e):
                        ready.append(e)
        return ready


class Executor:
    """Runs the callbacks of its nodes on `num_threads` simulated workers."""

    def __init__(
        self,
        world: Any,
        *,
        num_threads: int = 1,
        name: str | None = None,
        dispatch: RclpyWaitSetOrder | None = None,
    ) -> None:
        kernel = world if isinstance(world, Kernel) else getattr(world, "kernel", None)
        if not isinstance(kernel, Kernel):
            raise TypeError(f"an executor needs the World it runs in, got {type(world).__name__}; pass world")
        if isinstance(num_threads, bool) or not isinstance(num_threads, int) or num_threads < 1:
            raise GraphsimError(f"num_threads must be an int >= 1, got {num_threads!r}")
        self.name = name or f"executor{kernel.next_id('executor')}"
        self._kernel = kernel
        self._num_threads = num_threads
        self._policy = dispatch or RclpyWaitSetOrder()
        self._nodes: list[ExecutableNode] = []
        self._cycle: deque[Dispatchable] = deque()
        self._wake_event: simpy.Event | None = None
        self._started = False
        self._tasks: list[Task] = []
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
    def create_task(self, callback: Callable[..., Any], *args: Any, **kwargs: Any) -> Task:
        """Run callback(*args, **kwargs) at the start of the next wait cycle; returns its Task (a Future)."""
        fn = (lambda *a: callback(*a, **kwargs)) if kwargs else callback
        return self._add_task(Task(self, f"task:{self._kernel.next_id('task')}", fn, args))

    def task_for(self, owner: Any, entity_id: str, fn: Callable[..., Any], *args: Any) -> Task:
        """A task run on behalf of `owner` (a node): traced as its entity, crashed with it."""
        return self._add_task(Task(owner, entity_id, fn, args))

    def _add_task(self, task: Task) -> Task:
        self._tasks.append(task)
        self._start()
        self.notify()
        return task

    # -- nodes -------------------------------------------------------------------
    def add_node(self, node: ExecutableNode) -> bool:
        if node in self._nodes:
            return False
        node._attach_executor(self)
        self._nodes.append(node)
        self._start()
        self.notify()
        return True

    def remove_node(self, node: ExecutableNode) -> None:
        if node in self._nodes:
            self._nodes.remove(node)
            node._attach_executor(None)

    def get_nodes(self) -> list[ExecutableNode]:
        return list(self._nodes)

    # -- waking ------------------------------------------------------------------
    def notify(self) -> None:
        """Something may have become ready: wake idle workers."""
        ev = self._wake_event
        if ev is not None and not ev.triggered:
            ev.succeed()

    def _idle(self) -> None:
        ev = self._wake_event
        if ev is None or ev.triggered:
            ev = self._wake_event = self._kernel.env.event()
        self._kernel.block(ev)

    # -- workers -------------------------------------------------------------------
    def _start(self) -> None:
        if self._started:
            return
        self._started = True
        for i in range(self._num_threads):
            self._kernel.spawn(f"{self.name}/worker{i}", self._worker)

    def _worker(self) -> None:
        thread = current_thread()
        assert thread is not None
        thread.executor = self  # read by client.call() to detect a deadlock (E4)
        kernel = self._kernel
        env = kernel.env
        while True:
            entity = self._next_ready()
            thread.entity = entity
            self._execute(entity)
            thread.entity = None
            # Executors are parallel processes: if others have work due at this same
            # instant, let them run before this worker's next callback (fair interleaving).
            if env.peek() <= env.now:
                kernel.block(env.timeout(0))

    def _next_ready(self) -> Dispatchable:
        kernel = self._kernel
        cycle = self._cycle
        while True:
            now = kernel.env.now
            while cycle:
                e = cycle.popleft()
                if e.is_ready(now) and e.callback_group.can_execute(e):
                    return e
            if self._tasks:
                self._tasks = [t for t in self._tasks if not t._started]
            ready = self._policy.collect(self._nodes, now, self._tasks)
            if ready:
                cycle.extend(ready)
            else:
                self._idle()

    def _execute(self, entity: Dispatchable) -> None:
        job = entity.take()
        if job is None:
            return
        callback, args, cost = job
        kernel = self._kernel
        group = entity.callback_group
        owner = entity.owner
        group.beginning_execution(entity)
        t0 = kernel.env.now
        if kernel.tracing:
            kernel.emit("callback_start", owner.fqn, entity.entity_id)
        try:
            if cost:
                kernel.block(kernel.env.timeout(cost))
            callback(*args)
        except Exception as exc:
            group.ending_execution(entity)
            if not owner._callback_failed(entity, exc):
                if kernel.tracing:
                    kernel.emit("callback_error", owner.fqn, entity.entity_id,
                                {"error": f"{type(exc).__name__}: {exc}"})
                raise CallbackError(owner.fqn, entity.entity_id, kernel.env.now, exc) from exc
            self.notify()
            return
        group.ending_execution(entity)
        dt = kernel.env.now - t0
        entity.runs += 1
        entity.busy_ns += dt
        self.callbacks += 1
        self.busy_ns += dt
        if kernel.tracing:
            kernel.emit("callback_end", owner.fqn, entity.entity_id)
        if self._num_threads > 1:
            self.notify()  # the group is free again: another worker may take its entities

    def statistics(self) -> ExecutorStatistics:
        return ExecutorStatistics(
            name=self.name,
            threads=self._num_threads,
            callbacks=self.callbacks,
            busy_ns=self.busy_ns,
            nodes=tuple(n.fqn for n in self._nodes),
        )


class SingleThreadedExecutor(Executor):
    def __init__(self, world: Any, *, name: str | None = None) -> None:
        super().__init__(world, num_threads=1, name=name)


class MultiThreadedExecutor(Executor):
    def __init__(self, world: Any, num_threads: int | None = None, *, name: str | None = None) -> None:
        super().__init__(world, num_threads=num_threads or DEFAULT_NUM_THREADS, name=name)
