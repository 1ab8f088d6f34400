"""Best effort against reliable over a lossy link (ROS2-BEHAVIOUR A5-style link model)."""

from __future__ import annotations

from typing import Any

from graphsim import QoSProfile, ReliabilityPolicy, World
from graphsim.msgs.sensor_msgs import LaserScan
from graphsim.tools.scenario import Param, ScenarioResult

description = ("Sensor data loss: over a lossy Wi-Fi link, BEST_EFFORT scans are simply lost; RELIABLE ones "
               "all arrive, later when they had to be resent.")
params = {
    "loss": Param(0.3, "chance that one transmission is lost", minimum=0.0, maximum=0.95),
    "rate_hz": Param(10.0, "scan rate", minimum=0.1, maximum=1000),
}
until = 10.0
_REL = {"best_effort": ReliabilityPolicy.BEST_EFFORT, "reliable": ReliabilityPolicy.RELIABLE}


def build(world: World, *, loss: float, rate_hz: float) -> dict[str, Any]:
    lidar = world.create_node("lidar")
    pubs = {kind: lidar.create_publisher(LaserScan, f"scan_{kind}", QoSProfile(depth=50, reliability=rel))
            for kind, rel in _REL.items()}
    lidar.create_timer(1.0 / rate_hz, lambda: [p.publish(LaserScan(ranges=[1.0] * 360)) for p in pubs.values()])
    base = world.create_node("base_station")
    for kind, rel in _REL.items():
        base.create_subscription(LaserScan, f"scan_{kind}", lambda m: None, QoSProfile(depth=50, reliability=rel))
    world.set_link(publisher="/lidar", subscriber="/base_station", latency=0.005, loss=loss)
    return {}


def check(result: ScenarioResult) -> dict[str, bool]:
    be = result.statistics.subscription("/base_station", "/scan_best_effort")
    rel = result.statistics.subscription("/base_station", "/scan_reliable")
    loss = float(result.params["loss"])
    lost = be.dropped_by_reason.get("link_loss", 0)
    return {
        "BEST_EFFORT loses about the link's share of scans, and says so (link_loss)":
            (lost == 0) if loss == 0 else abs(lost / be.sent - loss) < 0.15,
        "RELIABLE loses none: lost transmissions are resent": rel.dropped == 0 and rel.taken + rel.queued
        + rel.in_flight == rel.sent,
        "resending costs time: RELIABLE's slowest scans arrive later":
            loss == 0 or (rel.latency_p99_ns or 0) > (be.latency_p99_ns or 0),
    }
