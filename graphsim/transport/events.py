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

from graphsim.qos import QoSPolicyKind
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
    last_policy_kind: QoSPolicyKind  # rclpy's enum (an IntEnum; .name is the policy's name)


@record
class QoSOfferedIncompatibleQoSInfo:
    total_count: int
    total_count_change: int
    last_policy_kind: QoSPolicyKind  # rclpy's enum (an IntEnum; .name is the policy's name)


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

    __slots__ = ("_handlers", "_pending", "_taps", "callbacks", "matched_total")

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
        self._taps: dict[str, list[EventTap]] = {}  # kind -> the C API's event handles that take it themselves
        self.matched_total = 0  # the matched event's total_count
        self.runs = 0
        self.busy_ns = 0

    def wants(self, kind: str) -> bool:
        return kind in self._handlers or kind in self._taps

    def handles(self, kind: str) -> bool:
        """Does a handler run for `kind` (a tap aside)?"""
        return kind in self._handlers

    def tap(self, kind: str) -> EventTap:
        """A status of `kind` that its holder takes itself (rclpy's C-level EventHandle), besides any handler."""
        tap = EventTap(self, kind)
        self._taps.setdefault(kind, []).append(tap)
        return tap

    def untap(self, tap: EventTap) -> None:
        taps = self._taps.get(tap.kind, [])
        if tap in taps:
            taps.remove(tap)
        if not taps:
            self._taps.pop(tap.kind, None)

    def handle(self, kind: str, callback: Callable[[Any], None]) -> None:
        """Add a handler for a kind the user gave none for (rclpy's default incompatible-QoS warning)."""
        self._handlers.setdefault(kind, callback)

    def push(self, kind: str, info: Any) -> None:
        for tap in self._taps.get(kind, ()):
            tap.pending = info if tap.pending is None else coalesce(tap.pending, info)
            self.owner._waker.executor.notify()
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


class EventTap:
    """One kind of an endpoint's QoS status, taken by its holder (take()), not by a handler; ready while a
    status came since the last take."""

    __slots__ = ("kind", "last", "pending", "queue")

    def __init__(self, queue: EventQueue, kind: str) -> None:
        self.queue = queue
        self.kind = kind
        self.pending: Any = None
        self.last: Any = None  # the status last taken

    def is_ready(self, now: int) -> bool:
        return self.pending is not None

    def take(self) -> Any:
        """The status since the last take, or the last one with nothing changed (None before any)."""
        if self.pending is not None:
            self.last, self.pending = self.pending, None
            return self.last
        if self.last is None:
            return None
        return replace(self.last, **{f.name: 0 for f in fields(self.last) if f.name.endswith("_change")})
