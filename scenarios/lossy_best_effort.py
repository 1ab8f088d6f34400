"""Bursty loss on a BEST_EFFORT topic: losses come in runs, at the channel's long-run rate."""

from __future__ import annotations

import itertools
from typing import Any

from graphsim import World, qos_profile_sensor_data
from graphsim.faults import Faults
from graphsim.liveness import expect, progress
from graphsim.msgs.std_msgs import Int64
from graphsim.tools.scenario import Param, ScenarioResult
from graphsim.transport.link import GilbertElliott
from scenarios._counting import counting_talker

description = ("Loss bursts (a Gilbert-Elliott channel) on a BEST_EFFORT sensor topic: lost samples are gone "
               "(link_loss), they come in runs rather than one by one, and the rate matches the channel's "
               "stationary loss p/(p+r).")
params = {
    "p": Param(0.05, "chance per transmission that a good link turns bad", minimum=0.0, maximum=1.0),
    "r": Param(0.25, "chance per transmission that a bad link recovers", minimum=0.01, maximum=1.0),
    "rate_hz": Param(200.0, "publish rate", minimum=0.1, maximum=10000.0),
    "burst_from": Param(1.0, "when the lossy period starts (s)", minimum=0.0),
    "burst_s": Param(20.0, "how long it lasts (s)", minimum=0.001),
}
until = 22.0


def build(world: World, *, p: float, r: float, rate_hz: float, burst_from: float, burst_s: float) -> dict[str, Any]:
    counting_talker(world, "imu", "imu", qos_profile_sensor_data, rate_hz)
    heard: list[int] = []
    sub = world.create_node("estimator").create_subscription(Int64, "imu", lambda m: heard.append(m.data),
                                                             qos_profile_sensor_data)
    Faults.of(world).add(f"loss topic=/imu at={burst_from} for={burst_s} p={p} r={r}")
    after = expect(world, progress(lambda: sub.taken), after=burst_from + burst_s, within=0.1,
                   what="delivery goes on after the lossy period")
    return {"heard": heard, "after": after}


def _lost_runs(heard: list[int]) -> list[int]:
    return [b - a - 1 for a, b in itertools.pairwise(heard) if b - a > 1]


def check(result: ScenarioResult) -> dict[str, bool]:
    p, r = float(result.params["p"]), float(result.params["r"])
    stats = result.statistics.subscriptions[0]
    lost = stats.dropped_by_reason.get("link_loss", 0)
    rate = float(result.params["rate_hz"])
    in_burst = min(float(result.params["burst_s"]), max(0.0, result.until - float(result.params["burst_from"])))
    exposed = max(1, round(in_burst * rate))
    expected = GilbertElliott(p=p, r=r).mean_loss
    # The loss count over n correlated transmissions: its spread grows with the mean burst length 1/r.
    spread = 4 * (expected * (1 - expected) * (2 / r) / exposed) ** 0.5 + 0.01
    runs = _lost_runs(result.built["heard"])
    return {
        "lost samples are traced as link_loss, nothing else": stats.dropped == lost,
        "the loss rate is the channel's p/(p+r), within sampling error": abs(lost / exposed - expected) <= spread,
        "losses come in bursts (mean run > 1)": not runs or p == 0 or sum(runs) / len(runs) > 1.0,
        "delivery goes on after the lossy period (liveness)": result.built["after"].ok
        or not result.built["after"].decided,
    }


def explain(result: ScenarioResult) -> list[str]:
    stats = result.statistics.subscriptions[0]
    runs = _lost_runs(result.built["heard"])
    mean_run = sum(runs) / len(runs) if runs else 0.0
    p, r = float(result.params["p"]), float(result.params["r"])
    return [f"{stats.dropped_by_reason.get('link_loss', 0)} samples were lost on the link, in {len(runs)} runs of "
            f"{mean_run:.1f} on average (a Gilbert-Elliott channel stays bad for 1/r = {1 / r:.1f} transmissions); "
            f"its long-run loss is p/(p+r) = {GilbertElliott(p=p, r=r).mean_loss:.3f}; BEST_EFFORT never resends",
            result.built["after"].line()]
