"""graphsim.testing: the pytest plugin (with pytester), launch files, strategies, trace invariants, always/sometimes."""

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, find, given, settings

from graphsim import QoSProfile, World, testing
from graphsim.compat.launchfile import LaunchFileError, is_launch_file, launch_file, plan_launch_file
from graphsim.faults import Fault
from graphsim.msgs.sensor_msgs import Imu
from graphsim.msgs.std_msgs import String
from graphsim.testing import strategies
from graphsim.testing.invariants import check_trace
from graphsim.tools.cli import main
from graphsim.tools.scenario import run_scenario

pytest_plugins = ["pytester"]
DEMO = Path(__file__).parent / "programs" / "launch_demo" / "demo_py"
LAUNCH = DEMO / "launch"


# -- the plugin ------------------------------------------------------------------------------------

def test_world_fixture_is_seeded_and_a_failure_prints_its_replay(pytester, tmp_path):
    pytester.makepyfile(test_mine="""
        def test_seed_from_option(world):
            assert world.seed == 7

        def test_fails(world):
            world.create_node("n").create_timer(0.1, lambda: None)
            world.run(until=1.0)
            assert False, "boom"
    """)
    result = pytester.runpytest("--graphsim-seed", "7",
                                "--graphsim-trace-dir", str(tmp_path / "traces"))
    result.assert_outcomes(passed=1, failed=1)
    result.stdout.fnmatch_lines(["*graphsim seed 7; replay this test: pytest test_mine.py::test_fails "
                                 "--graphsim-seed 7*", "*trace kept: *test_mine.py_test_fails.jsonl*"])
    kept = list((tmp_path / "traces").iterdir())
    assert len(kept) == 1 and '"kind":"callback_start"' in kept[0].read_text()
    assert main(["explain", str(kept[0])]) == 0


def test_world_seed_defaults_to_the_test_id(pytester):
    pytester.makepyfile(test_ids="""
        SEEN = {}

        def test_a(world):
            SEEN["a"] = world.seed

        def test_b(world):
            SEEN["b"] = world.seed
            assert SEEN["a"] != SEEN["b"]
    """)
    pytester.runpytest().assert_outcomes(passed=2)


def test_launch_fixture_helpers(pytester):
    pytester.makepyfile(test_launch=f"""
        import pytest

        def test_talks(launch):
            result = launch({str(LAUNCH / "talk_listen_launch.py")!r}, "rate_hz:=4.0", until=2.0)
            record = result.wait_for_output("listener", r"I heard: hello \\d+", within=1.5)
            assert record.t_ns == 1_000_000_000
            result.assert_exit_codes()
            with pytest.raises(AssertionError, match="logged nothing matching"):
                result.wait_for_output("talker", "goodbye")

        def test_exit_codes(launch):
            result = launch({str(LAUNCH / "robot.launch.py")!r}, until=1.0)
            result.assert_exit_codes((0, 3))
            with pytest.raises(AssertionError, match="one_shot exited 3"):
                result.assert_exit_codes()
    """)
    pytester.runpytest().assert_outcomes(passed=2)


def test_sim_fixture_runs_rclpy_in_process(pytester):
    pytester.makepyfile(test_sim="""
        def test_rclpy(sim):
            import rclpy
            from std_msgs.msg import String

            heard = []

            def main():
                rclpy.init()
                node = rclpy.create_node("n")
                pub = node.create_publisher(String, "t", 10)
                node.create_subscription(String, "t", lambda m: heard.append(m.data), 10)
                node.create_timer(0.5, lambda: pub.publish(String(data="x")))
                rclpy.spin(node)

            sim.program(main)
            sim.run(until=2.2)
            assert heard == ["x"] * 4
    """)
    pytester.runpytest().assert_outcomes(passed=1)


def test_a_failed_always_fails_the_test_and_the_session_reports(pytester):
    pytester.makepyfile(test_always="""
        from graphsim.testing import always, sometimes

        def test_always(world):
            node = world.create_node("n")
            node.create_timer(0.1, lambda: always(world.now < 0.35, "time stays small"))
            world.run(until=1.0)

        def test_sometimes(world):
            sometimes(False, "never reached")
    """)
    result = pytester.runpytest()
    result.assert_outcomes(passed=1, failed=1)
    result.stdout.fnmatch_lines(["*graphsim assertion(s) failed during this test: always time stays small*",
                                 "*always time stays small: FAILED 6 of 9 times (first at t=0.400000000 s in /n "
                                 "timer:0)*", "*sometimes never reached: NEVER held in 1 evaluations*"])
    testing.reset()  # the inner session ran in this process: its failed always is not this test's


def test_always_and_sometimes_count_across_runs():
    testing.reset()
    for seed in range(3):
        world = World(seed=seed)
        node = world.create_node("n")
        node.create_timer(0.1, lambda world=world: testing.sometimes(world.rng("x").random() < 0.05, "rare draw"))
        world.run(until=1.0)
    assert testing.report() == ["sometimes rare draw: held 2 of 27 times"]
    assert testing.failures() == []
    with pytest.raises(TypeError, match="needs a text"):
        testing.always(True, "")
    testing.reset()


# -- launch files ----------------------------------------------------------------------------------

def test_launch_file_arguments_timers_and_yaml_parameters():
    result = launch_file(str(LAUNCH / "talk_listen_launch.py"), ["rate_hz:=4.0"], until=2.0, echo=False)
    lines = result.lines()
    assert lines[0] == "[INFO] [0.000000000] [launch.user]: starting with rate 4.0"
    assert "[INFO] [0.250000000] [talker]: Publishing: hello 1" in lines
    heard = [line for line in lines if "I heard" in line]
    assert heard[0].startswith("[INFO] [1.000000000]")  # the listener starts at 1 s (TimerAction)


def test_launch_file_groups_includes_set_parameter_and_events():
    result = launch_file(str(LAUNCH / "robot.launch.py"), until=2.0, echo=False)
    names = [(p.name, p.exit_code) for p in result.programs]
    assert names == [("talker", 0), ("listener", 0), ("talker", 0), ("one_shot", 3), ("late_listener", 0),
                     ("listener", 0)]
    lines = result.lines()
    assert "[INFO] [0.250000000] [robot1.talker]: Publishing: hi from yaml 1" in lines  # YAML file, then rate 4
    assert "[INFO] [0.000000000] [launch.user]: starting with rate 1.0" in lines  # the include's argument


def test_respawn(tmp_path):
    (tmp_path / "pkg").mkdir()
    (tmp_path / "pkg" / "flaky.py").write_text(
        "import rclpy\nrclpy.init()\nn = rclpy.create_node('flaky')\nn.get_logger().info('up')\n"
        "rclpy.spin_once(n, timeout_sec=0.5)\nraise SystemExit(1)\n")
    (tmp_path / "respawn_launch.py").write_text(
        "from launch import LaunchDescription\nfrom launch_ros.actions import Node\n"
        "def generate_launch_description():\n"
        "    return LaunchDescription([Node(package='pkg', executable='flaky', respawn=True, respawn_delay=1.0)])\n")
    result = launch_file(str(tmp_path / "respawn_launch.py"), until=4.0, echo=False)
    ups = [line.split("]")[1].strip(" [") for line in result.lines() if "up" in line]
    assert ups == ["0.000000000", "1.500000000", "3.000000000"]


def test_an_opaque_function_makes_nodes_from_the_launch_configurations(tmp_path):
    (tmp_path / "pkg").mkdir()
    (tmp_path / "pkg" / "hello.py").write_text(
        "import rclpy\nrclpy.init()\nn = rclpy.create_node('hello')\nn.get_logger().info(n.get_namespace())\n")
    (tmp_path / "opaque_launch.py").write_text(
        "from launch import LaunchDescription\nfrom launch.actions import DeclareLaunchArgument, OpaqueFunction, "
        "TimerAction\nfrom launch.substitutions import LaunchConfiguration\nfrom launch_ros.actions import Node\n"
        "def robots(context, prefix):\n"
        "    count = int(LaunchConfiguration('count').perform(context))\n"
        "    return [Node(package='pkg', executable='hello', namespace=f'{prefix}{i}') for i in range(count)]\n"
        "def generate_launch_description():\n"
        "    return LaunchDescription([DeclareLaunchArgument('count', default_value='1'),\n"
        "        TimerAction(period=0.5, actions=[OpaqueFunction(function=robots, args=['robot'])])])\n")
    result = launch_file(str(tmp_path / "opaque_launch.py"), ["count:=2"], until=1.0, echo=False)
    assert [line.split("]: ")[1] for line in result.lines() if "hello" in line] == ["/robot0", "/robot1"]
    assert all("[0.500000000]" in line for line in result.lines() if "hello" in line)


@pytest.mark.parametrize("body, message", [
    ("from launch.actions import ResetLaunchConfigurations",
     "launch.actions.ResetLaunchConfigurations is not mirrored"),
    ("from launch.actions import OpaqueFunction\n    return LaunchDescription([OpaqueFunction(function=lambda c: 3)])",
     "an OpaqueFunction's function must return a list of actions"),
    ("return LaunchDescription([object()])", "unknown launch action builtins.object"),
    ("from launch.actions import DeclareLaunchArgument\n    return LaunchDescription([DeclareLaunchArgument('x')])",
     "launch argument 'x' is required; pass x:=VALUE"),
    ("from launch_ros.actions import Node\n    return LaunchDescription([Node(package='nope', executable='a')])",
     "package 'nope' not found beside the launch file; pass --package nope=DIR"),
    ("return 3", "returned int, not a LaunchDescription"),
])
def test_launch_file_errors_are_one_clear_line(tmp_path, body, message):
    path = tmp_path / "bad_launch.py"
    path.write_text(f"from launch import LaunchDescription\ndef generate_launch_description():\n    {body}\n")
    with pytest.raises(LaunchFileError, match=message):
        plan_launch_file(str(path))


def test_launch_file_from_the_cli(capsys):
    cwd = os.getcwd()
    try:
        os.chdir(LAUNCH)
        assert main(["launch", "talk_listen_launch.py", "rate_hz:=2.0", "--until", "1.6", "--quiet"]) == 0
        assert "[INFO] [1.000000000] [listener]: I heard: hello 2" in capsys.readouterr().out
        assert main(["launch", "talk_listen_launch.py", "rate_hz:=x:=y", "--until", "1"]) in (0, 1)
        assert main(["launch", "talk_listen_launch.py", "--package", "demo_py=/nowhere"]) == 2
        assert "no program 'talker' in package 'demo_py'" in capsys.readouterr().err
    finally:
        os.chdir(cwd)
    assert is_launch_file(str(LAUNCH / "robot.launch.py"))


def test_standard_packages_programs_run_from_a_launch_file(tmp_path):
    # tf2_ros's static_transform_publisher (new and old argument styles) and the demo talker and listener,
    # which launch files start by package and name; a tf2 listener program sees the latched transforms
    (tmp_path / "std_launch.py").write_text(
        "from launch import LaunchDescription\nfrom launch_ros.actions import Node\n"
        "def generate_launch_description():\n    return LaunchDescription([\n"
        "        Node(package='demo_nodes_cpp', executable='talker'),\n"
        "        Node(package='demo_nodes_py', executable='listener'),\n"
        "        Node(package='tf2_ros', executable='static_transform_publisher', arguments=['--x', '0.1', "
        "'--yaw', '1.5707963267948966', '--frame-id', 'base_link', '--child-frame-id', 'laser']),\n"
        "        Node(package='tf2_ros', executable='static_transform_publisher', "
        "arguments=['0', '0', '1', '0', '0', '0', 'world', 'base_link']),\n"
        "        Node(package='tf2_ros', executable='static_transform_publisher', arguments=['--qx', '1', "
        "'--roll', '1', '--frame-id', 'a', '--child-frame-id', 'b']),\n"
        "        Node(package='me', executable='look')])\n")
    (tmp_path / "me").mkdir()
    (tmp_path / "me" / "look.py").write_text(
        "import rclpy\nfrom rclpy.time import Time\nfrom tf2_ros import Buffer, TransformListener\n"
        "rclpy.init()\nnode = rclpy.create_node('look')\nbuf = Buffer()\nlistener = TransformListener(buf, node)\n"
        "def look():\n    t = buf.lookup_transform('world', 'laser', Time()).transform.translation\n"
        "    node.get_logger().info(f'laser at {t.x:.3f} {t.y:.3f} {t.z:.3f}')\n"
        "node.create_timer(0.5, look)\nrclpy.spin(node)\n")
    result = launch_file(str(tmp_path / "std_launch.py"), [], until=1.2, echo=False)
    said = [line.split("]: ", 1)[1] for line in result.lines()]
    assert "Publishing: 'Hello World: 1'" in said and "I heard: [Hello World: 1]" in said
    assert said.count("laser at 0.100 0.000 1.000") == 2
    assert "Old-style arguments are deprecated; see --help for new-style arguments" in said
    assert "error parsing command line arguments: Cannot specify both quaternion and Euler rotations" in said
    assert [(p.status, p.exit_code) for p in result.programs if "static_transform" in p.name] == [
        ("exited", 0), ("exited", 0), ("exited", 1)]


def test_launch_with_a_fault_kills_and_restarts_the_program(capsys):
    assert main(["launch", str(LAUNCH / "talk_listen_launch.py"), "--until", "3", "--quiet", "--fault",
                 "crash node=/talker at=0.7 restart=0.5"]) == 1  # a killed program fails the launch (-9)
    out = capsys.readouterr().out
    assert "[ERROR] [0.700000000] [talker]: node crashed: fault injected" in out
    assert "[INFO] [1.700000000] [talker]: Publishing: hello 1" in out  # the new process counts afresh


# -- strategies ------------------------------------------------------------------------------------

@settings(max_examples=30, deadline=None)
@given(strategies.qos_profiles(max_depth=8), strategies.messages(Imu), strategies.costs(max_seconds=0.01))
def test_strategies_make_usable_values(qos, imu, cost):
    assert isinstance(qos, QoSProfile) and 1 <= qos.depth <= 8
    assert len(imu.orientation_covariance) == 9
    world = World()
    node = world.create_node("n")
    pub = node.create_publisher(Imu, "imu", qos)
    got = []
    node.create_subscription(Imu, "imu", got.append, qos, cost=cost)
    pub.publish(imu)
    world.run(until=0.1)
    assert got and list(got[0].orientation_covariance) == list(imu.orientation_covariance)


def test_strategies_validate_their_options():
    with pytest.raises(ValueError, match="max_depth must be a finite int > 0"):
        strategies.qos_profiles(max_depth=0)
    with pytest.raises(ValueError, match="needs a message class"):
        strategies.messages(3)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="needs the nodes"):
        strategies.fault_schedules(nodes=[])
    with pytest.raises(ValueError, match="start must be before end"):
        strategies.fault_schedules(nodes=["/a"], start=2, end=1)


def test_a_failing_fault_schedule_shrinks_to_the_minimal_one():
    """The property "the listener hears at least 20 messages" fails once the talker is down long enough;
    hypothesis shrinks any failing schedule to one crash of the talker, as early as it can."""
    def hears_enough(schedule):
        result = run_scenario("greeting", {"rate_hz": 10.0}, until=3.0, trace="stats", faults=schedule)
        return result.statistics.subscriptions[0].taken >= 20

    schedules = strategies.fault_schedules(nodes=["/greeting_publisher", "/greeting_subscriber"],
                                           start=0.0, end=3.0, max_faults=4, kinds=("crash", "pause"))
    minimal = find(schedules, lambda s: not hears_enough(s),
                   settings=settings(max_examples=200, database=None, suppress_health_check=list(HealthCheck)))
    assert len(minimal) == 1 and minimal[0].kind == "crash"
    assert minimal[0].at <= 1.0
    replay = run_scenario("greeting", {"rate_hz": 10.0}, until=3.0, faults=minimal).replay_command()
    assert "--fault 'crash at=" in replay


@settings(max_examples=15, deadline=None)
@given(strategies.graphs(max_nodes=3), strategies.workloads(max_rate_hz=50.0))
def test_graphs_and_workloads_keep_the_trace_invariants(spec, workload):
    from graphsim.testing.specs import build

    world, rec, _ = build(spec)
    assert 1.0 <= workload["rate_hz"] <= 50.0
    world.run(until=spec["until"])
    assert check_trace(rec) == [], f"replay: python -m graphsim.testing.specs '{spec}'"


# -- trace invariants: they can fail -----------------------------------------------------------------

def _ev(t, kind, node="/s", entity="sub:/t", **fields):
    return {"t": t, "kind": kind, "node": node, "entity": entity, **fields}


def test_invariants_catch_each_kind_of_violation():
    events = [
        _ev(0, "create", what="subscription", qos="KEEP_LAST(1) RELIABLE VOLATILE", gid=2),
        _ev(0, "create", node="/p", entity="node", what="node"),
        _ev(0, "create", node="/p", entity="pub:/t", what="publisher", gid=1),
        _ev(1, "publish", node="/p", entity="pub:/t", pub=1, n=1),
        _ev(1, "deliver", pub=1, n=1),
        _ev(1, "publish", node="/p", entity="pub:/t", pub=1, n=2),
        _ev(1, "deliver", pub=1, n=2),  # holds 2 > KEEP_LAST(1)
        _ev(2, "take", pub=1, n=2),
        _ev(2, "take", pub=1, n=1),  # out of order
        _ev(3, "take", pub=1, n=9),  # never received
        _ev(3, "drop", pub=1, n=3, reason="gremlins"),
        _ev(4, "node_crashed", node="/p", entity="node"),
        _ev(5, "deliver", pub=1, n=3),  # sent after the crash
        _ev(6, "goal", node="/srv", entity="action:/a", goal="ab", **{"from": "", "to": "ACCEPTED"}),
        _ev(6, "goal", node="/srv", entity="action:/a", goal="ab", **{"from": "ACCEPTED", "to": "SUCCEEDED"}),
        _ev(7, "goal", node="/srv", entity="action:/a", goal="cd", **{"from": "", "to": "REJECTED"}),
        _ev(7, "goal", node="/srv", entity="action:/a", goal="cd", **{"from": "REJECTED", "to": "EXECUTING"}),
        _ev(8, "take", node="/c", entity="client:/x", pub=9, n=1),  # a response with no request
    ]
    found = "\n".join(check_trace(events))
    for words in ("more than its KEEP_LAST(1)", "after #2 (per-pair order, B3)", "which it had not received",
                  "no known reason ('gremlins')", "sent after its node crashed", "ACCEPTED -> SUCCEEDED is not "
                  "a legal transition", "after its terminal state REJECTED", "one response per request"):
        assert words in found, words


def test_every_scenario_keeps_the_trace_invariants():
    for name in ("slow-subscriber", "mid-goal-cancel", "server-restart", "partition-heal", "node-crash"):
        assert check_trace(run_scenario(name).trace) == [], name


def test_fault_is_data():
    assert Fault.parse("crash node=/a at=1").to_mapping() == {"kind": "crash", "at": 1.0, "node": "/a"}
    assert String  # the mirror's message types are graphsim's


def test_launch_file_in_the_tutorials_module_style():
    """`import launch, launch_ros.actions` and attribute access, as the ROS 2 launch tutorials write it."""
    result = launch_file(str(LAUNCH / "mimic_launch.py"), ["greeting:=yo"], until=1.1, echo=False)
    assert "[INFO] [0.500000000] [turtlesim1.ear]: I heard: yo 1" in result.lines()


def test_launch_check_determinism(capsys):
    assert main(["launch", str(LAUNCH / "talk_listen_launch.py"), "--until", "1.5", "--check-determinism"]) == 0
    assert "deterministic: two fresh runs" in capsys.readouterr().out


def test_exploration_shuffles_which_reader_of_a_publish_runs_first():
    """DDS orders no two readers of one sample: under schedule seeds each subscriber is sometimes first."""
    firsts = set()
    for k in range(8):
        world = World(schedule_seed=k)
        pub = world.create_node("p").create_publisher(String, "t", 10)
        order: list[str] = []
        for name in ("a", "b", "c"):
            world.create_node(name).create_subscription(String, "t", lambda m, name=name, order=order: order.append(
                name), 10)
        world.call_at(0.5, lambda pub=pub: pub.publish(String(data="x")))
        world.run(until=1.0)
        assert sorted(order) == ["a", "b", "c"]
        firsts.add(order[0])
    assert firsts == {"a", "b", "c"}


def test_a_launch_files_run_replays(tmp_path, capsys):
    trace = tmp_path / "lf.jsonl"
    launch_path = str(LAUNCH / "robot.launch.py")
    assert main(["launch", launch_path, "--until", "1.5", "--quiet", "--trace", str(trace)]) == 1  # one_shot: 3
    assert main(["replay", str(trace)]) == 2
    assert "name the launch file" in capsys.readouterr().err
    assert main(["replay", str(trace), "--programs-from-trace"]) == 0
    assert main(["replay", str(trace), launch_path]) == 0
    assert "identical: " in capsys.readouterr().out


def test_one_program_launched_twice_records_both(tmp_path):
    program = str(Path(__file__).parent / "programs" / "seed" / "greeting_publisher.py")
    trace = tmp_path / "two.jsonl"
    assert main(["launch", program, program, "--until", "1", "--quiet", "--trace", str(trace)]) == 0
    assert main(["replay", str(trace), "--programs-from-trace"]) == 0


def test_random_faults_in_a_launch_are_drawn_once_programs_run_and_replay(tmp_path, capsys):
    trace = tmp_path / "rf.jsonl"
    assert main(["launch", str(LAUNCH / "talk_listen_launch.py"), "--until", "4", "--quiet", "--fault",
                 "random count=3 from=1 to=3", "--trace", str(trace)]) in (0, 1)
    import json

    header = json.loads(trace.read_text().splitlines()[0])
    assert header["faults"] == [{"kind": "random", "count": 3, "from": 1.0, "to": 3.0,
                                 "kinds": ["crash", "pause", "partition", "loss", "delay"], "stream": "faults"}]
    assert '"kind":"fault"' in trace.read_text()
    assert main(["replay", str(trace), "--programs-from-trace"]) == 0
    assert "identical" in capsys.readouterr().out
