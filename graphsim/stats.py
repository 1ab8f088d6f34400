"""Layer 2: statistics snapshots (frozen dataclasses) that entities return.

Counters live on the entities themselves, so they are exact whatever the
trace level; statistics() freezes them into these records. The counts use
DDS's words: published (by a publisher), sent (copies to matched readers),
received (entered a reader history), taken (handed to a callback), dropped (by
reason), queued (in a reader history now), in flight (on a link, or held back
by its writer behind a full KEEP_ALL reader).
"""

from __future__ import annotations

import dataclasses
from array import array
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import field
from typing import Any

from graphsim.kernel_errors import GraphsimError, NotFoundError
from graphsim.records import record

# Why a sample was discarded. Every drop is counted and traced with one of these.
DROP_REASONS = (
    "queue_full",  # a KEEP_LAST reader history was full: its oldest sample was discarded
    "resource_limit",  # a BEST_EFFORT KEEP_ALL reader hit max_samples: the new sample was refused
    "lifespan_expired",  # older than the QoS lifespan when received or taken
    "link_loss",  # lost on a lossy link (BEST_EFFORT; RELIABLE retransmits instead)
    "partitioned",  # sent across a network partition (BEST_EFFORT; RELIABLE resends once it heals)
    "incompatible_type",  # a subscription on the topic with another message type
    "incompatible_qos",  # a subscription on the topic whose QoS does not match the publisher's
    "no_subscribers",  # a VOLATILE publish with nobody to receive it
    "node_crashed",  # the receiving node had crashed
    "destroyed",  # the subscription (or a writer with the sample still to resend) was destroyed
    "overwritten",  # a KEEP_LAST writer history replaced it before its reader had it (a lost send, or a full reader)
    "client_gone",  # a service response whose client no longer exists (or never matched back)
    "unmatched_response",  # a response whose request is no longer pending (timed out or removed)
)


class LatencySketch:
    """Streaming quantiles of nanosecond latencies in O(1) memory.

    Exact (nearest rank) for the first `BUFFER` values; beyond, a DDSketch with 1%
    relative accuracy. `add` appends to a small buffer and folds it into the sketch
    when full, equal values at once, since simulated latencies repeat a lot (the
    subscription's hot path appends to `_buffer` itself and folds at the same size).
    ddsketch is imported at the first fold.

        >>> s = LatencySketch()
        >>> for v in range(1, 1001):
        ...     s.add(v * 1000)
        >>> s.quantile(50), len(s)
        (500000, 1000)
    """

    __slots__ = ("_buffer", "_sketch", "count")
    BUFFER = 4096

    def __init__(self) -> None:
        self._buffer = array("q")
        self._sketch: Any = None
        self.count = 0  # values folded in (see fold)

    def __len__(self) -> int:
        return self.count + len(self._buffer)

    def add(self, value: int) -> None:
        buffer = self._buffer
        buffer.append(value)
        if len(buffer) >= self.BUFFER:
            self.fold()

    def fold(self) -> None:
        """Move the buffered values into the sketch."""
        buffer = self._buffer
        if not buffer:
            return
        if self._sketch is None:
            from ddsketch import DDSketch

            self._sketch = DDSketch(relative_accuracy=0.01)
        sketch = self._sketch
        for value, times in sorted(Counter(buffer).items()):  # sorted: the same sketch whatever the order
            sketch.add(value, times)
        self.count += len(buffer)
        del buffer[:]

    def quantile(self, q: float) -> int | None:
        """The q-th percentile (0..100) in ns: exact while few, within 1% beyond; None before any value."""
        if self._sketch is None:
            return percentile(sorted(self._buffer), q)
        self.fold()
        value = self._sketch.get_quantile_value(q / 100)
        return None if value is None else max(0, round(value))


def percentile(sorted_values: Sequence[int], q: float) -> int | None:
    """Nearest-rank percentile of an ascending sequence (None if empty)."""
    if not sorted_values:
        return None
    k = max(0, min(len(sorted_values) - 1, round(q / 100 * len(sorted_values) + 0.5) - 1))
    return sorted_values[k]


@record
class PublisherStatistics:
    node: str
    topic: str
    published: int
    sent: int  # copies handed to matched subscriptions
    dropped_by_reason: dict[str, int] = field(default_factory=dict)
    blocked: int = 0  # publishes that waited for room in a full RELIABLE KEEP_ALL writer history (A4)
    blocked_ns: int = 0  # simulated time they waited, in total
    failed: int = 0  # publishes that raised after max_blocking_time

    @property
    def dropped(self) -> int:
        return sum(self.dropped_by_reason.values())


@record
class SubscriptionStatistics:
    node: str
    topic: str
    depth: int | None  # None for KEEP_ALL
    sent: int  # copies sent to it by matched publishers
    received: int  # samples that entered its reader history
    taken: int  # samples handed to its callback
    queued: int  # still in the reader history
    in_flight: int  # on a link or backed up behind a full KEEP_ALL history
    high_water: int
    dropped_by_reason: dict[str, int]
    latency_p50_ns: int | None  # publish -> callback start
    latency_p99_ns: int | None
    callbacks: int
    busy_ns: int

    @property
    def dropped(self) -> int:
        return sum(self.dropped_by_reason.values())

    @property
    def conserved(self) -> bool:
        """sent = taken + dropped on the way + still queued + still in flight."""
        return self.sent == self.taken + self.dropped + self.queued + self.in_flight


@record
class ServiceStatistics:
    node: str
    service: str
    received: int
    answered: int
    queued: int
    dropped_by_reason: dict[str, int]


@record
class ClientStatistics:
    node: str
    service: str
    sent: int
    answered: int
    pending: int  # still waiting: ROS never tells a client that its server died (E3)
    timed_out: int  # graphsim's client-side deadline extension
    round_trip_p50_ns: int | None
    round_trip_p99_ns: int | None


@record
class TimerStatistics:
    node: str
    period_ns: int
    calls: int
    busy_ns: int


@record
class TopicStatistics:
    topic: str
    type: str
    publishers: int
    subscriptions: int
    published: int
    sent: int  # copies its publishers handed to matched subscriptions (a sample to three readers is three)
    received: int  # copies that entered a reader history
    taken: int  # copies handed to subscription callbacks
    dropped_by_reason: dict[str, int]

    @property
    def dropped(self) -> int:
        return sum(self.dropped_by_reason.values())


@record
class NodeStatistics:
    node: str
    crashed: bool
    callbacks: int
    busy_ns: int
    published: int
    taken: int


@record
class ExecutorStatistics:
    name: str
    threads: int
    callbacks: int
    busy_ns: int
    nodes: tuple[str, ...]


def merge_counts(into: dict[str, int], more: dict[str, int]) -> None:
    for k, v in more.items():
        into[k] = into.get(k, 0) + v


@record
class WorldStatistics:
    now_ns: int
    topics: dict[str, TopicStatistics]
    publishers: tuple[PublisherStatistics, ...]
    subscriptions: tuple[SubscriptionStatistics, ...]
    nodes: tuple[NodeStatistics, ...]
    executors: tuple[ExecutorStatistics, ...]
    services: tuple[ServiceStatistics, ...] = ()
    clients: tuple[ClientStatistics, ...] = ()

    def to_dataframe(self) -> Any:
        """One row per topic, publisher, subscription, node, executor, service and client (column `what`), drops
        by reason spread into `dropped_<reason>` columns; pandas is imported now (the `data` extra)."""
        try:
            import pandas as pd
        except ImportError:
            raise GraphsimError("DataFrames need pandas: pip install 'graphsim[data]'") from None
        rows: list[dict[str, Any]] = []
        groups: tuple[tuple[str, Iterable[Any]], ...] = (
            ("topic", self.topics.values()), ("publisher", self.publishers), ("subscription", self.subscriptions),
            ("node", self.nodes), ("executor", self.executors), ("service", self.services), ("client", self.clients))
        for what, items in groups:
            for item in items:
                row: dict[str, Any] = {"what": what}
                for f in dataclasses.fields(item):
                    value = getattr(item, f.name)
                    if isinstance(value, dict):
                        for key, count in value.items():
                            row[f"{f.name.removesuffix('_by_reason')}_{key}"] = count
                    elif isinstance(value, (int, float, str, bool)) or value is None:
                        row[f.name] = value
                for prop in ("dropped", "conserved"):
                    if hasattr(item, prop):
                        row[prop] = getattr(item, prop)
                rows.append(row)
        df = pd.DataFrame.from_records(rows)
        df["what"] = df["what"].astype("category")
        return df

    def subscription(self, node: str, topic: str) -> SubscriptionStatistics:
        for s in self.subscriptions:
            if s.node == node and s.topic == topic:
                return s
        raise NotFoundError(f"no subscription of node {node} on {topic}")
