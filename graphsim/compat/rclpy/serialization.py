"""rclpy.serialization: messages to and from CDR bytes (rosbags' encoder; the `cdr` extra)."""

from __future__ import annotations

from typing import Any

from graphsim.msgs.cdr import deserialize, serialize


def serialize_message(message: Any) -> bytes:
    return serialize(message)


def deserialize_message(serialized_message: bytes, message_type: Any) -> Any:
    return deserialize(serialized_message, message_type)


__all__ = ["deserialize_message", "serialize_message"]
