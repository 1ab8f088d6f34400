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
- `down` (a network partition, see graphsim.faults): every transmission is
  lost, traced as `partitioned`; RELIABLE keeps resending, so what the writer
  history still holds arrives once the link is up again.
- `burst` (Gilbert-Elliott): each connection is in a good or a bad state,
  switching before each transmission with probabilities p (good -> bad) and
  r (bad -> good); a transmission is lost with the state's loss probability.
"""

from __future__ import annotations

import fnmatch
import math
import random

from graphsim.errors import GraphsimError
from graphsim.kernel import NS_PER_S, seconds_to_ns
from graphsim.records import record


class LinkError(GraphsimError, ValueError):
    pass


def _probability(what: str, value: object, *, below_one: bool) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
            0 <= value < 1 if below_one else 0 <= value <= 1):
        bound = "[0, 1)" if below_one else "[0, 1]"
        raise LinkError(f"{what} must be a probability in {bound}, got {value!r}; use e.g. 0.1")


@record
class GilbertElliott:
    """Bursty loss: a two-state Markov chain per connection (starting good), stepped per transmission."""

    p: float  # good -> bad, per transmission
    r: float  # bad -> good, per transmission
    loss_bad: float = 1.0
    loss_good: float = 0.0

    def __post_init__(self) -> None:
        for name in ("p", "r", "loss_bad", "loss_good"):
            _probability(f"Gilbert-Elliott {name}", getattr(self, name), below_one=False)
        if self.r == 0 and self.p > 0 and self.loss_bad == 1:
            raise LinkError("Gilbert-Elliott r=0 with loss_bad=1 loses everything after the first burst for ever; "
                            "give r > 0 (e.g. 0.3) or use a partition")

    @property
    def mean_loss(self) -> float:
        """The long-run loss rate: the chain's stationary share of time in each state, times its loss."""
        if self.p + self.r == 0:
            return self.loss_good
        bad = self.p / (self.p + self.r)
        return bad * self.loss_bad + (1 - bad) * self.loss_good


@record
class Link:
    latency: float = 0.0
    jitter: float = 0.0
    loss: float = 0.0
    bandwidth: float | None = None
    retransmit: float | None = None
    down: bool = False
    burst: GilbertElliott | None = None

    def __post_init__(self) -> None:
        for name in ("latency", "jitter"):
            seconds_to_ns(getattr(self, name), what=f"link {name}")
        _probability("link loss", self.loss, below_one=True)
        if not isinstance(self.down, bool):
            raise LinkError(f"link down must be True or False, got {self.down!r}")
        if self.burst is not None and not isinstance(self.burst, GilbertElliott):
            raise LinkError(f"link burst must be a GilbertElliott(p, r, ...) or None, got {self.burst!r}")
        if self.bandwidth is not None and (
            not isinstance(self.bandwidth, (int, float)) or not math.isfinite(self.bandwidth) or self.bandwidth <= 0
        ):
            raise LinkError(f"link bandwidth must be bytes per second > 0 or None, got {self.bandwidth!r}")
        if self.retransmit is not None:
            seconds_to_ns(self.retransmit, what="link retransmit", allow_zero=False)

    @property
    def ideal(self) -> bool:
        return not (self.latency or self.jitter or self.loss or self.bandwidth or self.down or self.burst)


IDEAL = Link()


@record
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

    __slots__ = ("bad", "bandwidth", "burst", "down", "ideal", "jitter", "last_arrival", "latency", "loss", "pipe",
                 "rng", "rto")

    def __init__(self, link: Link, rng: random.Random, pipe: Pipe) -> None:
        self.rng = rng
        self.last_arrival = 0
        self.bad = False  # the Gilbert-Elliott state
        self.update(link, pipe)

    def update(self, link: Link, pipe: Pipe) -> None:
        self.latency = seconds_to_ns(link.latency, what="link latency")
        self.jitter = seconds_to_ns(link.jitter, what="link jitter")
        self.loss = float(link.loss)
        self.bandwidth = link.bandwidth
        rto = link.retransmit if link.retransmit is not None else max(2 * link.latency, 0.001)
        self.rto = seconds_to_ns(rto, what="link retransmit")
        self.ideal = link.ideal
        self.down = link.down
        self.burst = link.burst
        if link.burst is None:
            self.bad = False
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
        if self.down:
            return True
        burst = self.burst
        if burst is not None:
            rng = self.rng
            self.bad = rng.random() >= burst.r if self.bad else rng.random() < burst.p
            p = burst.loss_bad if self.bad else burst.loss_good
            if p and rng.random() < p:
                return True
        return bool(self.loss) and self.rng.random() < self.loss

    @property
    def loss_reason(self) -> str:
        """How a lost transmission is traced."""
        return "partitioned" if self.down else "link_loss"

    def arrival(self, t: int) -> int:
        """The arrival time of a copy that would land at t: never before the pair's previous one (B3)."""
        if t < self.last_arrival:
            t = self.last_arrival
        self.last_arrival = t
        return t
