"""A camera publishing to three consumers: one publish, three copies."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.msgs.sensor_msgs import Image
from graphsim.tools.scenario import Param, ScenarioResult

description = "One-to-many: a camera's frames reach every subscriber; each gets its own copy, in order."
params = {
    "rate_hz": Param(30.0, "camera frame rate", minimum=0.1, maximum=1000),
    "subscribers": Param(3, "how many nodes subscribe", minimum=1, maximum=50),
}
until = 2.0


def build(world: World, *, rate_hz: float, subscribers: int) -> dict[str, Any]:
    camera = world.create_node("camera")
    pub = camera.create_publisher(Image, "image_raw", 10)
    count = 0

    def capture() -> None:
        nonlocal count
        count += 1
        pub.publish(Image(height=count, width=4, encoding="mono8", step=4, data=[count % 256] * 16))

    camera.create_timer(1.0 / rate_hz, capture)
    seen: dict[str, list[int]] = {}
    for i in range(subscribers):
        name = f"consumer_{i}"
        seen[name] = []
        node = world.create_node(name)
        node.create_subscription(Image, "image_raw", lambda m, got=seen[name]: got.append(m.height), 10)
    return {"seen": seen}


def check(result: ScenarioResult) -> dict[str, bool]:
    topic = result.statistics.topics["/image_raw"]
    seen = result.built["seen"]
    frames = list(range(1, topic.published + 1))
    return {
        "every consumer gets every frame, in order": all(got == frames for got in seen.values()),
        "one publish sends one copy per subscriber": topic.sent == topic.published * len(seen),
    }
