"""The seed's greeting pair: a 1 Hz publisher and a subscriber that logs each message."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.msgs.std_msgs import String
from graphsim.tools.scenario import Param, ScenarioResult

description = "The textbook's greeting publisher and subscriber: every message arrives, in order."
params = {
    "rate_hz": Param(1.0, "publisher timer rate", minimum=0.01, maximum=10_000),
    "depth": Param(10, "queue depth (KEEP_LAST) of both endpoints", minimum=1),
}
until = 5.5


def build(world: World, *, rate_hz: float, depth: int) -> dict[str, Any]:
    pub_node = world.create_node("greeting_publisher")
    publisher = pub_node.create_publisher(String, "greetings", depth)
    count = 0

    def tick() -> None:
        nonlocal count
        msg = String(data=f"Hello ROS 2! Message #{count}")
        publisher.publish(msg)
        pub_node.get_logger().info(f'Publishing: "{msg.data}"')
        count += 1

    pub_node.create_timer(1.0 / rate_hz, tick)
    pub_node.get_logger().info("Greeting Publisher started!")
    sub_node = world.create_node("greeting_subscriber")
    received: list[str] = []

    def heard(msg: String) -> None:
        received.append(msg.data)
        sub_node.get_logger().info(f'Received: "{msg.data}"')

    sub_node.create_subscription(String, "greetings", heard, depth)
    sub_node.get_logger().info("Greeting Subscriber started!")
    return {"received": received}


def check(result: ScenarioResult) -> dict[str, bool]:
    received = result.built["received"]
    topic = result.statistics.topics["/greetings"]
    expected = [f"Hello ROS 2! Message #{i}" for i in range(topic.published)]
    return {
        "every published greeting is received": topic.taken == topic.published > 0,
        "greetings arrive in publish order": received == expected,
        "nothing is dropped": topic.dropped == 0,
    }
