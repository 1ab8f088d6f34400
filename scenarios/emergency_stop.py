"""An emergency stop under load: how late, and whether at all, over a lossy link."""

from __future__ import annotations

from typing import Any

from graphsim import QoSProfile, ReliabilityPolicy, World
from graphsim.msgs.geometry_msgs import Twist
from graphsim.msgs.std_msgs import Bool
from graphsim.tools.scenario import Param, ScenarioResult

description = ("Emergency stop: stop commands reach a controller busy with 100 Hz velocity commands; BEST_EFFORT "
               "may lose one on a lossy link, RELIABLE delivers every stop, a little later when it is resent.")
params = {
    "reliability": Param("reliable", "the stop topic's reliability", choices=("reliable", "best_effort")),
    "loss": Param(0.3, "chance that one transmission of a stop is lost", minimum=0.0, maximum=0.9),
    "load_cost_s": Param(0.008, "seconds each velocity callback takes", minimum=0.0, maximum=0.009),
}
until = 10.0
STOPS_AT = (1.0025, 2.0025, 3.0025, 4.0025, 5.0025, 6.0025, 7.0025, 8.0025)
LINK_LATENCY = 0.002


def build(world: World, *, reliability: str, loss: float, load_cost_s: float) -> dict[str, Any]:
    rel = ReliabilityPolicy.RELIABLE if reliability == "reliable" else ReliabilityPolicy.BEST_EFFORT
    teleop = world.create_node("teleop")
    cmd = teleop.create_publisher(Twist, "cmd_vel", 10)
    teleop.create_timer(0.01, lambda: cmd.publish(Twist()))
    safety = world.create_node("safety_button")
    stop = safety.create_publisher(Bool, "e_stop", QoSProfile(depth=10, reliability=rel))
    sent: list[float] = []

    def press() -> None:
        sent.append(world.now)
        stop.publish(Bool(data=True))

    for t in STOPS_AT:
        world.call_at(t, press)
    controller = world.create_node("base_controller")
    controller.create_subscription(Twist, "cmd_vel", lambda m: None, 10, cost=load_cost_s)
    stopped: list[float] = []
    controller.create_subscription(Bool, "e_stop", lambda m: stopped.append(world.now),
                                   QoSProfile(depth=10, reliability=rel))
    world.set_link(topic="/e_stop", latency=LINK_LATENCY, loss=loss)
    return {"sent": sent, "stopped": stopped, "cost": load_cost_s}


def check(result: ScenarioResult) -> dict[str, bool]:
    b = result.built
    sub = result.statistics.subscription("/base_controller", "/e_stop")
    lost = sub.dropped_by_reason.get("link_loss", 0)
    first_try = LINK_LATENCY + b["cost"] + 1e-9  # the link, then at most one velocity callback ahead of it
    if result.params["reliability"] == "reliable":
        delays = [t - s for s, t in zip(b["sent"], b["stopped"], strict=True)] if len(b["stopped"]) == len(
            b["sent"]) else []
        resend = 2 * LINK_LATENCY  # the link model's default retransmission timeout
        return {
            "every stop arrives": len(b["stopped"]) == len(STOPS_AT) and lost == 0,
            "each within the link, one callback and a few resend timeouts":
                all(d <= first_try + 10 * resend for d in delays),
        }
    return {
        "every stop that is not lost on the link arrives, and the losses are traced":
            len(b["stopped"]) + lost == len(STOPS_AT),
        "a stop that arrives waits at most the link and one velocity callback": all(
            t - s <= first_try for s, t in _pairs(b["sent"], b["stopped"])),
    }


def _pairs(sent: list[float], stopped: list[float]) -> list[tuple[float, float]]:
    """Each arrival with the press it answers: the latest press before it."""
    return [(max(s for s in sent if s <= t), t) for t in stopped]


def explain(result: ScenarioResult) -> list[str]:
    b = result.built
    delays = [t - s for s, t in _pairs(b["sent"], b["stopped"])]
    worst = max(delays, default=0.0)
    return [f"{len(b['stopped'])} of {len(STOPS_AT)} stops arrived ({result.params['reliability']}); the slowest "
            f"took {worst * 1000:.1f} ms. A safety command wants RELIABLE: a lost BEST_EFFORT stop is never resent."]
