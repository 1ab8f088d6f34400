"""Layer 6: the liveness phase: after faults stop, what must happen again, within how long.

Safety properties (queue bounds, order, conservation) hold at every instant;
liveness ones ("delivery resumes", "the goal completes", "the client gets its
answer") need time. Two forms, both polling the predicate in simulated time:

- `eventually(world, predicate, within=S)` runs the world on now until the
  predicate holds (returns the seconds it took) or S passes (LivenessError);
- `expect(world, predicate, after=T, within=S)` schedules the same check
  for later, inside a run; its Expectation says whether and when it held.

`progress(counter)` is the usual predicate: "this count grew since the check
began". Every check is traced (`liveness`, held or failed).

    >>> from graphsim.world import World
    >>> world = World()
    >>> ticks = []
    >>> timer = world.create_node("n").create_timer(0.25, lambda: ticks.append(world.now))
    >>> eventually(world, lambda: len(ticks) >= 3, within=1.0)
    0.75
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from graphsim import eventkinds as kinds
from graphsim.errors import GraphsimError
from graphsim.kernel import ns_to_seconds, seconds_to_ns
from graphsim.kernel_errors import InvalidArgumentTypeError
from graphsim.world import World

DEFAULT_POLL_S = 0.001


class LivenessError(GraphsimError, AssertionError):
    """Something that had to happen again did not, within its time."""


class progress:
    """A predicate: true once counter() is above what it was when the check began."""

    def __init__(self, counter: Callable[[], int | float]) -> None:
        self.counter = counter
        self.start: int | float | None = None

    def begin(self) -> None:
        self.start = self.counter()

    def __call__(self) -> bool:
        if self.start is None:
            self.begin()
            return False
        return self.counter() > self.start


def _validated(predicate: Any, within: float, poll: float) -> tuple[int, int]:
    if not callable(predicate):
        raise InvalidArgumentTypeError(f"a liveness predicate must be callable (e.g. lambda: sub.taken > 0), got "
                                       f"{type(predicate).__name__} {predicate!r}")
    return (seconds_to_ns(within, what="within", allow_zero=False),
            seconds_to_ns(poll, what="poll", allow_zero=False))


class Expectation:
    """A scheduled liveness check (see expect()): `ok`, `held_at` (seconds) and `line()` once decided."""

    def __init__(self, world: World, predicate: Callable[[], Any], after: float, within: float, what: str,
                 poll: float) -> None:
        self.within_ns, self._poll_ns = _validated(predicate, within, poll)
        self.world = world
        self.predicate = predicate
        self.what = what
        self.after_ns = seconds_to_ns(after, what="after")
        self.held_at: float | None = None
        self.failed = False
        world.kernel.call_at(max(self.after_ns, world.kernel.now), self._begin)

    @property
    def ok(self) -> bool:
        return self.held_at is not None

    @property
    def decided(self) -> bool:
        return self.ok or self.failed

    def _begin(self, _: object) -> None:
        begin = getattr(self.predicate, "begin", None)
        if begin is not None:
            begin()
        self._poll(None)

    def _poll(self, _: object) -> None:
        # Looked at once the instant's other due events have run (behind them in the queue of now).
        self.world.kernel.call_at(self.world.kernel.now, self._check)

    def _check(self, _: object) -> None:
        kernel = self.world.kernel
        if self.decided:
            return
        if self.predicate():
            self.held_at = ns_to_seconds(kernel.now)
            _trace(self.world, self.what, True, kernel.now - self.after_ns)
            self.on_decided()
        elif kernel.now >= self.after_ns + self.within_ns:
            self.failed = True
            _trace(self.world, self.what, False, kernel.now - self.after_ns)
            self.on_decided()
        else:
            kernel.call_at(min(kernel.now + self._poll_ns, self.after_ns + self.within_ns), self._poll)

    def on_decided(self) -> None:
        """Called once it held or failed (eventually() stops the run here)."""

    def line(self) -> str:
        start = ns_to_seconds(self.after_ns)
        if self.ok:
            assert self.held_at is not None
            return f"{self.what}: held at t={self.held_at:.6f} s, {self.held_at - start:.6f} s after t={start:g} s"
        if self.failed:
            return f"{self.what}: did not hold within {ns_to_seconds(self.within_ns):g} s after t={start:g} s"
        return f"{self.what}: not decided (the run ended before t={ns_to_seconds(self.after_ns + self.within_ns):g} s)"


def _trace(world: World, what: str, held: bool, after_ns: int) -> None:
    if world.kernel.tracing:
        kinds.LIVENESS.emit(world.kernel, "", "liveness", what, held, after_ns)


def expect(world: World, predicate: Callable[[], Any], *, after: float, within: float, what: str = "eventually",
           poll: float = DEFAULT_POLL_S) -> Expectation:
    """Check, from simulated time `after` on, that predicate() holds within `within` seconds."""
    return Expectation(world, predicate, after, within, what, poll)


def eventually(world: World, predicate: Callable[[], Any], *, within: float, what: str = "eventually",
               poll: float = DEFAULT_POLL_S) -> float:
    """Run the world on until predicate() holds: the simulated seconds it took; LivenessError after `within`.

    The predicate is looked at every `poll` seconds, after the instant's events, and the run stops where
    it first holds (world.now is then that time)."""
    kernel = world.kernel
    check = Expectation(world, predicate, ns_to_seconds(kernel.now), within, what, poll)
    check.on_decided = kernel.stop_soon  # type: ignore[method-assign]
    world.run(until=ns_to_seconds(check.after_ns + check.within_ns + 1))
    if not check.ok:
        raise LivenessError(f"{what}: did not hold within {ns_to_seconds(check.within_ns):g} s (from t="
                            f"{ns_to_seconds(check.after_ns):.6f} s to t={world.now:.6f} s)")
    return ns_to_seconds(kernel.now - check.after_ns)
