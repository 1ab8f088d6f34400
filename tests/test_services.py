import pytest

from graphsim import (
    CallbackError,
    GraphsimError,
    MultiThreadedExecutor,
    MutuallyExclusiveCallbackGroup,
    ServiceDeadlockError,
    ServiceTimeoutError,
    World,
    sleep,
)
from graphsim.msgs.example_interfaces import AddTwoInts
from graphsim.observe.trace import Recorder
from tests.helpers import traced_world


def adder(world, name="server", cost=None, log=None):
    node = world.create_node(name)

    def add(req, res):
        if log is not None:
            log.append((world.now, req.a))
        res.sum = req.a + req.b
        return res

    return node, node.create_service(AddTwoInts, "add_two_ints", add, cost=cost)


def test_round_trip_and_default_qos():  # ROS2-BEHAVIOUR E1
    world = World()
    _, srv = adder(world)
    client = world.create_node("c").create_client(AddTwoInts, "add_two_ints")
    assert srv.qos_profile.short() == "KEEP_LAST(10) RELIABLE VOLATILE" == client.qos_profile.short()
    fut = client.call_async(AddTwoInts.Request(a=2, b=3))
    world.run(until=0.1)
    assert fut.done() and fut.result().sum == 5 and client.service_is_ready()


def test_callback_must_return_a_response():  # ROS2-BEHAVIOUR E1
    world = World()
    world.create_node("s").create_service(AddTwoInts, "add", lambda req, res: None)
    world.create_node("c").create_client(AddTwoInts, "add").call_async(AddTwoInts.Request())
    with pytest.raises(CallbackError, match=r"raised TypeError: service /add callback must return a "
                                            r"example_interfaces/srv/AddTwoInts_Response, got NoneType") as e:
        world.run(until=1.0)
    assert isinstance(e.value.__cause__, TypeError)


def test_wait_for_service_in_sim_time():  # ROS2-BEHAVIOUR E2
    world = World()
    node = world.create_node("c")
    client = node.create_client(AddTwoInts, "add_two_ints")
    seen = []

    def probe():
        timer.cancel()
        seen.append(("first", client.wait_for_service(timeout_sec=1.0), world.now))
        seen.append(("second", client.wait_for_service(), world.now))  # None waits forever

    timer = node.create_timer(0.5, probe)
    world.call_at(3.25, lambda: adder(world))
    world.run(until=5.0)
    assert seen == [("first", False, 1.5), ("second", True, 3.25)]


def test_wait_for_service_outside_a_thread():  # ROS2-BEHAVIOUR E2
    world = World()
    client = world.create_node("c").create_client(AddTwoInts, "x")
    assert client.wait_for_service(timeout_sec=0) is False
    with pytest.raises(GraphsimError, match="would block outside a simulated callback"):
        client.wait_for_service(timeout_sec=1.0)


def test_call_async_without_server_never_completes():  # ROS2-BEHAVIOUR E3
    world, rec = traced_world()
    client = world.create_node("c").create_client(AddTwoInts, "add_two_ints")
    fut = client.call_async(AddTwoInts.Request(a=1, b=1))
    world.run(until=100.0)
    assert not fut.done() and client.statistics().pending == 1
    assert [e["reason"] for e in rec.events() if e["kind"] == "drop"] == ["no_subscribers"]  # traced, not silent


def test_server_gone_leaves_the_future_pending():  # ROS2-BEHAVIOUR E3, I1
    world = World()
    node, srv = adder(world, cost=1.0)
    client = world.create_node("c").create_client(AddTwoInts, "add_two_ints")
    fut = client.call_async(AddTwoInts.Request(a=1, b=1))
    world.call_at(0.5, lambda: node.destroy_service(srv))
    world.run(until=10.0)
    assert not fut.done() and not client.service_is_ready()
    assert srv.statistics().dropped_by_reason == {"destroyed": 1}


def test_remove_pending_request_drops_the_late_response():  # ROS2-BEHAVIOUR E3
    world, rec = traced_world()
    adder(world, cost=1.0)
    client = world.create_node("c").create_client(AddTwoInts, "add_two_ints")
    fut = client.call_async(AddTwoInts.Request(a=1, b=1))
    client.remove_pending_request(fut)
    world.run(until=2.0)
    assert not fut.done()
    assert [e["reason"] for e in rec.events() if e["kind"] == "drop"] == ["unmatched_response"]


def test_client_deadline_extension():  # graphsim extension for E3
    world = World()
    adder(world, cost=5.0)
    client = world.create_node("c").create_client(AddTwoInts, "add_two_ints")
    fut = client.call_async(AddTwoInts.Request(a=1, b=1), timeout_sec=2.0)
    world.run(until=1.999)
    assert not fut.done()
    world.run(until=2.001)
    with pytest.raises(ServiceTimeoutError, match=r"no response from /add_two_ints within 2 s \(request #1\)"):
        fut.result()
    assert isinstance(fut.exception(), TimeoutError) and client.statistics().timed_out == 1


def test_call_inside_a_single_threaded_callback_is_detected():  # ROS2-BEHAVIOUR E4
    world = World()
    adder(world)
    node = world.create_node("c")
    client = node.create_client(AddTwoInts, "add_two_ints")
    node.create_timer(0.1, lambda: client.call(AddTwoInts.Request()))
    with pytest.raises(CallbackError, match=r"ServiceDeadlockError.*would never return") as e:
        world.run(until=1.0)
    assert isinstance(e.value.__cause__, ServiceDeadlockError)


def test_a_timed_call_inside_a_single_threaded_callback_stalls_then_returns_none():  # ROS2-BEHAVIOUR E4
    # rclpy's call(timeout_sec=...) gives up after the timeout: the executor it blocks cannot take the
    # response meanwhile, so it always returns None; graphsim does the same and says why, once.
    world = World()
    adder(world)
    node = world.create_node("c")
    client = node.create_client(AddTwoInts, "add_two_ints")
    got, ticks = [], []

    def ask():
        asker.cancel()
        got.append((client.call(AddTwoInts.Request(a=1, b=2), timeout_sec=0.5), world.now))

    asker = node.create_timer(0.1, ask)
    node.create_timer(0.2, lambda: ticks.append(world.now))  # stalled while the call waits
    world.run(until=1.0)
    assert got == [(None, pytest.approx(0.6))]
    assert ticks == [pytest.approx(0.6), pytest.approx(0.8)]  # due at 0.2, 0.4 and 0.6: one call at 0.6
    warnings = [r.text for r in world.logs if r.name == "c" and "stalls the executor" in r.text]
    assert len(warnings) == 1 and "timeout_sec=0.5 and returns None" in warnings[0]
    assert client.responses_dropped == {"unmatched_response": 1}  # the answer came, after it was given up


def test_call_blocks_in_sim_time_with_the_client_in_another_group():  # ROS2-BEHAVIOUR E4, C4
    world = World()
    adder(world, cost=0.3)
    node = world.create_node("c", executor=MultiThreadedExecutor(world, 2))
    client = node.create_client(AddTwoInts, "add_two_ints", callback_group=MutuallyExclusiveCallbackGroup())
    got = []

    def ask():
        timer.cancel()
        got.append((client.call(AddTwoInts.Request(a=4, b=5)).sum, world.now))

    timer = node.create_timer(0.1, ask)
    world.run(until=1.0)
    assert got == [(9, pytest.approx(0.4))]


def test_call_in_the_same_exclusive_group_is_detected():  # ROS2-BEHAVIOUR E4, C7
    world = World()
    adder(world)
    node = world.create_node("c", executor=MultiThreadedExecutor(world, 2))
    client = node.create_client(AddTwoInts, "add_two_ints")  # the default group, like the timer
    node.create_timer(0.1, lambda: client.call(AddTwoInts.Request()))
    with pytest.raises(CallbackError, match="ServiceDeadlockError"):
        world.run(until=1.0)


def test_call_outside_a_thread_is_an_error():  # ROS2-BEHAVIOUR E4
    client = World().create_node("c").create_client(AddTwoInts, "x")
    with pytest.raises(GraphsimError, match=r"must run inside a callback or program; use call_async\(\)"):
        client.call(AddTwoInts.Request())


def test_one_request_per_cycle_in_order_and_bounded_queue():  # ROS2-BEHAVIOUR E5, I10
    world = World()
    served = []
    _, srv = adder(world, cost=0.1, log=served)
    client = world.create_node("c").create_client(AddTwoInts, "add_two_ints")
    # 12 requests land at one instant, before the server takes any: its depth-10 queue keeps the newest 10
    futures = [client.call_async(AddTwoInts.Request(a=i, b=0)) for i in range(12)]
    world.run(until=5.0)
    assert [a for _, a in served] == list(range(2, 12))  # in order
    assert [t for t, _ in served] == pytest.approx([0.1 * (k + 1) for k in range(10)])  # one at a time
    assert srv.statistics().dropped_by_reason == {"queue_full": 2} and not futures[0].done() and not futures[1].done()
    assert all(f.result().sum == i for i, f in enumerate(futures) if i >= 2)


def test_qos_keyword_alias_and_best_effort_services():
    world = World()
    from graphsim.qos import QoSProfile, ReliabilityPolicy

    be = QoSProfile(depth=2, reliability=ReliabilityPolicy.BEST_EFFORT)
    srv = world.create_node("s").create_service(AddTwoInts, "x", lambda q, r: r, qos=be)
    assert srv.qos_profile is be
    with pytest.raises(TypeError, match="either qos_profile= or qos="):
        world.create_node("c").create_client(AddTwoInts, "x", qos_profile=be, qos=be)


def test_links_apply_to_services():
    world = World()
    world.set_link(topic="/add_two_ints", latency=0.05)
    adder(world)
    client = world.create_node("c").create_client(AddTwoInts, "add_two_ints")
    client.call_async(AddTwoInts.Request())
    world.run(until=1.0)
    assert client.statistics().round_trip_p50_ns == 100_000_000


def test_services_are_not_topics():
    world = World()
    node, _ = adder(world)
    assert node.get_topic_names_and_types() == []
    assert node.get_service_names_and_types() == [("/add_two_ints", ["example_interfaces/srv/AddTwoInts"])]


def test_crashed_server_mid_request_is_traced():  # ROS2-BEHAVIOUR E3
    world = World()
    world.add_instrument(rec := Recorder())
    node = world.create_node("s")

    def slow(req, res):
        sleep(1.0)
        return res

    node.create_service(AddTwoInts, "x", slow)
    fut = world.create_node("c").create_client(AddTwoInts, "x").call_async(AddTwoInts.Request())
    world.call_at(0.5, lambda: node.crash("killed"))
    world.run(until=3.0)
    assert not fut.done()
    crashed = [(e["t"], e["kind"]) for e in rec.events() if e.get("reason") == "node_crashed" or
               e["kind"] == "node_crashed"]
    assert crashed == [(500_000_000, "node_crashed"), (1_000_000_000, "drop")]


def test_wait_for_service_polls_every_quarter_second_as_rclpy():  # ROS2-BEHAVIOUR E2 (rclpy's loop)
    from graphsim import World

    world = World()
    client = world.create_node("c").create_client(AddTwoInts, "add")
    found = []
    node = world.create_node("waiter")

    def wait() -> None:
        timer.cancel()
        found.append((client.wait_for_service(timeout_sec=10.0), world.now))
        found.append((client.wait_for_service(timeout_sec=0.1), world.now))  # ready now: at once

    timer = node.create_timer(0.001, wait)
    world.call_at(2.2, lambda: world.create_node("s").create_service(AddTwoInts, "add", lambda q, r: r))
    world.run(until=5.0)
    assert found == [(True, 2.251), (True, 2.251)]  # checks at 0.001 + k * 0.25: 2.251 is the first after 2.2


def test_a_blocking_call_with_a_timeout_gives_up_and_returns_none():  # rclpy's Client.call(request, timeout_sec)
    from graphsim import World, sleep

    world = World()

    def slow(req, res):
        sleep(1.0)
        res.sum = req.a + req.b
        return res

    world.create_node("s").create_service(AddTwoInts, "add", slow)
    client = world.create_node("c").create_client(AddTwoInts, "add")
    got = []
    node = world.create_node("caller")

    def call() -> None:
        timer.cancel()
        got.append((client.call(AddTwoInts.Request(a=1, b=2), 0.5), world.now))
        got.append((client.call(AddTwoInts.Request(a=1, b=2), 5.0).sum, world.now))

    timer = node.create_timer(0.1, call)
    world.run(until=5.0)
    assert got == [(None, 0.6), (3, 2.1)]  # the second waits for the slow server's queue: 1.0 s each
    assert client.statistics().pending == 0


def test_the_account_says_why_a_call_is_still_pending():  # ROS2-BEHAVIOUR E3, C7
    from graphsim.tools.explain import explain_services

    def pending_reason(world):
        (line,) = [t for t in explain_services(world) if "called" in t]
        return line.split("still pending at the end: ", 1)[1]

    # an async callback awaits a client of its own MutuallyExclusive group: the response waits, untaken
    world = World()
    adder(world)
    node = world.create_node("caller")
    client = node.create_client(AddTwoInts, "add_two_ints")

    async def tick():
        timer.cancel()
        await client.call_async(AddTwoInts.Request(a=1, b=2))

    timer = node.create_timer(1.0, tick)
    world.run(until=3.0)
    assert pending_reason(world) == (
        "1 response(s) came and were never taken: the async callback of timer:0 awaited them while it held the "
        "callback group the client needs to take them (C7); put the client in another callback group (e.g. a "
        "ReentrantCallbackGroup)")
    # the server crashed with the request in hand; its endpoint lingers, so the client still sees a server
    world = World()
    server, _ = adder(world, cost=1.0)
    client = world.create_node("c").create_client(AddTwoInts, "add_two_ints")
    client.call_async(AddTwoInts.Request(a=1, b=1))
    world.call_at(0.5, lambda: server.crash())
    world.run(until=3.0)
    assert client.service_is_ready() and pending_reason(world) == (
        "its server is gone, and ROS never tells a client that (E3)")
    # a slow server, still working at the end
    world = World()
    adder(world, cost=5.0)
    client = world.create_node("c").create_client(AddTwoInts, "add_two_ints")
    client.call_async(AddTwoInts.Request(a=1, b=1))
    world.run(until=3.0)
    assert pending_reason(world) == "the server had not answered them yet"


def test_the_account_of_a_crashed_server_says_a_live_one_answered_too():  # ROS2-BEHAVIOUR E3, I1
    from graphsim.tools.explain import explain_services
    from graphsim.tools.scenario import run_scenario

    def crash_lines(name):
        return [t for t in explain_services(run_scenario(name).world) if "crashed with requests in hand" in t]

    (restarted,) = crash_lines("server-restart")
    assert restarted.endswith("their clients not told; the ones sent while a live server of the name was up "
                              "(/adder, restarted or another) reached that one too, which answered them")
    (gone,) = crash_lines("server-gone")
    assert gone.endswith("were dropped (node_crashed), their clients not told")
