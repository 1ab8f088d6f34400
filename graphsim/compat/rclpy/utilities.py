"""rclpy.utilities."""

from __future__ import annotations

from graphsim.compat.rclpy import get_default_context, ok, try_shutdown
from graphsim.compat.rosargs import parse_ros_args

RMW_IMPLEMENTATION = "rmw_graphsim"  # no DDS underneath: graphsim's own simulated middleware


def get_rmw_implementation_identifier() -> str:
    return RMW_IMPLEMENTATION


def remove_ros_args(args: list[str] | None = None) -> list[str]:
    import sys

    return parse_ros_args(list(sys.argv if args is None else args))[1]


__all__ = ["get_default_context", "get_rmw_implementation_identifier", "ok", "remove_ros_args", "try_shutdown"]
