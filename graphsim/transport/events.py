"""Layer 3: QoS events (deadline missed, incompatible QoS) and their callbacks.

As in rclpy, events are delivered through the executor: an EventQueue is a
waitable that is ready while it holds undelivered events (C1 runs waitables
before a node's timers and subscriptions).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class QoSRequestedDeadlineMissedInfo:
    total_count: int
    total_count_change: int


@dataclass(frozen=True)
class QoSOfferedDeadlineMissedInfo:
    total_count: int
    total_count_change: int


@dataclass(frozen=True)
class QoSRequestedIncompatibleQoSInfo:
    total_count: int
    total_count_change: int
    last_policy_kind: str


@dataclass(frozen=True)
class QoSOfferedIncompatibleQoSInfo:
    total_count: int
    total_count_change: int
    last_policy_kind: str


@dataclass(frozen=True)
class QoSMessageLostInfo:
    total_count: int
    total_count_change: int


@dataclass(frozen=True)
class QoSLivelinessLostInfo:
    total_count: int
    total_count_change: int


@dataclass(frozen=True)
class QoSLivelinessChangedInfo:
    alive_count: int
    not_alive_count: int
    alive_count_change: int
    not_alive_count_change: int


Callback = Callable[[Any], None] | None


class SubscriptionEventCallbacks:
    """rclpy's SubscriptionEventCallbacks(deadline=..., incompatible_qos=..., ...)."""

    def __init__(
        self,
        *,
        deadline: Callback = None,
        incompatible_qos: Callback = None,
        liveliness: Callback = None,
        message_lost: Callback = None,
        incompatible_type: Callback = None,
    ) -> None:
        self.deadline = deadline
        self.incompatible_qos = incompatible_qos
        self.liveliness = liveliness
        self.message_lost = message_lost
        self.incompatible_type = incompatible_type


class PublisherEventCallbacks:
    """rclpy's PublisherEventCallbacks(deadline=..., incompatible_qos=..., ...)."""

    def __init__(
        self,
        *,
        deadline: Callback = None,
        incompatible_qos: Callback = None,
        liveliness: Callback = None,
        incompatible_type: Callback = None,
    ) -> None:
        self.deadline = deadline
        self.incompatible_qos = incompatible_qos
        self.liveliness = liveliness
        self.incompatible_type = incompatible_type


class EventQueue:
    """Undelivered QoS events of one endpoint, dispatched by its executor."""

    __slots__ = ("_pending", "busy_ns", "callback_group", "callbacks", "entity_id", "owner", "runs")

    def __init__(
        self,
        owner: Any,
        entity_id: str,
        callbacks: SubscriptionEventCallbacks | PublisherEventCallbacks,
        callback_group: Any,
    ) -> None:
        self.owner = owner
        self.entity_id = entity_id + ":events"
        self.callbacks = callbacks
        self.callback_group = callback_group
        self._pending: deque[tuple[Callable[[Any], None], Any]] = deque()
        self.runs = 0
        self.busy_ns = 0

    def wants(self, kind: str) -> bool:
        return getattr(self.callbacks, kind, None) is not None

    def push(self, kind: str, info: Any) -> None:
        cb = getattr(self.callbacks, kind, None)
        if cb is not None:
            self._pending.append((cb, info))
            self.owner._wake()

    def is_ready(self, now: int) -> bool:
        return bool(self._pending)

    def clear(self) -> None:
        self._pending.clear()

    def take(self) -> tuple[Callable[..., Any], tuple[Any, ...], int] | None:
        if not self._pending:
            return None
        cb, info = self._pending.popleft()
        return cb, (info,), 0
