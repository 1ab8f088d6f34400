"""TRANSIENT_LOCAL vs VOLATILE: what a subscriber that joins late receives."""

from __future__ import annotations

from typing import Any

from graphsim import DurabilityPolicy, QoSProfile, World
from graphsim.msgs.std_msgs import Int32
from graphsim.tools.scenario import Param, ScenarioResult

description = "A late joiner gets the publisher's last depth messages only if both sides are TRANSIENT_LOCAL."
_DUR = {"transient_local": DurabilityPolicy.TRANSIENT_LOCAL, "volatile": DurabilityPolicy.VOLATILE}
params = {
    "depth": Param(3, "publisher history depth", minimum=1),
    "early": Param(5, "messages published before anyone subscribes", minimum=0),
    "pub_durability": Param("transient_local", "publisher durability", choices=tuple(_DUR)),
    "join_at": Param(2.0, "when the two subscribers join (s)", minimum=0.0),
}
until = 5.0


def build(world: World, *, depth: int, early: int, pub_durability: str, join_at: float) -> dict[str, Any]:
    node = world.create_node("map_server")
    pub = node.create_publisher(Int32, "map", QoSProfile(depth=depth, durability=_DUR[pub_durability]))
    # The early messages are spread over [0, join_at): all published before anyone subscribes (with
    # join_at=0 they come first at t=0, scheduled before the join).
    for i in range(early):
        world.call_at(join_at * i / early, lambda i=i: pub.publish(Int32(data=i)))
    got: dict[str, list[int]] = {"transient_local": [], "volatile": []}

    def join() -> None:
        for kind, dur in _DUR.items():
            late = world.create_node(f"{kind}_listener")
            late.create_subscription(Int32, "map", lambda m, k=kind: got[k].append(m.data),
                                     QoSProfile(depth=10, durability=dur))

    world.call_at(join_at, join)
    world.call_at(join_at + 1.0, lambda: pub.publish(Int32(data=100)))
    return {"got": got, "publisher": pub}


def check(result: ScenarioResult) -> dict[str, bool]:
    p = result.params
    got = result.built["got"]
    early, depth = int(p["early"]), int(p["depth"])
    joined = result.until > float(p["join_at"])
    late_new = [100] if result.until > float(p["join_at"]) + 1.0 else []
    if p["pub_durability"] == "transient_local":
        replay = list(range(max(0, early - depth), early)) if joined else []
        return {
            "a TRANSIENT_LOCAL late joiner gets the last depth messages, then new ones": got["transient_local"]
            == replay + late_new,
            "a VOLATILE late joiner gets new messages only": got["volatile"] == late_new,
        }
    return {
        "a VOLATILE publisher does not connect to a TRANSIENT_LOCAL subscriber": got["transient_local"] == [],
        "a VOLATILE subscriber still gets new messages": got["volatile"] == late_new,
    }
