"""Layer 7: invariants every trace must keep, checked by streaming its events.

`check_trace(source)` reads a Recorder, a trace file or any iterable of event
dicts and returns the violations, each in words (empty: all hold):

- queue bound: a KEEP_LAST(N) subscription never holds more than N samples;
- per-pair order (B3): a subscription takes one publisher's samples in publish order, each once;
- conservation: every sample a subscription received is taken, dropped or still queued, and every
  drop has one of graphsim.stats.DROP_REASONS;
- no delivery from a crashed node: nothing its publishers send after the crash reaches anyone;
- the goal lifecycle (F2): only legal transitions, each from the state the goal was in, none after
  its terminal state;
- one response per request: a client takes no more responses than it sent requests.

Memory is bounded by the graph, not the run: per subscription the samples queued now, per pair the
last sample number, per goal its state (goals are forgotten once terminal).
"""

from __future__ import annotations

import re
from typing import Any

from graphsim.observe.trace import events_of
from graphsim.stats import DROP_REASONS

GOAL_MOVES = {  # (from, to) -> legal (F2); ACCEPTED/REJECTED come from "" when the goal is answered
    ("", "ACCEPTED"), ("", "REJECTED"),
    ("ACCEPTED", "EXECUTING"), ("ACCEPTED", "CANCELING"), ("EXECUTING", "CANCELING"),
    ("EXECUTING", "SUCCEEDED"), ("EXECUTING", "ABORTED"),
    ("CANCELING", "SUCCEEDED"), ("CANCELING", "ABORTED"), ("CANCELING", "CANCELED"),
}
TERMINAL = ("SUCCEEDED", "ABORTED", "CANCELED", "REJECTED")
_DEPTH = re.compile(r"KEEP_LAST\((\d+)\)")


class TraceChecker:
    """Feed it events (dicts, in trace order); `violations` lists what broke, at most `limit` of them."""

    def __init__(self, *, limit: int = 50) -> None:
        self.limit = limit
        self.violations: list[str] = []
        self._depth: dict[tuple[str, str], int | None] = {}  # subscription -> KEEP_LAST depth
        self._queued: dict[tuple[str, str], set[tuple[int, int]]] = {}  # (pub, n) held now
        self._last: dict[tuple[str, str, int], int] = {}  # (node, entity, pub) -> last n taken
        self._pub_of_node: dict[str, list[int]] = {}
        self._published: dict[int, int] = {}  # pub gid -> last n published
        self._dead: dict[int, int] = {}  # pub gid of a crashed node -> its last n before the crash
        self._goals: dict[tuple[str, str, str], str] = {}
        self._requests: dict[tuple[str, str], list[int]] = {}  # client -> [sent, answered]
        self.counts = {"received": 0, "taken": 0, "dropped": 0}

    def _bad(self, event: dict[str, Any], text: str) -> None:
        if len(self.violations) < self.limit:
            self.violations.append(f"t={event.get('t', 0) / 1e9:.9f} s {event.get('node', '')} "
                                   f"{event.get('entity', '')}: {text}")

    def feed(self, e: dict[str, Any]) -> None:
        kind = e.get("kind")
        node, entity = e.get("node", ""), e.get("entity", "")
        key = (node, entity)
        if kind == "publish":
            pub, n = e.get("pub"), e.get("n")
            if isinstance(pub, int) and isinstance(n, int):
                self._published[pub] = n
                if pub in self._dead:
                    self._bad(e, f"publisher {pub} of a crashed node published #{n}")
                if entity.startswith("client:"):
                    self._requests.setdefault(key, [0, 0])[0] += 1
        elif kind == "deliver":
            self.counts["received"] += 1
            pub, n = e.get("pub"), e.get("n")
            dead = self._dead.get(pub) if isinstance(pub, int) else None
            if dead is not None and isinstance(n, int) and n > dead:
                self._bad(e, f"received #{n} of publisher {pub}, sent after its node crashed (at #{dead})")
            held = self._queued.setdefault(key, set())
            held.add((pub, n))  # type: ignore[arg-type]
            depth = self._depth.get(key)
            if depth is not None and len(held) > depth:
                self._bad(e, f"holds {len(held)} samples, more than its KEEP_LAST({depth}) (queue bound, A4)")
        elif kind == "take":
            self.counts["taken"] += 1
            pub, n = e.get("pub"), e.get("n")
            maybe = self._queued.get(key)
            sample = (pub, n)
            held = maybe if maybe is not None else set()
            if sample not in held:
                if not entity.startswith(("client:", "srv:")) or maybe is not None:
                    self._bad(e, f"took #{n} of publisher {pub}, which it had not received (conservation)")
            else:
                held.discard(sample)  # type: ignore[arg-type]
            if isinstance(pub, int) and isinstance(n, int):
                pair = (node, entity, pub)
                last = self._last.get(pair, 0)
                if n <= last:
                    self._bad(e, f"took #{n} of publisher {pub} after #{last} (per-pair order, B3)")
                self._last[pair] = n
            if entity.startswith("client:"):
                counts = self._requests.setdefault(key, [0, 0])
                counts[1] += 1
                if counts[1] > counts[0]:
                    self._bad(e, f"took response {counts[1]} having sent {counts[0]} requests (one response "
                              "per request)")
        elif kind == "drop":
            self.counts["dropped"] += 1
            reason = e.get("reason")
            if reason not in DROP_REASONS:
                self._bad(e, f"a drop with no known reason ({reason!r}); every drop must say why")
            queued = self._queued.get(key)
            if queued is not None:
                queued.discard((e.get("pub"), e.get("n")))  # type: ignore[arg-type]
        elif kind == "create":
            what = e.get("what")
            if what == "subscription":
                m = _DEPTH.search(str(e.get("qos", "")))
                self._depth[key] = int(m.group(1)) if m else None
                self._queued[key] = set()
            elif what == "publisher" and isinstance(e.get("gid"), int):
                self._pub_of_node.setdefault(node, []).append(e["gid"])
            elif what == "node":
                self._pub_of_node[node] = []  # a new process of that name: its publishers are new
        elif kind == "node_crashed":
            for gid in self._pub_of_node.get(node, []):
                self._dead[gid] = self._published.get(gid, 0)
        elif kind == "goal":
            goal = (node, entity, str(e.get("goal")))
            before, after = str(e.get("from", "")), str(e.get("to", ""))
            state = self._goals.get(goal, "")
            if state in TERMINAL:
                self._bad(e, f"goal {goal[2][:8]} moved {before} -> {after} after its terminal state {state}")
            elif before != state:
                self._bad(e, f"goal {goal[2][:8]} moved from {before}, but it was {state or 'unknown'}")
            elif (before, after) not in GOAL_MOVES:
                self._bad(e, f"goal {goal[2][:8]}: {before} -> {after} is not a legal transition (F2)")
            self._goals[goal] = after

    def queued(self) -> int:
        """Samples still held at the end (received, neither taken nor dropped)."""
        return sum(len(held) for held in self._queued.values())


def check_trace(source: Any, *, limit: int = 50) -> list[str]:
    """The invariants' violations over a trace (a Recorder, a trace file path, or event dicts)."""
    checker = TraceChecker(limit=limit)
    for event in events_of(source):
        checker.feed(event)
    return checker.violations


def assert_trace_ok(source: Any) -> None:
    """check_trace, raising AssertionError with every violation."""
    bad = check_trace(source)
    if bad:
        raise AssertionError("trace invariants violated:\n  " + "\n  ".join(bad))

