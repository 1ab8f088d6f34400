"""Copy on read against eager copies (ROS2-BEHAVIOUR A5: a reader gets what was published).

A taker's message is a view of the publish-time snapshot whose sequences, arrays and nested
messages are copied when first read. Random readers read, mutate in place, assign, keep and
relay what they take, while the publisher keeps mutating its one reused message; every reader
must observe exactly what an eager deep copy per reader would give (the model: the message as
plain data, taken at publish and changed only by that reader's own operations).

A failure prints the spec and `python -m tests.property.test_views '<spec>'`, which reruns it.
"""

from __future__ import annotations

import copy
import json
import sys
from typing import Any

from hypothesis import given
from hypothesis import strategies as st

from graphsim import DurabilityPolicy, QoSProfile, World
from graphsim.msgs import define_message, lookup_type, to_plain
from graphsim.msgs.geometry_msgs import Point

OPS = ("read", "grow_data", "poke_point", "rename_frame", "assign_data", "assign_header", "relay")


def blob_type() -> Any:
    try:
        return lookup_type("graphsim_test/msg/Blob")
    except Exception:
        return define_message("graphsim_test/msg/Blob", {
            "seq": "int32", "label": "string", "header": "std_msgs/msg/Header", "data": "sequence<uint8>",
            "points": "sequence<geometry_msgs/msg/Point>", "names": "sequence<string>"})


def specs() -> st.SearchStrategy[dict[str, Any]]:
    reader = st.fixed_dictionaries({
        "ops": st.lists(st.sampled_from(OPS), max_size=4),
        "keep": st.booleans(),
        "cost": st.sampled_from([0.0, 0.004, 0.013]),
        "depth": st.integers(1, 4),
        "late": st.booleans(),  # joins at 0.05 s: with a history, its first takes come from it
    })
    return st.fixed_dictionaries({
        "readers": st.lists(reader, min_size=1, max_size=4),
        "publishes": st.integers(1, 8),
        "history": st.booleans(),  # the publisher keeps a TRANSIENT_LOCAL history: every taker gets a view
        "mutations": st.lists(st.sampled_from(["grow", "poke", "rename", "names"]), min_size=1, max_size=3),
    })


def run(spec: dict[str, Any]) -> list[str]:
    """Every difference between what readers observed and what eager copies would have given."""
    blob = blob_type()
    world = World()
    qos = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL if spec["history"] else
                     DurabilityPolicy.VOLATILE)
    pub = world.create_node("camera").create_publisher(blob, "blob", qos)
    relay_pub = world.create_node("relay").create_publisher(blob, "relayed", 10)
    msg = blob(label="frame", data=bytes([1, 2, 3]), points=[Point(x=1.0)], names=["a"])
    published: list[Any] = []  # the model: each publish's contents as plain data
    relayed_expected: list[Any] = []
    problems: list[str] = []
    kept: list[tuple[str, Any, Any]] = []  # (who, the message they keep, what it must be)

    def mutate(kind: str) -> None:  # the publisher changes its reused message in place after each publish
        if kind == "grow":
            msg.data.append(len(msg.data) % 256)
        elif kind == "poke":
            msg.points[0].x += 1.0
        elif kind == "rename":
            msg.header.frame_id += "'"
        else:
            msg.names.append("n")

    def tick() -> None:
        msg.seq = len(published)
        msg.header.stamp.sec = len(published)
        published.append(to_plain(msg))
        pub.publish(msg)
        for kind in spec["mutations"]:
            mutate(kind)

    for i in range(spec["publishes"]):
        world.call_at(0.01 * i, tick)

    def reader(who: str, ops: list[str], keep: bool) -> Any:
        def cb(m: Any) -> None:
            want = copy.deepcopy(published[m.seq])
            for op in ops:
                if op == "read":
                    if to_plain(m) != want:
                        problems.append(f"{who} read {to_plain(m)} for publish #{want['seq']}, not {want}")
                elif op == "grow_data":
                    m.data.append(7)
                    want["data"].append(7)
                elif op == "poke_point" and m.points:
                    m.points[0].x = -5.0
                    want["points"][0]["x"] = -5.0
                elif op == "rename_frame":
                    m.header.frame_id = who
                    want["header"]["frame_id"] = who
                elif op == "assign_data":
                    m.data = bytes([9])
                    want["data"] = [9]
                elif op == "assign_header":
                    m.header = type(m.header)(frame_id="assigned")
                    want["header"] = to_plain(m.header)
                elif op == "relay":
                    relayed_expected.append(copy.deepcopy(want))
                    relay_pub.publish(m)
            if keep:
                kept.append((who, m, want))
        return cb

    for j, r in enumerate(spec["readers"]):
        qos_r = QoSProfile(depth=r["depth"], durability=qos.durability)
        node = world.create_node(f"r{j}")
        cb = reader(f"r{j}", r["ops"], r["keep"])

        def join(node: Any = node, cb: Any = cb, qos_r: QoSProfile = qos_r, cost: float = r["cost"]) -> None:
            node.create_subscription(blob, "blob", cb, qos_r, cost=cost)

        world.call_at(0.05 if r["late"] else 0.0, join)
    relayed: list[Any] = []
    world.create_node("sink").create_subscription(blob, "relayed", relayed.append, 100)
    world.run(until=1.0)
    for who, m, want in kept:  # later changes by the publisher or other readers never reached a kept message
        if to_plain(m) != want:
            problems.append(f"{who} kept {to_plain(m)}, which should still be {want}")
    got = [to_plain(m) for m in relayed]
    if got != relayed_expected:
        problems.append(f"the relay's subscriber got {got}, not {relayed_expected}")
    return problems


def replay_command(spec: dict[str, Any]) -> str:
    return f"python -m tests.property.test_views '{json.dumps(spec, sort_keys=True)}'"


@given(specs())
def test_views_observe_what_eager_copies_would(spec):  # ROS2-BEHAVIOUR A5
    problems = run(spec)
    assert not problems, "\n".join(problems) + "\nreplay: " + replay_command(spec)


if __name__ == "__main__":
    found = run(json.loads(sys.argv[1]))
    print("\n".join(found) or "all readers observed what eager copies would give")
    sys.exit(1 if found else 0)
