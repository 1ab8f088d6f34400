"""What a subscriber receives is what was published: every sample is a snapshot (rclpy serializes at publish)."""

from graphsim import ActionClient, ActionServer, DurabilityPolicy, QoSProfile, World
from graphsim.msgs.example_interfaces import AddTwoInts, Fibonacci
from graphsim.msgs.std_msgs import Int32, String
from tests.helpers import count_copies, count_reads


def test_a_reused_message_is_taken_as_it_was_published():
    # The case: one Int32 reused by a 10 ms timer, taken behind a 50 ms callback.
    world = World()
    node = world.create_node("talker")
    pub = node.create_publisher(Int32, "n", 10)
    msg = Int32()

    def tick() -> None:
        pub.publish(msg)
        msg.data += 1

    node.create_timer(0.01, tick)
    got: list[int] = []
    world.create_node("slow").create_subscription(Int32, "n", lambda m: got.append(m.data), 10, cost=0.05)
    world.set_link(topic="/n", latency=0.003)
    world.run(until=0.2)
    assert got == [0, 1, 2]


def test_each_subscriber_gets_its_own_object():
    world = World()
    pub = world.create_node("talker").create_publisher(Int32, "n", 10)
    seen: dict[str, list[object]] = {"a": [], "b": []}

    def grab(who: str):
        def cb(m: Int32) -> None:
            seen[who].append(m)
            m.data = -1  # one subscriber changing its message changes nothing the other sees
        return cb

    world.create_node("a").create_subscription(Int32, "n", grab("a"), 10)
    world.create_node("b").create_subscription(Int32, "n", grab("b"), 10, cost=0.01)
    original = Int32(data=7)
    world.call_at(0.0, lambda: pub.publish(original))
    world.run(until=0.1)
    a, b = seen["a"][0], seen["b"][0]
    assert a is not b and a is not original and b is not original
    assert b.data == -1 and original.data == 7  # b saw 7 (then set -1 itself); the publisher's object untouched


def test_n_readers_cost_n_copies(monkeypatch):
    # The publish-time snapshot is handed to its last taker (nobody else can reach it then); every
    # earlier taker copies it. Three readers: the snapshot and two more copies, not four.
    copies = count_copies(monkeypatch, Int32)
    world = World()
    pub = world.create_node("talker").create_publisher(Int32, "n", 10)
    got: list[Int32] = []
    for i, cost in enumerate((0.0, 0.01, 0.02)):
        world.create_node(f"r{i}").create_subscription(Int32, "n", got.append, 10, cost=cost)
    original = Int32(data=7)
    world.call_at(0.0, lambda: pub.publish(original))
    world.run(until=0.1)
    assert copies[0] == 3
    assert [m.data for m in got] == [7, 7, 7]
    assert len({id(m) for m in [*got, original]}) == 4


def test_a_reader_that_dropped_a_sample_still_counts_as_its_holder(monkeypatch):  # ROS2-BEHAVIOUR A1
    # Three samples in one instant: reader "full" (depth 1) keeps only the newest, so samples 1 and 2
    # are pushed out of it. A drop does not release the snapshot (the safe side): "all" copies them.
    copies = count_copies(monkeypatch, Int32)
    world = World()
    pub = world.create_node("talker").create_publisher(Int32, "n", 10)
    full: list[int] = []
    everything: list[Int32] = []
    world.create_node("full").create_subscription(Int32, "n", lambda m: full.append(m.data), 1, cost=0.05)
    world.create_node("all").create_subscription(Int32, "n", everything.append, 10, cost=0.02)
    msg = Int32()

    def burst() -> None:
        for n in (1, 2, 3):
            msg.data = n
            pub.publish(msg)

    world.call_at(0.0, burst)
    world.run(until=0.5)
    assert full == [3] and [m.data for m in everything] == [1, 2, 3]
    # 3 snapshots; "all" copies samples 1 and 2; "full" takes sample 3 first (a copy), "all" gets its snapshot
    assert copies[0] == 6


def test_a_late_joiners_history_is_copied_for_every_taker(monkeypatch):  # ROS2-BEHAVIOUR A5
    copies = count_copies(monkeypatch, String)
    world = World()
    qos = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    pub = world.create_node("map").create_publisher(String, "map", qos)
    got: list[String] = []
    world.create_node("early").create_subscription(String, "map", got.append, qos)
    world.call_at(0.0, lambda: pub.publish(String(data="v1")))
    world.call_at(0.5, lambda: world.create_node("late").create_subscription(String, "map", got.append, qos))
    world.run(until=1.0)
    assert [m.data for m in got] == ["v1", "v1"] and got[0] is not got[1]
    assert copies[0] == 3  # the writer history keeps the snapshot: each of the two takers copies it


def test_nested_sequences_are_copied_deeply():
    world = World()
    pub = world.create_node("p").create_publisher(Fibonacci.Result, "r", 10)
    got: list[list[int]] = []
    world.create_node("s").create_subscription(Fibonacci.Result, "r", lambda m: got.append(list(m.sequence)), 10,
                                               cost=0.01)
    msg = Fibonacci.Result(sequence=[0, 1])

    def twice() -> None:
        pub.publish(msg)
        msg.sequence.append(1)  # mutated in place right after publish
        pub.publish(msg)

    world.call_at(0.0, twice)
    world.run(until=0.1)
    assert got == [[0, 1], [0, 1, 1]]


def test_transient_local_replay_is_the_publish_time_content():  # ROS2-BEHAVIOUR A5
    world = World()
    qos = QoSProfile(depth=2, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    pub = world.create_node("map").create_publisher(String, "map", qos)
    msg = String(data="v1")
    world.call_at(0.0, lambda: pub.publish(msg))
    world.call_at(0.1, lambda: setattr(msg, "data", "changed later"))
    got: list[str] = []
    world.call_at(0.5, lambda: world.create_node("late").create_subscription(
        String, "map", lambda m: got.append(m.data), qos))
    world.run(until=1.0)
    assert got == ["v1"]


def test_service_request_and_response_are_snapshots():  # ROS2-BEHAVIOUR E1
    world = World()
    kept: list[AddTwoInts.Response] = []

    def add(req: AddTwoInts.Request, res: AddTwoInts.Response) -> AddTwoInts.Response:
        res.sum = req.a + req.b
        kept.append(res)
        return res

    world.create_node("s").create_service(AddTwoInts, "add", add, cost=0.01)
    client = world.create_node("c").create_client(AddTwoInts, "add")
    req = AddTwoInts.Request(a=1, b=2)
    futures = []

    def call() -> None:
        futures.append(client.call_async(req))
        req.a = 100  # changed after sending: the server still sees 1 + 2

    world.call_at(0.0, call)
    world.run(until=0.1)
    response = futures[0].result()
    assert response.sum == 3 and response is not kept[0]
    kept[0].sum = 0  # the server's object is its own
    assert response.sum == 3


def test_action_feedback_and_result_are_snapshots():
    world = World()
    feedback = Fibonacci.Feedback()

    def execute(gh):
        from graphsim import sleep

        for i in range(3):
            feedback.sequence = [i]
            gh.publish_feedback(feedback)  # one feedback object, reused
            feedback.sequence.append(99)
            sleep(0.1)
        gh.succeed()
        result = Fibonacci.Result(sequence=[1, 2])
        results.append(result)
        return result

    results: list[Fibonacci.Result] = []
    ActionServer(world.create_node("server"), Fibonacci, "fib", execute)
    client = ActionClient(world.create_node("client"), Fibonacci, "fib")
    seen: list[list[int]] = []
    handles = []
    goal = Fibonacci.Goal(order=3)

    def send() -> None:
        fut = client.send_goal_async(goal, feedback_callback=lambda fb: seen.append(list(fb.feedback.sequence)))
        goal.order = 50  # the server got order 3
        fut.add_done_callback(lambda f: handles.append(f.result()))

    world.call_at(0.0, send)
    world.run(until=0.2)
    result_future = handles[0].get_result_async()
    world.run(until=2.0)
    assert seen == [[0], [1], [2]]
    got = result_future.result().result
    assert list(got.sequence) == [1, 2] and got is not results[0]


def test_parameter_events_are_snapshots():  # ROS2-BEHAVIOUR G4
    world = World()
    node = world.create_node("tuned")
    node._setup_ros_endpoints()  # what an rclpy node has (G5): /parameter_events among them
    node.declare_parameter("gain", 1.0)
    from graphsim.msgs.rcl_interfaces import ParameterEvent

    events: list[ParameterEvent] = []
    world.create_node("watcher").create_subscription(ParameterEvent, "/parameter_events", events.append, 10)
    from graphsim.transport.parameters import Parameter

    world.call_at(0.1, lambda: node.set_parameters([Parameter("gain", value=2.0)]))
    world.call_at(0.2, lambda: node.set_parameters([Parameter("gain", value=3.0)]))
    world.run(until=1.0)
    values = [e.changed_parameters[0].value.double_value for e in events if e.changed_parameters]
    assert values == [2.0, 3.0]


def test_a_user_changing_the_action_status_array_changes_nothing_for_others():
    # graphsim publishes status arrays without a copy (built afresh); any user reader still gets its own.
    from graphsim.msgs.action_msgs import GoalStatusArray
    from graphsim.qos import qos_profile_action_status_default

    world = World()

    def execute(gh):
        from graphsim import sleep

        sleep(0.5)
        gh.succeed()
        return Fibonacci.Result()

    ActionServer(world.create_node("server"), Fibonacci, "fib", execute)
    client = ActionClient(world.create_node("client"), Fibonacci, "fib")
    seen: list[list[int]] = []

    def vandal(msg: GoalStatusArray) -> None:
        for status in msg.status_list:
            status.status = 99

    world.create_node("vandal").create_subscription(GoalStatusArray, "/fib/_action/status", vandal,
                                                    qos_profile_action_status_default)
    world.create_node("watcher").create_subscription(
        GoalStatusArray, "/fib/_action/status", lambda m: seen.append([s.status for s in m.status_list]),
        qos_profile_action_status_default)
    handles = []
    world.call_at(0.0, lambda: client.send_goal_async(Fibonacci.Goal(order=1)).add_done_callback(
        lambda f: handles.append(f.result())))
    world.run(until=2.0)
    assert 99 not in [s for statuses in seen for s in statuses] and seen[-1] == [4]
    assert handles[0].status == 4  # the client's own view (STATUS_SUCCEEDED)


def _camera(world: World, readers: dict[str, object], depth: int = 10):
    """A camera publishing one reused 4-pixel frame, and a reader per callback."""
    from graphsim.msgs.sensor_msgs import Image

    pub = world.create_node("camera").create_publisher(Image, "image", 10)
    frame = Image(height=1, width=4, encoding="mono8", step=4, data=bytes([1, 2, 3, 4]))
    for i, (name, cb) in enumerate(readers.items()):
        world.create_node(name).create_subscription(Image, "image", cb, depth, cost=0.01 * i)
    return pub, frame


def test_a_reader_that_never_reads_the_pixels_never_copies_them(monkeypatch):  # ROS2-BEHAVIOUR A5
    from graphsim.msgs.sensor_msgs import Image

    copies = count_copies(monkeypatch, Image)
    reads = count_reads(monkeypatch, Image, "data")
    world = World()
    widths: list[int] = []
    pixels: list[list[int]] = []
    pub, frame = _camera(world, {"meta": lambda m: widths.append(m.width), "viewer": lambda m: pixels.append(
        list(m.data))})
    world.call_at(0.0, lambda: pub.publish(frame))
    world.run(until=0.1)
    assert widths == [4] and pixels == [[1, 2, 3, 4]]
    # One snapshot at publish; the viewer's first read of data copies it; "meta" never pays for the pixels.
    assert copies[0] == 1 and reads[0] == 1


def test_views_of_one_snapshot_never_see_each_others_changes():  # ROS2-BEHAVIOUR A5
    world = World()
    kept: list[object] = []

    def vandal(m) -> None:
        m.data[0] = 99  # in place, in its own copy
        m.header.frame_id = "vandal"

    pub, frame = _camera(world, {"vandal": vandal, "keeper": kept.append})
    world.call_at(0.0, lambda: pub.publish(frame))
    world.call_at(0.001, lambda: frame.data.append(5))  # the publisher changes its own message after publish
    world.run(until=0.1)
    (m,) = kept  # took the sample after the vandal, and reads it only now
    assert list(m.data) == [1, 2, 3, 4] and m.header.frame_id == ""
    assert list(frame.data) == [1, 2, 3, 4, 5]


def test_a_field_assigned_before_it_is_read_is_the_readers_own(monkeypatch):
    from graphsim.msgs.sensor_msgs import Image

    reads = count_reads(monkeypatch, Image, "data")
    world = World()
    relayed: list[object] = []
    out = world.create_node("relay_out").create_publisher(Image, "out", 10)

    def relay(m) -> None:
        m.data = bytes([7])  # never read: nothing copied from the snapshot
        out.publish(m)
        m.data.append(8)  # after the publish: the relay's own business

    pub, frame = _camera(world, {"relay": relay, "other": lambda m: None})
    world.create_node("sink").create_subscription(Image, "out", relayed.append, 10)
    world.call_at(0.0, lambda: pub.publish(frame))
    world.run(until=0.1)
    assert [list(m.data) for m in relayed] == [[7]] and reads[0] == 0


def test_relaying_an_unread_frame_copies_no_pixels(monkeypatch):  # ROS2-BEHAVIOUR A5
    from graphsim.msgs.sensor_msgs import Image

    reads = count_reads(monkeypatch, Image, "data")
    world = World()
    out = world.create_node("relay_out").create_publisher(Image, "out", 10)
    relayed: list[object] = []
    pub, frame = _camera(world, {"relay": out.publish, "other": lambda m: None})
    world.create_node("sink").create_subscription(Image, "out", relayed.append, 10)
    world.call_at(0.0, lambda: pub.publish(frame))
    world.run(until=0.1)
    assert reads[0] == 0  # the relay's snapshot reads the same untouched pixels
    (m,) = relayed
    assert list(m.data) == [1, 2, 3, 4] and reads[0] == 1


def test_a_view_is_a_message_like_any_other():
    import copy
    import pickle

    from graphsim.msgs.sensor_msgs import Image

    frame = Image(height=1, width=2, encoding="mono8", step=2, data=bytes([5, 6]))
    view = frame._copy()._view()
    assert view == frame and repr(view) == repr(frame)
    assert pickle.loads(pickle.dumps(frame._copy()._view())) == frame
    assert copy.deepcopy(frame._copy()._view()) == frame and copy.copy(frame._copy()._view()) == frame
    assert view.serialized_size() == frame.serialized_size()
    assert [getattr(frame, s) for s in type(frame).__slots__][-2:] == [None, 0]  # code may read every slot
    try:
        view.pixels  # noqa: B018
    except AttributeError as e:
        assert "pixels" in str(e)
    else:
        raise AssertionError("an unknown attribute must raise AttributeError")


def test_a_subclass_of_a_message_type_is_snapshotted_as_its_type():  # ROS2-BEHAVIOUR A5
    from graphsim.msgs import define_message

    Base = define_message("graphsim_test/msg/Tagged", {"tag": "string", "values": "sequence<int32>"})

    class Mine(Base):  # type: ignore[misc,valid-type]
        pass

    world = World()
    pub = world.create_node("p").create_publisher(Base, "tagged", 10)
    got: list[object] = []
    for name in ("a", "b"):
        world.create_node(name).create_subscription(Base, "tagged", got.append, 10)
    world.call_at(0.0, lambda: pub.publish(Mine(tag="x", values=[1, 2])))
    world.run(until=0.1)
    assert [type(m) for m in got] == [Base, Base]  # the topic's type, as rclpy deserializes it
    assert [(m.tag, list(m.values)) for m in got] == [("x", [1, 2])] * 2


def test_a_float32_field_arrives_as_the_nearest_float32():  # ROS2-BEHAVIOUR A5 (what crosses the wire)
    import copy

    from graphsim.msgs.sensor_msgs import Range
    from graphsim.msgs.std_msgs import Float32

    world = World()
    pub = world.create_node("p").create_publisher(Float32, "f", 10)
    got: list[float] = []
    world.create_node("s").create_subscription(Float32, "f", lambda m: got.append(m.data), 10)
    ranges: list[float] = []
    rpub = world.create_node("r").create_publisher(Range, "range", 10)
    world.create_node("rs").create_subscription(Range, "range", lambda m: ranges.append(m.range), 10)
    mine = Float32(data=0.1)
    world.call_at(0.0, lambda: (pub.publish(mine), pub.publish(Float32(data=1e300)), rpub.publish(Range(range=1.3))))
    world.run(until=1.0)
    assert got == [0.10000000149011612, float("inf")] and ranges == [1.2999999523162842]
    assert mine.data == 0.1 and copy.deepcopy(mine).data == 0.1 == copy.copy(mine).data  # the sender's own: a double
    from graphsim.msgs import define_message
    from graphsim.msgs.turtlesim import Pose

    Nest = define_message("demo/msg/Nest", {"p": "turtlesim/msg/Pose", "ps": "sequence<turtlesim/msg/Pose>"})
    nest = Nest(p=Pose(x=0.1), ps=[Pose(x=0.1)])
    assert (copy.deepcopy(nest).p.x, copy.deepcopy(nest).ps[0].x) == (0.1, 0.1)  # nested ones too
    assert (nest._copy().p.x, nest._copy().ps[0].x) == (0.10000000149011612, 0.10000000149011612)
