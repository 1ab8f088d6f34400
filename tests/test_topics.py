import re

import pytest

from graphsim import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    PublisherEventCallbacks,
    QoSProfile,
    ReliabilityPolicy,
    SubscriptionEventCallbacks,
    World,
)
from graphsim.msgs.std_msgs import Int32, String
from graphsim.qos import QoSPolicyKind
from graphsim.transport.link import Link, LinkError
from tests.helpers import block_node_until, publish_at, traced_world


def test_keep_last_drops_oldest_while_the_callback_is_busy():  # ROS2-BEHAVIOUR A4, C6
    world, rec = traced_world()
    pub = world.create_node("talker").create_publisher(Int32, "t", 10)
    listener = world.create_node("listener")
    block_node_until(world, listener, 0.05, 5.0)
    seen = []
    listener.create_subscription(Int32, "t", lambda m: seen.append(m.data), 3)
    publish_at(world, pub, [(0.1 * i, i) for i in range(1, 11)])
    world.run(until=6.0)
    assert seen == [8, 9, 10]
    sub = world.statistics().subscription("/listener", "/t")
    assert sub.dropped_by_reason == {"queue_full": 7} and sub.high_water == 3 and sub.conserved
    drops = [e for e in rec.events() if e["kind"] == "drop"]
    assert [e["n"] for e in drops] == list(range(1, 8)) and {e["reason"] for e in drops} == {"queue_full"}


def test_reliable_keep_all_backs_up_instead_of_dropping():  # ROS2-BEHAVIOUR A4
    world = World(max_samples=3)
    pub = world.create_node("talker").create_publisher(Int32, "t", 10)
    listener = world.create_node("listener")
    block_node_until(world, listener, 0.05, 2.0)
    seen = []
    sub = listener.create_subscription(Int32, "t", lambda m: seen.append(m.data),
                                       QoSProfile(history=HistoryPolicy.KEEP_ALL))
    publish_at(world, pub, [(0.1 * i, i) for i in range(1, 11)])
    world.run(until=1.5)
    st = sub.statistics()
    assert (st.queued, st.in_flight, st.dropped) == (3, 7, 0) and st.conserved
    world.run(until=3.0)
    assert seen == list(range(1, 11)) and sub.statistics().dropped == 0


def test_best_effort_keep_all_refuses_at_the_resource_limit():  # ROS2-BEHAVIOUR A4 (graphsim model)
    world = World(max_samples=2)
    pub = world.create_node("talker").create_publisher(Int32, "t", QoSProfile(depth=5, reliability=2))
    listener = world.create_node("listener")
    block_node_until(world, listener, 0.05, 2.0)
    seen = []
    listener.create_subscription(Int32, "t", lambda m: seen.append(m.data),
                                 QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.BEST_EFFORT))
    publish_at(world, pub, [(0.1 * i, i) for i in range(1, 6)])
    world.run(until=3.0)
    assert seen == [1, 2]
    assert world.statistics().subscription("/listener", "/t").dropped_by_reason == {"resource_limit": 3}


TL = DurabilityPolicy.TRANSIENT_LOCAL
VOL = DurabilityPolicy.VOLATILE


@pytest.mark.parametrize("pub_dur, sub_dur, expected", [
    (TL, TL, [2, 3, 4, 9]),  # the writer's last depth (3) samples, then new ones
    (TL, VOL, [9]),  # connects, new messages only
    (VOL, TL, []),  # does not connect
])
def test_durability_for_late_joiners(pub_dur, sub_dur, expected):  # ROS2-BEHAVIOUR A5
    world = World()
    pub = world.create_node("talker").create_publisher(Int32, "t", QoSProfile(depth=3, durability=pub_dur))
    publish_at(world, pub, [(0.0, i) for i in range(5)] + [(2.0, 9)])
    seen = []
    world.call_at(1.0, lambda: world.create_node("late").create_subscription(
        Int32, "t", lambda m: seen.append(m.data), QoSProfile(depth=10, durability=sub_dur)))
    world.run(until=3.0)
    assert seen == expected


def test_transient_local_is_per_publisher():  # ROS2-BEHAVIOUR A5, I4
    world = World()
    qos = QoSProfile(depth=1, durability=TL)
    a = world.create_node("a").create_publisher(Int32, "t", qos)
    b = world.create_node("b").create_publisher(Int32, "t", qos)
    publish_at(world, a, [(0.0, 1), (0.1, 2)])
    publish_at(world, b, [(0.0, 10)])
    seen = []
    late_qos = QoSProfile(depth=10, durability=TL)
    world.call_at(1.0, lambda: world.create_node("late").create_subscription(
        Int32, "t", lambda m: seen.append(m.data), late_qos))
    world.run(until=2.0)
    assert seen == [2, 10]


def test_subscription_deadline_missed_events():  # ROS2-BEHAVIOUR A6
    world, rec = traced_world()
    pub = world.create_node("talker").create_publisher(Int32, "t", QoSProfile(depth=1, deadline=0.5))
    infos = []
    world.create_node("listener").create_subscription(
        Int32, "t", lambda m: None, QoSProfile(depth=1, deadline=1.0),
        event_callbacks=SubscriptionEventCallbacks(deadline=infos.append))
    publish_at(world, pub, [(0.5, 1), (1.0, 2)])  # then silence from t=1.0
    world.run(until=3.5)
    assert [(i.total_count, i.total_count_change) for i in infos] == [(1, 1), (2, 1)]
    missed = [e["t"] for e in rec.events() if e["kind"] == "qos_event" and e["event"] == "requested_deadline_missed"]
    assert missed == [2_000_000_000, 3_000_000_000]


def test_publisher_offered_deadline_missed():  # ROS2-BEHAVIOUR A6
    world = World()
    infos = []
    pub = world.create_node("talker").create_publisher(
        Int32, "t", QoSProfile(depth=1, deadline=1.0), event_callbacks=PublisherEventCallbacks(deadline=infos.append))
    publish_at(world, pub, [(0.5, 1)])
    world.run(until=3.0)
    assert [i.total_count for i in infos] == [1, 2] and pub.deadline_missed_count == 2


def test_lifespan_drops_old_samples():  # ROS2-BEHAVIOUR A6
    world = World()
    pub = world.create_node("talker").create_publisher(Int32, "t", QoSProfile(depth=10, lifespan=0.3))
    listener = world.create_node("listener")
    block_node_until(world, listener, 0.01, 1.0)
    seen = []
    listener.create_subscription(Int32, "t", lambda m: seen.append(m.data), 10)
    publish_at(world, pub, [(0.1, 1), (0.8, 2), (0.9, 3)])
    world.run(until=2.0)
    assert seen == [2, 3]
    assert world.statistics().subscription("/listener", "/t").dropped_by_reason == {"lifespan_expired": 1}


def test_incompatible_qos_never_connects_and_both_sides_warn():  # ROS2-BEHAVIOUR A7, B2, I3
    world = World()
    sensor = world.create_node("sensor")
    pub = sensor.create_publisher(String, "scan", QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT))
    mapper = world.create_node("mapper")
    got = []
    mapper.create_subscription(String, "scan", got.append, 5)
    pub.publish(String(data="x"))
    assert got == [] and pub.get_subscription_count() == 0 and sensor.count_subscribers("scan") == 1
    assert list(world.logs) == []  # the warning is an event handler: it runs when the executor takes it
    world.run(until=0.001)
    warns = [(r.name, r.text) for r in world.logs if r.severity.name == "WARN"]
    assert ("mapper", "New publisher discovered on topic 'scan', offering incompatible QoS. No messages will be "
            "received from it. Last incompatible policy: RELIABILITY") in warns
    assert ("sensor", "New subscription discovered on topic 'scan', requesting incompatible QoS. No messages will be "
            "sent to it. Last incompatible policy: RELIABILITY") in warns
    assert pub.statistics().dropped_by_reason == {"incompatible_qos": 1}


def test_incompatible_qos_event_callback_replaces_the_warning():  # ROS2-BEHAVIOUR A7
    world = World()
    events = []
    world.create_node("sub").create_subscription(
        String, "x", lambda m: None, QoSProfile(depth=1, durability=TL),
        event_callbacks=SubscriptionEventCallbacks(incompatible_qos=events.append))
    world.create_node("pub").create_publisher(String, "x", 1)
    world.run(until=0.1)
    assert [(e.total_count, e.last_policy_kind) for e in events] == [(1, QoSPolicyKind.DURABILITY)]
    assert events[0].last_policy_kind.name == "DURABILITY"  # rclpy's enum, as rclpy.qos.QoSPolicyKind
    assert [r.name for r in world.logs] == ["pub"]  # only the side without a callback logs


def test_publish_without_subscribers():  # ROS2-BEHAVIOUR B1
    world, rec = traced_world()
    node = world.create_node("lonely")
    vol = node.create_publisher(String, "a", 10)
    tl = node.create_publisher(String, "b", QoSProfile(depth=2, durability=TL))
    for _ in range(3):
        vol.publish(String())
        tl.publish(String())
    assert vol.statistics().dropped_by_reason == {"no_subscribers": 3}
    assert tl.statistics().dropped_by_reason == {} and len(tl._writer) == 2
    assert [e["reason"] for e in rec.events() if e["kind"] == "drop"] == ["no_subscribers"] * 3


def test_subscription_count_vs_count_subscribers():  # ROS2-BEHAVIOUR B2
    world = World()
    n = world.create_node("n")
    pub = n.create_publisher(String, "t", QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT))
    n.create_subscription(String, "t", lambda m: None, QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT))
    n.create_subscription(String, "t", lambda m: None, 1)  # reliable: incompatible
    assert pub.get_subscription_count() == 1 and n.count_subscribers("t") == 2 and n.count_publishers("/t") == 1


def test_per_pair_order_survives_jitter():  # ROS2-BEHAVIOUR B3
    world = World(seed=3)
    world.set_link(latency=0.01, jitter=0.2)
    pubs = [world.create_node(f"p{i}").create_publisher(Int32, "t", 100) for i in range(2)]
    seen = []
    world.create_node("s").create_subscription(Int32, "t", lambda m: seen.append(m.data), 100)
    for i in range(50):
        world.call_at(0.01 * i, lambda i=i: pubs[0].publish(Int32(data=i)))
        world.call_at(0.01 * i, lambda i=i: pubs[1].publish(Int32(data=1000 + i)))
    world.run(until=2.0)
    a = [v for v in seen if v < 1000]
    b = [v for v in seen if v >= 1000]
    assert a == list(range(50)) and b == [1000 + i for i in range(50)]
    assert seen != sorted(seen, key=lambda v: (v % 1000, v))  # the two publishers do interleave freely


def test_intra_process_still_matches_qos():  # ROS2-BEHAVIOUR B4
    world = World()
    n = world.create_node("n")
    got = []
    n.create_subscription(Int32, "t", got.append, 1)
    n.create_publisher(Int32, "t", QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)).publish(Int32())
    world.run(until=0.1)
    assert got == []


def test_link_latency_loss_and_reliable_retransmission():
    world = World(seed=1)
    world.set_link(topic="/lossy", latency=0.05, loss=0.5)
    talker = world.create_node("talker")
    be = talker.create_publisher(Int32, "lossy", QoSProfile(depth=100, reliability=ReliabilityPolicy.BEST_EFFORT))
    rel = talker.create_publisher(Int32, "lossy", 100)
    listener = world.create_node("listener")
    got_be, got_rel = [], []
    listener.create_subscription(Int32, "lossy", lambda m: got_be.append(m.data),
                                 QoSProfile(depth=100, reliability=ReliabilityPolicy.BEST_EFFORT))
    world.create_node("l2").create_subscription(Int32, "lossy", lambda m: got_rel.append((world.now, m.data)), 100)
    for i in range(100):
        world.call_at(0.01 * i, lambda i=i: (be.publish(Int32(data=i)), rel.publish(Int32(data=1000 + i))))
    world.run(until=10.0)
    st = world.statistics().subscription("/listener", "/lossy")
    assert st.sent == 200 and 60 < st.dropped_by_reason["link_loss"] < 140 and st.conserved  # both publishers
    reliable = [v for _, v in got_rel if v >= 1000]
    assert reliable == [1000 + i for i in range(100)]  # RELIABLE loses nothing, keeps order
    assert min(t for t, _ in got_rel) >= 0.05  # latency applies


def test_bandwidth_serialises_samples():
    world = World()
    world.set_link(bandwidth=1000.0)  # bytes per second
    pub = world.create_node("talker").create_publisher(String, "t", 10)
    times = []
    world.create_node("listener").create_subscription(String, "t", lambda m: times.append(world.now), 10)
    world.call_at(0.0, lambda: [pub.publish(String(data="x" * 91)) for _ in range(3)])  # 100 bytes each
    world.run(until=1.0)
    assert times == pytest.approx([0.1, 0.2, 0.3])


def test_link_validation():
    with pytest.raises(LinkError, match=r"loss must be a probability in \[0, 1\)"):
        Link(loss=1.0)
    with pytest.raises(ValueError, match="latency"):
        Link(latency=-1)
    with pytest.raises(LinkError, match="bandwidth"):
        Link(bandwidth=0)


def test_type_mismatch_does_not_connect():
    world = World()
    a = world.create_node("a").create_publisher(Int32, "t", 1)
    got = []
    world.create_node("b").create_subscription(String, "t", got.append, 1)
    a.publish(Int32())
    assert got == [] and a.statistics().dropped_by_reason == {"incompatible_type": 1}
    assert sum("will not connect" in r.text for r in world.logs) == 2


def test_publish_checks_the_message_type():
    pub = World().create_node("n").create_publisher(Int32, "t", 1)
    with pytest.raises(TypeError, match="publisher on /t expects std_msgs/msg/Int32, got String"):
        pub.publish(String())


def test_destroyed_subscription_accounts_for_queued_samples():
    world = World()
    pub = world.create_node("talker").create_publisher(Int32, "t", 10)
    listener = world.create_node("listener")
    block_node_until(world, listener, 0.01, 5.0)
    sub = listener.create_subscription(Int32, "t", lambda m: None, 10)
    publish_at(world, pub, [(0.1, 1), (0.2, 2)])
    world.call_at(0.5, lambda: listener.destroy_subscription(sub))
    world.run(until=1.0)
    st = sub.statistics()
    assert st.dropped_by_reason == {"destroyed": 2} and st.conserved
    assert pub.get_subscription_count() == 0


def test_manual_liveliness_lost_and_regained():  # ROS2-BEHAVIOUR A6
    world, rec = traced_world()
    lost, changed = [], []
    qos = QoSProfile(depth=1, liveliness=LivelinessPolicy.MANUAL_BY_TOPIC, liveliness_lease_duration=1.0)
    pub = world.create_node("heart").create_publisher(
        Int32, "beat", qos, event_callbacks=PublisherEventCallbacks(liveliness=lost.append))
    sub = world.create_node("watch").create_subscription(
        Int32, "beat", lambda m: None, qos,
        event_callbacks=SubscriptionEventCallbacks(liveliness=lambda i: changed.append((world.now, i))))
    publish_at(world, pub, [(0.5, 1)])  # alive until 1.5, then silent
    world.call_at(3.0, pub.assert_liveliness)  # alive again
    world.run(until=3.5)
    assert [(i.total_count, i.total_count_change) for i in lost] == [(1, 1)]
    # Its first assertion makes it alive for the reader (alive +1, not_alive unchanged), then lost and regained.
    assert [(t, i.alive_count, i.not_alive_count, i.alive_count_change, i.not_alive_count_change)
            for t, i in changed] == [(0.5, 1, 0, 1, 0), (1.5, 0, 1, -1, 1), (3.0, 1, 0, 1, -1)]
    assert sub.alive_publisher_count == 1 and pub.liveliness_lost_count == 1
    assert [e["event"] for e in rec.events() if e["kind"] == "qos_event"] == [
        "liveliness_changed", "liveliness_lost", "liveliness_changed", "liveliness_changed"]


def test_automatic_liveliness_is_lost_a_lease_after_the_node_dies():  # ROS2-BEHAVIOUR A6
    world = World()
    qos = QoSProfile(depth=1, liveliness=LivelinessPolicy.AUTOMATIC, liveliness_lease_duration=0.5)
    node = world.create_node("heart")
    node.create_publisher(Int32, "beat", qos)  # never publishes: AUTOMATIC needs nothing
    changed = []
    world.create_node("watch").create_subscription(
        Int32, "beat", lambda m: None, qos,
        event_callbacks=SubscriptionEventCallbacks(liveliness=lambda i: changed.append((world.now, i.alive_count))))
    world.call_at(2.0, lambda: node.crash("killed"))
    world.run(until=5.0)
    assert changed == [(0.0, 1), (2.5, 0)]  # alive from discovery on (AUTOMATIC), lost a lease after the crash


def test_a_writer_destroyed_normally_leaves_the_alive_count():  # ROS2-BEHAVIOUR A6 (DDS's counts)
    world = World()
    node = world.create_node("talker")
    pub = node.create_publisher(Int32, "beat", 1)  # an infinite lease: alive while it exists
    changed = []
    world.create_node("watch").create_subscription(
        Int32, "beat", lambda m: None, 1,
        event_callbacks=SubscriptionEventCallbacks(liveliness=lambda i: changed.append(
            (world.now, i.alive_count, i.not_alive_count, i.alive_count_change, i.not_alive_count_change))))
    world.call_at(1.0, lambda: node.destroy_publisher(pub))
    world.run(until=2.0)
    assert changed == [(0.0, 1, 0, 1, 0), (1.0, 0, 0, -1, 0)]


def test_a_crashed_node_replays_nothing_and_leaves_after_its_participant_lease():
    world = World(participant_lease=5.0)
    node = world.create_node("map_server")
    pub = node.create_publisher(Int32, "map", QoSProfile(depth=1, durability=TL))
    world.call_at(0.0, lambda: pub.publish(Int32(data=7)))
    world.call_at(1.0, lambda: node.crash("killed"))
    got = []
    late = world.create_node("late")
    world.call_at(2.0, lambda: late.create_subscription(Int32, "map", lambda m: got.append(m.data),
                                                        QoSProfile(depth=1, durability=TL)))
    counts = []
    world.call_at(3.0, lambda: counts.append(late.count_publishers("map")))
    world.call_at(6.5, lambda: counts.append(late.count_publishers("map")))
    world.run(until=7.0)
    assert got == []  # nothing leaves a crashed node's process, its TRANSIENT_LOCAL history neither
    assert counts == [1, 0] and node.gone  # still discovered until the lease (1 + 5 s) runs out, then gone


def test_deadline_events_are_coalesced_while_the_executor_is_busy():  # ROS2-BEHAVIOUR A6, C6
    # The case: a 10 ms deadline and a listener busy for one second: one callback, not ~100.
    world = World()
    events = []
    listener = world.create_node("listener")
    listener.create_subscription(String, "x", lambda m: None, QoSProfile(depth=1, deadline=0.01),
                                 event_callbacks=SubscriptionEventCallbacks(deadline=events.append))
    block_node_until(world, listener, 0.005, 1.0)
    world.run(until=1.0)
    assert events == []  # busy until 1.005 s: the handler has not run yet
    world.run(until=1.006)
    assert len(events) == 1
    assert events[0].total_count == 100 and events[0].total_count_change == 100
    world.run(until=1.0305)
    assert [(e.total_count, e.total_count_change) for e in events[1:]] == [(101, 1), (102, 1), (103, 1)]


def test_incompatible_events_coalesce_into_one_status():  # ROS2-BEHAVIOUR A7
    world = World()
    events = []
    world.create_node("sub").create_subscription(
        String, "x", lambda m: None, QoSProfile(depth=1, durability=TL),
        event_callbacks=SubscriptionEventCallbacks(incompatible_qos=events.append))
    for i in range(3):
        world.create_node(f"pub{i}").create_publisher(String, "x", 1)
    world.run(until=0.1)
    assert [(e.total_count, e.total_count_change, e.last_policy_kind) for e in events] == [
        (3, 3, QoSPolicyKind.DURABILITY)]


def test_use_default_callbacks_false_silences_the_warning():
    world = World()
    world.create_node("sub").create_subscription(
        String, "x", lambda m: None, QoSProfile(depth=1, durability=TL),
        event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False))
    world.create_node("pub").create_publisher(String, "x", 1, event_callbacks=PublisherEventCallbacks(
        use_default_callbacks=False))
    world.run(until=0.1)
    assert list(world.logs) == []


def test_matched_events_count_connections_made_and_gone():  # rmw's matched status
    world = World()
    got = []
    sub = world.create_node("l").create_subscription(
        String, "t", lambda m: None, 10,
        event_callbacks=SubscriptionEventCallbacks(matched=lambda i: got.append(
            (world.now, i.total_count, i.total_count_change, i.current_count, i.current_count_change))))
    talker = world.create_node("talker")
    first = talker.create_publisher(String, "t", 10)
    world.call_at(0.5, lambda: talker.create_publisher(String, "t", 10))
    world.call_at(1.0, lambda: talker.destroy_publisher(first))
    world.run(until=2.0)
    assert got == [(0.0, 1, 1, 1, 1), (0.5, 2, 1, 2, 1), (1.0, 2, 0, 1, -1)]
    assert sub.get_publisher_count() == 1


def test_endpoint_infos_are_rclpys():  # ROS2-BEHAVIOUR B2: what get_*_info_by_topic returns
    from graphsim.transport.discovery import GID_BYTES, TopicEndpointInfo, TopicEndpointTypeEnum

    world = World()
    cam = world.create_node("camera", namespace="/robot")
    pub = cam.create_publisher(Int32, "frames", QoSProfile(depth=3, reliability=ReliabilityPolicy.BEST_EFFORT))
    world.create_node("viewer").create_subscription(Int32, "/robot/frames", lambda m: None, 7)
    (info,) = cam.get_publishers_info_by_topic("frames")
    (reader,) = cam.get_subscriptions_info_by_topic("/robot/frames")
    assert (info.node_name, info.node_namespace, info.topic_type) == ("camera", "/robot", "std_msgs/msg/Int32")
    assert info.endpoint_type == TopicEndpointTypeEnum.PUBLISHER and reader.endpoint_type == 2
    assert len(info.endpoint_gid) == GID_BYTES and int.from_bytes(bytes(info.endpoint_gid), "big") == pub.gid
    assert info.qos_profile.depth == 3 and reader.qos_profile.depth == 7
    assert "Endpoint type: PUBLISHER" in str(info) and "Reliability: BEST_EFFORT" in str(info)
    assert TopicEndpointInfo(node_name="a") == TopicEndpointInfo(node_name="a") != TopicEndpointInfo()
    with pytest.raises(AssertionError):
        TopicEndpointInfo(node_name=3)  # type: ignore[arg-type]
    assert str(TopicEndpointInfo()).splitlines()[4:8] == [
        "Endpoint type: INVALID", "GID: ", "QoS profile:", "  Reliability: UNKNOWN"]


def test_a_callback_may_take_the_message_info():  # rclpy's MessageInfo callbacks (Subscription.CallbackType)
    from graphsim.errors import CallbackSignatureError
    from graphsim.transport.topics import SubscriptionCallbackType

    world = World()
    talker = world.create_node("talker")
    pub = talker.create_publisher(Int32, "n", 10)
    talker.create_timer(0.5, lambda: pub.publish(Int32(data=1)))
    got = []
    listener = world.create_node("listener")
    sub = listener.create_subscription(Int32, "n", lambda m, info: got.append(info), 10, cost=0.1)
    plain = listener.create_subscription(Int32, "n", lambda m: None, 10)
    raw = []
    listener.create_subscription(Int32, "n", lambda b, info: raw.append((b, info["publication_sequence_number"])),
                                 10, raw=True)
    world.run(until=1.2)
    # stamped when taken (before the cost), numbered by the writer and by this reader
    assert got == [{"source_timestamp": 500_000_000, "received_timestamp": 500_000_000,
                    "publication_sequence_number": 1, "reception_sequence_number": 1},
                   {"source_timestamp": 1_000_000_000, "received_timestamp": 1_000_000_000,
                    "publication_sequence_number": 2, "reception_sequence_number": 2}]
    assert [n for _, n in raw] == [1, 2] and all(isinstance(b, bytes) for b, _ in raw)
    assert sub._callback_type is SubscriptionCallbackType.WithMessageInfo
    assert plain._callback_type is sub.CallbackType.MessageOnly
    with pytest.raises(CallbackSignatureError, match=r"one argument .* or two") as err:
        listener.create_subscription(Int32, "n", lambda a, b, c: None, 10)
    assert isinstance(err.value, RuntimeError)  # what rclpy raises
    assert listener.create_subscription(Int32, "n", print, 10)._callback_type is sub.CallbackType.MessageOnly


@pytest.mark.parametrize("wrong, kind", [
    ("AddTwoInts", "a service type (it goes to create_service or create_client)"),
    ("Fibonacci", "an action type"), ("int", "a class that is no message, service or action type"),
    ("text", "a str, not a type"), ("Int32", "a message type (it goes to a publisher or subscription)")])
def test_each_entity_needs_its_kind_of_interface_type(wrong, kind):
    from graphsim.errors import InterfaceTypeError
    from graphsim.msgs.action_tutorials_interfaces import Fibonacci
    from graphsim.msgs.example_interfaces import AddTwoInts
    from graphsim.transport.actions import ActionClient, ActionServer

    given = {"AddTwoInts": AddTwoInts, "Fibonacci": Fibonacci, "int": int, "text": "std_msgs/msg/String",
             "Int32": Int32}[wrong]
    node = World().create_node("n")
    makers = {"message": [lambda: node.create_publisher(given, "t", 10),
                          lambda: node.create_subscription(given, "t", lambda m: None, 10)],
              "service": [lambda: node.create_service(given, "s", lambda rq, rs: rs),
                          lambda: node.create_client(given, "s")],
              "action": [lambda: ActionServer(node, given, "a", lambda gh: None),
                         lambda: ActionClient(node, given, "a")]}
    wanted_kinds = [k for k in makers if not kind.startswith(("a " + k, "an " + k))]
    assert len(wanted_kinds) == (2 if wrong in ("AddTwoInts", "Fibonacci", "Int32") else 3)
    for wanted in wanted_kinds:
        for make in makers[wanted]:
            with pytest.raises(InterfaceTypeError, match=f"needs an? {wanted} type such as .*; .* is "
                                                         f"{re.escape(kind)}") as err:
                make()
            assert isinstance(err.value, RuntimeError)  # rclpy's error for a wrong kind of type
