"""Layer 6: a trace as a terminal timeline: one lane per publisher and subscription, time across.

Each column is a slice of simulated time; a publisher's lane shows `P` where it published, a
subscription's `r` where a sample was received into its history, `t` taken by its callback, `x` a drop
(the strongest mark in a slice wins), and the line under it `#` while its callback is busy. Built from
trace events alone, so any trace (a scenario's, a launch's) draws the same way.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from graphsim.names import INFRASTRUCTURE_TOPICS

# A slice shows its strongest mark: a drop beats a take, which beats a receipt.
_RANK = {".": 0, "r": 2, "t": 3, "P": 3, "x": 4}
LEGEND = "P publish   r received   t taken by the callback   x dropped   . nothing   # callback busy"


def timeline(events: Iterable[dict[str, Any]], until_ns: int, width: int = 100,
             skip_topics: tuple[str, ...] = INFRASTRUCTURE_TOPICS) -> list[str]:
    """The lines of the timeline: a time axis, one lane per endpoint (in order of creation), the legend."""
    lanes: dict[tuple[str, str], list[str]] = {}
    busy: dict[tuple[str, str], list[str]] = {}  # a subscription's callback, running
    busy_since: dict[tuple[str, str], int] = {}
    labels: dict[tuple[str, str], str] = {}
    label_width = 0
    step = max(1, -(-until_ns // max(10, width - 40)))  # ns per column, rounded up
    columns = -(-until_ns // step)

    def mark(key: tuple[str, str], t: int, char: str) -> None:
        lane = lanes.get(key)
        if lane is None:
            return
        i = min(columns - 1, t // step)
        if _RANK[char] > _RANK[lane[i]]:
            lane[i] = char

    for e in events:
        kind, key = e.get("kind"), (e.get("node", ""), e.get("entity", ""))
        entity = key[1]
        if kind == "create" and e.get("what") in ("publisher", "subscription"):
            topic = entity.split(":", 1)[1]
            if topic in skip_topics or "/_action/" in topic:
                continue
            lanes[key] = ["."] * columns
            labels[key] = f"{key[0]} {'pub' if e['what'] == 'publisher' else 'sub'} {topic}"
            label_width = max(label_width, len(labels[key]))
            if e["what"] == "subscription":
                busy[key] = [" "] * columns
        elif key not in lanes:
            continue
        elif kind == "publish":
            mark(key, e["t"], "P")
        elif kind == "deliver":
            mark(key, e["t"], "r")
        elif kind == "take":
            mark(key, e["t"], "t")
        elif kind == "drop":
            mark(key, e["t"], "x")
        elif kind == "callback_start":
            busy_since[key] = e["t"]
        elif kind == "callback_end" and key in busy_since and key in busy:
            start, end = busy_since.pop(key), e["t"]
            for i in range(start // step, min(columns - 1, end // step) + 1):
                if i * step < end or start == end:  # the slices the callback ran in
                    busy[key][i] = "#"
    if not lanes:
        return ["(no publishers or subscriptions to draw)"]
    axis = f"{'':<{label_width}}  0 s{'':<{max(0, columns - 3 - len(f'{until_ns / 1e9:g} s'))}}{until_ns / 1e9:g} s"
    out = [axis]
    for key, lane in lanes.items():
        out.append(f"{labels[key]:<{label_width}}  {''.join(lane)}")
        if key in busy:
            out.append(f"{'  callback':<{label_width}}  {''.join(busy[key])}")
    out.append(f"{'':<{label_width}}  one column = {step / 1e9:g} s")
    out.append(f"{'':<{label_width}}  {LEGEND}")
    return out
