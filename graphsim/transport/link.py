"""Layer 3: the link model of publisher -> subscription connections.

graphsim's model (the middleware leaves it open):

- A rule's link is the writer's uplink for the connections it matches: a
  sample is serialised at `bandwidth` bytes/s, one after another, and the
  writer's connections under the same rule share that time (a writer with
  three readers sends three copies). Every transmission uses it, a
  retransmission too.
- Each transmission takes `latency` plus a uniform draw in [0, jitter], and
  is lost with probability `loss`. A sample never overtakes an earlier one of
  the same pair (B3).
- BEST_EFFORT: a lost sample is gone (drop `link_loss`, and the reader's
  message-lost event).
- RELIABLE: the writer resends a lost sample `retransmit` seconds after the
  lost attempt (default max(2 x latency, 1 ms), its NACK round trip), as long
  as its writer history still holds it: a KEEP_LAST(N) writer holds only its
  last N samples, so one replaced meanwhile is gone (drop `overwritten`).
  The reader hands samples on in order, holding later ones while it waits.
- Changing a rule mid-run updates each connection's link in place: samples
  in flight keep their arrival times, later ones never arrive before them.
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


class Pipe:
    """A writer's uplink under one link rule: when it is free to serialise the next sample."""

    __slots__ = ("free_at",)

    def __init__(self) -> None:
        self.free_at = 0


class LinkState:
    """One connection's link: the rule's model (updated in place when rules change), its random
    stream, its share of the writer's pipe, and when its last sample arrives (for order)."""

    __slots__ = ("bandwidth", "ideal", "jitter", "last_arrival", "latency", "loss", "pipe", "rng", "rto")

    def __init__(self, link: Link, rng: random.Random, pipe: Pipe) -> None:
        self.rng = rng
        self.last_arrival = 0
        self.update(link, pipe)

    def update(self, link: Link, pipe: Pipe) -> None:
        self.latency = seconds_to_ns(link.latency, what="link latency")
        self.jitter = seconds_to_ns(link.jitter, what="link jitter")
        self.loss = float(link.loss)
        self.bandwidth = link.bandwidth
        rto = link.retransmit if link.retransmit is not None else max(2 * link.latency, 0.001)
        self.rto = seconds_to_ns(rto, what="link retransmit")
        self.ideal = link.ideal
        self.pipe = pipe

    def transmit(self, now: int, size: int) -> int:
        """Serialise one copy onto the writer's pipe: when its last byte has left."""
        pipe = self.pipe
        start = now if now > pipe.free_at else pipe.free_at
        if self.bandwidth:
            start += math.ceil(size * NS_PER_S / self.bandwidth)
        pipe.free_at = start
        return start

    def delay(self) -> int:
        """Latency plus this transmission's jitter."""
        if self.jitter:
            return self.latency + round(self.rng.random() * self.jitter)
        return self.latency

    def lost(self) -> bool:
        """Is this transmission lost?"""
        return bool(self.loss) and self.rng.random() < self.loss

    def arrival(self, t: int) -> int:
        """The arrival time of a copy that would land at t: never before the pair's previous one (B3)."""
        if t < self.last_arrival:
            t = self.last_arrival
        self.last_arrival = t
        return t
