"""Layer 7: random graph specs (JSON data), the World each builds, their invariants, and replay.

A spec is plain JSON, so a failing property prints a one-line command that
rebuilds exactly that graph:

    python -m graphsim.testing.specs '<spec json>'

hypothesis is imported only by graph_specs(), so this module works without it.
"""

from __future__ import annotations

import json
import sys
from typing import Any

from graphsim.executor.executor import MultiThreadedExecutor
from graphsim.executor.groups import ReentrantCallbackGroup
from graphsim.kernel_errors import InvalidArgumentError
from graphsim.msgs.std_msgs import Int64
from graphsim.observe.trace import Recorder
from graphsim.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from graphsim.world import World

Spec = dict[str, Any]
_STRIDE = 1_000_000  # a sample carries pub_gid * _STRIDE + its number, so receivers can name it
_SHARED = -1  # in what a subscription saw, (_SHARED, j): its message object was one subscription j had taken
_REL = {"reliable": ReliabilityPolicy.RELIABLE, "best_effort": ReliabilityPolicy.BEST_EFFORT}
_DUR = {"volatile": DurabilityPolicy.VOLATILE, "transient_local": DurabilityPolicy.TRANSIENT_LOCAL}


def graph_specs(*, max_nodes: int = 4, max_topics: int = 3) -> Any:
    """A hypothesis strategy of random graph specs (publishers, subscriptions, links, executors)."""
    from hypothesis import strategies as st

    if max_nodes < 1 or max_topics < 1:
        raise InvalidArgumentError(f"max_nodes and max_topics must be >= 1, got {max_nodes}, {max_topics}")
    nodes = st.integers(0, max_nodes - 1)
    topics = st.integers(0, max_topics - 1)
    rel = st.sampled_from(sorted(_REL))
    dur = st.sampled_from(sorted(_DUR))
    pub = st.fixed_dictionaries({
        "node": nodes, "topic": topics, "period": st.sampled_from([0.01, 0.03, 0.05, 0.1]),
        "burst": st.integers(1, 4), "depth": st.integers(1, 8), "reliability": rel, "durability": dur,
        "start": st.sampled_from([0.0, 0.05, 0.2]),
    })
    sub = st.fixed_dictionaries({
        "node": nodes, "topic": topics, "depth": st.integers(1, 8),
        "history": st.sampled_from(["keep_last", "keep_all"]), "reliability": rel, "durability": dur,
        "cost": st.sampled_from([0.0, 0.005, 0.02, 0.08]), "join": st.sampled_from([0.0, 0.15, 0.4]),
    })
    link = st.fixed_dictionaries({
        "topic": topics, "latency": st.sampled_from([0.0, 0.001, 0.01]),
        "jitter": st.sampled_from([0.0, 0.005, 0.03]), "loss": st.sampled_from([0.0, 0.2, 0.5]),
    })
    # A link rule changed mid-run (set_link while samples are in flight): order and conservation must hold.
    relink = st.fixed_dictionaries({
        "at": st.sampled_from([0.05, 0.3, 0.6]), "topic": topics, "latency": st.sampled_from([0.0, 0.002, 0.05]),
        "jitter": st.sampled_from([0.0, 0.01]), "loss": st.sampled_from([0.0, 0.3]),
    })
    return st.fixed_dictionaries({
        "seed": st.integers(0, 2**16),
        "relinks": st.lists(relink, max_size=2),
        "until": st.sampled_from([0.5, 1.0, 2.0]),
        "max_samples": st.integers(2, 30),
        "multi_threaded": st.lists(st.booleans(), min_size=max_nodes, max_size=max_nodes),
        "publishers": st.lists(pub, min_size=1, max_size=5),
        "subscriptions": st.lists(sub, min_size=1, max_size=5),
        "links": st.lists(link, max_size=2),
    })


def build(spec: Spec) -> tuple[World, Recorder, dict[int, list[tuple[int, int]]]]:
    """The World of a spec (not yet run), its recorder, and what each subscription will see."""
    rec = Recorder()
    world = World(seed=spec["seed"], instruments=[rec], max_samples=spec["max_samples"])
    nodes = []
    for i, multi in enumerate(spec["multi_threaded"]):
        ex = MultiThreadedExecutor(world, 2, name=f"ex{i}") if multi else None
        nodes.append(world.create_node(f"n{i}", executor=ex))
    groups = {i: ReentrantCallbackGroup() for i, multi in enumerate(spec["multi_threaded"]) if multi}
    for link in spec["links"]:
        world.set_link(topic=f"/t{link['topic']}", latency=link["latency"], jitter=link["jitter"], loss=link["loss"])
    for r in spec.get("relinks", []):
        def relink(r: dict[str, Any] = r) -> None:
            world.set_link(topic=f"/t{r['topic']}", latency=r["latency"], jitter=r["jitter"], loss=r["loss"])

        world.call_at(r["at"], relink)
    for p in spec["publishers"]:
        node = nodes[p["node"]]
        qos = QoSProfile(depth=p["depth"], reliability=_REL[p["reliability"]], durability=_DUR[p["durability"]])
        pub = node.create_publisher(Int64, f"t{p['topic']}", qos)
        counter = [0]
        reused = Int64()

        def fire(pub: Any = pub, counter: list[int] = counter, burst: int = p["burst"], msg: Any = reused) -> None:
            # One message object, reused and mutated after each publish, as ROS code often does: what
            # subscribers take must still be each publish's contents (snapshots).
            for _ in range(burst):
                counter[0] += 1
                msg.data = pub.gid * _STRIDE + counter[0]
                pub.publish(msg)
            msg.data = -1

        def start(node: Any = node, period: float = p["period"], fire: Any = fire) -> None:
            node.create_timer(period, fire)

        world.call_at(p["start"], start)
    seen: dict[int, list[tuple[int, int]]] = {}
    # Who received each message object (kept alive, so an id is never reused within a run): no two takes
    # may get the same object, or one subscriber's change would reach another.
    receivers: dict[int, tuple[int, Any]] = {}
    for j, s in enumerate(spec["subscriptions"]):
        node_i = s["node"]
        hist = HistoryPolicy.KEEP_LAST if s["history"] == "keep_last" else HistoryPolicy.KEEP_ALL
        qos = QoSProfile(history=hist, depth=s["depth"], reliability=_REL[s["reliability"]],
                         durability=_DUR[s["durability"]])
        got = seen.setdefault(j, [])

        def take(m: Any, got: list[Any] = got, j: int = j) -> None:
            if id(m) in receivers:
                got.append((_SHARED, receivers[id(m)][0]))
            receivers[id(m)] = (j, m)
            got.append(divmod(m.data, _STRIDE))
            m.data = -2  # a subscriber may change what it received: no other subscriber may see it

        def join(node_i: int = node_i, topic: int = s["topic"], qos: QoSProfile = qos, take: Any = take,
                 cost: float = s["cost"]) -> None:
            nodes[node_i].create_subscription(Int64, f"t{topic}", take, qos, cost=cost,
                                              callback_group=groups.get(node_i))

        world.call_at(s["join"], join)
    return world, rec, seen


def violations(world: World, seen: dict[int, list[tuple[int, int]]], rec: Recorder | None = None) -> list[str]:
    """Invariants every run must keep; an empty list when all hold."""
    out: list[str] = []
    if rec is not None:
        out += pair_violations(world, rec)
    for sub in world.subscriptions():
        st = sub.statistics()
        bound = st.depth if st.depth is not None else world.topics.max_samples
        if st.high_water > bound:
            out.append(f"queue bound: {st.node} {st.topic} held {st.high_water} > {bound}")
        if not st.conserved:
            out.append(f"conservation: {st.node} {st.topic}: sent {st.sent} != taken {st.taken} + dropped "
                       f"{st.dropped} + queued {st.queued} + in flight {st.in_flight}")
    published = {p.gid: p.published for p in world.publishers()}
    for j, got in seen.items():
        last: dict[int, int] = {}
        for gid, n in got:
            if gid == _SHARED:
                out.append(f"snapshot: subscription {j} took the very message object subscription {n} had taken")
                break
            if not 1 <= n <= published.get(gid, 0):
                out.append(f"snapshot: subscription {j} took {gid * _STRIDE + n}, which no publish sent (a message "
                           "changed after publish, or by another subscriber, reached it)")
                break
            if n <= last.get(gid, 0):
                out.append(f"per-pair order (B3): subscription {j} took #{n} of publisher {gid} after #{last[gid]}")
                break
            last[gid] = n
    sent = sum(p.sent_count for p in world.publishers())
    received = sum(s.sent for s in world.subscriptions())
    if sent != received:
        out.append(f"conservation: publishers sent {sent} copies, subscriptions were sent {received}")
    return out


def pair_violations(world: World, rec: Recorder) -> list[str]:
    """Per connection: sent = taken + dropped + queued + in flight, from the trace's take/drop events."""
    fates: dict[tuple[str, str, int], int] = {}
    for event in rec.events():
        if event["kind"] in ("take", "drop") and "sub" not in event:
            key = (event["node"], event["entity"], event["pub"])
            fates[key] = fates.get(key, 0) + 1
    out = []
    for sub in world.subscriptions():
        for conn in sub.connections:
            queued, flight = sub.pair_backlog(conn.pub.gid)
            done = fates.get((sub.owner.fqn, sub.entity_id, conn.pub.gid), 0)
            if conn.sent != done + queued + flight:
                out.append(f"pair conservation: {conn.pub.owner.fqn} -> {sub.owner.fqn} on {sub.topic_name}: sent "
                           f"{conn.sent} != taken/dropped {done} + queued {queued} + in flight {flight}")
    return out


def run(spec: Spec) -> tuple[World, Recorder, list[str]]:
    world, rec, seen = build(spec)
    world.run(until=spec["until"])
    return world, rec, violations(world, seen, rec)


def replay_command(spec: Spec) -> str:
    return f"python -m graphsim.testing.specs '{json.dumps(spec, sort_keys=True)}'"


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m graphsim.testing.specs '<spec json>'", file=sys.stderr)
        return 2
    _, rec, bad = run(json.loads(args[0]))
    for line in bad:
        print(f"VIOLATED {line}")
    print(f"{len(rec)} events, digest {rec.digest()}, {len(bad)} violations")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
