"""rclpy.task."""

from graphsim.executor.executor import Task
from graphsim.transport.futures import Future

__all__ = ["Future", "Task"]
