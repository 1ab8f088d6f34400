"""Layer 6: time series from a trace, for plots and for theory beside measurement.

- `occupancy(source)`: per subscription (node, entity), the steps (t_ns, samples held) of its reader history:
  +1 when a sample is received, -1 when it is taken or a held one is dropped;
- `time_average(steps, until_ns)`: the mean of such a step function over [first step, until_ns);
- `latencies(source)`: per subscription, each taken sample's publish -> take seconds;
- `callback_spans(source)`: (node, entity, start_ns, end_ns) of every finished callback;
- `goal_states(source)`: per goal (server node, action, goal id), its (t_ns, state) transitions.

All stream the events (a Recorder, a trace file or event dicts); latencies() keeps each publish time.
"""

from __future__ import annotations

from typing import Any

from graphsim.observe.trace import events_of

Key = tuple[str, str]


class Holdings:
    """What each reader history holds, event by event: feed() returns (key, samples held) when it changed."""

    def __init__(self) -> None:
        self._held: dict[Key, set[tuple[Any, Any]]] = {}

    def feed(self, e: dict[str, Any]) -> tuple[Key, int] | None:
        kind = e.get("kind")
        if kind not in ("deliver", "take", "drop"):
            return None
        key = (e["node"], e["entity"])
        sample = (e.get("pub"), e.get("n"))
        queue = self._held.setdefault(key, set())
        if kind == "deliver":
            queue.add(sample)
        elif sample in queue:
            queue.discard(sample)
        else:
            return None  # a drop of a sample it never held (lost on the way, refused)
        return key, len(queue)


def occupancy(source: Any) -> dict[Key, list[tuple[int, int]]]:
    holdings = Holdings()
    steps: dict[Key, list[tuple[int, int]]] = {}
    for e in events_of(source):
        changed = holdings.feed(e)
        if changed is not None:
            steps.setdefault(changed[0], []).append((e["t"], changed[1]))
    return steps


def time_average(steps: list[tuple[int, int]], until_ns: int) -> float:
    if not steps:
        return 0.0
    total = 0
    for (t0, n), (t1, _) in zip(steps, [*steps[1:], (until_ns, 0)], strict=True):
        total += n * (t1 - t0)
    span = until_ns - steps[0][0]
    return total / span if span > 0 else 0.0


def latencies(source: Any) -> dict[Key, list[float]]:
    published: dict[tuple[Any, Any], int] = {}
    out: dict[Key, list[float]] = {}
    for e in events_of(source):
        kind = e.get("kind")
        if kind == "publish":
            published[(e.get("pub"), e.get("n"))] = e["t"]
        elif kind == "take":
            t0 = published.get((e.get("pub"), e.get("n")))
            if t0 is not None:
                out.setdefault((e["node"], e["entity"]), []).append((e["t"] - t0) / 1e9)
    return out


def callback_spans(source: Any) -> list[tuple[str, str, int, int]]:
    open_: dict[Key, list[int]] = {}
    spans = []
    for e in events_of(source):
        kind = e.get("kind")
        if kind == "callback_start":
            open_.setdefault((e["node"], e["entity"]), []).append(e["t"])
        elif kind == "callback_end":
            starts = open_.get((e["node"], e["entity"]))
            if starts:
                spans.append((e["node"], e["entity"], starts.pop(0), e["t"]))
    return spans


def goal_states(source: Any) -> dict[tuple[str, str, str], list[tuple[int, str]]]:
    out: dict[tuple[str, str, str], list[tuple[int, str]]] = {}
    for e in events_of(source):
        if e.get("kind") == "goal":
            out.setdefault((e["node"], e["entity"], str(e.get("goal"))), []).append((e["t"], str(e.get("to"))))
    return out
