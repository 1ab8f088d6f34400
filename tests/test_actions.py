import pytest

from graphsim import (
    ActionClient,
    ActionServer,
    CancelResponse,
    GoalResponse,
    GoalTransitionError,
    MultiThreadedExecutor,
    ReentrantCallbackGroup,
    World,
    sleep,
)
from graphsim.msgs import action_msgs as am
from graphsim.msgs.action_msgs import CancelGoal, GoalInfo, GoalStatus
from graphsim.msgs.builtin_interfaces import Time
from graphsim.msgs.example_interfaces import Fibonacci
from graphsim.msgs.unique_identifier_msgs import UUID
from graphsim.transport.actions import TRANSITIONS, GoalEvent, next_state
from tests.helpers import traced_world


def test_status_and_cancel_codes():  # ROS2-BEHAVIOUR F1
    assert [GoalStatus.STATUS_UNKNOWN, GoalStatus.STATUS_ACCEPTED, GoalStatus.STATUS_EXECUTING,
            GoalStatus.STATUS_CANCELING, GoalStatus.STATUS_SUCCEEDED, GoalStatus.STATUS_CANCELED,
            GoalStatus.STATUS_ABORTED] == list(range(7))
    r = CancelGoal.Response
    assert (r.ERROR_NONE, r.ERROR_REJECTED, r.ERROR_UNKNOWN_GOAL_ID, r.ERROR_GOAL_TERMINATED) == (0, 1, 2, 3)


def test_the_transition_table_is_exactly_f2():  # ROS2-BEHAVIOUR F2
    legal = {(1, "EXECUTE"): 2, (1, "CANCEL_GOAL"): 3, (2, "CANCEL_GOAL"): 3, (2, "SUCCEED"): 4, (2, "ABORT"): 6,
             (3, "SUCCEED"): 4, (3, "ABORT"): 6, (3, "CANCELED"): 5}
    assert {(s, e.name): t for (s, e), t in TRANSITIONS.items()} == legal
    for state in range(7):
        for event in GoalEvent:
            if (state, event.name) in legal:
                assert next_state(state, event) == legal[(state, event.name)]
            else:
                with pytest.raises(GoalTransitionError, match="goal_handle attempted invalid transition from state"):
                    next_state(state, event)
    with pytest.raises(GoalTransitionError, match="from state SUCCEEDED with event EXECUTE"):
        next_state(4, GoalEvent.EXECUTE)


def make(world, execute=None, *, threads=1, **kw):
    ex = MultiThreadedExecutor(world, threads) if threads > 1 else None
    server_node = world.create_node("server", executor=ex)
    if threads > 1:
        kw.setdefault("callback_group", ReentrantCallbackGroup())
    server = ActionServer(server_node, Fibonacci, "fib", execute or counting(), **kw)
    client_node = world.create_node("client")
    client = ActionClient(client_node, Fibonacci, "fib")
    return server, client, client_node


def counting(steps=3, step_s=1.0, poll_cancel=True):
    def execute(gh):
        seq = [0, 1]
        for _ in range(steps):
            if poll_cancel and gh.is_cancel_requested:
                gh.canceled()
                return Fibonacci.Result(sequence=seq)
            seq.append(seq[-1] + seq[-2])
            gh.publish_feedback(Fibonacci.Feedback(sequence=seq))
            sleep(step_s)
        gh.succeed()
        return Fibonacci.Result(sequence=seq)

    return execute


def send(world, client, order=3, at=0.0, feedback=None):
    box = {}

    def go():
        box["future"] = client.send_goal_async(Fibonacci.Goal(order=order), feedback_callback=feedback)
        box["future"].add_done_callback(lambda f: box.setdefault("handle", f.result()))

    world.call_at(at, go)
    return box


def result_of(world, handle):
    box = {}
    handle.get_result_async().add_done_callback(lambda f: box.setdefault("r", (world.now, f.result())))
    return box


def test_defaults_accept_execute_and_reject_cancels():  # ROS2-BEHAVIOUR F3, I5
    world = World()
    server, client, _ = make(world, threads=2)
    box = send(world, client)
    world.run(until=0.5)
    handle = box["handle"]
    assert handle.accepted and server.goal_handles[0].status == am.STATUS_EXECUTING
    cancel = {}
    handle.cancel_goal_async().add_done_callback(lambda f: cancel.setdefault("r", f.result()))
    res = result_of(world, handle)
    world.run(until=5.0)
    assert cancel["r"].return_code == am.ERROR_REJECTED and list(cancel["r"].goals_canceling) == []
    assert res["r"][1].status == am.STATUS_SUCCEEDED


def test_duplicate_goal_id_is_rejected():  # ROS2-BEHAVIOUR F3
    world = World()
    _, client, _ = make(world)
    uid = UUID(uuid=list(range(16)))
    got = []
    for _ in range(2):
        client.send_goal_async(Fibonacci.Goal(order=1), goal_uuid=uid).add_done_callback(
            lambda f: got.append(f.result().accepted))
    world.run(until=5.0)
    assert got == [True, False]


def test_goal_callback_can_reject():  # ROS2-BEHAVIOUR F3
    world = World()
    _, client, _ = make(world, goal_callback=lambda goal: GoalResponse.REJECT if goal.order > 10 else
                        GoalResponse.ACCEPT)
    a, b = send(world, client, order=3), send(world, client, order=50)
    world.run(until=3.5)  # single-threaded: the second request waits until the first goal is done
    assert a["handle"].accepted and not b["handle"].accepted and b["handle"].status == am.STATUS_UNKNOWN


def test_returning_while_active_aborts_with_a_warning():  # ROS2-BEHAVIOUR F4
    world = World()
    _, client, _ = make(world, lambda gh: Fibonacci.Result(sequence=[7]))
    box = send(world, client)
    world.run(until=0.5)
    res = result_of(world, box["handle"])
    world.run(until=1.0)
    assert res["r"][1].status == am.STATUS_ABORTED and list(res["r"][1].result.sequence) == [7]
    assert any(r.text.startswith("Goal state not set, assuming aborted. Goal ID: [") for r in world.logs)


def test_raising_execute_callback_aborts_with_an_empty_result():  # ROS2-BEHAVIOUR F4
    world = World()

    def boom(gh):
        raise RuntimeError("motor stalled")

    _, client, _ = make(world, boom)
    box = send(world, client)
    world.run(until=0.5)
    res = result_of(world, box["handle"])
    world.run(until=1.0)
    assert res["r"][1].status == am.STATUS_ABORTED and list(res["r"][1].result.sequence) == []
    assert "Error raised in execute callback: motor stalled" in [r.text for r in world.logs]


def test_status_is_published_on_every_transition():  # ROS2-BEHAVIOUR F4
    world = World()
    _, client, node = make(world)
    arrays = []
    node.create_subscription(am.GoalStatusArray, "/fib/_action/status",
                             lambda m: arrays.append([s.status for s in m.status_list]), 100)
    send(world, client)
    world.run(until=5.0)
    assert arrays == [[1], [2], [4]]


def test_cancel_accepted_goes_to_canceling_and_the_callback_decides():  # ROS2-BEHAVIOUR F5
    world = World()
    server, client, _ = make(world, counting(steps=5), threads=2, cancel_callback=lambda gh: CancelResponse.ACCEPT)
    box = send(world, client)
    world.run(until=1.5)
    cancel = {}
    box["handle"].cancel_goal_async().add_done_callback(lambda f: cancel.setdefault("r", f.result()))
    res = result_of(world, box["handle"])
    world.run(until=1.6)
    assert server.goal_handles[0].status == am.STATUS_CANCELING  # not stopped: the callback is still running
    assert cancel["r"].return_code == am.ERROR_NONE and len(cancel["r"].goals_canceling) == 1
    world.run(until=10.0)
    assert res["r"][0] == 2.0 and res["r"][1].status == am.STATUS_CANCELED


def _cancel_request(world, client, goal_id=None, stamp_ns=0):
    sec, nsec = divmod(stamp_ns, 10**9)
    req = CancelGoal.Request(goal_info=GoalInfo(goal_id=goal_id or UUID(), stamp=Time(sec=sec, nanosec=nsec)))
    out = {}
    client._cancel_client.call_async(req).add_done_callback(lambda f: out.setdefault("r", f.result()))
    return out


def test_cancel_targets():  # ROS2-BEHAVIOUR F5
    world = World()
    server, client, _ = make(world, counting(steps=20), threads=4, cancel_callback=lambda gh: CancelResponse.ACCEPT)
    boxes = [send(world, client, at=t) for t in (0.0, 1.0, 2.0)]
    world.run(until=2.5)
    by_stamp = _cancel_request(world, client, stamp_ns=1_000_000_000)  # accepted at or before 1.0 s
    world.run(until=2.6)
    assert [h.status for h in server.goal_handles] == [3, 3, 2] and len(by_stamp["r"].goals_canceling) == 2
    unknown = _cancel_request(world, client, goal_id=UUID(uuid=[9] * 16))
    everything = _cancel_request(world, client)  # zero id, zero stamp: all goals
    world.run(until=2.7)
    assert unknown["r"].return_code == am.ERROR_UNKNOWN_GOAL_ID
    assert len(everything["r"].goals_canceling) == 1  # only the third was still cancelable
    world.run(until=25.0)
    terminated = _cancel_request(world, client, goal_id=boxes[0]["handle"].goal_id)
    world.run(until=26.0)
    assert terminated["r"].return_code == am.ERROR_GOAL_TERMINATED


def test_names_and_qos_of_the_parts():  # ROS2-BEHAVIOUR F6
    world = World()
    server, _, node = make(world)
    topics = dict(node.get_topic_names_and_types())
    assert topics == {"/fib/_action/feedback": ["example_interfaces/action/Fibonacci_FeedbackMessage"],
                      "/fib/_action/status": ["action_msgs/msg/GoalStatusArray"]}
    assert [n for n, _ in node.get_service_names_and_types()] == [
        "/fib/_action/cancel_goal", "/fib/_action/get_result", "/fib/_action/send_goal"]
    assert server._status_pub.qos_profile.short() == "KEEP_LAST(1) RELIABLE TRANSIENT_LOCAL"
    assert server._feedback_pub.qos_profile.short() == "KEEP_LAST(10) RELIABLE VOLATILE"
    assert server._goal_srv.qos_profile.short() == "KEEP_LAST(10) RELIABLE VOLATILE"


def test_results_expire_result_timeout_after_acceptance():  # ROS2-BEHAVIOUR F7, I6
    world = World()
    server, client, _ = make(world, counting(steps=3), result_timeout=5.0)
    box = send(world, client)
    world.run(until=4.0)  # done at 3.0, accepted at 0.0: kept until 5.0
    early = result_of(world, box["handle"])
    world.run(until=5.5)
    late = result_of(world, box["handle"])
    world.run(until=6.0)
    assert early["r"][1].status == am.STATUS_SUCCEEDED and late["r"][1].status == am.STATUS_UNKNOWN
    assert server.goal_handles == [] and len(server.recent_goals) == 1


def test_client_handles_feedback_routing_and_deterministic_ids():  # ROS2-BEHAVIOUR F8
    def run(seed):
        world = World(seed=seed)
        _, client, _ = make(world, counting(steps=2), threads=2)
        fb: dict[str, list] = {"a": [], "b": []}
        a = send(world, client, feedback=lambda m: fb["a"].append(list(m.feedback.sequence)))
        b = send(world, client, at=0.5, feedback=lambda m: fb["b"].append(list(m.feedback.sequence)))
        world.run(until=5.0)
        return [bytes(x["handle"].goal_id.uuid) for x in (a, b)], fb, a["handle"]

    ids, fb, handle = run(3)
    assert ids == run(3)[0] and ids != run(4)[0] and ids[0] != ids[1]
    assert fb == {"a": [[0, 1, 1], [0, 1, 1, 2]], "b": [[0, 1, 1], [0, 1, 1, 2]]}
    assert handle.accepted and handle.status == am.STATUS_SUCCEEDED


def test_client_handles_the_goal_response_before_feedback_taken_with_it():  # ROS2-BEHAVIOUR F8
    # rclpy's ActionClient takes and executes its parts in one order: goal, cancel and result responses,
    # then feedback, then status. A goal that publishes feedback as it starts has its response and that
    # feedback ready in the same wait, so the goal's done callback runs before the feedback callback.
    world = World()
    _, client, _ = make(world, counting(steps=1), threads=2)
    seen: list[str] = []
    box = send(world, client, feedback=lambda m: seen.append("feedback"))
    world.call_at(0.0, lambda: box["future"].add_done_callback(lambda f: seen.append("accepted")))
    world.run(until=3.0)
    assert seen == ["accepted", "feedback"]


def test_a_goals_last_feedback_reaches_the_client_before_its_result():  # ROS2-BEHAVIOUR F8
    # The server publishes a last feedback and succeeds at one instant, so the client takes both together.
    # Feedback runs before the result, as the server sent them: the result forgets the feedback callback.
    world = World()

    def execute(gh):
        sleep(1.0)
        gh.publish_feedback(Fibonacci.Feedback(sequence=[9]))
        gh.succeed()
        return Fibonacci.Result(sequence=[9])

    _, client, _ = make(world, execute, threads=2)
    seen: list[object] = []
    box = send(world, client, feedback=lambda m: seen.append(list(m.feedback.sequence)))
    world.call_at(0.5, lambda: box["handle"].get_result_async().add_done_callback(
        lambda f: seen.append(f.result().status)))
    world.run(until=3.0)
    assert seen == [[9], am.STATUS_SUCCEEDED]


def test_several_goals_at_once_on_a_multi_threaded_server():  # F / C4
    world = World()
    server, client, _ = make(world, counting(steps=2, step_s=1.0), threads=3)
    for _ in range(3):
        send(world, client)
    world.run(until=2.5)
    assert [h.status for h in server.recent_goals] == [am.STATUS_SUCCEEDED] * 3  # 3 x 2 s of work in 2 s


def test_blocking_send_goal_from_a_thread():  # ROS2-BEHAVIOUR F8
    world = World()
    make(world, counting(steps=2))
    node2 = world.create_node("driver", executor=MultiThreadedExecutor(world, 2))
    blocking = ActionClient(node2, Fibonacci, "fib", callback_group=ReentrantCallbackGroup())
    out = []

    def drive():
        timer.cancel()
        blocking.wait_for_server()
        r = blocking.send_goal(Fibonacci.Goal(order=2))
        out.append((world.now, r.status, list(r.result.sequence)))

    timer = node2.create_timer(0.1, drive)
    world.run(until=5.0)
    assert out == [(pytest.approx(2.1), am.STATUS_SUCCEEDED, [0, 1, 1, 2])]


def test_goal_transitions_are_traced():
    world, rec = traced_world()
    _, client, _ = make(world)
    send(world, client)
    world.run(until=5.0)
    assert [(e["event"], e["to"]) for e in rec.events() if e["kind"] == "goal"] == [
        ("ACCEPT", "ACCEPTED"), ("EXECUTE", "EXECUTING"), ("SUCCEED", "SUCCEEDED")]
