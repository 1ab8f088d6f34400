"""graphsim ros2 ...: ros2cli's introspection verbs in its formats (ROS2-BEHAVIOUR H1-H7)."""

import pytest

from graphsim.tools.cli import main


def lines(capsys, *args):
    assert main(["ros2", *args]) == 0
    return capsys.readouterr().out.splitlines()


def test_node_topic_service_and_action_lists(capsys):  # ROS2-BEHAVIOUR H1, H2, H5, H6
    assert lines(capsys, "fibonacci", "node", "list") == ["/fibonacci_action_server", "/fibonacci_client"]
    assert lines(capsys, "fibonacci", "topic", "list") == []  # an action's topics are hidden
    assert lines(capsys, "fibonacci", "topic", "list", "-t", "--include-hidden-topics") == [
        "/fibonacci/_action/feedback [action_tutorials_interfaces/action/Fibonacci_FeedbackMessage]",
        "/fibonacci/_action/status [action_msgs/msg/GoalStatusArray]"]
    assert lines(capsys, "fibonacci", "action", "list", "-t") == [
        "/fibonacci [action_tutorials_interfaces/action/Fibonacci]"]
    assert lines(capsys, "add-two-ints", "service", "list", "-t") == [
        "/add_two_ints [example_interfaces/srv/AddTwoInts]"]
    assert lines(capsys, "add-two-ints", "service", "type", "/add_two_ints") == ["example_interfaces/srv/AddTwoInts"]


def test_infos_in_ros2clis_layout(capsys):  # ROS2-BEHAVIOUR H3, H6, H7
    assert lines(capsys, "greeting", "topic", "info", "/greetings") == [
        "Type: std_msgs/msg/String", "Publisher count: 1", "Subscription count: 1"]
    verbose = lines(capsys, "greeting", "topic", "info", "/greetings", "-v")
    assert verbose[:10] == ["Type: std_msgs/msg/String", "", "Publisher count: 1", "", "Node name: greeting_publisher",
                            "Node namespace: /", "Topic type: std_msgs/msg/String", "Endpoint type: PUBLISHER",
                            "QoS profile:", "  Reliability: RELIABLE"]
    assert "  History (Depth): KEEP_LAST (10)" in verbose and "Subscription count: 1" in verbose
    assert lines(capsys, "fibonacci", "action", "info", "/fibonacci") == [
        "Action: /fibonacci", "Action clients: 1", "    /fibonacci_client", "Action servers: 1",
        "    /fibonacci_action_server"]
    info = lines(capsys, "greeting", "node", "info", "/greeting_publisher")
    assert info[0] == "/greeting_publisher" and "    /greetings: std_msgs/msg/String" in info
    assert [line for line in info if line.startswith("  ") and line.endswith(":")] == [
        "  Subscribers:", "  Publishers:", "  Service Servers:", "  Service Clients:", "  Action Servers:",
        "  Action Clients:"]
    assert lines(capsys, "add-two-ints", "interface", "show", "example_interfaces/srv/AddTwoInts") == [
        "int64 a", "int64 b", "---", "int64 sum"]


def test_ros2_views_of_a_launch_trace_at_an_instant(tmp_path, monkeypatch, capsys):
    import shutil
    from pathlib import Path

    seed = Path(__file__).parent / "programs" / "seed"
    shutil.copy(seed / "greeting_publisher.py", tmp_path)
    monkeypatch.chdir(tmp_path)
    assert main(["launch", "--quiet", "--until", "2", "--trace", "t.jsonl", "greeting_publisher.py"]) == 0
    capsys.readouterr()
    assert lines(capsys, "t.jsonl", "node", "list") == ["/greeting_publisher"]
    topics = lines(capsys, "t.jsonl", "topic", "list")
    assert topics == ["/greetings", "/parameter_events", "/rosout"]  # ros2 topic list shows ROS's own too
    assert "/greeting_publisher/get_parameters" in lines(capsys, "t.jsonl", "service", "list")


@pytest.mark.parametrize("args, words", [
    (["greeting", "topic", "info", "/nope"], "unknown topic '/nope'; the topics are: /greetings"),
    (["greeting", "topic", "pub"], "has no 'topic pub'"),
    (["greeting", "node", "info"], "name the node"),
    (["greeting", "interface", "show", "no/msg/Such"], "unknown interface 'no/msg/Such'"),
])
def test_bad_ros2_requests_say_what_to_do(capsys, args, words):
    assert main(["ros2", *args]) == 2
    assert words in capsys.readouterr().err


def test_param_views_from_the_trace_at_any_instant(capsys):  # ROS2-BEHAVIOUR G4, traced
    assert lines(capsys, "parameter-tuning", "param", "list", "/controller") == [
        "  gain", "  start_type_description_service", "  use_sim_time"]
    assert lines(capsys, "parameter-tuning", "param", "get", "/controller", "gain") == ["Double value is: 2.5"]
    assert lines(capsys, "parameter-tuning", "param", "get", "/controller", "gain", "--at", "1") == [
        "Double value is: 1.0"]  # before the operator changed it
    assert lines(capsys, "parameter-tuning", "param", "get", "/controller", "use_sim_time") == [
        "Boolean value is: False"]
    dump = lines(capsys, "parameter-tuning", "param", "dump", "/controller")
    assert dump[:3] == ["/controller:", "  ros__parameters:", "    gain: 2.5"]


def test_topic_hz_over_simulated_time(capsys):  # ROS2-BEHAVIOUR H4
    assert lines(capsys, "greeting", "topic", "hz", "/greetings") == [
        "average rate: 1.000", "\tmin: 1.000s max: 1.000s std dev: 0.00000s window: 4"]
    rate = lines(capsys, "slow-subscriber", "topic", "hz", "/chatter")
    assert rate[0] == "average rate: 10.000"


def test_echo_bw_and_delay_from_a_trace_with_messages(tmp_path, monkeypatch, capsys):  # ROS2-BEHAVIOUR H4
    from graphsim import World
    from graphsim.msgs.sensor_msgs import Imu
    from graphsim.observe.trace import Recorder, read_jsonl

    recorder = Recorder()
    world = World(instruments=[recorder], trace_messages=True)
    imu = world.create_node("imu")
    pub = imu.create_publisher(Imu, "imu", 10)
    imu.create_timer(0.5, lambda: pub.publish(Imu(header=_header(world))))
    world.create_node("ekf").create_subscription(Imu, "imu", lambda m: None, 10)
    world.set_link(topic="/imu", latency=0.02)
    world.run(until=2.1)
    path = tmp_path / "imu.jsonl"
    recorder.write_jsonl(path, {"format": 3, "graphsim": "test", "scenario": None, "params": {}, "seed": 0,
                                "until": 2.1})
    assert read_jsonl(path)[0]["format"] == 3
    echo = lines(capsys, str(path), "topic", "echo", "/imu", "--once", "--field", "header.stamp")
    assert echo == ["sec: 0", "nanosec: 500000000", "---"]
    assert lines(capsys, str(path), "topic", "delay", "/imu") == [
        "average delay: 0.020", "\tmin: 0.020s max: 0.020s std dev: 0.00000s window: 4"]
    bw = lines(capsys, str(path), "topic", "bw", "/imu")
    assert bw[0].endswith("/s from 4 messages") and "Message size mean: " in bw[1]


def test_echo_keeps_field_order_inside_arrays_of_messages(tmp_path, capsys):  # ROS2-BEHAVIOUR H4
    from graphsim import World
    from graphsim.msgs.diagnostic_msgs import DiagnosticArray, DiagnosticStatus, KeyValue
    from graphsim.observe.trace import Recorder

    recorder = Recorder()
    world = World(instruments=[recorder], trace_messages=True)
    node = world.create_node("monitor")
    pub = node.create_publisher(DiagnosticArray, "diagnostics", 10)
    status = DiagnosticStatus(name="battery", message="low", values=[KeyValue(key="v", value="11.1")])
    node.create_timer(0.5, lambda: pub.publish(DiagnosticArray(status=[status])))
    world.run(until=0.6)
    path = tmp_path / "d.jsonl"
    recorder.write_jsonl(path, {"format": 3, "graphsim": "test", "scenario": None, "params": {}, "seed": 0,
                                "until": 0.6})
    echo = lines(capsys, str(path), "topic", "echo", "/diagnostics", "--once", "--field", "status")
    assert [line.split(":")[0].strip("- ") for line in echo[:-1]] == [
        "level", "name", "message", "hardware_id", "values", "key", "value"]  # the .msg order, not sorted


def _header(world):
    from graphsim.msgs.std_msgs import Header

    now = world.kernel.now
    return Header(stamp=_stamp(now))


def _stamp(ns):
    from graphsim.msgs.builtin_interfaces import Time

    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def test_echo_needs_a_trace_with_messages(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "greeting", "--trace", "g.jsonl"]) == 0
    capsys.readouterr()
    assert main(["ros2", "g.jsonl", "topic", "echo", "/greetings"]) == 2
    assert "record it with --trace-messages" in capsys.readouterr().err
    assert main(["run", "greeting", "--trace", "m.jsonl", "--trace-messages"]) == 0
    capsys.readouterr()
    assert lines(capsys, "m.jsonl", "topic", "echo", "/greetings", "--once") == [
        "data: 'Hello ROS 2! Message #0'", "---"]


def test_hz_window_and_explains_client_table(tmp_path, monkeypatch, capsys):
    assert lines(capsys, "greeting", "topic", "hz", "/greetings", "--window", "2") == [
        "average rate: 1.000", "\tmin: 1.000s max: 1.000s std dev: 0.00000s window: 2"]
    assert main(["ros2", "greeting", "topic", "hz", "/greetings", "--window", "0"]) == 2
    capsys.readouterr()
    monkeypatch.chdir(tmp_path)
    assert main(["run", "server-gone", "--trace", "g.jsonl"]) == 0
    capsys.readouterr()
    assert main(["explain", "g.jsonl"]) == 0
    out = capsys.readouterr().out
    assert "/careful_client  /add_two_ints  1     0         0        1" in out  # sent, answered, pending, timed out


def test_a_scenario_at_an_instant_is_cut_there(capsys):  # ROS2-BEHAVIOUR H4: nothing after --at counts
    assert lines(capsys, "slow-subscriber", "topic", "hz", "/chatter", "--at", "0") == [
        "no new messages on /chatter: fewer than two were published"]
    assert lines(capsys, "slow-subscriber", "topic", "hz", "/chatter", "--at", "1")[1].endswith("window: 8")
    assert lines(capsys, "slow-subscriber", "node", "list", "--at", "0") == ["/listener", "/talker"]


def test_interface_show_loads_a_package_no_one_imported_yet():
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "graphsim", "ros2", "greeting", "interface", "show",
                           "turtlesim/action/RotateAbsolute"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == ["float32 theta", "---", "float32 delta", "---", "float32 remaining"]
    shown = subprocess.run(
        [sys.executable, "-m", "graphsim", "ros2", "greeting", "interface", "show",
         "diagnostic_msgs/msg/DiagnosticStatus"], capture_output=True, text=True, timeout=60).stdout.splitlines()
    assert shown[:5] == ["byte ERROR=2", "byte OK=0", "byte STALE=3", "byte WARN=1", "byte level"]
    # a field of a message type: as the package's own file names it, that type's fields under it, a tab in
    assert shown[-3:] == ["KeyValue[] values", "\tstring key", "\tstring value"]
    imu = subprocess.run(
        [sys.executable, "-m", "graphsim", "ros2", "greeting", "interface", "show", "sensor_msgs/msg/Imu"],
        capture_output=True, text=True, timeout=60).stdout.splitlines()
    assert imu[:6] == ["std_msgs/Header header", "\tbuiltin_interfaces/Time stamp", "\t\tint32 sec",
                         "\t\tuint32 nanosec", "\tstring frame_id", "geometry_msgs/Quaternion orientation"]
    assert "float64[9] orientation_covariance" in imu


def test_interface_catalogue_from_the_command_line(capsys):
    assert lines(capsys, "greeting", "interface", "package", "std_srvs") == [
        "std_srvs/srv/Empty", "std_srvs/srv/SetBool", "std_srvs/srv/Trigger"]
    assert lines(capsys, "greeting", "interface", "proto", "example_interfaces/srv/AddTwoInts") == [
        '"a: 0', "b: 0", '"']  # a service's request
    listed = lines(capsys, "greeting", "interface", "list")
    assert listed[0] == "Messages:" and "    geometry_msgs/msg/Twist" in listed
    assert listed.index("Services:") < listed.index("    turtlesim/srv/Spawn") < listed.index("Actions:")
    assert "turtlesim" in lines(capsys, "greeting", "interface", "packages")
    assert main(["ros2", "greeting", "interface", "package", "no_such_pkg"]) == 2
    assert "Unknown package 'no_such_pkg'" in capsys.readouterr().err
