"""Two terminals, two ROS_DOMAIN_IDs: a talker and a listener that never find each other."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.msgs.std_msgs import String
from graphsim.tools.scenario import Param, ScenarioResult
from graphsim.world import MAX_DOMAIN_ID

description = ("Wrong ROS domain: a talker and a listener with different ROS_DOMAIN_IDs never discover each "
               "other; nothing warns, the listener just hears nothing.")
params = {
    "talker_domain": Param(0, "the talker's ROS_DOMAIN_ID", minimum=0, maximum=MAX_DOMAIN_ID),
    "listener_domain": Param(1, "the listener's ROS_DOMAIN_ID", minimum=0, maximum=MAX_DOMAIN_ID),
    "rate_hz": Param(2.0, "talker rate", minimum=0.01, maximum=100_000),
}
until = 5.0


def build(world: World, *, talker_domain: int, listener_domain: int, rate_hz: float) -> dict[str, Any]:
    talker = world.create_node("talker", domain_id=talker_domain)
    pub = talker.create_publisher(String, "chatter", 10)
    talker.create_timer(1.0 / rate_hz, lambda: pub.publish(String(data="Hello World")))
    listener = world.create_node("listener", domain_id=listener_domain)
    heard: list[str] = []
    listener.create_subscription(String, "chatter", lambda m: heard.append(m.data), 10)
    return {"talker": talker, "listener": listener, "heard": heard}


def check(result: ScenarioResult) -> dict[str, bool]:
    b = result.built
    topic = result.statistics.topics["/chatter"]
    if result.params["talker_domain"] == result.params["listener_domain"]:
        return {"one domain: every message arrives": len(b["heard"]) == topic.published > 0}
    warned = [r for r in result.world.logs if r.severity.name in ("WARN", "ERROR")]
    return {
        "the listener hears nothing": not b["heard"] and topic.taken == 0,
        "neither side is warned (unlike a QoS mismatch)": not warned,
        "each sees no one on /chatter: count_publishers and count_subscribers are 0":
            b["listener"].count_publishers("/chatter") == 0 and b["talker"].count_subscribers("/chatter") == 0,
        "and not the other node: get_node_names lists its own domain's":
            b["listener"].get_node_names() == ["listener"] and b["talker"].get_node_names() == ["talker"],
        "every publish is traced as a no_subscribers drop (nothing lost silently)":
            topic.dropped_by_reason.get("no_subscribers", 0) == topic.published > 0,
    }


def explain(result: ScenarioResult) -> list[str]:
    p = result.params
    if p["talker_domain"] == p["listener_domain"]:
        return []
    return [f"the talker is in ROS domain {p['talker_domain']} and the listener in {p['listener_domain']}: DDS "
            "participants of two domains never discover each other, so ROS has no mismatch to warn about; "
            f"`ros2 node list` in either terminal shows only its own node. Give both the same ROS_DOMAIN_ID "
            f"(export ROS_DOMAIN_ID={p['talker_domain']}), or run `-p listener_domain={p['talker_domain']}`"]
