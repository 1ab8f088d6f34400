"""tf2_ros.buffer: tf2's BufferCore, with waiting lookups and the tf2_frames service.

A lookup with a timeout polls every 20 ms of simulated time, as tf2_ros's does in wall time: so it waits
in the calling thread, and a lookup inside a callback of the executor that would deliver the transforms
waits for nothing (tf2_ros's well-known single-threaded pitfall), where one in another thread sees them come.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from graphsim.compat.rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from graphsim.compat.rclpy.clock import Clock
from graphsim.compat.rclpy.task import Future
from graphsim.compat.tf2_py import BufferCore, LookupException
from graphsim.compat.tf2_ros.buffer_interface import NO_WAIT, BufferInterface
from graphsim.kernel import current_thread
from graphsim.msgs.tf2_msgs import FrameGraph
from graphsim.timebase import Duration, Time

POLL_NS = 20_000_000  # tf2_ros sleeps 0.02 s between looks


class Buffer(BufferCore, BufferInterface):
    def __init__(self, cache_time: Duration | None = None, node: Any = None) -> None:
        BufferCore.__init__(self, cache_time)
        BufferInterface.__init__(self)
        self._new_data_callbacks: list[Callable[[], None]] = []
        self.node = node
        if node is not None:
            self.srv = node.create_service(FrameGraph, "tf2_frames", self._frames_service)
            self.clock = node.get_clock()
        else:
            self.clock = Clock()

    def _frames_service(self, request: Any, response: Any) -> Any:
        response.frame_yaml = self.all_frames_as_yaml()
        return response

    def set_transform(self, transform: Any, authority: str) -> bool:
        done = super().set_transform(transform, authority)
        self._call_new_data_callbacks()
        return done

    def set_transform_static(self, transform: Any, authority: str) -> bool:
        done = super().set_transform_static(transform, authority)
        self._call_new_data_callbacks()
        return done

    def _call_new_data_callbacks(self) -> None:
        for callback in list(self._new_data_callbacks):
            callback()

    # -- looking up, waiting --------------------------------------------------------------------
    def lookup_transform(self, target_frame: str, source_frame: str, time: Any,
                         timeout: Duration = NO_WAIT) -> Any:
        self.can_transform(target_frame, source_frame, time, timeout)
        return self.lookup_transform_core(target_frame, source_frame, time)

    def lookup_transform_full(self, target_frame: str, target_time: Any, source_frame: str, source_time: Any,
                              fixed_frame: str, timeout: Duration = NO_WAIT) -> Any:
        self.can_transform_full(target_frame, target_time, source_frame, source_time, fixed_frame, timeout)
        return self.lookup_transform_full_core(target_frame, target_time, source_frame, source_time, fixed_frame)

    def can_transform(self, target_frame: str, source_frame: str, time: Any, timeout: Duration = NO_WAIT,
                      return_debug_tuple: bool = False) -> Any:
        self._wait(timeout, lambda: self.can_transform_core(target_frame, source_frame, time)[0])
        result = self.can_transform_core(target_frame, source_frame, time)
        return result if return_debug_tuple else result[0]

    def can_transform_full(self, target_frame: str, target_time: Any, source_frame: str, source_time: Any,
                           fixed_frame: str, timeout: Duration = NO_WAIT, return_debug_tuple: bool = False) -> Any:
        def ready() -> bool:
            return self.can_transform_full_core(target_frame, target_time, source_frame, source_time, fixed_frame)[0]

        self._wait(timeout, ready)
        result = self.can_transform_full_core(target_frame, target_time, source_frame, source_time, fixed_frame)
        return result if return_debug_tuple else result[0]

    def _wait(self, timeout: Duration, ready: Callable[[], bool]) -> None:
        """Poll ready() every 20 ms of simulated time until it holds or `timeout` has passed."""
        if not isinstance(timeout, Duration):
            raise TypeError(f"timeout must be an rclpy.duration.Duration, got {type(timeout).__name__}")
        if timeout.nanoseconds <= 0 or ready():
            return
        thread = current_thread()
        if thread is None:
            return  # nothing can arrive while no simulated thread waits
        kernel = thread.kernel
        deadline = kernel.now + timeout.nanoseconds
        while kernel.now < deadline and not ready():
            kernel.sleep_ns(min(POLL_NS, deadline - kernel.now))

    def wait_for_transform_async(self, target_frame: str, source_frame: str, time: Any,
                                 timeout: Duration | None = None) -> Future:
        """A Future that gets the transform once it can be looked up (LookupException at the timeout)."""
        fut = Future()
        if self.can_transform_core(target_frame, source_frame, time)[0]:
            fut.set_result(self.lookup_transform_core(target_frame, source_frame, time))
            return fut
        timer: Any = None
        if timeout is not None:
            if self.node is None:
                raise RuntimeError("Async timeouts require a Node instance to be set.")

            def on_timeout() -> None:
                timer.cancel()
                self.node.destroy_timer(timer)
                if not fut.done():
                    fut.set_exception(LookupException(
                        f"Failed to find transform from '{source_frame}' to '{target_frame}'"))

            timer = self.node.create_timer(timeout.nanoseconds / 1e9, on_timeout,
                                           callback_group=MutuallyExclusiveCallbackGroup())

        def on_new_data() -> None:
            if fut.done():
                return
            try:
                if self.can_transform_core(target_frame, source_frame, time)[0]:
                    fut.set_result(self.lookup_transform_core(target_frame, source_frame, time))
            except BaseException as exc:  # handed to whoever awaits the future
                fut.set_exception(exc)

        self._new_data_callbacks.append(on_new_data)
        fut.add_done_callback(lambda _: self._new_data_callbacks.remove(on_new_data))
        return fut

    async def lookup_transform_async(self, target_frame: str, source_frame: str, time: Any,
                                     timeout: Duration | None = None) -> Any:
        return await self.wait_for_transform_async(target_frame, source_frame, time, timeout)


__all__ = ["Buffer", "Time"]
