"""Layer 3: topics: publishers (writer histories), subscriptions (reader histories),
connections between them, QoS matching, durability, deadline and lifespan.

A sample travels as one list `[t_pub, expires_at, pub_gid, n, msg, holders]`
(a list: its holder count changes in place); with an ideal link it is put
into every matched reader history inside publish(), so the hot path
allocates no event and no process per message.

What a subscriber receives is what was published: publish() keeps a snapshot
(msg._copy(), generated per type), never the caller's object, as rclpy
serializes at publish. `holders` counts the readers that may still take that
snapshot: one per connection it was sent on, less one per taker. A taker that
leaves others holding it gets a message of its own, msg._view(): a copy, or for
a type with sequences, arrays or nested messages, a view whose mutable fields
are copied from the snapshot when first read (graphsim.msgs), so a callback
that never reads a camera frame's pixels never pays for copying them. The last
taker is handed the snapshot itself, which nobody else can reach any more,
unless a view still reads from it (then every taker gets a view). So no two
subscribers hold the same object, and N readers that all take it cost N copies,
not N + 1. (A reader that drops the sample still counts as a holder: every later
taker copies, which is safe; releasing on drops bought nothing measurable, since
drops mostly come after the takes.) A snapshot kept in a writer history for
late joiners, or a graphsim-built message shared as is, has no count (None):
every taker gets a view of it.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import asdict
from enum import Enum
from typing import Any, ClassVar, Protocol

from mypy_extensions import mypyc_attr

from graphsim import eventkinds as kinds
from graphsim.errors import CallbackSignatureError, GraphsimError, InvalidHandleError, PublishError
from graphsim.kernel import Kernel, Signal, current_thread, flat_fields
from graphsim.kernel_errors import InvalidArgumentTypeError
from graphsim.msgs import to_plain, type_name_of
from graphsim.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSPolicyKind,
    QoSProfile,
    ReliabilityPolicy,
    check_compatibility,
    resolve_offered,
    resolve_requested,
)
from graphsim.stats import LatencySketch, PublisherStatistics, SubscriptionStatistics, TopicStatistics, merge_counts
from graphsim.transport.entity import EntityHandle, Job, NodeEntity, Relay, Waker
from graphsim.transport.events import (
    EVENT_KINDS,
    EventQueue,
    PublisherEventCallbacks,
    QoSLivelinessChangedInfo,
    QoSLivelinessLostInfo,
    QoSMessageLostInfo,
    QoSOfferedDeadlineMissedInfo,
    QoSOfferedIncompatibleQoSInfo,
    QoSPublisherMatchedInfo,
    QoSRequestedDeadlineMissedInfo,
    QoSRequestedIncompatibleQoSInfo,
    QoSSubscriptionMatchedInfo,
    SubscriptionEventCallbacks,
)
from graphsim.transport.link import IDEAL, Link, LinkRule, LinkState, Pipe

# [t_pub, expires_at or 0, pub_gid, n, snapshot, holders: how many readers may still take it, or None]
Entry = list[Any]
CostFn = Callable[[Any], int]


class EndpointOwner(Protocol):
    """What an endpoint needs from its node (implemented by graphsim.node.Node)."""

    @property
    def fqn(self) -> str: ...

    domain_id: int  # its ROS domain: endpoints of two domains never discover each other
    _waker: Waker  # its line to its executor: every entity that may have work tells it through this

    def _endpoint_warning(self, text: str) -> None: ...

    def _add_events(self, events: EventQueue | None) -> None: ...


def raise_qos_event(endpoint: Publisher | Subscription, event: str, kind: str, info: Any,
                    **extra: Any) -> None:
    """Trace a QoS event, then hand it to the endpoint's `kind` event callback, if it has one."""
    k = endpoint._kernel
    if k.tracing:
        k.emit("qos_event", endpoint.owner.fqn, endpoint.entity_id, "event", event,
               *flat_fields({**extra, **asdict(info)}))
    if endpoint.events is not None:
        endpoint.events.push(kind, info)


def _matched(endpoint: Publisher | Subscription, change: int, current: int) -> None:
    """The matched event (a connection made or gone), for an endpoint with a matched callback: rmw's
    counts, traced only when someone listens (the match itself is traced anyway)."""
    events = endpoint.events
    if events is None or not events.wants("matched"):
        return
    total_change = 1 if change > 0 else 0
    events.matched_total += total_change
    kind = QoSPublisherMatchedInfo if isinstance(endpoint, Publisher) else QoSSubscriptionMatchedInfo
    raise_qos_event(endpoint, "matched", "matched", kind(events.matched_total, total_change, current, change))


def event_handler_kinds(callbacks: Any) -> list[str]:
    """The QoS events an endpoint handles, in the order rclpy makes its event handlers: one per callback
    given, and (unless use_default_callbacks is False) its default incompatible-QoS and incompatible-type ones."""
    defaults = ("incompatible_qos", "incompatible_type") if getattr(callbacks, "use_default_callbacks", True) else ()
    return [k for k in EVENT_KINDS if getattr(callbacks, k, None) is not None or k in defaults]


# rclpy's default incompatible-QoS handlers log these (the writer's side, the reader's side).
OFFERED_INCOMPATIBLE_WARNING = ("New subscription discovered on topic '{topic}', requesting incompatible QoS. "
                                "No messages will be sent to it. Last incompatible policy: {policy}")
REQUESTED_INCOMPATIBLE_WARNING = ("New publisher discovered on topic '{topic}', offering incompatible QoS. "
                                  "No messages will be received from it. Last incompatible policy: {policy}")


def _incompatible_event(endpoint: Publisher | Subscription, info: Any, warning: str) -> None:
    """The incompatible-QoS event (A7). Without a callback of the user's, rclpy's default handler logs
    `warning`; either way it runs when the endpoint's executor takes it, like any event handler. The
    handler's waitable is made only now, when first needed: one that is never ready changes nothing."""
    events = endpoint.events
    user = endpoint._event_callbacks
    if events is None or not events.handles("incompatible_qos"):
        if user is not None and not user.use_default_callbacks:
            return
        if events is None:
            events = endpoint.events = EventQueue(endpoint.owner, endpoint.entity_id,
                                                  user or SubscriptionEventCallbacks(), endpoint.callback_group)
            endpoint.owner._add_events(events)
        owner = endpoint.owner
        events.handle("incompatible_qos", lambda status: owner._endpoint_warning(warning.format(
            topic=endpoint.given_name, policy=status.last_policy_kind.name)))
    events.push("incompatible_qos", info)


class _Watchdog:
    """Fires `_due(now)` when `period` passes with no `last` refresh; re-arms itself meanwhile."""

    __slots__ = ("_kernel", "last", "period", "stopped")

    def __init__(self, kernel: Kernel, period: int) -> None:
        self._kernel = kernel
        self.period = period
        self.last = kernel.now
        self.stopped = False

    def _arm(self) -> None:
        self._kernel.call_at(self.last + self.period, self._check)

    def _check(self, _: object) -> None:
        if self.stopped or not self._watching():
            return
        now = self._kernel.now
        if self.last + self.period > now:
            self._arm()  # refreshed meanwhile: wait for the new due time
            return
        self._due(now)

    def _watching(self) -> bool:
        return True

    def _due(self, now: int) -> None:
        raise NotImplementedError


class DeadlineMonitor(_Watchdog):
    """Counts deadline periods in which nothing happened (A6)."""

    __slots__ = ("_on_miss", "total")

    def __init__(self, kernel: Kernel, period: int, on_miss: Callable[[int], None]) -> None:
        super().__init__(kernel, period)
        self.total = 0
        self._on_miss = on_miss
        self._arm()

    def _due(self, now: int) -> None:
        self.total += 1
        self.last = now
        self._on_miss(self.total)
        self._arm()


class LivelinessMonitor(_Watchdog):
    """A writer's liveliness under a lease (A6).

    MANUAL_BY_TOPIC: alive while it publishes or asserts within each lease.
    AUTOMATIC: alive while its node lives; lost one lease after the node crashes.
    """

    __slots__ = ("_pub", "alive", "lost_count", "manual", "unannounced")

    def __init__(self, kernel: Kernel, pub: Publisher, lease: int, manual: bool) -> None:
        super().__init__(kernel, lease)
        self._pub = pub
        self.manual = manual
        self.alive = True
        self.lost_count = 0
        self.unannounced = False  # matched readers that have not seen it assert yet (MANUAL_BY_TOPIC)
        if manual:
            self._arm()

    @property
    def lease(self) -> int:
        return self.period

    def assert_(self) -> None:
        self.last = self._kernel.now
        if self.stopped:
            return
        if not self.alive:
            self.alive = True
            self.unannounced = False
            self._pub._liveliness_changed(alive=True)
            self._arm()
        elif self.unannounced:
            self.unannounced = False
            self._pub._liveliness_changed(alive=True)  # its first assertion these readers see

    def _watching(self) -> bool:
        return self.alive

    def _due(self, now: int) -> None:
        self._lose()

    def _lose(self) -> None:
        self.alive = False
        self.lost_count += 1
        self._pub._liveliness_lost(self.lost_count)

    def node_died(self) -> None:
        """The writer's process is gone: readers notice when the lease runs out."""
        if self.alive and not self.stopped:
            self.manual = False
            self._kernel.call_at(self._kernel.now + self.period, lambda _: self._lose() if self.alive else None)


RETIRED_PER_TOPIC = 100  # destroyed endpoints a topic keeps whole; older ones are folded into its counts


class Topic:
    """One topic name: its endpoints, and what its destroyed ones (retired) leave in its counts."""

    __slots__ = ("_folded", "_folded_dropped", "name", "publishers", "retired", "subscriptions", "type_name")

    def __init__(self, name: str, type_name: str) -> None:
        self.name = name
        self.type_name = type_name
        self.publishers: list[Publisher] = []
        self.subscriptions: list[Subscription] = []
        # Destroyed endpoints: the latest whole (their statistics), the rest only counted, so a run that
        # creates and destroys endpoints all along stays bounded and its topic totals stay exact.
        self.retired: deque[Publisher | Subscription] = deque()
        self._folded = [0, 0, 0, 0]  # published, sent, received, taken
        self._folded_dropped: dict[str, int] = {}

    def retire(self, endpoint: Publisher | Subscription) -> None:
        self.retired.append(endpoint)
        if len(self.retired) > RETIRED_PER_TOPIC:
            old = self.retired.popleft()
            folded = self._folded
            if isinstance(old, Publisher):
                folded[0] += old.published
                folded[1] += old.sent_count
            else:
                folded[2] += old.received
                folded[3] += old.taken
            merge_counts(self._folded_dropped, old.dropped)

    def statistics(self) -> TopicStatistics:
        dropped = dict(self._folded_dropped)
        published, sent, received, taken = self._folded
        for pub in (*self.publishers, *(e for e in self.retired if isinstance(e, Publisher))):
            published += pub.published
            sent += pub.sent_count
            merge_counts(dropped, pub.dropped)
        for sub in (*self.subscriptions, *(e for e in self.retired if isinstance(e, Subscription))):
            received += sub.received
            taken += sub.taken
            merge_counts(dropped, sub.dropped)
        return TopicStatistics(
            topic=self.name,
            type=self.type_name,
            publishers=len(self.publishers),
            subscriptions=len(self.subscriptions),
            published=published,
            sent=sent,
            received=received,
            taken=taken,
            dropped_by_reason=dict(sorted(dropped.items())),
        )


class TopicGraph:
    """Every topic of a World, its endpoints, and the link rules between them."""

    def __init__(self, kernel: Kernel, *, max_samples: int = 5000, max_blocking_ns: int = 100_000_000,
                 link_rules: list[LinkRule] | None = None) -> None:
        self.kernel = kernel
        self.max_samples = max_samples  # DDS resource limits: a KEEP_ALL writer or reader history holds at most this
        self.max_blocking_ns = max_blocking_ns  # how long a RELIABLE writer's publish() waits for room
        self.topics: dict[str, Topic] = {}
        self.link_rules: list[LinkRule] = [] if link_rules is None else link_rules

    @property
    def retired(self) -> list[Publisher | Subscription]:
        """Destroyed endpoints still kept whole (the latest RETIRED_PER_TOPIC of each topic)."""
        return [e for topic in self.topics.values() for e in topic.retired]

    def new_gid(self) -> int:
        """An endpoint's gid: unique in the World (topics, requests and replies draw from one count, as
        DDS GUIDs are), so a trace's `pub` names one writer whatever graph it is in."""
        return self.kernel.next_id("gid")

    def _topic(self, name: str, type_name: str) -> Topic:
        topic = self.topics.get(name)
        if topic is None:
            topic = self.topics[name] = Topic(name, type_name)
        return topic

    # -- links ---------------------------------------------------------------
    def add_link_rule(self, rule: LinkRule) -> None:
        self.link_rules.append(rule)
        self.refresh_links()

    def remove_link_rule(self, rule: LinkRule) -> None:
        """Take a rule away (a healed fault): connections fall back to the next matching rule, in place."""
        for index in range(len(self.link_rules) - 1, -1, -1):
            if self.link_rules[index] is rule:
                del self.link_rules[index]
                break
        self.refresh_links()

    def refresh_links(self) -> None:
        """Follow changed (possibly shared) rules: every connection's link is updated in place (see link)."""
        for topic in self.topics.values():
            for pub in topic.publishers:
                for conn in pub._connections:
                    self._relink(conn)
                pub._refresh_size_need()

    def _relink(self, conn: Connection) -> None:
        pub, sub = conn.pub, conn.sub
        link: Link | None = None
        index = -1
        for index in range(len(self.link_rules) - 1, -1, -1):
            if self.link_rules[index].matches(pub.topic_name, pub.owner.fqn, sub.owner.fqn):
                link = self.link_rules[index].link
                break
        state = conn.link
        if link is None or link.ideal:
            if state is None:
                return
            if not conn._flight:
                conn.link = None  # the fast path again: nothing in flight could be overtaken
                return
            link = IDEAL  # samples in flight land first: until then new ones queue behind them
        pipe = pub._pipes.get(index)
        if pipe is None:
            pipe = pub._pipes[index] = Pipe()
        if state is None:
            name = f"link {pub.topic_name} {pub.owner.fqn}/{pub.entity_id} -> {sub.owner.fqn}/{sub.entity_id}"
            conn.link = LinkState(link, self.kernel.rng(name), pipe)
        else:
            state.update(link, pipe)

    # -- endpoints -----------------------------------------------------------
    def add_publisher(self, pub: Publisher) -> None:
        topic = self._topic(pub.topic_name, pub.type_name)
        topic.publishers.append(pub)
        for sub in topic.subscriptions:
            self._match(pub, sub, late_subscriber=False)

    def resolve_subscription(self, sub: Subscription) -> None:
        """Fix the subscription's effective QoS (BEST_AVAILABLE looks at the publishers there now)."""
        topic = self.topics.get(sub.topic_name)
        sub.qos_profile = resolve_requested(sub.qos_profile, [p.qos_profile for p in topic.publishers] if topic else [])
        sub._configure()

    def add_subscription(self, sub: Subscription) -> None:
        """Connect a resolved subscription to the topic's publishers."""
        topic = self._topic(sub.topic_name, sub.type_name)
        topic.subscriptions.append(sub)
        for pub in topic.publishers:
            self._match(pub, sub, late_subscriber=True)

    def remove(self, endpoint: Publisher | Subscription) -> None:
        topic = self.topics[endpoint.topic_name]
        if isinstance(endpoint, Publisher):
            topic.publishers.remove(endpoint)
            for conn in endpoint._connections:
                conn.sub._connections.remove(conn)
                _matched(conn.sub, -1, len(conn.sub._connections))
                if endpoint.gid in conn.sub._alive_writers:
                    conn.sub._writer_liveliness(endpoint.gid, None)  # left the graph
        else:
            topic.subscriptions.remove(endpoint)
            for pub in topic.publishers:
                before = len(pub._connections)
                pub._connections = tuple(c for c in pub._connections if c.sub is not endpoint)
                if len(pub._connections) < before:
                    _matched(pub, -1, len(pub._connections))
                pub._incompatible = [(s, r) for s, r in pub._incompatible if s is not endpoint]
                pub._refresh_size_need()
        topic.retire(endpoint)

    def _match(self, pub: Publisher, sub: Subscription, *, late_subscriber: bool) -> None:
        k = self.kernel
        if pub.owner.domain_id != sub.owner.domain_id:
            return  # DDS participants of two domains never discover each other: not a mismatch, nothing at all
        if pub.type_name != sub.type_name:
            pub._incompatible.append((sub, "incompatible_type"))
            text = (
                f"New endpoint discovered on topic '{pub.topic_name}' with type '{{}}' while this one uses "
                f"'{{}}'; they will not connect"
            )
            pub.owner._endpoint_warning(text.format(sub.type_name, pub.type_name))
            sub.owner._endpoint_warning(text.format(pub.type_name, sub.type_name))
            if k.tracing:
                kinds.INCOMPATIBLE.emit(k, sub.owner.fqn, sub.entity_id, pub.gid, sub.gid, "TYPE")
            return
        compat = check_compatibility(pub.qos_profile, sub.qos_profile)
        if not compat.compatible:
            pub._incompatible.append((sub, "incompatible_qos"))
            sub._on_incompatible(compat.policy)
            pub._on_incompatible(compat.policy)
            if k.tracing:
                kinds.INCOMPATIBLE_QOS.emit(k, sub.owner.fqn, sub.entity_id, pub.gid, sub.gid, compat.policy,
                                         compat.reason)
            return
        conn = Connection(pub, sub)
        self._relink(conn)
        pub._connections = (*pub._connections, conn)  # a tuple: one object fewer for publish() to touch
        sub._connections.append(conn)
        _matched(pub, +1, len(pub._connections))
        _matched(sub, +1, len(sub._connections))
        if sub._tracks_liveliness(pub):
            lively = pub._liveliness
            if lively is None or not lively.manual:
                sub._writer_liveliness(pub.gid, True)  # AUTOMATIC: its participant asserts it from discovery on
            else:
                lively.unannounced = True  # MANUAL_BY_TOPIC: alive for this reader at its next assertion
        pub._refresh_size_need()
        if k.tracing:
            kinds.MATCH.emit(k, sub.owner.fqn, sub.entity_id, pub.gid, sub.gid)
        # A5: a late-joining TRANSIENT_LOCAL subscription gets the writer's history first.
        wants_history = sub.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
        if late_subscriber and pub._writer is not None and wants_history and not pub._blocked:
            # (a crashed writer's history died with its process: nothing is replayed from it, A5)
            now = k.now
            for entry in pub._writer:
                if entry[1] and now > entry[1]:
                    continue  # outlived its lifespan in the writer history (A6)
                size = entry[4].serialized_size() if pub._needs_size else 0
                pub.sent_count += 1
                conn.send(now, entry, size)


class _InFlight:
    """One sample on its way over a link (RELIABLE: until it lands or is given up)."""

    __slots__ = ("conn", "entry", "size", "state")

    def __init__(self, conn: Connection, entry: Entry, size: int) -> None:
        self.conn = conn
        self.entry = entry
        self.size = size
        self.state = _PENDING

    def land(self, _: object) -> None:
        self.state = _LANDED
        self.conn._drain()

    def resend(self, _: object) -> None:
        self.conn._resend(self)


_PENDING, _LANDED, _GONE = 0, 1, 2


class Connection:
    """A matched publisher -> subscription pair (per-pair order is kept, B3)."""

    __slots__ = ("_flight", "backlogged", "link", "pub", "reliable", "sent", "sub")

    def __init__(self, pub: Publisher, sub: Subscription) -> None:
        self.pub = pub
        self.sub = sub
        self.link: LinkState | None = None  # None: ideal, and nothing in flight (publish() delivers inline)
        self.reliable = sub.qos_profile.reliability == ReliabilityPolicy.RELIABLE
        self._flight: deque[_InFlight] = deque()  # in send order; the reader hands them on in that order
        self.backlogged = 0  # its samples the reader's full KEEP_ALL history refused (see Subscription._arrive)
        self.sent = 0

    def send(self, now: int, entry: Entry, size: int) -> None:
        self.sent += 1
        sub = self.sub
        sub.sent += 1
        link = self.link
        if link is None:
            sub._arrive(entry, self)
            return
        if not self.reliable:
            end = link.transmit(now, size)
            delay = link.delay()
            if link.lost():
                sub._drop(link.loss_reason, entry)
                sub._message_lost()
                return
            item = _InFlight(self, entry, size)
            sub.in_flight += 1
            self._flight.append(item)
            sub._kernel.call_at(link.arrival(end + delay), item.land)
            return
        item = _InFlight(self, entry, size)
        sub.in_flight += 1
        self._flight.append(item)
        self._attempt(item, now)

    def _attempt(self, item: _InFlight, now: int) -> None:
        """One RELIABLE transmission: it lands, or the writer resends it after the retransmit delay."""
        link = self.link
        assert link is not None  # a connection with something in flight keeps its link state
        end = link.transmit(now, item.size)
        delay = link.delay()
        kernel = self.sub._kernel
        if link.lost():
            kernel.call_at(end + link.rto, item.resend)
        else:
            kernel.call_at(link.arrival(end + delay), item.land)

    def _resend(self, item: _InFlight) -> None:
        pub = self.pub
        n = item.entry[3]
        reason = ""
        if pub._blocked:
            reason = "destroyed" if pub._destroyed else "node_crashed"  # nothing leaves a dead writer
        elif pub._keep_last and pub.published - n >= pub.qos_profile.depth:
            reason = "overwritten"  # the writer history no longer holds it: it cannot be resent
        if reason:
            item.state = _GONE
            self.sub.in_flight -= 1
            self.sub._drop(reason, item.entry)
            self._drain()
            return
        self._attempt(item, self.sub._kernel.now)

    def _drain(self) -> None:
        """Hand on, in send order, what has landed (or been given up) at the head of the flight."""
        flight = self._flight
        sub = self.sub
        while flight and flight[0].state:
            item = flight.popleft()
            if item.state == _LANDED:
                sub.in_flight -= 1
                sub._arrive(item.entry, self)
        link = self.link
        if not flight and link is not None and link.ideal:
            self.link = None
            self.pub._refresh_size_need()


@mypyc_attr(allow_interpreted_subclasses=True)
class Publisher(NodeEntity):
    """A topic's writer: publish(), its writer history, its matched readers."""

    _destroy_with = "destroy_publisher"

    # Slots: publish() and the executor read these on every message.
    __slots__ = ("_blocked", "_connections", "_deadline", "_destroyed", "_event_callbacks", "_full", "_graph",
                 "_incompatible", "_incompatible_count", "_keep_last", "_kernel", "_lifespan", "_liveliness",
                 "_needs_size", "_pipes", "_snapshot", "_space", "_writer", "blocked", "blocked_ns", "dropped",
                 "events", "failed", "first_ns", "gid", "given_name", "last_ns", "msg_type", "published", "qos_profile",
                 "sent_count", "topic_name", "type_name")

    def __init__(
        self,
        graph: TopicGraph,
        owner: EndpointOwner,
        msg_type: type,
        topic_name: str,
        qos_profile: QoSProfile,
        entity_id: str,
        *,
        event_callbacks: PublisherEventCallbacks | None = None,
        callback_group: Any = None,
        type_name: str | None = None,
    ) -> None:
        # What publish() reads comes first: compiled, attributes are laid out in the order they are first
        # assigned, so those share a few cache lines (in a 10,000-node graph each line is a miss of its own).
        self.owner = owner
        self.owner_fqn = owner.fqn
        self.entity_id = entity_id
        self.callback_group = callback_group
        self.runs = 0  # nothing of its own to run (its event queue is a waitable of its own)
        self.busy_ns = 0
        self._blocked = False  # destroyed, or its node crashed: checked first on the hot path
        self.msg_type: type[Any] = msg_type
        self._full: list[Connection] = []
        self._kernel = graph.kernel
        self.published = 0
        self.first_ns = self.last_ns = 0  # when it first and last published (its period, for explanations)
        self._connections: tuple[Connection, ...] = ()  # replaced, not changed, as readers come and go
        self._writer: deque[Entry] | None = None
        # False for graphsim's own publishers of messages it builds afresh and never changes (action status,
        # parameter events, rosout): publish() then skips the snapshot; readers still copy for the user.
        self._snapshot = True
        self._lifespan = 0
        self.gid = graph.new_gid()
        self._deadline: DeadlineMonitor | None = None
        self._liveliness: LivelinessMonitor | None = None
        self._needs_size = False
        self.sent_count = 0
        self._incompatible: list[tuple[Subscription, str]] = []
        self._graph = graph
        self.type_name = type_name or type_name_of(msg_type)
        self.topic_name = topic_name
        self.given_name = topic_name  # as the program wrote it (rclpy warns with that); its node sets it
        self.qos_profile = resolve_offered(qos_profile)
        self.dropped: dict[str, int] = {}
        self._incompatible_count = 0
        self._destroyed = False
        self._pipes: dict[int, Pipe] = {}  # link rule index -> this writer's uplink under that rule
        # Back-pressure (A4): connections whose reader holds back max_samples of this writer's samples,
        # which fill a KEEP_ALL writer's history (_full); publish() then blocks until there is room.
        self._space: Signal | None = None  # what a blocked publish() waits for
        self.blocked = 0  # publishes that had to wait for room
        self.blocked_ns = 0
        self.failed = 0  # publishes that gave up after max_blocking_time (and raised)
        qos = self.qos_profile
        self._keep_last = qos.history == HistoryPolicy.KEEP_LAST
        self._lifespan = qos.lifespan.nanoseconds
        if qos.durability == DurabilityPolicy.TRANSIENT_LOCAL:
            keep = qos.depth if qos.history == HistoryPolicy.KEEP_LAST else graph.max_samples
            self._writer = deque(maxlen=keep)
        self._event_callbacks = event_callbacks
        self.events: EventQueue | None = None
        if event_callbacks is not None:
            self.events = EventQueue(owner, entity_id, event_callbacks, callback_group)
        if qos.deadline.nanoseconds:
            self._deadline = DeadlineMonitor(self._kernel, qos.deadline.nanoseconds, self._on_deadline_missed)
        if qos.liveliness_lease_duration.nanoseconds:
            self._liveliness = LivelinessMonitor(self._kernel, self, qos.liveliness_lease_duration.nanoseconds,
                                                 qos.liveliness == LivelinessPolicy.MANUAL_BY_TOPIC)

    # -- rclpy surface ----------------------------------------------------------
    def hand_over_fresh_messages(self) -> None:
        """For graphsim's own publishers only (action status, parameter events, rosout): each message is
        built afresh for one publish and never changed after, so publish() hands it over without its
        snapshot copy (readers still get copies of their own). Never for a publisher a user's code holds."""
        self._snapshot = False

    def publish(self, msg: Any) -> None:
        if self._blocked:
            if self._destroyed:
                raise InvalidHandleError(f"publisher on {self.topic_name} was destroyed; create a new one")
            self.published += 1  # a crashed node's code may still be unwinding: nothing leaves it
            self._count_drop("node_crashed", self.published, None)
            return
        if not isinstance(msg, self.msg_type):
            if not isinstance(msg, (bytes, bytearray)):
                raise InvalidArgumentTypeError(
                    f"publisher on {self.topic_name} expects {self.type_name}, got {type(msg).__name__} {msg!r}"
                )
            from graphsim.msgs.cdr import deserialize  # rclpy publishes serialised bytes as they are

            msg = deserialize(msg, self.msg_type)
        if self._full:
            self._wait_for_room()
        # The hot path: kept inline (send_to repeats these lines on purpose).
        k = self._kernel
        now = k.now
        self.published += 1
        n = self.published
        if n == 1:
            self.first_ns = now
        self.last_ns = now
        conns = self._connections
        writer = self._writer
        # The snapshot (see the module's docstring); nobody to receive it: no copy needed.
        if not self._snapshot:  # graphsim's own message, never changed after: shared by readers, copied for any user's
            entry = [now, now + self._lifespan if self._lifespan else 0, self.gid, n, msg, None]
        elif writer is not None:  # kept for late joiners too: every taker copies
            entry = [now, now + self._lifespan if self._lifespan else 0, self.gid, n, msg._copy(), None]
        else:
            entry = [now, now + self._lifespan if self._lifespan else 0, self.gid, n,
                     msg._copy() if conns else msg, len(conns)]
        if k.tracing:
            if k.trace_messages:
                kinds.PUBLISH_MESSAGE.emit(k, self.owner_fqn, self.entity_id, self.gid, n, msg.serialized_size(),
                                        to_plain(msg))
            else:
                k.sink([now, kinds.PUBLISH, self.owner_fqn, self.entity_id, self.gid, n])  # .emit(), inlined
        if self._deadline is not None:
            self._deadline.last = now
        if self._liveliness is not None:
            self._liveliness.assert_()
        if writer is not None:
            writer.append(entry)
        if conns:
            size = msg.serialized_size() if self._needs_size else 0
            self.sent_count += len(conns)
            if k.shuffle is not None and len(conns) > 1:
                conns = tuple(k.shuffle.sample(conns, len(conns)))  # exploration: DDS orders no two readers
            for conn in conns:
                if conn.link is None:  # Connection.send, inlined for the ideal link
                    conn.sent += 1
                    sub = conn.sub
                    sub.sent += 1
                    sub._arrive(entry, conn)
                else:
                    conn.send(now, entry, size)
        elif not self._incompatible and writer is None:
            self._count_drop("no_subscribers", n, None)
        for sub, reason in self._incompatible:
            self._count_drop(reason, n, sub)

    def send_to(self, sub_gid: int, msg: Any) -> None:
        """Publish to one matched reader only (a service response goes back to its client)."""
        if self._blocked:
            self.published += 1
            self._count_drop("destroyed" if self._destroyed else "node_crashed", self.published, None)
            return
        k = self._kernel
        now = k.now
        self.published += 1
        n = self.published
        entry = [now, now + self._lifespan if self._lifespan else 0, self.gid, n, msg._copy(), 1]
        if k.tracing:
            kinds.PUBLISH_TO.emit(k, self.owner_fqn, self.entity_id, self.gid, n, sub_gid)
        for conn in self._connections:
            if conn.sub.gid == sub_gid:
                self.sent_count += 1
                conn.send(now, entry, msg.serialized_size() if self._needs_size else 0)
                return
        self._count_drop("client_gone", n, None)

    def _wait_for_room(self) -> None:
        """The writer history is full of samples a reader has not acknowledged (RELIABLE KEEP_ALL, A4):
        block the publishing thread for up to max_blocking_time, as a DDS writer does, then fail as
        rmw does (rclpy raises RCLError "Failed to publish")."""
        k = self._kernel
        t0 = k.now
        limit = self._graph.max_blocking_ns
        self.blocked += 1
        if k.tracing:
            kinds.PUBLISH_BLOCKED.emit(k, self.owner_fqn, self.entity_id, self.gid, self._full[0].sub.gid)
        thread = current_thread()
        while self._full and not self._blocked:
            left = t0 + limit - k.now
            if thread is None or left <= 0:
                break
            if self._space is None:
                self._space = k.signal()
            k.block(self._space, left)
        self.blocked_ns += k.now - t0
        if self._full and not self._blocked:
            self.failed += 1
            reader = self._full[0].sub
            if k.tracing:
                kinds.PUBLISH_FAILED.emit(k, self.owner_fqn, self.entity_id, self.gid, k.now - t0, reader.gid)
            where = ("it was called outside a simulated thread, so it could not wait" if thread is None
                     else f"it waited max_blocking_time ({limit / 1e9:g} s)")
            raise PublishError(
                f"Failed to publish: cannot publish data on {self.topic_name}: the writer history of this RELIABLE "
                f"KEEP_ALL publisher is full ({self._graph.max_samples} samples {reader.owner.fqn} has not taken) "
                f"and {where}; make the subscriber faster, use KEEP_LAST, or raise World(max_samples=...)")

    def _room(self, conn: Connection) -> None:
        """A reader took one of this writer's held-back samples: a blocked publish() may go on."""
        if conn.backlogged < self._graph.max_samples and conn in self._full:
            self._full.remove(conn)
            if not self._full and self._space is not None:
                self._space.succeed()
                self._space = None

    def get_subscription_count(self) -> int:
        """Only QoS-compatible matches count (B2)."""
        return len(self._connections)

    @property
    def incompatible_readers(self) -> tuple[tuple[Subscription, str], ...]:
        """The subscriptions on its topic it cannot reach, each with why: incompatible_qos or its type."""
        return tuple(self._incompatible)

    # How often wait_for_all_acked() looks again while samples are still on their way.
    ACK_POLL_NS = 1_000_000

    def wait_for_all_acked(self, timeout: Any = None) -> bool:
        """True once every RELIABLE reader holds all it was sent (none in flight, none refused and held
        back); False after `timeout` (a Duration; None or negative: no limit). BEST_EFFORT readers never ack."""
        kernel = self._kernel
        ns = getattr(timeout, "nanoseconds", timeout)
        deadline = None if ns is None or ns < 0 else kernel.now + int(ns)
        while any(c._flight or c.backlogged for c in self._connections if c.reliable):
            if deadline is not None and kernel.now >= deadline:
                return False
            step = self.ACK_POLL_NS if deadline is None else min(self.ACK_POLL_NS, deadline - kernel.now)
            kernel.sleep_ns(step)
        return True

    def assert_liveliness(self) -> None:
        """Manual liveliness (A6): counts like a publish for the lease."""
        if self._liveliness is not None:
            self._liveliness.assert_()

    @property
    def handle(self) -> EntityHandle:
        return EntityHandle(self, lambda: self._destroyed)

    @property
    def event_handlers(self) -> list[str]:
        """The kinds of QoS event handled for it (rclpy lists its EventHandler objects here)."""
        return event_handler_kinds(self._event_callbacks)

    # -- internals ---------------------------------------------------------------
    def _count_drop(self, reason: str, n: int, sub: Subscription | None) -> None:
        self.dropped[reason] = self.dropped.get(reason, 0) + 1
        k = self._kernel
        if k.tracing:
            if sub is None:
                kinds.DROP.emit(k, self.owner_fqn, self.entity_id, reason, self.gid, n)
            else:
                kinds.DROP_FOR.emit(k, self.owner_fqn, self.entity_id, reason, self.gid, n, sub.gid)

    def _refresh_size_need(self) -> None:
        self._needs_size = any(c.link is not None and c.link.bandwidth for c in self._connections)

    def _on_incompatible(self, policy: str) -> None:
        self._incompatible_count += 1
        _incompatible_event(self, QoSOfferedIncompatibleQoSInfo(self._incompatible_count, 1, QoSPolicyKind[policy]),
                            OFFERED_INCOMPATIBLE_WARNING)

    def _on_deadline_missed(self, total: int) -> None:
        raise_qos_event(self, "offered_deadline_missed", "deadline", QoSOfferedDeadlineMissedInfo(total, 1))

    @property
    def deadline_missed_count(self) -> int:
        return self._deadline.total if self._deadline else 0

    @property
    def liveliness_lost_count(self) -> int:
        return self._liveliness.lost_count if self._liveliness else 0

    def _liveliness_lost(self, total: int) -> None:
        raise_qos_event(self, "liveliness_lost", "liveliness", QoSLivelinessLostInfo(total, 1))
        self._liveliness_changed(alive=False)

    def _liveliness_changed(self, *, alive: bool) -> None:
        for conn in self._connections:
            conn.sub._writer_liveliness(self.gid, alive)

    def _destroy(self) -> None:
        self._destroyed = True
        self._blocked = True
        if self._deadline is not None:
            self._deadline.stopped = True
        if self._liveliness is not None:
            self._liveliness.stopped = True

    def _crash(self) -> None:
        self._blocked = True
        if self._deadline is not None:
            self._deadline.stopped = True
        if self._liveliness is not None:
            self._liveliness.node_died()

    def statistics(self) -> PublisherStatistics:
        return PublisherStatistics(
            node=self.owner_fqn,
            topic=self.topic_name,
            published=self.published,
            sent=self.sent_count,
            dropped_by_reason=dict(sorted(self.dropped.items())),
            blocked=self.blocked,
            blocked_ns=self.blocked_ns,
            failed=self.failed,
        )


class SubscriptionCallbackType(Enum):
    """rclpy's Subscription.CallbackType: what a subscription's callback takes."""

    MessageOnly = 0
    WithMessageInfo = 1  # (msg, msg_info): msg_info a dict of rmw's message info


def takes_message_info(callback: Callable[..., Any], what: str) -> bool:
    """True if `callback` takes (msg, msg_info), False if (msg); rclpy's RuntimeError for anything else."""
    import inspect

    try:
        signature = inspect.signature(callback)
    except (TypeError, ValueError):
        return False  # a builtin without a signature: given the message alone
    for args, with_info in (((None,), False), ((None, None), True)):
        try:
            signature.bind(*args)
            return with_info
        except TypeError:
            pass
    raise CallbackSignatureError(f"the callback of {what} must take one argument (the message) or two (the "
                                 f"message and its message info), not {signature}")


@mypyc_attr(allow_interpreted_subclasses=True)
class Subscription(NodeEntity):
    """A topic's reader: its reader history, taken by the executor one sample at a time."""

    _destroy_with = "destroy_subscription"
    CallbackType: ClassVar[type[SubscriptionCallbackType]] = SubscriptionCallbackType

    __slots__ = ("_alive_writers", "_backlog", "_connections", "_copies", "_cost", "_dead_reason", "_deadline",
                 "_event_callbacks", "_graph", "_history", "_incompatible_count", "_keep_last", "_kernel",
                 "_lat_buffer", "_limit", "_reliable", "_waker", "_with_info", "callback", "dropped", "events", "gid",
                 "given_name", "high_water", "in_flight", "last_source_ns", "latencies", "lost_count", "msg_type",
                 "qos_profile", "received", "sent", "taken", "topic_name", "type_name")

    def __init__(
        self,
        graph: TopicGraph,
        owner: EndpointOwner,
        msg_type: type,
        topic_name: str,
        callback: Callable[..., Any],
        qos_profile: QoSProfile,
        entity_id: str,
        *,
        callback_group: Any,
        cost: int | CostFn = 0,
        event_callbacks: SubscriptionEventCallbacks | None = None,
        type_name: str | None = None,
        with_message_info: bool = False,
    ) -> None:
        # What the hot path reads comes first: compiled, attributes are laid out in the order they are first
        # assigned, and what _arrive() and take() read then shares a few cache lines (in a 10,000-node graph
        # each line is a miss of its own).
        self.owner = owner
        self.owner_fqn = owner.fqn
        self.entity_id = entity_id
        self.callback_group = callback_group
        self.runs = 0
        self.busy_ns = 0
        self._kernel = graph.kernel
        self._waker = owner._waker
        self._history: deque[Entry] = deque()
        # RELIABLE + KEEP_ALL at max_samples: samples the reader has refused, still held (unacknowledged) by
        # their writers, in arrival order; a deque once something is (most never need one).
        self._backlog: deque[tuple[Connection, Entry]] | tuple[()] = ()
        self._dead_reason = ""  # "destroyed" or "node_crashed" once it takes nothing more
        self._deadline: DeadlineMonitor | None = None
        self._limit = 0
        self._keep_last = True
        self.sent = 0
        self.received = 0  # samples that entered its reader history
        self.high_water = 0
        self.taken = 0
        self.last_source_ns = 0  # the publish time of the sample taken last
        self.latencies = LatencySketch()  # publish -> take, streamed (O(1) memory)
        self._lat_buffer = self.latencies._buffer  # what take() appends to
        self._copies = True  # False: a graphsim-internal reader that only reads what it takes
        self._cost = cost
        self.callback = callback
        self._with_info = with_message_info  # the callback takes (msg, msg_info)
        self.dropped: dict[str, int] = {}
        self._graph = graph
        self.msg_type = msg_type
        self.type_name = type_name or type_name_of(msg_type)
        self.topic_name = topic_name
        self.given_name = topic_name  # as the program wrote it (rclpy warns with that); its node sets it
        self.qos_profile = qos_profile
        self.gid = graph.new_gid()
        self._connections: list[Connection] = []
        self._incompatible_count = 0
        self._alive_writers: dict[int, bool] = {}  # pub gid -> alive, for writers with a liveliness lease
        self.in_flight = 0
        self.lost_count = 0  # BEST_EFFORT samples lost on links (the message-lost event's total_count)
        self._event_callbacks = event_callbacks
        self.events: EventQueue | None = None
        if event_callbacks is not None:
            self.events = EventQueue(owner, entity_id, event_callbacks, callback_group)

    def _configure(self) -> None:
        """Called once the profile is resolved (BEST_AVAILABLE needs the publishers)."""
        qos = self.qos_profile
        self._keep_last = qos.history == HistoryPolicy.KEEP_LAST
        self._limit = qos.depth if self._keep_last else self._graph.max_samples
        self._reliable = qos.reliability == ReliabilityPolicy.RELIABLE
        if qos.deadline.nanoseconds:
            self._deadline = DeadlineMonitor(self._kernel, qos.deadline.nanoseconds, self._on_deadline_missed)

    # -- rclpy surface ----------------------------------------------------------
    def get_publisher_count(self) -> int:
        return len(self._connections)

    # -- what observers read (lints, explanations, checks) ---------------------------
    @property
    def queued(self) -> int:
        """Samples in its history now, not taken yet."""
        return len(self._history)

    @property
    def keep_last(self) -> bool:
        """Its history is KEEP_LAST (the oldest sample makes room), not KEEP_ALL."""
        return bool(self._keep_last)

    @property
    def reliable(self) -> bool:
        return bool(self._reliable)

    @property
    def cost(self) -> int | Callable[[Any], int]:
        """Its callback's cost: fixed ns, or a function of the message (drawn costs have a .distribution)."""
        return self._cost

    @property
    def connections(self) -> tuple[Connection, ...]:
        """Its matched publishers' connections (each: .pub, .sent), in matching order."""
        return tuple(self._connections)

    def pair_backlog(self, pub_gid: int) -> tuple[int, int]:
        """(queued, in flight) samples from one publisher: for per-connection conservation."""
        queued = sum(1 for e in self._history if e[2] == pub_gid)
        flight = sum(1 for _, e in self._backlog if e[2] == pub_gid)
        flight += sum(sum(1 for i in c._flight if i.state != _GONE) for c in self._connections if c.pub.gid == pub_gid)
        return queued, flight

    @property
    def handle(self) -> EntityHandle:
        return EntityHandle(self, lambda: self._dead_reason == "destroyed")

    @property
    def event_handlers(self) -> list[str]:
        """The kinds of QoS event handled for it (rclpy lists its EventHandler objects here)."""
        return event_handler_kinds(self._event_callbacks)

    @property
    def _callback_type(self) -> SubscriptionCallbackType:
        """rclpy's: whether the callback is given the message alone or with its message info."""
        return SubscriptionCallbackType.WithMessageInfo if self._with_info else SubscriptionCallbackType.MessageOnly

    def take_message(self, msg_type: Any = None, raw: bool = False) -> tuple[Any, dict[str, int]] | None:
        """rclpy's handle.take_message(): the oldest sample without running the callback, as (message,
        its message info), or None when there is none."""
        if raw:
            raise GraphsimError("take_message(raw=True) needs serialised bytes, which graphsim does not model")
        with_info = self._with_info
        self._with_info = True  # take() then builds the message info, whatever the callback takes
        try:
            job = self.take()
        finally:
            self._with_info = with_info
        if job is None:
            return None
        msg, info = job[1]
        return msg, info

    def _message_info(self, source_ns: int, n: int) -> dict[str, int]:
        """rmw's message info of the sample taken now (n: its number at its writer): received_timestamp is
        when it was taken (graphsim keeps no arrival time per reader), the reception sequence number this
        reader's count of samples taken."""
        return {"source_timestamp": source_ns, "received_timestamp": self._kernel.now,
                "publication_sequence_number": n, "reception_sequence_number": self.taken}

    def tell_also(self, listener: Callable[[], None]) -> None:
        """Call `listener` too (after telling the node's executor) whenever a sample arrives: for a wait on
        this subscription alone, outside any executor, as rclpy's wait_for_message waits on a wait set of
        its own."""
        waker = Waker()
        waker.executor = Relay(self.owner._waker, listener)
        self._waker = waker

    # -- the hot path ------------------------------------------------------------
    def _arrive(self, entry: Entry, conn: Connection) -> None:
        if self._dead_reason:
            self._drop(self._dead_reason, entry)
            return
        k = self._kernel
        now = k.now
        if entry[1] and now > entry[1]:
            self._drop("lifespan_expired", entry)
            return
        if self._deadline is not None:
            self._deadline.last = now
        hist = self._history
        if len(hist) >= self._limit or self._backlog:
            if self._keep_last:  # the oldest sample makes room (A1): _drop, inlined
                oldest = hist.popleft()
                dropped = self.dropped
                dropped["queue_full"] = dropped.get("queue_full", 0) + 1
                if k.tracing:  # the drop ledger: which sample pushed which out
                    k.sink([now, kinds.DROP_PUSHED_OUT, self.owner_fqn, self.entity_id, "queue_full",
                            oldest[2], oldest[3], entry[2], entry[3]])
            elif self._reliable:
                self._hold_back(conn, entry)
                return
            else:
                self._drop("resource_limit", entry)
                return
        hist.append(entry)
        self.received += 1
        if len(hist) > self.high_water:
            self.high_water = len(hist)
        if k.tracing:
            k.sink([now, kinds.DELIVER, self.owner_fqn, self.entity_id, entry[2], entry[3]])
        self._waker.executor.notify()

    def _drop(self, reason: str, entry: Entry) -> None:
        self.dropped[reason] = self.dropped.get(reason, 0) + 1
        k = self._kernel
        if k.tracing:
            kinds.DROP.emit(k, self.owner_fqn, self.entity_id, reason, entry[2], entry[3])

    def is_ready(self, now: int) -> bool:
        return bool(self._history)

    def take(self) -> Job | None:
        """Take the oldest live sample: (callback, (msg,), cost_ns), or None."""
        hist = self._history
        k = self._kernel
        now = k.now
        while hist:
            entry = hist.popleft()
            if self._backlog:
                self._refill()
            if entry[1] and now > entry[1]:
                self._drop("lifespan_expired", entry)
                continue
            self.taken += 1
            self.last_source_ns = entry[0]
            lat = self._lat_buffer
            lat.append(now - entry[0])
            if len(lat) >= 4096:  # LatencySketch.BUFFER (add(), inlined)
                self.latencies.fold()
            if k.tracing:
                k.sink([now, kinds.TAKE, self.owner_fqn, self.entity_id, entry[2], entry[3]])
            # Its own view, unless it is the snapshot's last holder (see the module's docstring). graphsim's
            # own read-only readers copy nothing and stay holders, so a user's reader never gets theirs.
            msg = entry[4]
            if self._copies:
                holders = entry[5]
                if holders is None:
                    msg = msg._view()
                elif holders > 1:
                    msg = msg._view()
                    # A view that reads the snapshot later needs it unchanged: then nobody gets it itself.
                    entry[5] = None if msg._views_share_source else holders - 1
            cost = self._cost
            args = (msg, self._message_info(entry[0], entry[3])) if self._with_info else (msg,)
            return self.callback, args, cost if cost.__class__ is int else cost(msg)  # type: ignore[operator]
        return None

    def _hold_back(self, conn: Connection, entry: Entry) -> None:
        """A RELIABLE KEEP_ALL reader at max_samples refuses the sample: its writer keeps it (A4).

        A KEEP_LAST(N) writer keeps only its newest N, so an older one it still held for this reader is
        replaced (drop `overwritten`); a KEEP_ALL writer's history fills up instead, until publish() blocks.
        """
        if not self._backlog:
            self._backlog = deque()
        backlog = self._backlog
        backlog.append((conn, entry))
        self.in_flight += 1
        conn.backlogged += 1
        pub = conn.pub
        if pub._keep_last:
            if conn.backlogged > pub.qos_profile.depth:
                for i, (c, old) in enumerate(backlog):  # its oldest held-back sample: bounded by depth + others
                    if c is conn:
                        del backlog[i]
                        conn.backlogged -= 1
                        self.in_flight -= 1
                        self._drop("overwritten", old)
                        break
        elif conn.backlogged >= self._graph.max_samples and conn not in pub._full:
            pub._full.append(conn)

    def _refill(self) -> None:
        """Room in the history: the oldest held-back sample comes in (its writer resends it)."""
        conn, entry = self._backlog.popleft()  # type: ignore[union-attr]
        self.in_flight -= 1
        conn.backlogged -= 1
        if conn.pub._full:
            conn.pub._room(conn)
        self._history.append(entry)
        self.received += 1
        if self._kernel.tracing:
            kinds.DELIVER.emit(self._kernel, self.owner_fqn, self.entity_id, entry[2], entry[3])

    # -- events and lifecycle ------------------------------------------------------
    def _on_incompatible(self, policy: str) -> None:
        self._incompatible_count += 1
        _incompatible_event(self, QoSRequestedIncompatibleQoSInfo(self._incompatible_count, 1,
                                                                  QoSPolicyKind[policy]),
                            REQUESTED_INCOMPATIBLE_WARNING)

    def _on_deadline_missed(self, total: int) -> None:
        raise_qos_event(self, "requested_deadline_missed", "deadline", QoSRequestedDeadlineMissedInfo(total, 1))

    def _message_lost(self) -> None:
        """A BEST_EFFORT sample lost on its link: the message-lost event (traced only when a callback listens,
        since the drop event already records the loss)."""
        self.lost_count += 1
        if self.events is not None and self.events.wants("message_lost"):
            raise_qos_event(self, "message_lost", "message_lost", QoSMessageLostInfo(self.lost_count, 1))

    @property
    def deadline_missed_count(self) -> int:
        return self._deadline.total if self._deadline else 0

    def _tracks_liveliness(self, pub: Publisher) -> bool:
        """Liveliness is followed for writers with a lease, and for every writer when a callback listens."""
        return pub._liveliness is not None or (self.events is not None and self.events.wants("liveliness"))

    def _writer_liveliness(self, pub_gid: int, alive: bool | None) -> None:
        """A matched writer became alive (first assertion, or again), not alive, or left (None): the
        liveliness-changed event with DDS's counts (A6). A writer destroyed normally only leaves the alive
        count; not_alive_count is unchanged."""
        writers = self._alive_writers
        was = writers.get(pub_gid)
        if was is alive:
            return
        if alive is None:
            del writers[pub_gid]
        else:
            writers[pub_gid] = alive
        alive_change = (1 if alive else 0) - (1 if was else 0)
        not_alive_change = (1 if alive is False else 0) - (1 if was is False else 0)
        alive_n = sum(1 for v in writers.values() if v)
        info = QoSLivelinessChangedInfo(alive_n, len(writers) - alive_n, alive_change, not_alive_change)
        raise_qos_event(self, "liveliness_changed", "liveliness", info, pub=pub_gid)

    @property
    def alive_publisher_count(self) -> int:
        return sum(1 for v in self._alive_writers.values() if v)

    def _kill(self, reason: str) -> None:
        """Take nothing more: drop what is queued or backed up, and all later arrivals."""
        if self._dead_reason:
            return
        self._dead_reason = reason
        while self._history:
            self._drop(reason, self._history.popleft())
        while self._backlog:
            conn, entry = self._backlog.popleft()  # type: ignore[union-attr]
            self.in_flight -= 1
            conn.backlogged -= 1
            if conn.pub._full:
                conn.pub._room(conn)
            self._drop(reason, entry)
        if self._deadline is not None:
            self._deadline.stopped = True

    def statistics(self) -> SubscriptionStatistics:
        lat = self.latencies
        return SubscriptionStatistics(
            node=self.owner_fqn,
            topic=self.topic_name,
            depth=self.qos_profile.depth if self._keep_last else None,
            sent=self.sent,
            received=self.received,
            taken=self.taken,
            queued=len(self._history),
            in_flight=self.in_flight,
            high_water=self.high_water,
            dropped_by_reason=dict(sorted(self.dropped.items())),
            latency_p50_ns=lat.quantile(50),
            latency_p99_ns=lat.quantile(99),
            callbacks=self.runs,
            busy_ns=self.busy_ns,
        )


__all__ = ["Connection", "GraphsimError", "Publisher", "Subscription", "Topic", "TopicGraph"]
