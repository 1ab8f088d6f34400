"""Bursty loss on a RELIABLE topic: retransmissions hide it, at the price of latency."""

from __future__ import annotations

from typing import Any

from graphsim import QoSProfile, World
from graphsim.faults import Faults
from graphsim.liveness import expect, progress
from graphsim.msgs.std_msgs import Int64
from graphsim.tools.scenario import Param, ScenarioResult
from scenarios._counting import counting_talker

description = ("Loss bursts (a Gilbert-Elliott channel) on a RELIABLE topic: every sample still arrives, in "
               "order, as long as the writer history holds it until it is resent; the cost is latency.")
params = {
    "p": Param(0.1, "chance per transmission that a good link turns bad", minimum=0.0, maximum=1.0),
    "r": Param(0.3, "chance per transmission that a bad link recovers", minimum=0.01, maximum=1.0),
    "depth": Param(50, "the writer's KEEP_LAST depth", minimum=1, maximum=10000),
    "rate_hz": Param(50.0, "publish rate", minimum=0.1, maximum=1000.0),
    "burst_from": Param(1.0, "when the lossy period starts (s)", minimum=0.0),
    "burst_s": Param(2.0, "how long it lasts (s)", minimum=0.001),
}
until = 4.0


def build(world: World, *, p: float, r: float, depth: int, rate_hz: float, burst_from: float,
          burst_s: float) -> dict[str, Any]:
    count = counting_talker(world, "talker", "telemetry", QoSProfile(depth=depth), rate_hz)
    heard: list[int] = []
    sub = world.create_node("ground").create_subscription(Int64, "telemetry", lambda m: heard.append(m.data),
                                                          QoSProfile(depth=1000))
    world.set_link(topic="/telemetry", latency=0.002)
    Faults.of(world).add(f"loss topic=/telemetry at={burst_from} for={burst_s} p={p} r={r}")
    after = expect(world, progress(lambda: sub.taken), after=burst_from + burst_s, within=0.5,
                   what="delivery goes on after the lossy period")
    return {"heard": heard, "count": count, "after": after}


def check(result: ScenarioResult) -> dict[str, bool]:
    heard = result.built["heard"]
    stats = result.statistics.subscriptions[0]
    depth, rate = int(result.params["depth"]), float(result.params["rate_hz"])
    lost = stats.dropped_by_reason.get("overwritten", 0)
    return {
        "what arrives arrives once, in order (B3)": heard == sorted(set(heard)),
        "a writer history of a second's samples or more loses nothing": depth < rate or lost == 0,
        "every sample is accounted for (sent = taken + dropped + queued + in flight)": stats.conserved,
        "delivery goes on after the lossy period (liveness)": result.built["after"].ok
        or not result.built["after"].decided,
    }


def explain(result: ScenarioResult) -> list[str]:
    stats = result.statistics.subscriptions[0]
    return [f"the link lost transmissions in bursts, yet {stats.taken} of {stats.sent} samples arrived: RELIABLE "
            f"resent each lost one (latency p99 {stats.latency_p99_ns / 1e6:.1f} ms against 2 ms on a clean link); "
            "a writer history too shallow for a burst would lose the oldest as overwritten",
            result.built["after"].line()]
