"""rosidl_runtime_py.utilities: interface types from their names ('std_msgs/msg/String')."""

from __future__ import annotations

import importlib
from typing import Any

_KINDS = ("msg", "srv", "action")


def get_interface(identifier: str) -> Any:
    """The type named 'pkg/kind/Name' (kind msg, srv or action)."""
    parts = identifier.split("/") if isinstance(identifier, str) else []
    if len(parts) != 3 or parts[1] not in _KINDS or not all(parts):
        raise ValueError(f"Expected the full name of an interface, e.g. 'std_msgs/msg/String', got: {identifier!r}")
    package, kind, name = parts
    try:
        module = importlib.import_module(f"{package}.{kind}")
    except ImportError:
        raise ValueError(f"Interface package {package!r} with {kind} types was not found") from None
    try:
        return getattr(module, name)
    except AttributeError:
        raise ValueError(f"Interface {identifier!r} was not found in {package}.{kind}") from None


def _get(identifier: str, kind: str) -> Any:
    parts = identifier.split("/") if isinstance(identifier, str) else []
    if len(parts) == 2:
        parts.insert(1, kind)
    if len(parts) != 3 or parts[1] != kind:
        raise ValueError(f"Expected the full name of a {'message' if kind == 'msg' else kind}, e.g. "
                         f"'pkg/{kind}/Name', got: {identifier!r}")
    return get_interface("/".join(parts))


def get_message(identifier: str) -> Any:
    return _get(identifier, "msg")


def get_service(identifier: str) -> Any:
    return _get(identifier, "srv")


def get_action(identifier: str) -> Any:
    return _get(identifier, "action")


def is_message(interface: Any) -> bool:
    from graphsim.msgs import interface_kind

    return interface_kind(interface) == "message"


def is_service(interface: Any) -> bool:
    from graphsim.msgs import interface_kind

    return interface_kind(interface) == "service"


def is_action(interface: Any) -> bool:
    from graphsim.msgs import interface_kind

    return interface_kind(interface) == "action"


__all__ = ["get_action", "get_interface", "get_message", "get_service", "is_action", "is_message", "is_service"]
