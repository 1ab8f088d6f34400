"""Two nodes in one process share a variable: correct only in the node order graphsim happens to use."""

from __future__ import annotations

from typing import Any

from graphsim import SingleThreadedExecutor, World
from graphsim.msgs.std_msgs import Int64
from graphsim.tools.scenario import Param, ScenarioResult

description = ("A camera and a detector run in one process (one executor, like a component container). The "
               "detector reads the camera's latest frame from a shared variable on its own timer: right only when "
               "the camera's timer runs first at each tick, which ROS does not promise (rclpy keeps an executor's "
               "nodes in a set). `graphsim explore shared-state-race` finds the schedules where it breaks; "
               "design=topic is the fix.")
params = {
    "design": Param("shared-variable", "how the detector gets frames", choices=("shared-variable", "topic")),
    "rate_hz": Param(10.0, "the camera's (and the detector's) rate", minimum=0.1, maximum=1000.0),
}
until = 2.0


def build(world: World, *, design: str, rate_hz: float) -> dict[str, Any]:
    process = SingleThreadedExecutor(world, name="container")
    camera = world.create_node("camera", executor=process)
    detector = world.create_node("detector", executor=process)
    period = 1.0 / rate_hz
    latest = {"frame": 0}
    processed: list[tuple[int, int]] = []  # (tick the detector ran at, frame it processed)
    pub = camera.create_publisher(Int64, "frames", 10) if design == "topic" else None

    def capture() -> None:
        latest["frame"] = round(world.now / period)  # frame k is taken at tick k
        if pub is not None:
            pub.publish(Int64(data=latest["frame"]))

    camera.create_timer(period, capture)
    if design == "shared-variable":
        detector.create_timer(period, lambda: processed.append((round(world.now / period), latest["frame"])))
    else:
        detector.create_subscription(Int64, "frames", lambda m: processed.append((round(world.now / period), m.data)),
                                     10)
    return {"processed": processed}


def check(result: ScenarioResult) -> dict[str, bool]:
    processed = result.built["processed"]
    return {
        "the detector processed frames": bool(processed),
        "the detector always processes the frame of its own tick": all(tick == frame for tick, frame in processed),
    }


def explain(result: ScenarioResult) -> list[str]:
    stale = [(tick, frame) for tick, frame in result.built["processed"] if tick != frame]
    if not stale:
        return ["in this schedule the camera ran first at every tick, so the shared variable always held the "
                "current frame; explore other schedules (graphsim explore shared-state-race --seeds 20) to see it "
                "fail" if result.params["design"] == "shared-variable" else
                "the detector is driven by the frames themselves (a subscription): whichever order the executor "
                "takes, it processes each frame once it exists"]
    return [f"{len(stale)} time(s) the detector ran before the camera at the same tick and processed the previous "
            f"frame (first at tick {stale[0][0]}): the code depended on an order ROS leaves open; subscribe to the "
            "frames instead (design=topic)"]
