"""Layer 7: `graphsim bench`: how fast graphsim is, against a hand-written SimPy model.

Everything is measured in one process and one run, so the ratios compare like
with like on whatever machine runs it (absolute seconds do not travel):

1. pipeline: one publisher at 1 kHz, three subscribers with KEEP_LAST(10) and
   1.5 ms callbacks, 60 simulated seconds; graphsim (stats only, then with the
   full in-memory trace) against `baseline_pipeline`, the same behaviour written
   directly on SimPy. Repetitions interleave A B C A B C, each side timed alike
   (timed(): a full collection before, the collector off during); each ratio is
   taken within its repetition and reported as min, median and max, and the
   three must agree on published, taken and dropped counts. A target is met
   only when the whole spread is on its right side.
2. scale: the same per-node workload on chains and fan-outs of 10 to 10^4
   nodes; wall seconds per taken message, how much it grows from the smallest
   to the largest graph, and that growth divided by the hand-written model's.
3. services and actions: round trips and goals per wall second.
4. memory: peak RSS of a child process that streams a 10-million-event trace.
5. real-time factor of the seed's graphs and of a humanoid-like graph, the latter against the same graph
   hand-written on SimPy (`HandWrittenNodes`), interleaved and agreeing on every topic's counts.
6. start-up: `import graphsim` and `graphsim list`, in fresh processes, with graphsim's bytecode cached (as
   installed) and, for the import, compiled from source.
"""

from __future__ import annotations

import gc
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections import deque
from collections.abc import Callable, Generator, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, NamedTuple

import simpy

from graphsim._version import __version__
from graphsim.errors import GraphsimError

# What issue #14 asks of this 2-core machine: (direction, bound). The bench reports; it does not fail on a
# miss. A target counts as met only when the whole spread of the measurement is on the right side of it
# (its worst repetition), since these shared machines move +-30% from run to run.
TARGETS: dict[str, tuple[str, float]] = {
    "ratio_stats": ("<=", 1.5),
    "ratio_full_trace": ("<=", 2.5),
    "trace_stream_us_per_event": ("<=", 1.0),
    "scale_growth_vs_baseline": ("<=", 1.1),
    "rtf_humanoid": (">=", 1000.0),
    "import_s": ("<=", 0.1),
    "memory_growth_mb": ("<=", 2.0),
    "peak_rss_mb": ("<=", 300.0),
}


def timed(run: Callable[..., object], *args: Any, **kwargs: Any) -> float:
    """Wall seconds of run(*args, **kwargs), the garbage collector treated alike for every side: a full
    collection first, then none during the measurement (what it allocated is collected after, untimed)."""
    gc.collect()
    gc.disable()
    try:
        t0 = time.perf_counter()
        run(*args, **kwargs)
        return time.perf_counter() - t0
    finally:
        gc.enable()


def spread(values: list[float]) -> dict[str, float]:
    """min, median, max of repeated measurements, and the spread (max / min - 1)."""
    low, high = min(values), max(values)
    return {"min": low, "median": statistics.median(values), "max": high,
            "spread": high / low - 1 if low > 0 else float("inf")}


def target_met(name: str, measured: dict[str, float] | float) -> bool:
    """Met only when the worst of the repetitions is on the right side of the bound."""
    direction, bound = TARGETS[name]
    if isinstance(measured, dict):
        return measured["max"] <= bound if direction == "<=" else measured["min"] >= bound
    return measured <= bound if direction == "<=" else measured >= bound


NS = 1_000_000_000


class BenchError(GraphsimError):
    """The bench found graphsim and its baseline disagreeing, or could not measure."""


@dataclass(frozen=True)
class PipelineSpec:
    """The pipeline workload; the defaults are issue #5's."""

    until_s: float = 60.0
    rate_hz: float = 1000.0
    subscribers: int = 3
    depth: int = 10
    cost_s: float = 0.0015


@dataclass(frozen=True)
class Counts:
    published: int
    taken: int  # taken by a callback
    dropped: int


# -- the hand-written SimPy model ---------------------------------------------------------------
class HandWritten:
    """Publishers and readers written directly on SimPy: the simplest correct model of what graphsim
    does with them, the baseline of the pipeline and of the scale workload.

    A deque per reader (its oldest sample dropped when full, KEEP_LAST), an
    event per wake-up of an idle reader, a timeout per callback. Taken
    counts what callbacks took; what is still queued at the end is neither.
    """

    def __init__(self, depth: int, cost_ns: int) -> None:
        self.env = simpy.Environment()
        self.depth = depth
        self.cost = cost_ns
        self.queues: dict[int, deque[int]] = {}
        self.waiting: dict[int, simpy.Event | None] = {}
        self.published = self.taken = self.dropped = 0

    def reader(self, r: int) -> None:
        self.queues[r] = deque()
        self.waiting[r] = None
        self.env.process(self._read(r))

    def publisher(self, first_ns: int, period_ns: int, readers: list[int]) -> None:
        self.env.process(self._publish(first_ns, period_ns, readers))

    def counts(self) -> Counts:
        return Counts(self.published, self.taken, self.dropped)

    def _publish(self, first_ns: int, period_ns: int, readers: list[int]) -> Generator[simpy.Event, None, None]:
        env, queues, waiting, depth = self.env, self.queues, self.waiting, self.depth
        n = 0
        yield env.timeout(first_ns)
        while True:
            n += 1
            self.published += 1
            for r in readers:
                q = queues[r]
                if len(q) >= depth:
                    q.popleft()
                    self.dropped += 1
                q.append(n)
                ev = waiting[r]
                if ev is not None:
                    waiting[r] = None
                    ev.succeed()
            yield env.timeout(period_ns)

    def _read(self, r: int) -> Generator[simpy.Event, None, None]:
        env, q, waiting, cost = self.env, self.queues[r], self.waiting, self.cost
        while True:
            if not q:
                ev = waiting[r] = env.event()
                yield ev
            q.popleft()
            self.taken += 1
            yield env.timeout(cost)


# -- 1. the pipeline ---------------------------------------------------------------------
def baseline_model(spec: PipelineSpec) -> HandWritten:
    """The pipeline hand-written on SimPy (see HandWritten), built, not yet run."""
    model = HandWritten(spec.depth, round(spec.cost_s * NS))
    for r in range(spec.subscribers):
        model.reader(r)
    period = round(NS / spec.rate_hz)
    model.publisher(period, period, list(range(spec.subscribers)))
    return model


def baseline_pipeline(spec: PipelineSpec = PipelineSpec()) -> Counts:
    """The hand-written pipeline, run: its counts."""
    model = baseline_model(spec)
    model.env.run(until=round(spec.until_s * NS))
    return model.counts()


def timed_baseline(spec: PipelineSpec) -> tuple[float, Counts]:
    """(wall seconds of env.run alone, as graphsim's world.run alone is timed, counts)."""
    model = baseline_model(spec)
    wall = timed(model.env.run, until=round(spec.until_s * NS))
    return wall, model.counts()


def pipeline_world(spec: PipelineSpec, instruments: list[Any]) -> Any:
    """The pipeline as a graphsim World, not yet run."""
    from graphsim.msgs.std_msgs import Int32
    from graphsim.world import World

    world = World(instruments=instruments)
    talker = world.create_node("talker")
    pub = talker.create_publisher(Int32, "chatter", spec.depth)
    msg = Int32(data=1)
    talker.create_timer(1.0 / spec.rate_hz, lambda: pub.publish(msg))
    for i in range(spec.subscribers):
        listener = world.create_node(f"listener{i}")
        listener.create_subscription(Int32, "chatter", lambda m: None, spec.depth, cost=spec.cost_s)
    return world


def graphsim_pipeline(spec: PipelineSpec = PipelineSpec(), *, trace: bool = False) -> tuple[float, Counts, int]:
    """The pipeline as a graphsim World: (wall seconds of world.run, counts, trace events)."""
    from graphsim.observe.trace import Recorder

    recorder = Recorder() if trace else None
    world = pipeline_world(spec, [recorder] if recorder is not None else [])
    wall = timed(world.run, until=spec.until_s)
    topic = world.statistics().topics["/chatter"]
    world.close()
    return wall, Counts(topic.published, topic.taken, topic.dropped), len(recorder) if recorder else 0


def bench_pipeline(repetitions: int = 7, spec: PipelineSpec = PipelineSpec()) -> dict[str, Any]:
    """Interleaved repetitions of the baseline, graphsim (stats) and graphsim (full trace), each side timed
    alike (timed()); each ratio is taken within its repetition, then summarised (min, median, max)."""
    walls: dict[str, list[float]] = {"baseline": [], "stats": [], "full_trace": []}
    ratios: dict[str, list[float]] = {"stats": [], "full_trace": []}
    events = 0
    for _ in range(repetitions):
        base, expected = timed_baseline(spec)
        stats_wall, stats_counts, _ = graphsim_pipeline(spec)
        full_wall, full_counts, events = graphsim_pipeline(spec, trace=True)
        if not stats_counts == full_counts == expected:
            raise BenchError(f"graphsim and the SimPy baseline disagree: baseline {expected}, graphsim stats "
                             f"{stats_counts}, graphsim full trace {full_counts}")
        walls["baseline"].append(base)
        walls["stats"].append(stats_wall)
        walls["full_trace"].append(full_wall)
        ratios["stats"].append(stats_wall / base)
        ratios["full_trace"].append(full_wall / base)
    return {
        "spec": vars(spec),
        "repetitions": repetitions,
        "counts": vars(expected),
        "trace_events": events,
        "wall_s": {name: spread(w) for name, w in walls.items()},
        "ratio_stats": spread(ratios["stats"]),
        "ratio_full_trace": spread(ratios["full_trace"]),
    }


# -- 2. scale ------------------------------------------------------------------------------
SCALE_RATE_HZ = 100.0
SCALE_COST_S = 0.0001
FAN_OUT = 10  # a hub and 9 readers


def _phase_s(i: int) -> float:
    """Node i's timer starts this far into the first period: a golden-ratio spread, as processes started
    one after another would be (and so no two share an instant)."""
    return round((i * 0.6180339887) % 1.0 / SCALE_RATE_HZ, 9)


def _scale_topology(kind: str, nodes: int) -> tuple[list[int], list[list[int]]]:
    """(the nodes that publish, the readers of each publisher's topic), reader nodes by index."""
    if kind == "chain":
        return list(range(nodes)), [[i + 1] if i + 1 < nodes else [] for i in range(nodes)]
    hubs = list(range(0, nodes, FAN_OUT))
    return hubs, [list(range(h + 1, min(h + FAN_OUT, nodes))) for h in hubs]


def _scale_model(kind: str, nodes: int) -> HandWritten:
    """The scale workload hand-written on SimPy, built, not yet run."""
    model = HandWritten(10, round(SCALE_COST_S * NS))
    period = round(NS / SCALE_RATE_HZ)
    publishers, readers = _scale_topology(kind, nodes)
    for group in readers:
        for r in group:
            model.reader(r)
    for i, group in zip(publishers, readers, strict=True):
        model.publisher(round(_phase_s(i) * NS) + period, period, group)
    return model


def baseline_scale(kind: str, nodes: int, segment_s: float, segments: int) -> tuple[list[float], int]:
    """The scale workload hand-written on SimPy (see HandWritten): wall seconds per taken message
    for each segment, so the kernel's own growth with size can be told from graphsim's, and the
    messages taken in them."""
    model = _scale_model(kind, nodes)
    until = 2 * round(NS / SCALE_RATE_HZ)
    model.env.run(until=until)
    start = model.taken
    samples = []
    for _ in range(segments):
        before = model.taken
        until += round(segment_s * NS)
        wall = timed(model.env.run, until=until)
        samples.append(wall / max(1, model.taken - before))
    return samples, model.taken - start


def _scale_world(kind: str, nodes: int) -> Any:
    """`nodes` nodes, each with the same work per simulated second whatever the size.

    chain: node i publishes on its own topic at 100 Hz and subscribes to node i-1's.
    fanout: stars of 10, a hub publishing at 100 Hz to 9 readers.
    Timers start at staggered phases, as processes started one by one would.
    """
    from graphsim.msgs.std_msgs import Int32
    from graphsim.world import World

    world = World()
    msg = Int32(data=1)
    period = 1.0 / SCALE_RATE_HZ

    def start_timer(node: Any, pub: Any, i: int) -> None:
        world.call_at(_phase_s(i), lambda: node.create_timer(period, lambda: pub.publish(msg)))

    def noop(_: Any) -> None:
        pass

    for i in range(nodes):
        node = world.create_node(f"n{i}")
        if kind == "chain":
            pub = node.create_publisher(Int32, f"chain{i}", 10)
            start_timer(node, pub, i)
            if i:
                node.create_subscription(Int32, f"chain{i - 1}", noop, 10, cost=SCALE_COST_S)
        elif i % FAN_OUT == 0:
            start_timer(node, node.create_publisher(Int32, f"fan{i // FAN_OUT}", 10), i)
        else:
            node.create_subscription(Int32, f"fan{i // FAN_OUT}", noop, 10, cost=SCALE_COST_S)
    return world


def _taken(world: Any) -> int:
    return sum(t.taken for t in world.statistics().topics.values())


def bench_scale(sizes: tuple[int, ...] = (10, 100, 1000, 10_000), deliveries: int = 200_000,
                segments: int = 3) -> dict[str, Any]:
    """Wall seconds per taken message per graph kind and size (median over run segments), for
    graphsim and for the same workload hand-written on SimPy."""
    per_message: dict[str, dict[str, float]] = {}
    simpy_per_message: dict[str, dict[str, float]] = {}
    # Per kind and size, each segment's seconds per message: segment i of the largest graph against segment i
    # of the smallest gives one growth per segment, so the growth has a spread like every other ratio.
    segment_samples: dict[tuple[str, str, int], list[float]] = {}
    for kind in ("chain", "fanout"):
        per_message[kind] = {}
        simpy_per_message[kind] = {}
        for n in sizes:
            world = _scale_world(kind, n)
            readers = sum(len(group) for group in _scale_topology(kind, n)[1])
            segment_s = deliveries / segments / (readers * SCALE_RATE_HZ)
            world.run(until=2.0 / SCALE_RATE_HZ)  # every timer started
            samples = []
            for _ in range(segments):
                before = _taken(world)
                wall = timed(world.run, until=world.now + segment_s)
                samples.append(wall / max(1, _taken(world) - before))
            per_message[kind][str(n)] = statistics.median(samples)
            world.close()
            gc.collect()
            theirs_samples = baseline_scale(kind, n, segment_s, segments)[0]
            simpy_per_message[kind][str(n)] = statistics.median(theirs_samples)
            segment_samples[(kind, "graphsim", n)] = samples
            segment_samples[(kind, "simpy", n)] = theirs_samples

    def flatness(table: dict[str, dict[str, float]]) -> dict[str, float]:
        return {kind: max(v.values()) / min(v.values()) for kind, v in table.items()}

    def growth(table: dict[str, dict[str, float]]) -> dict[str, float]:
        first, last = str(sizes[0]), str(sizes[-1])
        return {kind: v[last] / v[first] for kind, v in table.items()}

    own, theirs = growth(per_message), growth(simpy_per_message)
    relative = {kind: own[kind] / theirs[kind] for kind in own}
    small, large = sizes[0], sizes[-1]

    def segment_growth(kind: str, i: int) -> float:
        mine = segment_samples[(kind, "graphsim", large)][i] / segment_samples[(kind, "graphsim", small)][i]
        base = segment_samples[(kind, "simpy", large)][i] / segment_samples[(kind, "simpy", small)][i]
        return mine / base

    worst = [max(segment_growth(kind, i) for kind in ("chain", "fanout")) for i in range(segments)]
    return {"sizes": list(sizes), "s_per_taken": per_message, "flatness": flatness(per_message),
            "growth": own, "simpy_s_per_taken": simpy_per_message, "simpy_flatness": flatness(simpy_per_message),
            "simpy_growth": theirs, "growth_vs_baseline": relative,
            "scale_growth_vs_baseline": max(relative.values()),
            "scale_growth_vs_baseline_spread": spread(worst)}


def scale_messages(kind: str, side: str, nodes: int, messages: int) -> int:
    """Build the scale workload (graphsim's World, or side="simpy" the hand-written model), run it past its
    start-up, then for about `messages` more taken messages; the number taken in that last run.

    For counting what a message costs where wall time is too noisy: run it under a cache simulator
    at two message counts and divide the difference (see the README's Performance section).
    """
    if side not in ("graphsim", "simpy") or kind not in ("chain", "fanout"):
        raise BenchError(f"scale_messages takes kind 'chain' or 'fanout' and side 'graphsim' or 'simpy', "
                         f"got {kind!r}, {side!r}")
    readers = sum(len(group) for group in _scale_topology(kind, nodes)[1])
    segment_s = messages / (readers * SCALE_RATE_HZ)
    if side == "graphsim":
        world = _scale_world(kind, nodes)
        world.run(until=2.0 / SCALE_RATE_HZ)
        before = _taken(world)
        world.run(until=world.now + segment_s)
        return _taken(world) - before
    model = _scale_model(kind, nodes)
    period = round(NS / SCALE_RATE_HZ)
    model.env.run(until=2 * period)
    before = model.taken
    model.env.run(until=2 * period + round(segment_s * NS))
    return model.taken - before


# -- 3. services and actions ------------------------------------------------------------------
def bench_services(sim_s: float = 20.0) -> dict[str, Any]:
    """Back-to-back service calls (1 ms server callback) and Fibonacci-style goals (2 feedbacks, 1 ms steps)."""
    from graphsim import ActionClient, ActionServer, sleep
    from graphsim.msgs.action_tutorials_interfaces import Fibonacci
    from graphsim.msgs.example_interfaces import AddTwoInts
    from graphsim.world import World

    world = World()
    server = world.create_node("adder")

    def add(request: Any, response: Any) -> Any:
        response.sum = request.a + request.b
        return response

    server.create_service(AddTwoInts, "add_two_ints", add, cost=0.001)
    client = world.create_node("asker").create_client(AddTwoInts, "add_two_ints")
    request = AddTwoInts.Request(a=2, b=3)
    trips = 0

    def ask(_: Any = None) -> None:
        nonlocal trips
        if _ is not None:
            trips += 1
        client.call_async(request).add_done_callback(ask)

    world.call_at(0.0, ask)
    t0 = time.perf_counter()
    world.run(until=sim_s)
    service_wall = time.perf_counter() - t0
    world.close()

    world = World()
    node = world.create_node("fibonacci_server")

    def execute(goal_handle: Any) -> Any:
        seq = [0, 1]
        for _ in range(goal_handle.request.order - 1):
            seq.append(seq[-1] + seq[-2])
            goal_handle.publish_feedback(Fibonacci.Feedback(partial_sequence=seq))
            sleep(0.001)
        goal_handle.succeed()
        return Fibonacci.Result(sequence=seq)

    # Results are kept 1 s, not rclpy's 900 (F7): every status array lists every goal kept, so at
    # hundreds of goals a second the default would measure the length of that list.
    ActionServer(node, Fibonacci, "fibonacci", execute, result_timeout=1)
    action_client = ActionClient(world.create_node("fibonacci_client"), Fibonacci, "fibonacci")
    goal = Fibonacci.Goal(order=3)
    goals = 0

    def send(_: Any = None) -> None:
        action_client.send_goal_async(goal).add_done_callback(accepted)

    def accepted(future: Any) -> None:
        future.result().get_result_async().add_done_callback(finished)

    def finished(_: Any) -> None:
        nonlocal goals
        goals += 1
        send()

    world.call_at(0.0, send)
    t0 = time.perf_counter()
    world.run(until=sim_s)
    action_wall = time.perf_counter() - t0
    world.close()
    if not trips or not goals:
        raise BenchError(f"the service/action bench completed {trips} round trips and {goals} goals; expected many")
    return {"sim_s": sim_s, "round_trips": trips, "round_trips_per_s": trips / service_wall,
            "goals": goals, "goals_per_s": goals / action_wall}


# -- 4. memory ------------------------------------------------------------------------------
def peak_rss_mb() -> float:
    """This process's peak resident set size, in MiB.

    Linux: VmHWM, which starts afresh at exec (ru_maxrss would carry the parent's peak into a child).
    """
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024
    except OSError:
        pass
    import resource

    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return float(rss) / (2**20 if sys.platform == "darwin" else 1024)  # bytes on macOS, KiB elsewhere


def stream_events(events: int, path: str) -> dict[str, Any]:
    """Run the pipeline streaming its trace to `path` until `events` events; this process's peak RSS."""
    from graphsim.observe.trace import Recorder

    start_rss = peak_rss_mb()
    t0 = time.perf_counter()
    with open(path, "w", encoding="utf-8") as out:
        recorder = Recorder(keep=False, stream=out)
        world = pipeline_world(PipelineSpec(), [recorder])
        while len(recorder) < events:
            world.run(until=world.now + 10.0)
        digest = recorder.digest()
        world.close()
    return {"events": len(recorder), "sim_s": world.now, "wall_s": time.perf_counter() - t0,
            "file_mb": os.path.getsize(path) / 2**20, "digest": digest, "start_rss_mb": start_rss,
            "peak_rss_mb": peak_rss_mb()}


def bench_memory(events: int = 10_000_000, repetitions: int = 3) -> dict[str, Any]:
    """stream_events, each repetition in a fresh process (so the peak is that run's alone), into a temporary
    file: the first run's details, every run's microseconds per event (`us_per_event`) and their spread."""
    fd, path = tempfile.mkstemp(suffix=".jsonl", prefix="graphsim-bench-")
    os.close(fd)
    try:
        code = f"import json; from graphsim.tools.bench import stream_events; " \
               f"print(json.dumps(stream_events({events}, {path!r})))"
        runs = [_child_json(code) for _ in range(repetitions)]
    finally:
        os.unlink(path)
    if len({run["digest"] for run in runs}) != 1:
        raise BenchError("the streamed runs of the memory bench gave different digests; a run is not deterministic")
    us = [run["wall_s"] / run["events"] * 1e6 for run in runs]
    return {**runs[0], "peak_rss_mb": max(run["peak_rss_mb"] for run in runs), "us_per_event": us,
            "us_per_event_spread": spread(us)}


# -- 5. real-time factors ------------------------------------------------------------------------
def bench_memory_growth(start_s: float = 100.0, end_s: float = 1000.0) -> dict[str, Any]:
    """Traced-memory growth (tracemalloc) of the stats-only pipeline between two simulated instants: what
    a long run costs beyond a short one. Statistics are streamed, so it should stay near zero."""
    import tracemalloc

    world = pipeline_world(PipelineSpec(until_s=end_s), [])
    t0 = time.perf_counter()
    world.run(until=start_s)  # the first stretch untraced: only what is allocated afterwards counts
    gc.collect()
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        world.run(until=end_s)
        gc.collect()
        after = tracemalloc.get_traced_memory()[0]
    finally:
        tracemalloc.stop()
        world.close()
    return {"start_s": start_s, "end_s": end_s, "traced_mb_at_start": before / 1e6, "traced_mb_at_end": after / 1e6,
            "memory_growth_mb": (after - before) / 1e6, "wall_s": time.perf_counter() - t0}


HUMANOID_IMAGE = {"image_width": 640, "image_height": 480}  # VGA
HUMANOID_IMAGE_BYTES = 640 * 480 * 3  # rgb8
HUMANOID_IMAGE_TOPIC = "/camera/image_raw"


class HandWrittenNodes:
    """Nodes with single-threaded executors written directly on SimPy: the baseline of the humanoid, whose
    nodes run several callbacks each (HandWritten gives every reader a process of its own, which is only
    right when each node has one).

    A node waits on one event when nothing is ready (a publish or a timer coming due succeeds it); each wait
    cycle runs what was ready when it began, timers first, then subscriptions in creation order, as rclpy's
    executor does. A callback takes its sample, lets its cost elapse, then publishes (graphsim's order). A
    timer keeps its phase (next deadline = last deadline + period). A node whose one callback is a timer that
    costs nothing is never busy when it comes due, so it is written as a loop that publishes (as HandWritten's
    publishers are). Samples are ints and nothing is traced.
    """

    def __init__(self) -> None:
        self.env = simpy.Environment()
        self.wake: dict[str, simpy.Event | None] = {}
        self.timers: dict[str, list[list[Any]]] = {}  # node -> [[ready, cost, out topic, period]]
        self.subs: dict[str, list[tuple[deque[int], str, int, str | None]]] = {}  # node -> (queue, topic, cost, out)
        self.readers: dict[str, list[tuple[str, deque[int], int]]] = {}  # topic -> (node, queue, depth)
        self.published: dict[str, int] = {}
        self.taken: dict[str, int] = {}
        self.dropped: dict[str, int] = {}

    def node(self, name: str) -> None:
        self.wake[name], self.timers[name], self.subs[name] = None, [], []

    def timer(self, node: str, period_s: float, out: str, cost_s: float = 0.0) -> None:
        self.timers[node].append([False, round(cost_s * NS), out, round(period_s * NS)])
        self.published.setdefault(out, 0)

    def subscription(self, node: str, topic: str, depth: int, cost_s: float, out: str | None = None) -> None:
        queue: deque[int] = deque()
        self.subs[node].append((queue, topic, round(cost_s * NS), out))
        self.readers.setdefault(topic, []).append((node, queue, depth))
        for counts in (self.published, self.taken, self.dropped):
            counts.setdefault(topic, 0)

    def start(self) -> None:
        for name in self.wake:
            timers = self.timers[name]
            if not self.subs[name] and len(timers) == 1 and not timers[0][1]:
                self.env.process(self._publish_every(timers[0][3], timers[0][2]))
                continue
            for state in timers:
                self.env.process(self._tick(name, state))
            self.env.process(self._spin(name))

    def counts(self) -> dict[str, Counts]:
        return {topic: Counts(self.published[topic], self.taken.get(topic, 0), self.dropped.get(topic, 0))
                for topic in sorted(self.published)}

    def _publish(self, topic: str) -> None:
        self.published[topic] += 1
        wake = self.wake
        for node, queue, depth in self.readers.get(topic, ()):
            if len(queue) >= depth:
                queue.popleft()
                self.dropped[topic] += 1
            queue.append(1)
            event = wake[node]
            if event is not None:
                wake[node] = None
                event.succeed()

    def _publish_every(self, period: int, topic: str) -> Generator[simpy.Event, None, None]:
        timeout = self.env.timeout
        while True:
            yield timeout(period)
            self._publish(topic)

    def _tick(self, node: str, state: list[Any]) -> Generator[simpy.Event, None, None]:
        env, wake, period = self.env, self.wake, state[3]
        while True:
            yield env.timeout(period)
            state[0] = True
            event = wake[node]
            if event is not None:
                wake[node] = None
                event.succeed()

    def _spin(self, node: str) -> Generator[simpy.Event, None, None]:
        env, wake, timers, subs = self.env, self.wake, self.timers[node], self.subs[node]
        taken = self.taken
        while True:
            ready_timers = [t for t in timers if t[0]]
            ready_subs = [s for s in subs if s[0]]
            if not ready_timers and not ready_subs:
                event = wake[node] = env.event()
                yield event
                continue
            for state in ready_timers:
                state[0] = False
                if state[1]:
                    yield env.timeout(state[1])
                self._publish(state[2])
            for queue, topic, cost, out in ready_subs:
                if queue:  # taken once per cycle, if still there
                    queue.popleft()
                    taken[topic] += 1
                    if cost:
                        yield env.timeout(cost)
                    if out is not None:
                        self._publish(out)


class TimerPlan(NamedTuple):
    node: str
    period_s: float
    out: str  # the topic it publishes on
    out_depth: int  # its publisher's KEEP_LAST depth; 5 is sensor data QoS
    cost_s: float = 0.0


class SubscriptionPlan(NamedTuple):
    node: str
    topic: str
    depth: int  # KEEP_LAST; 5 is sensor data QoS
    cost_s: float
    out: str | None = None  # the topic it publishes on, if any
    out_depth: int = 10


def humanoid_plan(detector_cost_s: float, balance_cost_s: float) -> list[TimerPlan | SubscriptionPlan]:
    """The humanoid scenario with its visualizer (scenarios/humanoid.py) as its callbacks, node by node in
    creation order: what baseline_humanoid and humanoid_engine_world build (the differential property test
    holds the model built from it to the scenario itself)."""
    viz = [SubscriptionPlan("visualizer", topic, 5, 0.001)
           for topic in ("/imu", "/joint_states", HUMANOID_IMAGE_TOPIC, "/detections", "/plan", "/cmd_vel")]
    return [
        TimerPlan("imu", 1 / 200, "/imu", 5),
        TimerPlan("joint_state_publisher", 1 / 100, "/joint_states", 5),
        TimerPlan("camera", 1 / 30, HUMANOID_IMAGE_TOPIC, 5),
        SubscriptionPlan("detector", HUMANOID_IMAGE_TOPIC, 5, detector_cost_s, "/detections"),
        SubscriptionPlan("planner", "/detections", 1, 0.0),
        TimerPlan("planner", 0.1, "/plan", 10, 0.02),
        SubscriptionPlan("balance_controller", "/imu", 5, balance_cost_s, "/cmd_vel"),
        SubscriptionPlan("balance_controller", "/joint_states", 5, 0.0002),
        *viz,
    ]


def baseline_humanoid(detector_cost_s: float, balance_cost_s: float) -> HandWrittenNodes:
    """The humanoid (humanoid_plan) hand-written on SimPy, built, not yet run."""
    model = HandWrittenNodes()
    for step in humanoid_plan(detector_cost_s, balance_cost_s):
        if step.node not in model.wake:
            model.node(step.node)
        if isinstance(step, TimerPlan):
            model.timer(step.node, step.period_s, step.out, step.cost_s)
        else:
            model.subscription(step.node, step.topic, step.depth, step.cost_s, step.out)
    model.start()
    return model


def humanoid_engine_world(detector_cost_s: float, balance_cost_s: float) -> Any:
    """The humanoid's graph (humanoid_plan) in graphsim with std_msgs/Empty for every message and no trace:
    graphsim's engine alone, doing what the hand-written model does (an Empty has no fields to copy)."""
    from graphsim.msgs.std_msgs import Empty
    from graphsim.qos import qos_profile_sensor_data
    from graphsim.world import World

    world = World()
    nodes: dict[str, Any] = {}
    msg = Empty()

    def publish_on(node: Any, topic: str, depth: int) -> Callable[..., None]:
        pub = node.create_publisher(Empty, topic, qos_profile_sensor_data if depth == 5 else depth)
        return lambda *_: pub.publish(msg)

    for step in humanoid_plan(detector_cost_s, balance_cost_s):
        node = nodes.get(step.node) or nodes.setdefault(step.node, world.create_node(step.node))
        if isinstance(step, TimerPlan):
            node.create_timer(step.period_s, publish_on(node, step.out, step.out_depth), cost=step.cost_s)
        else:
            callback = publish_on(node, step.out, step.out_depth) if step.out else (lambda _: None)
            qos = qos_profile_sensor_data if step.depth == 5 else step.depth
            node.create_subscription(Empty, step.topic, callback, qos, cost=step.cost_s)
    return world


def _humanoid_params() -> dict[str, Any]:
    from graphsim.tools.scenario import load_scenario

    return load_scenario("humanoid").resolve_params({**HUMANOID_IMAGE, "visualizer": "yes"})


def humanoid_world() -> Any:
    """The humanoid scenario at full size: a VGA camera, and a visualizer subscribing to everything."""
    from graphsim.observe.trace import Recorder
    from graphsim.tools.scenario import load_scenario
    from graphsim.world import World

    world = World(instruments=[Recorder()])
    load_scenario("humanoid").build(world, **_humanoid_params())
    return world


def topic_counts(world: Any) -> dict[str, Counts]:
    """Every topic's counts, by name, as HandWrittenNodes.counts() gives them."""
    return {name: Counts(t.published, t.taken, t.dropped) for name, t in sorted(world.statistics().topics.items())}


def bench_humanoid(sim_s: float, repetitions: int = 3) -> dict[str, Any]:
    """The humanoid's real-time factor with its full trace, against the same graph hand-written on SimPy
    (baseline_humanoid), and graphsim's engine alone on that graph (humanoid_engine_world), interleaved as
    the pipeline is; all three must agree on every topic's counts."""
    params = _humanoid_params()
    costs = params["detector_cost_s"], params["balance_cost_s"]
    until = round(sim_s * NS)
    walls: dict[str, list[float]] = {"baseline": [], "graphsim": [], "engine": []}
    for _ in range(repetitions):
        model = baseline_humanoid(*costs)
        walls["baseline"].append(timed(model.env.run, until=until))
        expected = model.counts()
        for side, world in (("graphsim", humanoid_world()), ("engine", humanoid_engine_world(*costs))):
            walls[side].append(timed(world.run, until=sim_s))
            counts = topic_counts(world)
            world.close()
            if counts != expected:
                raise BenchError(f"graphsim and the SimPy baseline disagree on the humanoid ({side} run): "
                                 f"baseline {expected}, graphsim {counts}")
    base = walls["baseline"]
    return {"sim_s": sim_s, "repetitions": repetitions, "counts": {name: vars(c) for name, c in expected.items()},
            "wall_s": {name: spread(w) for name, w in walls.items()},
            "rtf": sim_s / statistics.median(walls["graphsim"]),
            "rtf_baseline": sim_s / statistics.median(base),
            "rtf_engine": sim_s / statistics.median(walls["engine"]),
            "ratio": spread([w / b for w, b in zip(walls["graphsim"], base, strict=True)]),
            "ratio_engine": spread([w / b for w, b in zip(walls["engine"], base, strict=True)])}


def _scenario_world(name: str) -> Callable[[], Any]:
    def build() -> Any:
        from graphsim.observe.trace import Recorder
        from graphsim.tools.scenario import load_scenario
        from graphsim.world import World

        scenario = load_scenario(name)
        world = World(instruments=[Recorder()])
        scenario.build(world, **scenario.resolve_params({}))
        return world
    return build


def real_time_factor(build: Callable[[], Any], sim_s: float, repetitions: int = 3) -> float:
    """Simulated seconds per wall second of world.run (full in-memory trace, as `graphsim run` keeps)."""
    walls = []
    for _ in range(repetitions):
        world = build()
        walls.append(timed(world.run, until=sim_s))
        world.close()
    return sim_s / statistics.median(walls)


def humanoid_copy_bound(sim_s: float, repetitions: int = 3) -> dict[str, Any]:
    """The real-time factor the humanoid could reach if graphsim cost nothing but the copies of camera
    frames its snapshots must make (ROS2-BEHAVIOUR A5: a reader gets what was published, never a shared
    buffer): one per published frame (rclpy serializes at publish), and one for each reader that reads a
    frame's pixels, when it first reads them. Counted in a run, then timed as copies of a frame's bytes
    alone: this machine's memory bandwidth sets it."""
    from array import array

    with _frame_copies_counted() as copies:
        world = humanoid_world()
        world.run(until=sim_s)
        world.close()
    frame = array("B", bytes(HUMANOID_IMAGE_BYTES))
    made = copies[0]

    def copy_all() -> None:
        for _ in range(made):
            frame[:]

    copy_s = min(timed(copy_all) for _ in range(repetitions))
    return {"image_copies": made, "image_bytes": HUMANOID_IMAGE_BYTES, "copy_s": copy_s,
            "rtf_bound": sim_s / copy_s if copy_s > 0 else float("inf")}


@contextmanager
def _frame_copies_counted() -> Iterator[list[int]]:
    """Count every copy of an Image's pixels while it lasts: snapshots (Image._copy) and a view's first
    read of `data`."""
    from graphsim.msgs import compile_copies
    from graphsim.msgs.sensor_msgs import Image

    count = [0]
    copy, lazy = compile_copies(Image)._copy, Image._lazy  # generated first, then wrapped
    bit, read = lazy["data"]

    def counted_copy(msg: Any) -> Any:
        count[0] += 1
        return copy(msg)

    def counted_read(data: Any) -> Any:
        count[0] += 1
        return read(data)

    Image._copy, Image._lazy = counted_copy, {**lazy, "data": (bit, counted_read)}  # type: ignore[assignment]
    try:
        yield count
    finally:
        Image._copy, Image._lazy = copy, lazy  # type: ignore[method-assign]


def bench_rtf(humanoid_s: float = 60.0) -> dict[str, Any]:
    from graphsim.tools.scenario import load_scenario

    rtf = {name: real_time_factor(_scenario_world(name), load_scenario(name).until, repetitions=5)
           for name in ("greeting", "fibonacci")}
    humanoid = bench_humanoid(humanoid_s)
    rtf["humanoid"] = humanoid["rtf"]
    return {"rtf": rtf, "humanoid_sim_s": humanoid_s, "humanoid": humanoid,
            "humanoid_copy_bound": humanoid_copy_bound(humanoid_s)}


# -- 6. start-up ------------------------------------------------------------------------------------
def bench_startup(repetitions: int = 5) -> dict[str, Any]:
    """`import graphsim` and `graphsim list` in fresh processes, with the modules' bytecode cached as an
    installed package has it (pip writes it at install; here in a private cache, PYTHONPYCACHEPREFIX, so
    nothing is written beside the sources and PYTHONDONTWRITEBYTECODE is honoured there); and the import
    again with graphsim's own modules compiled from source (the rest cached), as a first import pays."""
    code = "import time; t0 = time.perf_counter(); import graphsim; print(time.perf_counter() - t0)"
    with tempfile.TemporaryDirectory() as work:
        cached, uncached = os.path.join(work, "cached"), os.path.join(work, "uncached")
        env = {name: value for name, value in os.environ.items() if name != "PYTHONDONTWRITEBYTECODE"}
        warm = {**env, "PYTHONPYCACHEPREFIX": cached}
        _child(["-c", "import graphsim.tools.cli"], warm)  # fills the cache
        if os.path.isdir(cached):
            shutil.copytree(cached, uncached)
        else:  # the interpreter cached nothing (it may not be allowed to): both measures are uncached
            os.makedirs(uncached)
        shutil.rmtree(os.path.join(uncached, PACKAGE_DIR.lstrip(os.sep)), ignore_errors=True)
        imports = [float(_child(["-c", code], warm)) for _ in range(repetitions)]
        cold = [float(_child(["-B", "-c", code], {**env, "PYTHONPYCACHEPREFIX": uncached}))
                for _ in range(repetitions)]
        lists = []
        for _ in range(3):
            t0 = time.perf_counter()
            _child(["-m", "graphsim", "list"], warm)
            lists.append(time.perf_counter() - t0)
    return {"import_s": statistics.median(imports), "import_s_spread": spread(imports),
            "import_uncached_s": spread(cold), "list_s": statistics.median(lists)}


PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # graphsim's sources


def _child(args: list[str], env: dict[str, str] | None = None) -> str:
    done = subprocess.run([sys.executable, *args], capture_output=True, text=True, check=False, env=env)
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["no output"])[-1]
        raise BenchError(f"bench child process {' '.join(args)[:60]!r} failed: {last}")
    return done.stdout


def _child_json(code: str) -> dict[str, Any]:
    result: dict[str, Any] = json.loads(_child(["-c", code]).strip().splitlines()[-1])
    return result


# -- the whole bench -------------------------------------------------------------------------------
def build() -> str:
    """Which build runs: "pure Python" (the reference), or the modules compiled with mypyc (see setup.py)."""
    import importlib
    import importlib.machinery

    importlib.import_module("graphsim.world")  # and with it every module of the hot path
    native = tuple(importlib.machinery.EXTENSION_SUFFIXES)
    compiled = sorted(name.removeprefix("graphsim.") for name, module in list(sys.modules.items())
                      if name.startswith("graphsim.") and str(getattr(module, "__file__", "")).endswith(native))
    return f"compiled with mypyc ({', '.join(compiled)})" if compiled else "pure Python"


def run_bench(*, quick: bool = False, progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Every section; `quick` shrinks the workloads (a smoke test, not numbers to quote)."""
    say = progress or (lambda _: None)
    report: dict[str, Any] = {
        "graphsim": __version__, "python": platform.python_version(), "simpy": simpy.__version__,
        "machine": f"{platform.machine()}, {os.cpu_count()} cores", "quick": quick, "targets": TARGETS,
        "build": build(),
    }
    say("pipeline: graphsim against the SimPy baseline")
    pipeline = bench_pipeline(3 if quick else 7, PipelineSpec(until_s=10.0) if quick else PipelineSpec())
    say("scale: chains and fan-outs")
    scale = bench_scale((10, 100, 1000) if quick else (10, 100, 1000, 10_000),
                        deliveries=20_000 if quick else 200_000)
    say("services and actions")
    services = bench_services(sim_s=2.0 if quick else 20.0)
    say("memory: a streamed trace, in a child process")
    memory = bench_memory(events=500_000 if quick else 10_000_000, repetitions=2 if quick else 3)
    say("memory growth: a long stats-only run, traced")
    growth = bench_memory_growth(*((10.0, 100.0) if quick else (100.0, 1000.0)))
    say("real-time factors")
    rtf = bench_rtf(humanoid_s=5.0 if quick else 60.0)
    say("start-up")
    startup = bench_startup(repetitions=3 if quick else 5)
    report.update(
        ratio_stats=pipeline["ratio_stats"]["median"], ratio_full_trace=pipeline["ratio_full_trace"]["median"],
        ratio_stats_spread=pipeline["ratio_stats"], ratio_full_trace_spread=pipeline["ratio_full_trace"],
        scale_flatness=max(scale["flatness"].values()), scale_growth_vs_baseline=scale["scale_growth_vs_baseline"],
        scale_growth_vs_baseline_spread=scale["scale_growth_vs_baseline_spread"],
        trace_stream_us_per_event=memory["us_per_event_spread"]["median"],
        trace_stream_us_per_event_spread=memory["us_per_event_spread"],
        rtf=rtf["rtf"], rtf_humanoid=rtf["rtf"]["humanoid"], peak_rss_mb=memory["peak_rss_mb"],
        rtf_humanoid_copy_bound=rtf["humanoid_copy_bound"]["rtf_bound"], humanoid_copies=rtf["humanoid_copy_bound"],
        rtf_humanoid_baseline=rtf["humanoid"]["rtf_baseline"], ratio_humanoid=rtf["humanoid"]["ratio"]["median"],
        ratio_humanoid_spread=rtf["humanoid"]["ratio"], humanoid=rtf["humanoid"],
        rtf_humanoid_engine=rtf["humanoid"]["rtf_engine"],
        ratio_humanoid_engine=rtf["humanoid"]["ratio_engine"]["median"],
        ratio_humanoid_engine_spread=rtf["humanoid"]["ratio_engine"],
        import_s=startup["import_s"], import_s_spread=startup["import_s_spread"],
        memory_growth_mb=growth["memory_growth_mb"],
        round_trips_per_s=services["round_trips_per_s"],
        goals_per_s=services["goals_per_s"],
        pipeline=pipeline, scale=scale, services=services, memory=memory, startup=startup, growth=growth,
    )
    measured = {name: report.get(f"{name}_spread", report[name]) for name in TARGETS}
    report["meets_targets"] = {name: target_met(name, value) for name, value in measured.items()}
    return report


def format_report(r: dict[str, Any]) -> str:
    """The report as the table the README quotes."""
    p, sc, sv, m, st, g = r["pipeline"], r["scale"], r["services"], r["memory"], r["startup"], r["growth"]
    ok = r["meets_targets"]

    def mark(name: str) -> str:
        direction, bound = TARGETS[name]
        return f"target {direction} {bound:g}: {'met' if ok[name] else 'MISSED'}"

    def three(d: dict[str, float], fmt: str = "5.2f") -> str:
        return f"min {d['min']:{fmt}} median {d['median']:{fmt}} max {d['max']:{fmt}} (spread {d['spread']:.0%})"

    lines = [
        f"graphsim {r['graphsim']} bench{' (quick)' if r['quick'] else ''}: Python {r['python']}, "
        f"simpy {r['simpy']}, {r['machine']}; {r.get('build', 'pure Python')}",
        "",
        f"pipeline ({p['spec']['rate_hz']:g} Hz -> {p['spec']['subscribers']} subscribers, depth "
        f"{p['spec']['depth']}, {p['spec']['cost_s'] * 1000:g} ms callbacks, {p['spec']['until_s']:g} s; "
        f"{p['repetitions']} interleaved repetitions; each side timed with a full GC before and none during)",
        f"  counts (all three agree)   published {p['counts']['published']}, taken "
        f"{p['counts']['taken']}, dropped {p['counts']['dropped']}",
        f"  SimPy baseline (s)         {three(p['wall_s']['baseline'], '6.3f')}",
        f"  graphsim, stats only (s)   {three(p['wall_s']['stats'], '6.3f')}",
        f"  graphsim, full trace (s)   {three(p['wall_s']['full_trace'], '6.3f')}   ({p['trace_events']} events)",
        f"  ratio_stats                {three(p['ratio_stats'])}   {mark('ratio_stats')}",
        f"  ratio_full_trace           {three(p['ratio_full_trace'])}   {mark('ratio_full_trace')}",
        "",
        "scale (same work per node; microseconds of wall time per taken message)",
        "  nodes        " + "".join(f"{n:>9}" for n in sc["sizes"]) + "   flatness",
    ]
    for kind, per in sc["s_per_taken"].items():
        lines.append(f"  {kind:<12} " + "".join(f"{per[str(n)] * 1e6:9.2f}" for n in sc["sizes"])
                     + f"   {sc['flatness'][kind]:5.2f}")
    for kind, per in sc["simpy_s_per_taken"].items():
        lines.append(f"  {kind + ' SimPy':<12} " + "".join(f"{per[str(n)] * 1e6:9.2f}" for n in sc["sizes"])
                     + f"   {sc['simpy_flatness'][kind]:5.2f}   (hand-written, for reference)")
    growth = sc["growth_vs_baseline"]
    lines += [
        f"  growth {sc['sizes'][0]} -> {sc['sizes'][-1]} nodes, graphsim / SimPy: "
        + ", ".join(f"{kind} {v:.2f}" for kind, v in growth.items())
        + f";  scale_growth_vs_baseline {r['scale_growth_vs_baseline']:.2f}",
        f"  per run segment, the worse kind: {three(r['scale_growth_vs_baseline_spread'])}   "
        f"{mark('scale_growth_vs_baseline')}",
        "",
        f"services and actions ({sv['sim_s']:g} simulated s each)",
        f"  service round trips        {sv['round_trips_per_s']:10.0f} per wall second",
        f"  action goals               {sv['goals_per_s']:10.0f} per wall second",
        "",
        f"memory: {m['events']} events streamed to a file ({m['file_mb']:.0f} MB, {m['sim_s']:g} simulated s, "
        f"{m['wall_s']:.1f} s wall), {len(m['us_per_event'])} times, each in a fresh process",
        f"  peak RSS {m['peak_rss_mb']:.0f} MB (after import {m['start_rss_mb']:.0f} MB)   {mark('peak_rss_mb')}",
        f"  trace_stream_us_per_event  {three(m['us_per_event_spread'])}   {mark('trace_stream_us_per_event')}",
        f"memory growth: the pipeline, stats only, from {g['start_s']:g} to {g['end_s']:g} simulated s (tracemalloc)",
        f"  {g['traced_mb_at_start']:.2f} MB -> {g['traced_mb_at_end']:.2f} MB: memory_growth_mb "
        f"{r['memory_growth_mb']:.3f}   {mark('memory_growth_mb')}",
        "",
        "real-time factor (simulated s per wall s, full trace)",
        *(f"  {name:<26} {factor:12.0f}" for name, factor in r["rtf"].items()),
        f"  rtf_humanoid {r['rtf_humanoid']:.0f}   {mark('rtf_humanoid')}",
        f"  the same graph hand-written on SimPy (ints for messages, no trace; counts agree): "
        f"rtf_humanoid_baseline {r['rtf_humanoid_baseline']:.0f}",
        f"  ratio_humanoid (graphsim / the model, {r['humanoid']['repetitions']} interleaved repetitions) "
        f"{three(r['ratio_humanoid_spread'])}",
        f"  graphsim's engine alone on that graph (Empty messages, no trace): rtf_humanoid_engine "
        f"{r['rtf_humanoid_engine']:.0f}, ratio_humanoid_engine {three(r['ratio_humanoid_engine_spread'])}",
        f"  its bound: {r['humanoid_copies']['image_copies']} copies of a {r['humanoid_copies']['image_bytes']:,}-byte "
        "frame (one per publish, one per reader that reads its pixels) alone take "
        f"{r['humanoid_copies']['copy_s'] * 1000:.1f} ms, "
        f"rtf_humanoid_copy_bound {r['rtf_humanoid_copy_bound']:.0f}",
        "",
        "start-up, in fresh processes, the bytecode cached (as installed):",
        f"  import graphsim (s)  {three(st['import_s_spread'], '6.3f')}   {mark('import_s')}",
        f"  graphsim's modules compiled from source (s) {three(st['import_uncached_s'], '6.3f')}",
        f"  graphsim list {st['list_s']:.3f} s (the whole process)",
    ]
    return "\n".join(lines)


__all__ = [
    "TARGETS",
    "BenchError",
    "Counts",
    "HandWritten",
    "HandWrittenNodes",
    "PipelineSpec",
    "SubscriptionPlan",
    "TimerPlan",
    "baseline_humanoid",
    "baseline_model",
    "baseline_pipeline",
    "baseline_scale",
    "bench_humanoid",
    "bench_memory",
    "bench_memory_growth",
    "bench_pipeline",
    "bench_rtf",
    "bench_scale",
    "bench_services",
    "bench_startup",
    "format_report",
    "graphsim_pipeline",
    "humanoid_copy_bound",
    "humanoid_engine_world",
    "humanoid_plan",
    "humanoid_world",
    "peak_rss_mb",
    "run_bench",
    "spread",
    "stream_events",
    "target_met",
    "timed",
    "timed_baseline",
    "topic_counts",
]
