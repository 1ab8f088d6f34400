"""A 10 Hz publisher and a subscriber whose callback costs more than the period."""

from __future__ import annotations

from typing import Any

from graphsim import HistoryPolicy, QoSProfile, World
from graphsim.msgs.std_msgs import String
from graphsim.theory import dd1k
from graphsim.tools.scenario import Param, ScenarioResult

description = "A subscriber slower than its publisher: KEEP_LAST drops the oldest, KEEP_ALL backs up instead."
params = {
    "depth": Param(10, "reader history depth (KEEP_LAST)", minimum=1),
    "rate_hz": Param(10.0, "publisher rate", minimum=0.01, maximum=100_000),
    "cost_s": Param(0.25, "seconds each subscriber callback takes", minimum=0.0),
    "history": Param("keep_last", "reader history policy", choices=("keep_last", "keep_all")),
}
until = 10.0


def build(world: World, *, depth: int, rate_hz: float, cost_s: float, history: str) -> dict[str, Any]:
    talker = world.create_node("talker")
    pub = talker.create_publisher(String, "chatter", QoSProfile(depth=depth))
    count = 0

    def tick() -> None:
        nonlocal count
        count += 1
        pub.publish(String(data=f"msg {count}"))

    talker.create_timer(1.0 / rate_hz, tick)
    listener = world.create_node("listener")
    qos = (QoSProfile(depth=depth) if history == "keep_last"
           else QoSProfile(history=HistoryPolicy.KEEP_ALL))
    seen: list[int] = []
    listener.create_subscription(String, "chatter", lambda m: seen.append(int(m.data.split()[1])), qos, cost=cost_s)
    return {"seen": seen}


def check(result: ScenarioResult) -> dict[str, bool]:
    p = result.params
    sub = result.statistics.subscription("/listener", "/chatter")
    seen = result.built["seen"]
    period = 1.0 / float(p["rate_hz"])
    cost = float(p["cost_s"])
    # How far the publisher gets ahead: messages sent minus callbacks the subscriber can run.
    capacity = result.until / cost if cost else float("inf")
    backlog = sub.sent - capacity
    keep_last = p["history"] == "keep_last"
    clearly_slow = cost > period and backlog > int(p["depth"]) + 2
    return {
        "the queue never holds more than its depth (KEEP_LAST)": (not keep_last) or sub.high_water <= int(p["depth"]),
        "drops happen exactly when the subscriber is too slow for its KEEP_LAST depth":
            (sub.dropped > 0) == (keep_last and clearly_slow) if (clearly_slow or cost <= period) else True,
        "KEEP_ALL + RELIABLE never drops (it backs up)": keep_last or sub.dropped == 0,
        "the subscriber takes messages in publish order": seen == sorted(seen),
        "conservation: sent = taken + dropped + queued + in flight": sub.conserved,
    }


def explain(result: ScenarioResult) -> list[str]:
    sub = result.statistics.subscription("/listener", "/chatter")
    period = 1.0 / float(result.params["rate_hz"])
    cost = float(result.params["cost_s"])
    if cost <= period:
        return [f"the callback ({cost:g} s) keeps up with a message every {period:g} s, so the queue stays short"]
    if result.params["history"] == "keep_all":
        return [f"with KEEP_ALL the subscriber fell behind: p99 latency {(sub.latency_p99_ns or 0) / 1e9:.2f} s "
                f"and {sub.queued + sub.in_flight} messages still waiting at the end"]
    depth = int(result.params["depth"])
    theory = dd1k(arrival_hz=1.0 / period, service_hz=1.0 / cost, capacity=depth + 1)
    measured = sub.dropped / sub.sent if sub.sent else 0.0
    return [f"theory beside measurement (D/D/1/K, K = depth + 1 = {depth + 1}): in the long run a fraction "
            f"1 - mu/lambda = {theory.drop:.0%} is dropped (measured {measured:.0%} over {result.until:g} s, the "
            f"start's empty queue included) and a taken message waited depth/lambda = {theory.latency_s:.2f} s "
            f"(measured p50 {(sub.latency_p50_ns or 0) / 1e9:.2f} s)"]
