"""Self-Assessment Q5: the queue size trades drops for staleness."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.msgs.std_msgs import Int32
from graphsim.tools.scenario import Param, ScenarioResult

description = "Queue size: depths 1, 10 and 100 side by side; a deeper queue drops less but hands on older data."
params = {
    "rate_hz": Param(20.0, "publisher rate", minimum=0.1, maximum=10_000),
    "cost_s": Param(0.1, "seconds each subscriber callback takes", minimum=0.0),
}
until = 10.0
DEPTHS = (1, 10, 100)


def build(world: World, *, rate_hz: float, cost_s: float) -> dict[str, Any]:
    camera = world.create_node("camera")
    pubs = {d: camera.create_publisher(Int32, f"frames_depth_{d}", d) for d in DEPTHS}
    count = 0

    def tick() -> None:
        nonlocal count
        count += 1
        for pub in pubs.values():
            pub.publish(Int32(data=count))

    camera.create_timer(1.0 / rate_hz, tick)
    for d in DEPTHS:  # one node each: their own executors, so they do not wait for one another
        node = world.create_node(f"viewer_depth_{d}")
        node.create_subscription(Int32, f"frames_depth_{d}", lambda m: None, d, cost=cost_s)
    return {}


def check(result: ScenarioResult) -> dict[str, bool]:
    subs = [result.statistics.subscription(f"/viewer_depth_{d}", f"/frames_depth_{d}") for d in DEPTHS]
    drops = [s.dropped for s in subs]
    staleness = [s.latency_p50_ns or 0 for s in subs]
    too_slow = float(result.params["cost_s"]) > 1.0 / float(result.params["rate_hz"])
    older = staleness[0] < staleness[1] < staleness[2] if too_slow else staleness[0] == staleness[2]
    return {
        "a deeper queue drops fewer messages": drops[0] >= drops[1] >= drops[2],
        "a deeper queue hands on older data when the subscriber is too slow (else all are fresh)": older,
        "no queue holds more than its depth": all(s.high_water <= d for s, d in zip(subs, DEPTHS, strict=True)),
        "conservation holds for every subscriber": all(s.conserved for s in subs),
    }


def explain(result: ScenarioResult) -> list[str]:
    lines = []
    for d in DEPTHS:
        s = result.statistics.subscription(f"/viewer_depth_{d}", f"/frames_depth_{d}")
        lines.append(f"depth {d:>3}: dropped {s.dropped:>3}, taken {s.taken:>3}, median age when taken "
                     f"{(s.latency_p50_ns or 0) / 1e9:.2f} s")
    lines.append("A slow subscriber cannot keep up at any depth; the depth only chooses between losing old "
                 "messages (small) and working on stale ones (large).")
    return lines
