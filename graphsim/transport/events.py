"""Layer 3: QoS events (deadline missed, incompatible QoS, liveliness, message lost) and their callbacks.

As in rclpy, events are delivered through the executor: an EventQueue is a
waitable that is ready while it holds an event not yet handled (C1 runs
waitables before a node's timers and subscriptions). Like an rmw event, each
kind is a status taken when its handler runs: however many times the event
happened since the last take, the callback runs once, its `*_change` fields
adding them up and its counts as they are now.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import fields, replace
from typing import Any

from graphsim.records import record
from graphsim.transport.entity import Dispatchable, Job


@record
class QoSRequestedDeadlineMissedInfo:
    total_count: int
    total_count_change: int


@record
class QoSOfferedDeadlineMissedInfo:
    total_count: int
    total_count_change: int


@record
class QoSRequestedIncompatibleQoSInfo:
    total_count: int
    total_count_change: int
    last_policy_kind: str


@record
class QoSOfferedIncompatibleQoSInfo:
    total_count: int
    total_count_change: int
    last_policy_kind: str


@record
class QoSMessageLostInfo:
    total_count: int
    total_count_change: int


@record
class QoSPublisherMatchedInfo:
    total_count: int  # subscriptions ever matched
    total_count_change: int
    current_count: int  # matched now
    current_count_change: int


@record
class QoSSubscriptionMatchedInfo:
    total_count: int  # publishers ever matched
    total_count_change: int
    current_count: int
    current_count_change: int


@record
class QoSLivelinessLostInfo:
    total_count: int
    total_count_change: int


@record
class QoSLivelinessChangedInfo:
    alive_count: int
    not_alive_count: int
    alive_count_change: int
    not_alive_count_change: int


Callback = Callable[[Any], None] | None


def coalesce(pending: Any, new: Any) -> Any:
    """One status for two occurrences not yet taken: the new counts, the changes added up."""
    changes = {f.name: getattr(pending, f.name) + getattr(new, f.name) for f in fields(new)
               if f.name.endswith("_change")}
    return replace(new, **changes)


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
        matched: Callback = None,
        use_default_callbacks: bool = True,
    ) -> None:
        self.deadline = deadline
        self.incompatible_qos = incompatible_qos
        self.liveliness = liveliness
        self.message_lost = message_lost
        self.incompatible_type = incompatible_type
        self.matched = matched
        self.use_default_callbacks = use_default_callbacks  # rclpy's: a warning when incompatible_qos is None


class PublisherEventCallbacks:
    """rclpy's PublisherEventCallbacks(deadline=..., incompatible_qos=..., ...)."""

    def __init__(
        self,
        *,
        deadline: Callback = None,
        incompatible_qos: Callback = None,
        liveliness: Callback = None,
        incompatible_type: Callback = None,
        matched: Callback = None,
        use_default_callbacks: bool = True,
    ) -> None:
        self.deadline = deadline
        self.incompatible_qos = incompatible_qos
        self.liveliness = liveliness
        self.incompatible_type = incompatible_type
        self.matched = matched
        self.use_default_callbacks = use_default_callbacks


EVENT_KINDS = ("deadline", "incompatible_qos", "liveliness", "message_lost", "incompatible_type", "matched")


class EventQueue(Dispatchable):
    """The QoS event handlers of one endpoint: a waitable its executor runs (C1)."""

    __slots__ = ("_handlers", "_pending", "callbacks", "matched_total")

    def __init__(
        self,
        owner: Any,
        entity_id: str,
        callbacks: SubscriptionEventCallbacks | PublisherEventCallbacks,
        callback_group: Any,
    ) -> None:
        self.owner = owner
        self.owner_fqn = owner.fqn
        self.entity_id = entity_id + ":events"
        self.callbacks = callbacks
        self.callback_group = callback_group
        self._handlers: dict[str, Callable[[Any], None]] = {
            kind: cb for kind in EVENT_KINDS if (cb := getattr(callbacks, kind, None)) is not None}
        self._pending: dict[str, Any] = {}  # kind -> its status not yet taken (in the order they first happened)
        self.matched_total = 0  # the matched event's total_count
        self.runs = 0
        self.busy_ns = 0

    def wants(self, kind: str) -> bool:
        return kind in self._handlers

    def handle(self, kind: str, callback: Callable[[Any], None]) -> None:
        """Add a handler for a kind the user gave none for (rclpy's default incompatible-QoS warning)."""
        self._handlers.setdefault(kind, callback)

    def push(self, kind: str, info: Any) -> None:
        if kind not in self._handlers:
            return
        pending = self._pending.get(kind)
        if pending is None:
            self._pending[kind] = info
            self.owner._waker.executor.notify()
        else:
            self._pending[kind] = coalesce(pending, info)

    def is_ready(self, now: int) -> bool:
        return bool(self._pending)

    def clear(self) -> None:
        self._pending.clear()

    def take(self) -> Job | None:
        """The oldest kind's status, taken now: its handler runs once for every occurrence since the last."""
        if not self._pending:
            return None
        kind = next(iter(self._pending))
        return self._handlers[kind], (self._pending.pop(kind),), 0
