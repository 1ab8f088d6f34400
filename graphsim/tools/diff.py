"""Layer 7: `graphsim diff A.jsonl B.jsonl`: where two runs part, in ROS words, and what counts differ.

Both traces are streamed side by side (memory stays bounded: one line of each,
and counters per node and event kind), so traces of any length compare. The
first divergence is the first event line that differs: its time, node and
entity, and what each run did there. Then, over the whole traces, the counts
per (node, kind) and drops per reason that differ.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

from graphsim.observe.trace import TraceReader

_EVENT = tuple[int, str, dict[str, Any]]


# Each kind's words: a template over the event's node, entity, sample and the fields it names (which are
# then not repeated after it).
_WORDS: dict[str, tuple[str, tuple[str, ...]]] = {
    "publish": ("{node} published message #{n} on {entity}", ()),
    "deliver": ("{node} received {sample} on {entity}", ()),
    "take": ("{node} took {sample} on {entity}", ()),
    "drop": ("{node} dropped {sample} on {entity} ({reason})", ("reason",)),
    "callback_start": ("{node} started the callback of {entity}", ()),
    "callback_end": ("{node} finished the callback of {entity}", ()),
    "log": ("{node} logged [{level}] {text!r}", ("level", "text")),
    "fault": ("fault {what}: {detail}", ("what", "detail")),
    "node_crashed": ("{node} crashed ({error})", ("error",)),
    "create": ("{node} created {entity}", ()),
    "destroy": ("{node} destroyed {entity}", ()),
}


def describe(event: dict[str, Any]) -> str:
    """One event in ROS words: "/listener took message #3 of publisher 1 on sub:/chatter"."""
    kind = str(event.get("kind"))
    rest = {k: v for k, v in event.items() if k not in ("seq", "t", "kind", "node", "entity")}
    pub, n = (rest.pop("pub", None), rest.pop("n", None)) if kind in _WORDS else (None, None)
    template, named = _WORDS.get(kind, ("{node} " + kind + " {entity}", ()))
    values = {key: rest.pop(key, "?") for key in named}
    text = template.format(node=event.get("node") or "graphsim", entity=event.get("entity", ""), n=n,
                           sample=f"message #{n} of publisher {pub}" if n is not None else "a message",
                           **values).rstrip()
    if rest:
        text += " (" + ", ".join(f"{k}={json.dumps(v)}" for k, v in sorted(rest.items())) + ")"
    return text


def _at(event: dict[str, Any]) -> str:
    t = event.get("t", 0)
    return f"t={t / 1e9:.9f} s"


@dataclass
class TraceDiff:
    first_line: int | None = None  # the line number (in both files) of the first difference
    a: dict[str, Any] | None = None  # the event of A there (None: A had ended)
    b: dict[str, Any] | None = None
    counts: dict[tuple[str, str], list[int]] = field(default_factory=dict)  # (node, kind) -> [A, B]
    drops: dict[str, list[int]] = field(default_factory=dict)  # reason -> [A, B]
    events: list[int] = field(default_factory=lambda: [0, 0])
    headers: tuple[dict[str, Any], dict[str, Any]] = ({}, {})

    @property
    def identical(self) -> bool:
        return self.first_line is None

    def lines(self) -> list[str]:
        if self.identical:
            return [f"identical: {self.events[0]} events"]
        out = []
        a, b = self.a, self.b
        where = a if a is not None else b
        assert where is not None
        out.append(f"first divergence at line {self.first_line}, {_at(where)}:")
        out.append(f"  A: {describe(a) + ' at ' + _at(a) if a is not None else 'the trace had ended'}")
        out.append(f"  B: {describe(b) + ' at ' + _at(b) if b is not None else 'the trace had ended'}")
        differ_head = [k for k in sorted({*self.headers[0], *self.headers[1]})
                       if k not in ("graphsim",) and self.headers[0].get(k) != self.headers[1].get(k)]
        if differ_head:
            out.append("the runs were made differently: " + "; ".join(
                f"{k} {json.dumps(self.headers[0].get(k))} vs {json.dumps(self.headers[1].get(k))}"
                for k in differ_head))
        out.append(f"events: A {self.events[0]}, B {self.events[1]}")
        differ = [(key, ab) for key, ab in sorted(self.counts.items()) if ab[0] != ab[1]]
        if differ:
            out.append("counts that differ (node, kind: A vs B):")
            out += [f"  {node or 'graphsim'} {kind}: {x} vs {y}" for (node, kind), (x, y) in differ[:40]]
            if len(differ) > 40:
                out.append(f"  ... and {len(differ) - 40} more")
        drops = [(reason, ab) for reason, ab in sorted(self.drops.items()) if ab[0] != ab[1]]
        if drops:
            out.append("drops by reason (A vs B): " + ", ".join(f"{r} {x} vs {y}" for r, (x, y) in drops))
        return out


def diff_traces(path_a: str, path_b: str) -> TraceDiff:
    """Compare two trace files, streaming both."""
    result = TraceDiff()
    with TraceReader(path_a) as ra, TraceReader(path_b) as rb:
        result.headers = (ra.header, rb.header)
        ia: Iterator[_EVENT] = iter(ra)
        ib: Iterator[_EVENT] = iter(rb)
        counts = result.counts
        drops = result.drops

        def count(side: int, event: dict[str, Any]) -> None:
            key = (str(event.get("node", "")), str(event.get("kind", "")))
            slot = counts.get(key)
            if slot is None:
                slot = counts[key] = [0, 0]
            slot[side] += 1
            if key[1] == "drop":
                reason = drops.setdefault(str(event.get("reason", "?")), [0, 0])
                reason[side] += 1
            result.events[side] += 1

        while True:
            xa, xb = next(ia, None), next(ib, None)
            if xa is None and xb is None:
                break
            if xa is not None:
                count(0, xa[2])
            if xb is not None:
                count(1, xb[2])
            if result.first_line is None and (xa is None or xb is None or xa[1] != xb[1]):
                result.first_line = (xa or xb)[0]  # type: ignore[index]
                result.a = xa[2] if xa is not None else None
                result.b = xb[2] if xb is not None else None
    return result


def diff(path_a: str, path_b: str, *, say: Callable[[str], None] = print) -> int:
    """The CLI: 0 identical, 1 they differ (said in words)."""
    result = diff_traces(path_a, path_b)
    for line in result.lines():
        say(line)
    return 0 if result.identical else 1
