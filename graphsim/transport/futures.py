"""Layer 3: Future, rclpy's shape: done(), result(), exception(), add_done_callback().

Done callbacks run at once, in the order they were added, when the future
completes (deterministic; rclpy schedules them on its executor). A simulated
thread can block on a future with wait(): that advances simulated time only.
"""

from __future__ import annotations

from collections.abc import Callable, Generator
from typing import Any

from graphsim.kernel import Kernel, current_thread


class Future:
    def __init__(self, *, executor: Any = None) -> None:
        # With an executor, done callbacks run as its tasks (rclpy's Future(executor=)); without, at once.
        self._executor = executor
        self._done = False
        self._cancelled = False
        self._result: Any = None
        self._exception: BaseException | None = None
        self._callbacks: list[Callable[[Future], Any]] = []
        self._waiters: list[Any] = []
        self._wakers: list[Callable[[Future], Any]] = []  # graphsim's own: told at once, never as tasks

    def done(self) -> bool:
        if not self._done:
            thread = current_thread()
            if thread is not None:
                thread.busy_poll()  # `while not future.done(): pass` must let the spinning thread run
        return self._done

    def cancelled(self) -> bool:
        return self._cancelled

    def result(self) -> Any:
        """The result, None if not done yet; re-raises the exception if one was set."""
        if self._exception is not None:
            raise self._exception
        return self._result

    def exception(self) -> BaseException | None:
        return self._exception

    def set_result(self, result: Any) -> None:
        if self._done:
            return
        self._result = result
        self._complete()

    def set_exception(self, exception: BaseException) -> None:
        if self._done:
            return
        self._exception = exception
        self._complete()

    def cancel(self) -> None:
        if not self._done:
            self._cancelled = True
            self._complete()

    def add_done_callback(self, callback: Callable[[Future], Any]) -> None:
        if self._done:
            self._call(callback)
        else:
            self._callbacks.append(callback)

    def _call(self, callback: Callable[[Future], Any]) -> None:
        if self._executor is not None:
            self._executor.create_task(callback, self)
        else:
            callback(self)

    @property
    def awaited_by(self) -> list[Any]:
        """What waits for it to be done (an async callback awaiting it: its task), for explanations."""
        return [getattr(waker, "__self__", None) for waker in self._wakers]

    def _wake_when_done(self, waker: Callable[[Future], Any]) -> None:
        """Tell `waker` the moment this completes (an awaiting coroutine task resumes in the same spin)."""
        if self._done:
            waker(self)
        else:
            self._wakers.append(waker)

    def _complete(self) -> None:
        self._done = True
        for ev in self._waiters:
            if not ev.triggered:
                ev.succeed()
        self._waiters.clear()
        wakers, self._wakers = self._wakers, []
        for waker in wakers:
            waker(self)
        callbacks, self._callbacks = self._callbacks, []
        for cb in callbacks:
            self._call(cb)

    def wait(self, kernel: Kernel, timeout_ns: int | None = None) -> bool:
        """Block the calling simulated thread until done (True) or the timeout (False)."""
        if self._done:
            return True
        ev = kernel.signal()
        self._waiters.append(ev)
        kernel.block(ev, timeout_ns)
        return self._done

    def __await__(self) -> Generator[Future, None, Any]:
        while not self._done:
            yield self
        return self.result()
