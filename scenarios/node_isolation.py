"""Self-Assessment Q1: a node that crashes does not take the others down."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.msgs.std_msgs import Int32
from graphsim.tools.scenario import Param, ScenarioResult

description = "Node isolation: when one node crashes, the others keep publishing and receiving."
params = {
    "crash_at_s": Param(2.0, "when the faulty processor's callback raises", minimum=0.0),
    "rate_hz": Param(10.0, "sensor rate", minimum=0.1, maximum=1000),
}
until = 5.0


def build(world: World, *, crash_at_s: float, rate_hz: float) -> dict[str, Any]:
    sensor = world.create_node("sensor")
    pub = sensor.create_publisher(Int32, "readings", 10)
    count = 0

    def tick() -> None:
        nonlocal count
        count += 1
        pub.publish(Int32(data=count))

    sensor.create_timer(1.0 / rate_hz, tick)
    # A node of its own process: on_exception="crash" is what a separate process gives you.
    processor = world.create_node("processor", on_exception="crash")
    processed: list[float] = []

    def process(msg: Int32) -> None:
        if world.now >= crash_at_s:
            raise RuntimeError("a bug in the processor")
        processed.append(world.now)

    processor.create_subscription(Int32, "readings", process, 10)
    monitor = world.create_node("monitor")
    monitored: list[float] = []
    monitor.create_subscription(Int32, "readings", lambda m: monitored.append(world.now), 10)
    return {"processed": processed, "monitored": monitored, "processor": processor, "crash_at": crash_at_s}


def check(result: ScenarioResult) -> dict[str, bool]:
    b = result.built
    crash_at = b["crash_at"]
    after = [t for t in b["monitored"] if t > crash_at]
    return {
        "the faulty node crashed": b["processor"].crashed,
        "it processed nothing after its crash": all(t < crash_at for t in b["processed"]),
        "the sensor kept publishing and the monitor kept receiving after the crash":
            len(after) >= int((result.until - crash_at) * float(result.params["rate_hz"])) - 1,
        "the monitor missed nothing": len(b["monitored"]) == result.statistics.topics["/readings"].published,
    }


def explain(result: ScenarioResult) -> list[str]:
    b = result.built
    return [f"processor crashed at t={b['crash_at']:g} s; the monitor still received {len(b['monitored'])} "
            "readings: in ROS each node is its own process (or at least its own object), so one node's "
            "exception ends that node, not the graph."]
