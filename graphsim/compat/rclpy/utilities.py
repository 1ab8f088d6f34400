"""rclpy.utilities."""

from __future__ import annotations

from graphsim.compat.rclpy import ok, try_shutdown
from graphsim.compat.rosargs import parse_ros_args


def remove_ros_args(args: list[str] | None = None) -> list[str]:
    import sys

    return parse_ros_args(list(sys.argv if args is None else args))[1]


__all__ = ["ok", "remove_ros_args", "try_shutdown"]
