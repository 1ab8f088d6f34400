"""A BEST_EFFORT publisher and a RELIABLE subscription: they never connect."""

from __future__ import annotations

from typing import Any

from graphsim import QoSProfile, ReliabilityPolicy, World, check_compatibility
from graphsim.msgs.std_msgs import String
from graphsim.tools.scenario import Param, ScenarioResult

description = "QoS mismatch is silent but for a warning: a best-effort publisher never reaches a reliable subscriber."
_REL = {"best_effort": ReliabilityPolicy.BEST_EFFORT, "reliable": ReliabilityPolicy.RELIABLE}
params = {
    "pub_reliability": Param("best_effort", "publisher reliability", choices=tuple(_REL)),
    "sub_reliability": Param("reliable", "subscription reliability", choices=tuple(_REL)),
    "rate_hz": Param(10.0, "publisher rate", minimum=0.01, maximum=100_000),
}
until = 3.0


def build(world: World, *, pub_reliability: str, sub_reliability: str, rate_hz: float) -> dict[str, Any]:
    sensor = world.create_node("sensor")
    pub = sensor.create_publisher(String, "scan", QoSProfile(depth=5, reliability=_REL[pub_reliability]))
    sensor.create_timer(1.0 / rate_hz, lambda: pub.publish(String(data="ranges")))
    mapper = world.create_node("mapper")
    got: list[str] = []
    sub = mapper.create_subscription(String, "scan", lambda m: got.append(m.data),
                                     QoSProfile(depth=5, reliability=_REL[sub_reliability]))
    return {"publisher": pub, "subscription": sub, "got": got, "mapper": mapper}


def check(result: ScenarioResult) -> dict[str, bool]:
    b = result.built
    compatible = check_compatibility(b["publisher"].qos_profile, b["subscription"].qos_profile).compatible
    topic = result.statistics.topics["/scan"]
    warns = [r.text for r in result.world.logs if r.severity.name == "WARN"]
    sub_warned = any(w.startswith("New publisher discovered on topic 'scan', offering incompatible QoS")
                     for w in warns)
    pub_warned = any(w.startswith("New subscription discovered on topic 'scan', requesting incompatible QoS")
                     for w in warns)
    if compatible:
        return {
            "compatible QoS connects and messages flow": topic.taken == topic.published > 0,
            "no incompatibility warning": not (sub_warned or pub_warned),
        }
    return {
        "nothing is received": topic.taken == 0 and not b["got"],
        "both sides log rclpy's incompatible-QoS warning": sub_warned and pub_warned,
        "get_subscription_count counts only compatible matches (0), count_subscribers all (1)":
            b["publisher"].get_subscription_count() == 0 and b["mapper"].count_subscribers("/scan") == 1,
        "every publish is traced as an incompatible_qos drop":
            topic.dropped_by_reason.get("incompatible_qos", 0) == topic.published > 0,
    }
