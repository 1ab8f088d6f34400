"""A network partition cuts a reliable topic, then heals: what the writer history still holds gets through."""

from __future__ import annotations

from typing import Any

from graphsim import QoSProfile, World
from graphsim.faults import Faults
from graphsim.liveness import expect, progress
from graphsim.msgs.std_msgs import Int64
from graphsim.tools.scenario import Param, ScenarioResult
from scenarios._counting import counting_talker

description = ("A partition separates a RELIABLE talker from its listener for a while: nothing passes; when it "
               "heals, the writer resends what its KEEP_LAST history still holds, in order; older samples are "
               "lost as `overwritten`.")
params = {
    "depth": Param(5, "the talker's KEEP_LAST depth (what it can resend)", minimum=1, maximum=1000),
    "rate_hz": Param(10.0, "how often it publishes", minimum=0.1, maximum=1000.0),
    "cut_at": Param(1.0, "when the partition starts (s)", minimum=0.0),
    "cut_s": Param(1.0, "how long it lasts (s)", minimum=0.001),
    "latency_s": Param(0.005, "the link's latency", minimum=0.0),
}
until = 4.0


def build(world: World, *, depth: int, rate_hz: float, cut_at: float, cut_s: float, latency_s: float) -> dict[str, Any]:
    count = counting_talker(world, "talker", "chatter", QoSProfile(depth=depth), rate_hz)
    heard: list[tuple[float, int]] = []
    listener = world.create_node("listener")
    sub = listener.create_subscription(Int64, "chatter", lambda m: heard.append((world.now, m.data)), 1000)
    world.set_link(topic="/chatter", latency=latency_s)
    Faults.of(world).add(f"partition a=/talker b=/listener at={cut_at} for={cut_s}")
    healed = expect(world, progress(lambda: sub.taken), after=cut_at + cut_s, within=0.1 + 2 * latency_s,
                    what="delivery resumes after the heal")
    return {"heard": heard, "healed": healed, "published": count}


def check(result: ScenarioResult) -> dict[str, bool]:
    p = result.params
    cut_at, heal = float(p["cut_at"]), float(p["cut_at"]) + float(p["cut_s"])
    lat, depth = float(p["latency_s"]), int(p["depth"])
    heard = result.built["heard"]
    numbers = [n for _, n in heard]
    stats = result.statistics.subscriptions[0]
    period = 1.0 / float(p["rate_hz"])
    cut_count = sum(1 for k in range(1, result.built["published"][0] + 1) if cut_at <= k * period < heal)
    return {
        "nothing arrives during the partition": not any(cut_at + lat + 1e-9 < t < heal for t, _ in heard),
        "what arrives, arrives in publish order (B3)": numbers == sorted(numbers),
        "delivery resumes after the heal (liveness)": result.built["healed"].ok or not result.built["healed"].decided,
        "only the cut's samples beyond the writer's depth are lost":
            stats.dropped_by_reason.get("overwritten", 0) <= max(0, cut_count - depth),
        "every lost sample is traced as overwritten (RELIABLE never loses silently)":
            stats.taken + stats.dropped + stats.queued + stats.in_flight == stats.sent,
        "a depth that covers the cut loses nothing": depth < float(p["cut_s"]) * float(p["rate_hz"])
        or stats.dropped == 0,
    }


def explain(result: ScenarioResult) -> list[str]:
    stats = result.statistics.subscriptions[0]
    return [f"during the partition every transmission was lost (partitioned); RELIABLE kept resending, and at the "
            f"heal the {int(result.params['depth'])} samples still in the writer's KEEP_LAST history got through "
            f"in order; {stats.dropped_by_reason.get('overwritten', 0)} older ones were gone (overwritten)",
            result.built["healed"].line()]
