"""Layer 3: the link model of one publisher -> subscription connection.

graphsim's model (the middleware leaves it open): a sample is serialised onto
the connection at `bandwidth` bytes/s (one sample after another), then takes
`latency` plus a uniform draw in [0, jitter]; it never overtakes the previous
sample of the same pair (B3). A BEST_EFFORT sample is lost with probability
`loss`; a RELIABLE one is retransmitted instead, each lost attempt adding
`retransmit` seconds (default max(2 x latency, 1 ms)), so nothing is lost.
"""

from __future__ import annotations

import fnmatch
import math
import random
from dataclasses import dataclass

from graphsim.errors import GraphsimError
from graphsim.kernel import NS_PER_S, seconds_to_ns


class LinkError(GraphsimError, ValueError):
    pass


@dataclass(frozen=True)
class Link:
    latency: float = 0.0
    jitter: float = 0.0
    loss: float = 0.0
    bandwidth: float | None = None
    retransmit: float | None = None

    def __post_init__(self) -> None:
        for name in ("latency", "jitter"):
            seconds_to_ns(getattr(self, name), what=f"link {name}")
        if isinstance(self.loss, bool) or not isinstance(self.loss, (int, float)) or not 0 <= self.loss < 1:
            raise LinkError(f"link loss must be a probability in [0, 1), got {self.loss!r}; use e.g. 0.1")
        if self.bandwidth is not None and (
            not isinstance(self.bandwidth, (int, float)) or not math.isfinite(self.bandwidth) or self.bandwidth <= 0
        ):
            raise LinkError(f"link bandwidth must be bytes per second > 0 or None, got {self.bandwidth!r}")
        if self.retransmit is not None:
            seconds_to_ns(self.retransmit, what="link retransmit", allow_zero=False)

    @property
    def ideal(self) -> bool:
        return not (self.latency or self.jitter or self.loss or self.bandwidth)


IDEAL = Link()


@dataclass(frozen=True)
class LinkRule:
    """Applies `link` to connections whose topic / publisher node / subscriber node match.

    Patterns are fnmatch globs on fully qualified names; None matches anything.
    The most recently added matching rule wins.
    """

    link: Link
    topic: str | None = None
    publisher: str | None = None
    subscriber: str | None = None

    def matches(self, topic: str, pub_node: str, sub_node: str) -> bool:
        return (
            (self.topic is None or fnmatch.fnmatchcase(topic, self.topic))
            and (self.publisher is None or fnmatch.fnmatchcase(pub_node, self.publisher))
            and (self.subscriber is None or fnmatch.fnmatchcase(sub_node, self.subscriber))
        )


class LinkState:
    """Per-connection link state: the compiled model plus order and occupancy."""

    __slots__ = ("bandwidth", "free_at", "jitter", "last_arrival", "latency", "loss", "rng", "rto")

    def __init__(self, link: Link, rng: random.Random) -> None:
        self.latency = seconds_to_ns(link.latency, what="link latency")
        self.jitter = seconds_to_ns(link.jitter, what="link jitter")
        self.loss = float(link.loss)
        self.bandwidth = link.bandwidth
        rto = link.retransmit if link.retransmit is not None else max(2 * link.latency, 0.001)
        self.rto = seconds_to_ns(rto, what="link retransmit")
        self.rng = rng
        self.free_at = 0
        self.last_arrival = 0

    def arrival(self, now: int, size: int, reliable: bool) -> int | None:
        """When a sample sent now arrives, or None if it is lost."""
        start = now if now > self.free_at else self.free_at
        if self.bandwidth:
            start += math.ceil(size * NS_PER_S / self.bandwidth)
        self.free_at = start
        delay = self.latency
        if self.jitter:
            delay += round(self.rng.random() * self.jitter)
        if self.loss:
            if not reliable:
                if self.rng.random() < self.loss:
                    return None
            else:
                while self.rng.random() < self.loss:
                    delay += self.rto
        t = start + delay
        if t < self.last_arrival:
            t = self.last_arrival
        self.last_arrival = t
        return t
