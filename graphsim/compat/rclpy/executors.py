"""rclpy.executors: executors that run callbacks on the spinning program's thread."""

from __future__ import annotations

from collections import deque
from typing import Any

from greenlet import GreenletExit

from graphsim.compat.program import Context, current_context, current_program
from graphsim.executor.executor import DEFAULT_NUM_THREADS, spin_timeout_ns
from graphsim.executor.executor import Executor as _CoreExecutor
from graphsim.kernel import current_thread


class ExternalShutdownException(Exception):
    """The context was shut down from outside while spinning."""


class ShutdownException(Exception):
    pass


class TimeoutException(Exception):
    pass


class ConditionReachedException(Exception):
    """wait_for_ready_callbacks() returned because its condition became true."""


class Executor(_CoreExecutor):
    def __init__(self, *, context: Context | None = None, num_threads: int = 1) -> None:
        ctx = context or current_context()
        super().__init__(ctx.world, num_threads=num_threads, autostart=False, ok=ctx.ok)
        self._context = ctx
        ctx.executors.append(self)

    @property
    def context(self) -> Context:
        return self._context

    def _spin_once(self, timeout: int | None, until: Any = None) -> Any:
        ran = super()._spin_once(timeout, until)
        self._check_context(ran, until)
        return ran

    def _check_context(self, ran: Any, until: Any) -> None:
        """A wait that ends, with no callback run, because the context was shut down raises, as rclpy's wait
        does: so spin() and spin_once() raise ExternalShutdownException when another thread (or a signal)
        shuts the context down, and a spin_once() after shutdown does too. The executor's own shutdown()
        ends them quietly, and so does shutdown for spin_until_future_complete() (`until`: C3)."""
        if ran is None and until is None and not self._is_shutdown and not self._context.ok():
            raise ExternalShutdownException()

    def remove_node(self, node: Any) -> None:
        was_here = node in self._nodes
        super().remove_node(node)
        if was_here and hasattr(node, "_last_executor"):
            node._last_executor = self  # rclpy's node still names this executor (see Node.executor)

    def wait_for_ready_callbacks(self, timeout_sec: float | None = None, nodes: Any = None,
                                 condition: Any = None) -> tuple[Any, Any, Any]:
        """(handler, entity, node) for the next ready callback; calling handler() runs it on the calling
        thread. Raises ShutdownException, ExternalShutdownException, TimeoutException or
        ConditionReachedException when there is none, as rclpy does."""
        self._caller("wait_for_ready_callbacks")
        self._wait_with(("wait_for_ready_callbacks", spin_timeout_ns(timeout_sec), nodes, condition))
        if not self._is_shutdown and self._context.ok():
            entity = self._next_ready(spin_timeout_ns(timeout_sec), condition)
            if entity is not None:
                def handler() -> None:
                    thread = current_thread()
                    assert thread is not None
                    self._run_on(thread, entity)

                return handler, entity, entity.owner
        if self._is_shutdown:
            raise ShutdownException()
        if not self._context.ok():
            raise ExternalShutdownException()
        if condition is not None and condition():
            raise ConditionReachedException()
        raise TimeoutException()

    def _wait_for_ready_callbacks(self, *args: Any, **kwargs: Any) -> Any:
        """rclpy's generator form of wait_for_ready_callbacks()."""
        while True:
            yield self.wait_for_ready_callbacks(*args, **kwargs)


class SingleThreadedExecutor(Executor):
    def __init__(self, *, context: Context | None = None) -> None:
        super().__init__(context=context, num_threads=1)


class MultiThreadedExecutor(Executor):
    """rclpy's: spin_once() hands the callback it takes to a pool of num_threads threads and returns, so
    spin_until_future_complete() goes on taking callbacks while earlier ones run (C4, C5: a callback's
    exception is raised by a later spin_once). num_threads defaults to a fixed number (not the CPU count)
    so runs are reproducible."""

    def __init__(self, num_threads: int | None = None, *, context: Context | None = None) -> None:
        super().__init__(context=context, num_threads=num_threads or DEFAULT_NUM_THREADS)
        self._pool: _Pool | None = None

    def _spin_once(self, timeout: int | None, until: Any = None) -> Any:
        entity = self._next_ready(timeout, until)
        if entity is None:
            if timeout == 0:
                thread = current_thread()
                assert thread is not None
                thread.busy_poll()
            self._check_context(None, until)
            return None
        job = self._begin(entity)  # taken, and its group entered, now; the body runs on a pool thread
        if job is not None:
            if self._pool is None:
                self._pool = _Pool(self)
            self._pool.submit(entity, job, self._kernel.now)
        return entity

    def shutdown(self, timeout_sec: float | None = None) -> bool:
        done = super().shutdown(timeout_sec)
        if self._pool is not None:
            self._pool.wake()
        return done


class _Pool:
    """A thread pool as concurrent.futures gives rclpy: threads named ThreadPoolExecutor-K_N, started as
    work arrives (up to the executor's num_threads), taking submitted callbacks in order."""

    def __init__(self, executor: MultiThreadedExecutor) -> None:
        self._executor = executor
        self._queue: deque[tuple[Any, Any, int]] = deque()
        self._threads = 0
        self._idle = 0
        self._event: Any = None
        program = current_program()
        self._name = f"ThreadPoolExecutor-{program.thread_pools}"
        program.thread_pools += 1

    def submit(self, entity: Any, job: Any, t0: int) -> None:
        self._queue.append((entity, job, t0))
        if self._idle:
            self.wake()
        elif self._threads < self._executor.num_threads:
            self._executor._kernel.spawn(f"{self._name}_{self._threads}", self._work)
            self._threads += 1

    def wake(self) -> None:
        ev, self._event = self._event, None
        if ev is not None and not ev.triggered:
            ev.succeed()

    def _work(self) -> None:
        executor = self._executor
        kernel = executor._kernel
        thread = current_thread()
        assert thread is not None
        while True:
            while not self._queue:
                if executor._is_shutdown:
                    return
                if self._event is None:
                    self._event = kernel.signal()
                self._idle += 1
                try:
                    kernel.block(self._event)
                finally:
                    self._idle -= 1
            entity, job, t0 = self._queue.popleft()
            thread.running.executor, thread.running.entity = executor, entity  # read by client.call() (E4)
            try:
                if job[2]:
                    kernel.wait(thread, job[2])  # the cost elapses first, then the body runs
                executor._complete(entity, job, t0, True)
            except GreenletExit:
                raise
            except BaseException as exc:
                executor._deferred.append(exc)  # a later spin_once raises it (C5)
                executor.notify()
            finally:
                thread.running.executor = thread.running.entity = None


def __getattr__(name: str) -> Any:  # rclpy.executors.Future etc. as rclpy re-exports them
    if name in ("Future", "Task"):
        from graphsim.compat.rclpy import task

        return getattr(task, name)
    raise AttributeError(name)
