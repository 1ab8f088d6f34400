"""A publisher that numbers its messages 1, 2, 3...: what the fault scenarios send."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.msgs.std_msgs import Int64


def counting_talker(world: World, name: str, topic: str, qos: Any, rate_hz: float) -> list[int]:
    """A node `name` publishing Int64 1, 2, 3... on `topic` at rate_hz; the returned list holds the count."""
    node = world.create_node(name)
    pub = node.create_publisher(Int64, topic, qos)
    count = [0]

    def tick() -> None:
        count[0] += 1
        pub.publish(Int64(data=count[0]))

    node.create_timer(1.0 / rate_hz, tick)
    return count
