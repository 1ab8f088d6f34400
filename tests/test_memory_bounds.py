"""Everything that grows with run length is bounded or streamed (long runs stay flat in memory)."""

from graphsim import ActionClient, ActionServer, World
from graphsim.msgs.example_interfaces import AddTwoInts, Fibonacci
from graphsim.msgs.std_msgs import Int32
from graphsim.stats import LatencySketch, percentile


def test_latency_quantiles_are_exact_while_few_and_bounded_beyond():
    exact = LatencySketch()
    values = [(i * 7919) % 1000 * 1000 for i in range(1000)]
    for v in values:
        exact.add(v)
    assert exact.quantile(50) == percentile(sorted(values), 50) and exact.quantile(99) == percentile(sorted(values), 99)
    many = LatencySketch()
    for i in range(100_000):
        many.add(1_000_000 + (i % 5000) * 1000)  # folds its buffer by itself
    assert len(many._buffer) < LatencySketch.BUFFER and len(many) == 100_000
    true_p50 = 1_000_000 + 2500 * 1000
    assert abs(many.quantile(50) - true_p50) <= 0.01 * true_p50  # 1% relative accuracy


def test_a_long_pipeline_keeps_no_per_sample_state():
    world = World()
    talker = world.create_node("talker")
    pub = talker.create_publisher(Int32, "chatter", 10)
    talker.create_timer(0.001, lambda: pub.publish(Int32()))
    subs = [world.create_node(f"l{i}").create_subscription(Int32, "chatter", lambda m: None, 10, cost=0.0015)
            for i in range(3)]
    world.run(until=20.0)
    for sub in subs:
        assert len(sub.latencies._buffer) < LatencySketch.BUFFER and sub.statistics().latency_p50_ns is not None


def test_logs_are_a_bounded_ring():
    world = World(log_history=50)
    node = world.create_node("chatty")
    node.create_timer(0.01, lambda: node.get_logger().info("hi"))
    world.run(until=10.0)
    assert len(world.logs) == 50 and world.logs[-1].t_ns == 9_990_000_000


def test_goals_and_client_handles_do_not_accumulate():  # ROS2-BEHAVIOUR F7
    from graphsim.transport import actions

    world = World()
    def execute(gh):
        gh.succeed()
        return Fibonacci.Result()

    server = ActionServer(world.create_node("server"), Fibonacci, "fib", execute, result_timeout=1.0)
    client = ActionClient(world.create_node("client"), Fibonacci, "fib")
    node = world.create_node("sender")
    node.create_timer(0.01, lambda: client.send_goal_async(Fibonacci.Goal(order=1)))
    world.run(until=30.0)
    assert len(server.goal_handles) <= 110  # only those within result_timeout (F7): ~100 per second
    assert len(server.recent_goals) == actions.RECENT_GOALS
    assert len(client._handles) <= 2  # terminal goals are forgotten by the client too


def test_polling_wait_for_service_leaves_nothing_behind():
    world = World()
    client = world.create_node("c").create_client(AddTwoInts, "add")
    node = world.create_node("poller")
    answers = []
    node.create_timer(0.5, lambda: answers.append(client.wait_for_service(timeout_sec=0.25)))
    world.run(until=50.0)
    assert answers and not any(answers)  # (each poll is a 0.25 s sleep: nothing is left waiting)


def test_finished_threads_are_forgotten():
    from graphsim import sleep

    world = World()
    node = world.create_node("n")
    node.create_timer(0.01, lambda: sleep(0.001))  # a blocking callback: it keeps a driver while it sleeps
    world.run(until=10.0)
    assert len(world.kernel.threads) < 64


def test_endpoints_destroyed_all_along_stay_bounded_and_counted():  # the topics.retired
    from graphsim.transport.topics import RETIRED_PER_TOPIC

    world = World()
    talker = world.create_node("talker")
    node = world.create_node("churn")
    pub = talker.create_publisher(Int32, "t", 10)
    talker.create_timer(0.01, lambda: pub.publish(Int32()))

    def churn() -> None:
        sub = node.create_subscription(Int32, "t", lambda m: None, 10)
        world.call_at(world.now + 0.05, lambda: node.destroy_subscription(sub))

    node.create_timer(0.1, churn)
    world.run(until=60.0)
    assert len(world.topics.topics["/t"].retired) == RETIRED_PER_TOPIC
    topic = world.statistics().topics["/t"]
    assert topic.taken > 500 and topic.received >= topic.taken  # counts of folded endpoints are kept


def test_diff_and_replay_stream_a_long_trace_in_bounded_memory(tmp_path):
    """A 100k-event trace: diff's and replay's peak memory is that of an empty run (nothing is held per line)."""
    import subprocess
    import sys

    from graphsim.tools.cli import main

    trace = tmp_path / "long.jsonl"
    assert main(["run", "greeting", "-p", "rate_hz=2000", "--until", "6", "--trace", str(trace), "--json"]) == 0
    peak = ("import sys\nfrom graphsim.tools.{mod} import {fn}\n{call}\n"
            "print(next(int(l.split()[1]) for l in open('/proc/self/status') if l.startswith('VmHWM')))")
    def run(mod, fn, call):
        out = subprocess.run([sys.executable, "-c", peak.format(mod=mod, fn=fn, call=call)], capture_output=True,
                             text=True, check=True).stdout.split()
        return int(out[-1]) / 1024  # MB

    idle = run("diff", "describe", "pass")
    streamed = run("diff", "diff", f"diff({str(trace)!r}, {str(trace)!r}, say=lambda _: None)")
    replayed = run("replay", "replay", f"replay({str(trace)!r}, say=lambda _: None)")
    assert sum(1 for _ in open(trace)) > 100_000
    assert streamed - idle < 15, (idle, streamed)
    assert replayed - idle < 40, (idle, replayed)  # a replay also runs the scenario (its statistics, not events)
