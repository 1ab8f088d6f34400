"""Layer 7: testing your own nodes: assertions counted over runs, invariants, liveness, strategies, the plugin.

- `always(cond, "text")` / `sometimes(cond, "text")`: assertions for your own code, as Antithesis has
  them. They never raise where they are evaluated (the program runs on); each is counted under its text
  across every run in the process (tests, `graphsim explore`, sweeps), and `report()` says which always
  failed (when first, in simulated time) and which sometimes never held. The pytest plugin fails a test
  whose always failed and prints the report at the end of the session.
- `check_trace`, `assert_trace_ok`: the invariants over a trace (graphsim.testing.invariants).
- `eventually`, `expect`, `progress`: the liveness phase (graphsim.liveness).
- `graphsim.testing.strategies`: hypothesis strategies (imports hypothesis).

    >>> reset()
    >>> for x in range(3):
    ...     _ = always(x < 2, "x stays small")
    ...     _ = sometimes(x == 5, "x reaches 5")
    >>> for line in report():
    ...     print(line)
    always x stays small: FAILED 1 of 3 times (first outside a run)
    sometimes x reaches 5: NEVER held in 3 evaluations
    >>> reset()
"""

from __future__ import annotations

from dataclasses import dataclass

from graphsim.kernel import current_thread
from graphsim.liveness import LivenessError, eventually, expect, progress
from graphsim.testing.invariants import assert_trace_ok, check_trace

__all__ = ["LivenessError", "always", "assert_trace_ok", "check_trace", "eventually", "expect", "failures",
           "progress", "report", "reset", "sometimes"]


@dataclass
class Assertion:
    kind: str  # "always" or "sometimes"
    text: str
    evaluations: int = 0
    held: int = 0
    first_failure: str | None = None  # where an always first failed

    @property
    def ok(self) -> bool:
        return self.held == self.evaluations if self.kind == "always" else self.held > 0

    def line(self) -> str:
        if self.kind == "always":
            if self.ok:
                return f"always {self.text}: held all {self.evaluations} times"
            return (f"always {self.text}: FAILED {self.evaluations - self.held} of {self.evaluations} times "
                    f"(first {self.first_failure})")
        if self.ok:
            return f"sometimes {self.text}: held {self.held} of {self.evaluations} times"
        return f"sometimes {self.text}: NEVER held in {self.evaluations} evaluations"


# Counted per process, across runs, in the order first evaluated (a dict: deterministic order).
_ASSERTIONS: dict[tuple[str, str], Assertion] = {}
MAX_ASSERTIONS = 10_000  # distinct texts; past it, a text made per call (f"x={x}") is refused loudly


def _where() -> str:
    thread = current_thread()
    if thread is None:
        return "outside a run"
    entity = thread.entity
    name = f" in {entity.owner.fqn} {entity.entity_id}" if entity is not None else ""
    return f"at t={thread.kernel.now / 1e9:.9f} s{name}"


def _count(kind: str, condition: object, text: str) -> bool:
    if not isinstance(text, str) or not text:
        raise TypeError(f"{kind}() needs a text naming the property, e.g. {kind}(x > 0, 'x stays positive')")
    key = (kind, text)
    found = _ASSERTIONS.get(key)
    if found is None:
        if len(_ASSERTIONS) >= MAX_ASSERTIONS:
            raise ValueError(f"more than {MAX_ASSERTIONS} distinct assertion texts: give {kind}() a fixed text, "
                             "not one made from values")
        found = _ASSERTIONS[key] = Assertion(kind, text)
    held = bool(condition)
    found.evaluations += 1
    if held:
        found.held += 1
    elif kind == "always" and found.first_failure is None:
        found.first_failure = _where()
    return held


def always(condition: object, text: str) -> bool:
    """Count a property that must hold every time it is evaluated; returns the condition."""
    return _count("always", condition, text)


def sometimes(condition: object, text: str) -> bool:
    """Count a property that must hold at least once over all runs (a case the tests must reach)."""
    return _count("sometimes", condition, text)


def report() -> list[str]:
    """Every assertion evaluated since reset(), in the order first seen."""
    return [a.line() for a in _ASSERTIONS.values()]


def failures() -> list[str]:
    """The assertions that failed: an always that did not hold, a sometimes that never did."""
    return [a.line() for a in _ASSERTIONS.values() if not a.ok]


def snapshot() -> dict[tuple[str, str], tuple[int, int]]:
    return {k: (a.evaluations, a.held) for k, a in _ASSERTIONS.items()}


def reset() -> None:
    _ASSERTIONS.clear()
