"""rclpy.impl.implementation_singleton: `rclpy_implementation` is the C extension's module (its errors here)."""

from graphsim.compat.rclpy import _rclpy_pybind11 as rclpy_implementation

__all__ = ["rclpy_implementation"]
