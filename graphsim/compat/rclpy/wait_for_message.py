"""rclpy.wait_for_message (Jazzy)."""

from __future__ import annotations

from typing import Any

from graphsim.transport.futures import Future


def wait_for_message(msg_type: Any, node: Any, topic: str, *, qos_profile: Any = 1,
                     time_to_wait: float = -1) -> tuple[bool, Any]:
    """(True, msg) for the next message on `topic`, or (False, None) after time_to_wait seconds."""
    from graphsim.compat.rclpy import spin_until_future_complete

    got = Future()
    sub = node.create_subscription(msg_type, topic, got.set_result, qos_profile)
    try:
        spin_until_future_complete(node, got, timeout_sec=None if time_to_wait < 0 else time_to_wait)
    finally:
        node.destroy_subscription(sub)
    return (True, got.result()) if got._done else (False, None)


__all__ = ["wait_for_message"]
