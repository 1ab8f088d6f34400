"""rclpy.executors: executors that run callbacks on the spinning program's thread."""

from __future__ import annotations

from typing import Any

from graphsim.compat.program import Context, current_context
from graphsim.executor.executor import DEFAULT_NUM_THREADS
from graphsim.executor.executor import Executor as _CoreExecutor


class ExternalShutdownException(Exception):
    """The context was shut down from outside while spinning."""


class ShutdownException(Exception):
    pass


class TimeoutException(Exception):
    pass


class Executor(_CoreExecutor):
    def __init__(self, *, context: Context | None = None, num_threads: int = 1) -> None:
        ctx = context or current_context()
        super().__init__(ctx.world, num_threads=num_threads, autostart=False, ok=ctx.ok)
        self._context = ctx
        ctx.executors.append(self)

    @property
    def context(self) -> Context:
        return self._context


class SingleThreadedExecutor(Executor):
    def __init__(self, *, context: Context | None = None) -> None:
        super().__init__(context=context, num_threads=1)


class MultiThreadedExecutor(Executor):
    """num_threads defaults to a fixed number (not the CPU count) so runs are reproducible (C4)."""

    def __init__(self, num_threads: int | None = None, *, context: Context | None = None) -> None:
        super().__init__(context=context, num_threads=num_threads or DEFAULT_NUM_THREADS)


def __getattr__(name: str) -> Any:  # rclpy.executors.Future etc. as rclpy re-exports them
    if name in ("Future", "Task"):
        from graphsim.compat.rclpy import task

        return getattr(task, name)
    raise AttributeError(name)
