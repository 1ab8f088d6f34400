"""Three sensors feeding one fusion node on one topic."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.msgs.std_msgs import String
from graphsim.tools.scenario import Param, ScenarioResult

description = "Many-to-one: three publishers on one topic; the subscriber hears all, each sender's in order."
params = {"depth": Param(10, "the fusion node's queue depth", minimum=1)}
until = 3.0
RATES = {"lidar": 10.0, "radar": 20.0, "sonar": 5.0}


def build(world: World, *, depth: int) -> dict[str, Any]:
    for name, rate in RATES.items():
        node = world.create_node(name)
        pub = node.create_publisher(String, "detections", 10)
        counter = iter(range(1, 1_000_000))
        node.create_timer(1.0 / rate, lambda pub=pub, name=name, counter=counter: pub.publish(
            String(data=f"{name} {next(counter)}")))
    heard: list[tuple[str, int]] = []
    fusion = world.create_node("fusion")
    fusion.create_subscription(String, "detections",
                               lambda m: heard.append((m.data.split()[0], int(m.data.split()[1]))), depth)
    return {"heard": heard}


def check(result: ScenarioResult) -> dict[str, bool]:
    heard = result.built["heard"]
    topic = result.statistics.topics["/detections"]
    per_sender = {name: [n for who, n in heard if who == name] for name in RATES}
    return {
        "the subscriber hears every publisher": all(per_sender.values()),
        "each publisher's messages arrive in its own order": all(
            ns == list(range(1, len(ns) + 1)) for ns in per_sender.values()),
        "nothing is lost when the subscriber keeps up": topic.taken == topic.published and topic.dropped == 0,
    }
