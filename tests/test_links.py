"""Links, retransmission and back-pressure: the writer history bounds what can be resent or held (A4)."""

import pytest

from graphsim import HistoryPolicy, QoSProfile, ReliabilityPolicy, World, sleep
from graphsim.errors import PublishError
from graphsim.msgs.std_msgs import Int32, String
from tests.helpers import publish_at, traced_world

KEEP_ALL = QoSProfile(history=HistoryPolicy.KEEP_ALL)
BEST_EFFORT = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)


def _pair(world, pub_qos, sub_qos=10, cost=0.0, period=0.001):
    node = world.create_node("talker")
    pub = node.create_publisher(Int32, "t", pub_qos)
    count = [0]

    def tick() -> None:
        count[0] += 1
        pub.publish(Int32(data=count[0]))

    node.create_timer(period, tick)
    seen: list[int] = []
    sub = world.create_node("listener").create_subscription(Int32, "t", lambda m: seen.append(m.data), sub_qos,
                                                            cost=cost)
    return pub, sub, seen


def test_keep_last_1_cannot_resend_what_it_has_replaced():  # ROS2-BEHAVIOUR A4 (the writer history bounds resends)
    world, rec = traced_world()
    _, sub, seen = _pair(world, 1)
    world.set_link(topic="/t", loss=0.5)
    world.run(until=0.2005)
    st = sub.statistics()
    assert st.sent == 200 and 0 < st.taken < 200 and st.conserved
    assert set(st.dropped_by_reason) == {"overwritten"} and st.dropped >= 40
    assert seen == sorted(seen)  # B3
    drops = [e for e in rec.events() if e["kind"] == "drop"]
    assert {e["reason"] for e in drops} == {"overwritten"} and len(drops) == st.dropped


def test_a_deep_writer_history_resends_every_lost_sample():  # ROS2-BEHAVIOUR A4
    world = World()
    _, _, seen = _pair(world, 1000)
    world.set_link(topic="/t", loss=0.5)
    world.run(until=0.3)
    assert seen == list(range(1, len(seen) + 1)) and len(seen) >= 290  # all, in order, a few still in flight


def test_best_effort_losses_are_drops_and_message_lost_events():
    from graphsim import SubscriptionEventCallbacks

    world = World()
    node = world.create_node("talker")
    pub = node.create_publisher(Int32, "t", BEST_EFFORT)
    node.create_timer(0.01, lambda: pub.publish(Int32()))
    lost = []
    sub = world.create_node("l").create_subscription(
        Int32, "t", lambda m: None, BEST_EFFORT,
        event_callbacks=SubscriptionEventCallbacks(message_lost=lost.append))
    world.set_link(topic="/t", loss=0.3)
    world.run(until=1.0)
    st = sub.statistics()
    assert st.dropped_by_reason["link_loss"] > 0 and st.conserved
    assert lost and lost[-1].total_count == st.dropped_by_reason["link_loss"]


def test_retransmissions_take_bandwidth():
    # 1000 bytes/s and ~12-byte samples: each transmission holds the writer's pipe for ~12 ms.
    world = World(seed=3)
    node = world.create_node("talker")
    pub = node.create_publisher(String, "t", 100)
    times: list[float] = []
    world.create_node("l").create_subscription(String, "t", lambda m: times.append(world.now), 100)
    world.set_link(topic="/t", bandwidth=1000, loss=0.5, retransmit=0.001)
    size = String(data="abcd").serialized_size()
    world.call_at(0.0, lambda: [pub.publish(String(data="abcd")) for _ in range(20)])
    world.run(until=5.0)
    assert len(times) == 20
    # 20 first transmissions plus about as many again resent: the last lands well after 20 sends' worth.
    assert times[-1] > 30 * size / 1000


def test_a_writer_shares_its_link_bandwidth_between_its_readers():
    world = World()
    pub = world.create_node("cam").create_publisher(String, "img", 10)
    arrivals: dict[str, list[float]] = {}
    for name in ("a", "b", "c"):
        got = arrivals.setdefault(name, [])
        world.create_node(name).create_subscription(String, "img", lambda m, got=got: got.append(world.now), 10)
    world.set_link(topic="/img", bandwidth=1000.0)
    msg = String(data="x" * 96)
    size = msg.serialized_size()  # 104 bytes: 0.104 s on the pipe per copy
    world.call_at(0.0, lambda: pub.publish(msg))
    world.run(until=1.0)
    got = sorted(t for ts in arrivals.values() for t in ts)
    assert got == pytest.approx([size / 1000, 2 * size / 1000, 3 * size / 1000], abs=1e-6)


def test_changing_a_link_mid_run_keeps_order_and_arrival_times():  # ROS2-BEHAVIOUR B3
    world = World()
    pub = world.create_node("talker").create_publisher(Int32, "t", 10)
    got: list[tuple[float, int]] = []
    world.create_node("l").create_subscription(Int32, "t", lambda m: got.append((round(world.now, 6), m.data)), 10)
    world.set_link(topic="/t", latency=0.5)
    publish_at(world, pub, [(0.0, 1), (0.1, 2)])
    world.call_at(0.2, lambda: world.set_link(topic="/t", latency=0.01))  # faster from now on
    publish_at(world, pub, [(0.25, 3)])
    world.call_at(0.3, lambda: world.set_link(topic="/t"))  # ideal again, with samples still in flight
    publish_at(world, pub, [(0.35, 4)])
    world.run(until=2.0)
    assert got == [(0.5, 1), (0.6, 2), (0.6, 3), (0.6, 4)]


def test_changing_to_an_ideal_link_comes_back_to_the_fast_path():
    world = World()
    pub = world.create_node("talker").create_publisher(Int32, "t", 10)
    sub = world.create_node("l").create_subscription(Int32, "t", lambda m: None, 10)
    world.set_link(topic="/t", latency=0.1)  # (the ideal fast path is conn.link None)
    publish_at(world, pub, [(0.0, 1)])
    world.call_at(0.05, lambda: world.set_link(topic="/t"))
    world.run(until=1.0)
    assert sub._connections[0].link is None and sub.statistics().taken == 1


def test_reliable_keep_all_behind_a_slow_reader_is_bounded_and_blocks_the_writer():  # ROS2-BEHAVIOUR A4
    world, rec = traced_world(max_samples=20)
    pub, sub, _ = _pair(world, KEEP_ALL, KEEP_ALL, cost=0.1, period=0.01)
    world.run(until=30.0)
    st, ps = sub.statistics(), pub.statistics()
    assert st.queued <= 20 and st.in_flight <= 20 and st.conserved and st.dropped == 0
    # The timer's callback waits in publish(): the writer runs at the reader's pace.
    assert ps.blocked > 0 and ps.blocked_ns > 0 and ps.failed == 0
    assert ps.published < 3000 / 4
    assert any(e["kind"] == "publish_blocked" for e in rec.events())


def test_a_publish_that_stays_blocked_fails_as_rmw_does():  # ROS2-BEHAVIOUR A4
    world, rec = traced_world(max_samples=5, max_blocking_time=0.05)
    node = world.create_node("talker")
    pub = node.create_publisher(Int32, "t", KEEP_ALL)
    outcomes: list[str] = []

    def burst() -> None:
        for _ in range(30):
            try:
                pub.publish(Int32())
            except PublishError as exc:
                outcomes.append(f"{world.now:.2f} {exc}")
                return

    node.create_timer(0.01, burst)
    listener = world.create_node("l")
    listener.create_subscription(Int32, "t", lambda m: sleep(10.0), KEEP_ALL)
    world.run(until=0.1)
    assert outcomes and outcomes[0].startswith("0.06 Failed to publish: cannot publish data on /t")
    assert pub.statistics().failed == 1
    assert isinstance(PublishError("x"), RuntimeError)  # rclpy's RCLError is a RuntimeError
    kinds = [e["kind"] for e in rec.events() if e["kind"].startswith("publish_")]
    assert kinds[kinds.index("publish_failed") - 1] == "publish_blocked"


def test_a_full_writer_cannot_block_outside_a_simulated_thread():
    world = World(max_samples=2)
    pub = world.create_node("talker").create_publisher(Int32, "t", KEEP_ALL)
    listener = world.create_node("l")
    listener.create_subscription(Int32, "t", lambda m: sleep(10.0), KEEP_ALL)
    errors: list[str] = []

    def flood() -> None:
        try:
            for _ in range(10):
                pub.publish(Int32())
        except PublishError as exc:
            errors.append(str(exc))

    world.call_at(0.0, flood)
    world.run(until=1.0)
    assert errors and "outside a simulated thread" in errors[0]


def test_a_keep_last_writer_replaces_what_a_full_reader_holds_back():  # ROS2-BEHAVIOUR A4
    world = World(max_samples=5)
    pub, sub, seen = _pair(world, 3, KEEP_ALL, cost=0.1, period=0.01)
    world.run(until=10.0)
    st = sub.statistics()
    assert st.queued <= 5 and st.in_flight <= 3 and st.dropped_by_reason.get("overwritten", 0) > 0 and st.conserved
    assert pub.statistics().blocked == 0 and seen == sorted(seen)


def test_long_keep_all_runs_stay_bounded():  # the 400 s case: bounded, not 195,000 samples
    world = World(max_samples=5000)
    _, sub, _ = _pair(world, KEEP_ALL, KEEP_ALL, cost=0.002, period=0.001)
    world.run(until=400.0)
    st = sub.statistics()
    assert st.queued <= 5000 and st.in_flight <= 5000 and st.conserved
