"""rclpy.type_support: checks that a type is a ROS 2 message, service or action type, as entities make them.

rclpy asks the type for its C type support; graphsim's types are all supported, so the checks are of the
kind: a message where a message belongs (RuntimeError otherwise, in rclpy's words), and a type that is no
ROS 2 interface at all fails as rclpy's does (AttributeError: it has no _TYPE_SUPPORT).
"""

from __future__ import annotations

from typing import Any

from graphsim.msgs import interface_kind

_ROS1_HINT = (" This might be a ROS 1 message type but it should be a ROS 2 message type. Make sure to source your "
              "ROS 2 workspace after your ROS 1 workspace.")


def check_for_type_support(msg_or_srv_type: Any) -> None:
    if interface_kind(msg_or_srv_type) not in ("message", "service", "action"):
        name = getattr(msg_or_srv_type, "__name__", type(msg_or_srv_type).__name__)
        raise AttributeError(f"type object '{name}' has no attribute '_TYPE_SUPPORT'.{_ROS1_HINT}")


def check_is_valid_msg_type(msg_type: Any) -> None:
    check_for_type_support(msg_type)
    if interface_kind(msg_type) != "message":
        raise RuntimeError(f"The message type provided is not valid ({msg_type}), this might be a service or action")


def check_is_valid_srv_type(srv_type: Any) -> None:
    check_for_type_support(srv_type)
    if interface_kind(srv_type) != "service":
        raise RuntimeError(f"The service type provided is not valid ({srv_type}), this might be a message or action")


__all__ = ["check_for_type_support", "check_is_valid_msg_type", "check_is_valid_srv_type"]
