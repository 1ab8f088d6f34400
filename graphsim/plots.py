"""Layer 7: figures of a run, with matplotlib (the `plot` extra, imported on first use).

Each function takes a trace (a Recorder, a trace file, or event dicts) and returns a matplotlib Figure,
titled, its time axis in simulated seconds, readable inline in a notebook and as a PNG or SVG (`save`):

- `timeline`: per subscription a lane of receipts, takes and drops, under its topic's publishes;
- `queue_occupancy`: each subscription's reader history over time (the step function);
- `executor_gantt`: callbacks as bars, a row per node and thread (overlapping callbacks of a node, as a
  multi-threaded executor runs them, get rows of their own), coloured by entity;
- `latency`: publish -> take latencies, histogram and CDF, per subscription;
- `goal_states`: each goal's state over time;
- `drop_rate_vs_depth`: from a sweep's DataFrame, the drop fraction against depth, a line per other
  parameter combination, seeds' spread as error bars;
- `overview`: timeline, queue occupancy, Gantt and latency CDF in one figure (`graphsim run --plot`).

    graphsim plot TRACE --kind timeline|queue|gantt|latency|goals|overview -o FILE.png
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from graphsim.errors import GraphsimError
from graphsim.observe import series
from graphsim.observe.trace import events_of

KINDS = ("overview", "timeline", "queue", "gantt", "latency", "goals")


class PlotError(GraphsimError, ValueError):
    pass


def _figure(rows: int = 1, cols: int = 1, *, height: float = 3.0, width: float = 10.0) -> tuple[Any, Any]:
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise PlotError("plots need matplotlib: pip install 'graphsim[plot]'") from None
    fig = Figure(figsize=(width, height * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    return fig, axes


def _events(source: Any) -> list[dict[str, Any]]:
    return list(events_of(source))


def _short(key: tuple[str, str]) -> str:
    node, entity = key
    return f"{node} {entity.split(':', 1)[-1]}"


def _timeline_on(ax: Any, events: list[dict[str, Any]]) -> None:
    lanes: dict[str, int] = {}
    marks = {"publish": ("|", "tab:blue"), "deliver": (".", "tab:green"), "take": ("o", "tab:olive"),
             "drop": ("x", "tab:red")}
    points: dict[str, tuple[list[float], list[int]]] = {k: ([], []) for k in marks}
    for e in events:
        kind = e.get("kind")
        if kind not in marks or not str(e.get("entity", "")).startswith(("pub:", "sub:")):
            continue
        lane = f"{e['node']} {e['entity']}"
        y = lanes.setdefault(lane, len(lanes))
        points[kind][0].append(e["t"] / 1e9)
        points[kind][1].append(y)
    for kind, (xs, ys) in points.items():
        marker, colour = marks[kind]
        if xs:
            ax.scatter(xs, ys, marker=marker, color=colour, s=18, label={"deliver": "received"}.get(kind, kind))
    ax.set_yticks(range(len(lanes)), list(lanes))
    ax.set_ylim(-0.7, max(len(lanes), 1) - 0.3)
    ax.set_xlabel("simulated time (s)")
    ax.set_title("publishes, receipts, takes and drops")
    if lanes:
        ax.legend(loc="upper right", fontsize="small", ncols=4)


def timeline(source: Any) -> Any:
    events = _events(source)
    fig, axes = _figure(height=max(2.5, 0.5 * _count_lanes(events) + 1.5))
    _timeline_on(axes[0][0], events)
    return fig


def _count_lanes(events: list[dict[str, Any]]) -> int:
    return len({(e["node"], e["entity"]) for e in events if e.get("kind") in ("publish", "deliver", "take", "drop")})


def _queue_on(ax: Any, events: list[dict[str, Any]]) -> None:
    end = max((e["t"] for e in events), default=0)
    for key, steps in series.occupancy(events).items():
        xs = [t / 1e9 for t, _ in steps] + [end / 1e9]
        ys = [n for _, n in steps] + [steps[-1][1]]
        ax.step(xs, ys, where="post", label=_short(key))
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("samples held")
    ax.set_title("reader history occupancy")
    if ax.lines:
        ax.legend(loc="upper right", fontsize="small")


def queue_occupancy(source: Any) -> Any:
    fig, axes = _figure()
    _queue_on(axes[0][0], _events(source))
    return fig


def _gantt_on(ax: Any, events: list[dict[str, Any]]) -> None:
    spans = series.callback_spans(events)
    rows: dict[tuple[str, int], int] = {}
    busy_until: dict[str, list[int]] = {}  # per node: when each of its rows (threads) is free again
    colours: dict[str, Any] = {}
    palette = [f"C{i}" for i in range(10)]
    labels: list[str] = []
    horizon = max((end for *_, end in spans), default=0) - min((start for *_, start, _ in spans), default=0)
    visible = max(horizon // 400, 1)  # an instant's callback still shows as a sliver
    for node, entity, start, end in sorted(spans, key=lambda s: (s[2], s[0], s[1])):
        lanes = busy_until.setdefault(node, [])
        lane = next((i for i, free in enumerate(lanes) if free <= start), None)
        if lane is None:
            lane = len(lanes)
            lanes.append(end)
        else:
            lanes[lane] = end
        row = rows.setdefault((node, lane), len(rows))
        if row == len(labels):
            labels.append(f"{node} #{lane + 1}" if lane else node)
        colour = colours.setdefault(f"{node} {entity}", palette[len(colours) % len(palette)])
        ax.barh(row, max(end - start, visible) / 1e9, left=start / 1e9, color=colour, height=0.7)
    ax.set_yticks(range(len(labels)), labels)
    ax.set_xlabel("simulated time (s)")
    ax.set_title("callbacks per node and thread (colour: entity)")
    from matplotlib.patches import Patch

    if colours:
        ax.legend(handles=[Patch(color=c, label=k) for k, c in colours.items()][:12], loc="upper right",
                  fontsize="small")


def executor_gantt(source: Any) -> Any:
    events = _events(source)
    fig, axes = _figure()
    _gantt_on(axes[0][0], events)
    return fig


def latency(source: Any) -> Any:
    waits = series.latencies(_events(source))
    fig, axes = _figure(1, 2)
    hist, cdf = axes[0]
    for key, values in waits.items():
        ms = [v * 1e3 for v in values]
        hist.hist(ms, bins=min(50, max(5, len(ms) // 5)), alpha=0.6, label=_short(key))
        ordered = sorted(ms)
        cdf.step(ordered, [(i + 1) / len(ordered) for i in range(len(ordered))], where="post", label=_short(key))
    hist.set_xlabel("latency, publish to take (ms)")
    hist.set_ylabel("messages")
    hist.set_title("latency histogram")
    cdf.set_xlabel("latency, publish to take (ms)")
    cdf.set_ylabel("fraction of messages")
    cdf.set_title("latency CDF")
    for ax in (hist, cdf):
        if waits:
            ax.legend(fontsize="small")
    return fig


def goal_states(source: Any) -> Any:
    goals = series.goal_states(_events(source))
    order = ["ACCEPTED", "EXECUTING", "CANCELING", "SUCCEEDED", "ABORTED", "CANCELED", "REJECTED"]
    fig, axes = _figure()
    ax = axes[0][0]
    for (_, action, goal), steps in goals.items():
        xs = [t / 1e9 for t, _ in steps]
        ys = [order.index(s) if s in order else -1 for _, s in steps]
        ax.step(xs, ys, where="post", marker="o", label=f"{action.split(':', 1)[-1]} {goal[:8]}")
    ax.set_yticks(range(len(order)), order)
    ax.set_xlabel("simulated time (s)")
    ax.set_title("goal states")
    if goals:
        ax.legend(fontsize="small")
    return fig


def drop_rate_vs_depth(df: Any, *, depth: str = "depth") -> Any:
    """A sweep's rows: the drop fraction (dropped / sent) against `depth`, a line per other swept parameter."""
    if depth not in df.columns:
        raise PlotError(f"the sweep has no column {depth!r}; sweep it (-p {depth}=1,5,10) or pass depth=...")
    frame = df.assign(drop_rate=df["dropped"] / df["sent"].where(df["sent"] > 0))
    varying = [c for c in df.columns if c not in (depth, "run", "seed", "digest") and c in _swept(df)]
    fig, axes = _figure(height=4.0, width=8.0)
    ax = axes[0][0]
    groups = frame.groupby(varying, sort=True) if varying else [((), frame)]
    for key, part in groups:
        stats = part.groupby(depth)["drop_rate"].agg(["mean", "min", "max"])
        label = ", ".join(f"{c}={v:g}" if isinstance(v, float) else f"{c}={v}"
                          for c, v in zip(varying, key if isinstance(key, tuple) else (key,), strict=True))
        spread = [(stats["mean"] - stats["min"]).clip(lower=0), (stats["max"] - stats["mean"]).clip(lower=0)]
        ax.errorbar(stats.index, stats["mean"], yerr=spread,
                    marker="o", capsize=3, label=label or "all runs")
    ax.set_xlabel(depth)
    ax.set_ylabel("fraction dropped")
    ax.set_title("drop rate against depth (bars: the seeds' range)")
    ax.legend(fontsize="small")
    return fig


def _swept(df: Any) -> list[str]:
    """The parameter columns that take more than one value (besides the seed)."""
    skip = {"run", "scenario", "seed", "until", "ok", "failed", "digest", "wall_s", "published", "sent", "received",
            "taken", "dropped", "latency_p50_ms", "latency_p99_ms"}
    return [c for c in df.columns if c not in skip and not c.startswith(("check: ", "dropped_"))
            and df[c].nunique() > 1]


def overview(source: Any) -> Any:
    events = _events(source)
    fig, axes = _figure(4, 1, height=2.6)
    _timeline_on(axes[0][0], events)
    _queue_on(axes[1][0], events)
    _gantt_on(axes[2][0], events)
    ax = axes[3][0]
    for key, values in series.latencies(events).items():
        ordered = sorted(v * 1e3 for v in values)
        ax.step(ordered, [(i + 1) / len(ordered) for i in range(len(ordered))], where="post", label=_short(key))
    ax.set_xlabel("latency, publish to take (ms)")
    ax.set_ylabel("fraction")
    ax.set_title("latency CDF")
    if ax.lines:
        ax.legend(fontsize="small")
    return fig


def plot(source: Any, kind: str = "overview") -> Any:
    """The figure of `kind` (one of KINDS) for a trace."""
    makers = {"overview": overview, "timeline": timeline, "queue": queue_occupancy, "gantt": executor_gantt,
              "latency": latency, "goals": goal_states}
    if kind not in makers:
        raise PlotError(f"unknown plot kind {kind!r}; choose one of {', '.join(KINDS)}")
    return makers[kind](source)


def save(fig: Any, path: str | Path) -> None:
    """A figure to .png or .svg (by its suffix)."""
    text = str(path)
    if not text.endswith((".png", ".svg")):
        raise PlotError(f"cannot tell the format of {text!r}: name a .png or .svg file")
    fig.savefig(text, dpi=110)
