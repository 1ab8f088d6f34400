"""Self-Assessment Q2: what happens when a publisher has no subscribers?"""

from __future__ import annotations

from typing import Any

from graphsim import DurabilityPolicy, QoSProfile, World
from graphsim.msgs.std_msgs import String
from graphsim.tools.scenario import Param, ScenarioResult

description = ("Publishing with nobody listening: no error; a VOLATILE message is simply gone, a TRANSIENT_LOCAL "
               "publisher keeps its last ones for late joiners.")
params = {
    "rate_hz": Param(2.0, "publisher rate", minimum=0.01, maximum=100_000),
    "durability": Param("volatile", "publisher durability", choices=("volatile", "transient_local")),
}
until = 5.0


def build(world: World, *, rate_hz: float, durability: str) -> dict[str, Any]:
    node = world.create_node("lonely_publisher")
    dur = DurabilityPolicy.VOLATILE if durability == "volatile" else DurabilityPolicy.TRANSIENT_LOCAL
    pub = node.create_publisher(String, "announcements", QoSProfile(depth=10, durability=dur))
    errors: list[BaseException] = []

    def tick() -> None:
        try:
            pub.publish(String(data="anyone there?"))
        except Exception as exc:  # the lesson: this never happens
            errors.append(exc)

    node.create_timer(1.0 / rate_hz, tick)
    return {"errors": errors, "publisher": pub}


def check(result: ScenarioResult) -> dict[str, bool]:
    topic = result.statistics.topics["/announcements"]
    volatile = result.params["durability"] == "volatile"
    kept = len(result.built["publisher"]._writer or ())
    return {
        "publish() returns without error": not result.built["errors"] and topic.published > 0,
        "nobody receives anything": topic.taken == 0,
        "every VOLATILE message is dropped as no_subscribers (traced, not silent)":
            topic.dropped_by_reason.get("no_subscribers", 0) == (topic.published if volatile else 0),
        "a TRANSIENT_LOCAL publisher keeps its last depth messages for late joiners":
            volatile or kept == min(10, topic.published),
    }


def explain(result: ScenarioResult) -> list[str]:
    if result.params["durability"] == "volatile":
        return []
    kept = len(result.built["publisher"]._writer or ())
    return [f"nobody received anything, yet nothing is lost: the TRANSIENT_LOCAL publisher holds its last {kept} "
            "messages, and a subscriber that joins later (TRANSIENT_LOCAL too) gets them at once (see late-joiner)"]
