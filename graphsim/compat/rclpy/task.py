"""rclpy.task: Future, and Task as rclpy's is (a handler, run by calling the task).

Executors make their own tasks (graphsim.executor's, with create_task); this Task is the one programs and
rclpy's tests build themselves: Task(handler, args, kwargs, executor=), run a step with task().
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

from graphsim.transport.futures import Future


class Task(Future):
    def __init__(self, handler: Callable[..., Any], args: Any = None, kwargs: Any = None,
                 executor: Any = None) -> None:
        super().__init__(executor=executor)
        self._handler: Any = handler
        self._args = tuple(args or ())
        self._kwargs = dict(kwargs or {})
        if inspect.iscoroutinefunction(handler):
            self._handler = handler(*self._args, **self._kwargs)  # a coroutine: each call runs one step
            self._args, self._kwargs = (), {}
        self._executing = False

    def executing(self) -> bool:
        return self._executing

    def __call__(self) -> None:
        """Run the handler (a coroutine: up to its next await); its result or exception completes the task."""
        if self._done or self._executing:
            return
        self._executing = True
        try:
            if inspect.iscoroutine(self._handler):
                try:
                    self._handler.send(None)
                except StopIteration as stop:
                    self._finish(result=stop.value)
                except Exception as exc:
                    self._finish(error=exc)
            else:
                try:
                    value = self._handler(*self._args, **self._kwargs)
                except Exception as exc:
                    self._finish(error=exc)
                else:
                    self._finish(result=value)
        finally:
            self._executing = False

    def _finish(self, *, result: Any = None, error: Exception | None = None) -> None:
        self._handler, self._args, self._kwargs = None, (), {}
        if error is not None:
            self.set_exception(error)
        else:
            self.set_result(result)

    def cancel(self) -> None:
        if not self._done and inspect.iscoroutine(self._handler):
            self._handler.close()
        super().cancel()


__all__ = ["Future", "Task"]
