"""Lints on purpose-built bad graphs, from a World and from a trace, and the queueing models' predictions."""

import pytest

from graphsim import Exponential, QoSProfile, ReliabilityPolicy, World
from graphsim.msgs.example_interfaces import AddTwoInts
from graphsim.msgs.std_msgs import Int32, String
from graphsim.tools.cli import main
from graphsim.tools.lint import lint_world, queueing


def bad_world() -> World:
    world = World()
    a = world.create_node("a")
    a.create_publisher(String, "nobody_listens", 10)
    a.create_subscription(String, "nobody_talks", lambda m: None, 10)
    a.create_publisher(String, "mixed", 10)
    b = world.create_node("b")
    b.create_subscription(Int32, "mixed", lambda m: None, 10)
    b.create_client(AddTwoInts, "add")
    b.create_publisher(String, "scan", QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT))
    a.create_subscription(String, "scan", lambda m: None, 5)
    b.create_timer(0.1, lambda: None, cost=0.25)
    world.create_node("c", namespace="/ns")
    ns = world.node("/ns/c")._sim_world  # the same world
    from graphsim.node import Node

    twin = Node(ns, "c", "/ns")  # a second node with the same name, as two programs could make
    ns._register_node(twin, allow_duplicate=True)
    return world


def test_a_bad_graph_gets_every_lint():
    lints = {(item.code, item.where) for item in lint_world(bad_world())}
    assert lints == {
        ("no-subscriber", "/nobody_listens"), ("no-publisher", "/nobody_talks"), ("two-types", "/mixed"),
        ("no-server", "/add"), ("incompatible-qos", "/scan"), ("cost-above-period", "/b/timer:0"),
        ("duplicate-node", "/ns/c")}
    words = [item.text for item in lint_world(bad_world()) if item.code == "incompatible-qos"]
    assert words == ["/b -> /a on /scan: New subscription discovered on topic '/scan', requesting incompatible QoS. "
                     "No messages will be sent to it. Last incompatible policy: RELIABILITY"]


def test_lint_command_on_scenarios_and_traces(tmp_path, monkeypatch, capsys):
    assert main(["lint", "greeting"]) == 0 and "nothing to say" in capsys.readouterr().out
    assert main(["lint", "qos-mismatch"]) == 1 and "incompatible-qos" in capsys.readouterr().out
    client_only = ("import rclpy\nfrom example_interfaces.srv import AddTwoInts\nrclpy.init()\n"
                   "node = rclpy.create_node('lonely')\nnode.create_client(AddTwoInts, 'add_two_ints')\n"
                   "rclpy.spin(node)\n")
    (tmp_path / "c.py").write_text(client_only)
    monkeypatch.chdir(tmp_path)
    assert main(["launch", "--quiet", "--until", "1", "--trace", "t.jsonl", "c.py"]) == 0
    capsys.readouterr()
    assert main(["lint", "t.jsonl"]) == 1
    assert capsys.readouterr().out.startswith("no-server: /add_two_ints has /lonely as client(s) and no server")


@pytest.mark.parametrize("params", [{}, {"depth": 1}, {"cost_s": 0.05}, {"rate_hz": 20.0, "cost_s": 0.1}])
def test_the_fixed_cost_model_predicts_the_measured_drops(params):
    from graphsim.tools.scenario import run_scenario

    result = run_scenario("slow-subscriber", params)
    (model,) = queueing(result.world, result.until)
    assert model.model == "D/D/1/K" and abs(model.predicted - model.measured) <= 0.05, model.line()


def test_exponential_costs_use_the_m_m_1_k_model():
    world = World(seed=3)
    talker = world.create_node("talker")
    pub = talker.create_publisher(Int32, "n", 10)
    talker.create_timer(0.01, lambda: pub.publish(Int32(data=1)))
    world.create_node("listener").create_subscription(Int32, "n", lambda m: None, 4, cost=Exponential(0.012))
    world.run(until=200.0)
    (model,) = queueing(world, 200.0)
    rho, k = 100 / (1 / 0.012), 5
    assert model.model == "M/M/1/K" and model.capacity == k
    assert model.predicted == pytest.approx((1 - rho) * rho**k / (1 - rho ** (k + 1)), rel=0.02)
    # M/M/1/K assumes Poisson arrivals; a timer's are regular, which loses fewer: the model errs on the safe side
    assert model.measured <= model.predicted < model.measured + 0.08, model.line()


def test_a_side_that_left_after_traffic_is_no_lint():
    # a launch lints its graph at the end, when programs that exited have taken their endpoints with them
    world = World()
    talker = world.create_node("talker")
    pub = talker.create_publisher(String, "news", 10)
    talker.create_timer(0.1, lambda: pub.publish(String(data="x")))
    world.create_node("reader").create_subscription(String, "news", lambda m: None, 10)
    world.create_node("late").create_subscription(String, "later", lambda m: None, 10)
    world.run(until=0.35)
    talker.destroy_node()
    assert {(item.code, item.where) for item in lint_world(world)} == {("no-publisher", "/later")}
    writer = world.create_node("writer")
    lonely = writer.create_publisher(String, "void", 10)
    lonely.publish(String(data="y"))
    assert ("no-subscriber", "/void") in {(item.code, item.where) for item in lint_world(world)}
