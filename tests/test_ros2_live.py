"""ros2cli's verbs as live processes: topic echo and hz, and the graph's snapshots (ROS2-BEHAVIOUR H1-H7) at
the instant the command runs, in ros2cli's formats."""

from __future__ import annotations

import io

from graphsim.compat.launcher import launch


def run(*commands: str, until: float = 2.0) -> tuple[str, str, list[int | None]]:
    out, err = io.StringIO(), io.StringIO()
    result = launch(list(commands), until=until, stdout=out, stderr=err)
    return out.getvalue(), err.getvalue(), [p.exit_code for p in result.programs]


def program(tmp_path, name: str, body: str) -> str:
    path = tmp_path / f"{name}.py"
    path.write_text("import rclpy\nfrom rclpy.qos import QoSProfile, DurabilityPolicy, ReliabilityPolicy\n"
                    "from std_msgs.msg import String\nrclpy.init()\n" + body +
                    "try:\n    rclpy.spin(node)\n"
                    "except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):\n    pass\n")
    return str(path)


def test_topic_echo_once_prints_the_message_as_yaml_then_a_separator():
    out, _, codes = run("turtlesim/turtlesim_node", "ros2 topic echo /turtle1/pose --once")
    assert ("x: 5.544444561004639\ny: 5.544444561004639\ntheta: 0.0\nlinear_velocity: 0.0\nangular_velocity: 0.0\n"
            "---\n") in out
    assert codes == [0, 0]  # --once: it ends after its message
    out, _, _ = run("turtlesim/turtlesim_node", "ros2 topic echo /turtle1/pose --once --field theta",
                    "ros2 topic echo /turtle1/pose --once --csv")
    assert "0.0\n---\n" in out and "5.544444561004639,5.544444561004639,0.0,0.0,0.0\n" in out


def test_topic_echo_matches_what_every_publisher_offers(tmp_path):
    # a latched (TRANSIENT_LOCAL, RELIABLE) publisher that published before echo started: echo asks for both,
    # as ros2cli does, so it still gets the sample
    latched = program(tmp_path, "latched",
                      "node = rclpy.create_node('latched')\n"
                      "pub = node.create_publisher(String, 'map', QoSProfile(depth=1, "
                      "durability=DurabilityPolicy.TRANSIENT_LOCAL))\npub.publish(String(data='the map'))\n")
    out, _, _ = run(latched, "ros2 topic echo /map --once")
    assert "data: the map\n---\n" in out
    mixed = program(tmp_path, "mixed",
                    "node = rclpy.create_node('mixed')\n"
                    "a = node.create_publisher(String, 'x', 10)\n"
                    "b = node.create_publisher(String, 'x', QoSProfile(depth=10, "
                    "reliability=ReliabilityPolicy.BEST_EFFORT))\n"
                    "node.create_timer(0.5, lambda: a.publish(String(data='from a')))\n")
    out, _, _ = run(mixed, "ros2 topic echo /x --once")
    assert ("Some, but not all, publishers are offering QoSReliabilityPolicy.RELIABLE. Falling back to "
            "QoSReliabilityPolicy.BEST_EFFORT as it will connect to all publishers") in out
    assert "data: from a\n---\n" in out


def test_topic_echo_of_an_unknown_topic_says_so_and_exits_1():
    out, err, codes = run("ros2 topic echo /nothing")
    assert "WARNING: topic [/nothing] does not appear to be published yet" in out
    assert "Could not determine the type for the passed topic" in err and codes == [1]


def test_topic_hz_prints_its_figures_once_a_second_of_messages_has_passed():
    out, _, _ = run("turtlesim/turtlesim_node", "ros2 topic hz /turtle1/pose", until=4.0)
    lines = out.splitlines()
    # the tick at 1 s only starts the count; the next figures wait for a message a full second after the
    # last counted one (at 0.992 s), so the tick at 2 s (last message 1.984 s) passes, as ros2cli's does
    assert [line for line in lines if not line.startswith("[")] == [
        "average rate: 62.500", "\tmin: 0.016s max: 0.016s std dev: 0.00000s window: 185"]


def test_graph_snapshots_at_the_instant_the_command_runs():
    out, _, _ = run("turtlesim/turtlesim_node", "ros2 topic list -t", "ros2 node list", "ros2 service list",
                    "ros2 action list -t", "ros2 param list", "ros2 param dump /turtlesim",
                    "ros2 node info /turtlesim", "ros2 topic info /turtle1/cmd_vel",
                    "ros2 interface show turtlesim/srv/Spawn", until=1.0)
    assert ("/parameter_events [rcl_interfaces/msg/ParameterEvent]\n/rosout [rcl_interfaces/msg/Log]\n"
            "/turtle1/cmd_vel [geometry_msgs/msg/Twist]\n/turtle1/color_sensor [turtlesim/msg/Color]\n"
            "/turtle1/pose [turtlesim/msg/Pose]\n") in out
    assert "\n/turtlesim\n" in out and "_ros2cli" not in out.split("/turtle1/pose [turtlesim/msg/Pose]")[1][:40]
    assert "/spawn\n/turtle1/set_pen\n" in out and "/turtlesim/set_parameters\n" in out
    assert "/turtle1/rotate_absolute [turtlesim/action/RotateAbsolute]\n" in out
    assert "/turtlesim:\n  background_b\n  background_g\n  background_r\n  holonomic\n" in out
    assert "/turtlesim:\n  ros__parameters:\n    background_b: 255\n" in out
    assert "  Subscribers:\n    /turtle1/cmd_vel: geometry_msgs/msg/Twist\n  Publishers:\n" in out
    assert "Type: geometry_msgs/msg/Twist\nPublisher count: 0\nSubscription count: 1\n" in out
    assert "float32 x\nfloat32 y\nfloat32 theta\nstring name\n---\nstring name\n" in out


def test_a_launch_files_handler_reads_what_ros2_topic_echo_printed(tmp_path):
    from graphsim.compat.launchfile import launch_file

    path = tmp_path / "echo_launch.py"
    path.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import ExecuteProcess, LogInfo, RegisterEventHandler\n"
        "from launch.event_handlers import OnProcessIO\n"
        "from launch_ros.actions import Node\n"
        "def generate_launch_description():\n"
        "    echo = ExecuteProcess(cmd=['ros2', 'topic', 'echo', '/turtle1/pose', '--once', '--field', 'x'])\n"
        "    return LaunchDescription([Node(package='turtlesim', executable='turtlesim_node'), echo,\n"
        "        RegisterEventHandler(OnProcessIO(target_action=echo, on_stdout=lambda event: LogInfo(\n"
        "            msg='x is ' + event.text.decode().split()[0])))])\n")
    result = launch_file(str(path), until=1.0, echo=False)
    # its stdout reaches the handler when it exits, after its one message (a pipe is block-buffered)
    assert "[INFO] [0.032000000] [launch.user]: x is 5.544444561004639" in result.lines()


def test_the_parameter_monitoring_tutorial_sees_its_own_and_the_blackboards_changes():
    from pathlib import Path

    from graphsim.msgs.rcl_interfaces import ListParameters

    assert ListParameters.Request.DEPTH_RECURSIVE == 0
    tutorial = str(Path(__file__).parent / "programs" / "params" / "parameter_event_handler.py")
    out, _, codes = run(tutorial, "demo_nodes_cpp/parameter_blackboard --ros-args -p x:=1",
                        "ros2 param set node_with_parameters an_int_param 43",
                        "ros2 param set parameter_blackboard a_double_param 3.45", until=1.0)
    assert ("[INFO] [0.000000000] [parameter_blackboard]: Parameter blackboard node named '/parameter_blackboard' "
            "ready, and serving '3' parameters already!") in out  # x, use_sim_time, start_type_description_service
    assert "Received an update to parameter: an_int_param: 43" in out
    assert "Received an update to parameter: a_double_param: 3.45" in out and codes == [0, 0, 0, 0]


def test_ros2_lifecycle_verbs_drive_a_managed_node_through_its_states(capsys):
    from pathlib import Path

    from graphsim.compat.launchfile import launch_file

    here = Path(__file__).parent / "programs" / "managed"
    result = launch_file(str(here / "lc_launch.py"), until=6.0)
    out, err = capsys.readouterr()
    assert ("/lc_talker\nunconfigured [1]\n- configure [1]\n\tStart: unconfigured\n\tGoal: configuring\n"
            "- shutdown [5]\n\tStart: unconfigured\n\tGoal: shuttingdown\n") in out
    lines = result.lines()
    assert "[INFO] [1.500000000] [lc_talker]: on_configure() is called." in lines
    assert ("[INFO] [2.500000000] [lc_talker]: Lifecycle publisher is currently inactive. Messages are not "
            "published.") in lines
    assert "[INFO] [3.500000000] [lc_talker]: Lifecycle publisher is active. Publishing: [Lifecycle HelloWorld #2]" \
        in lines
    assert out.count("Transitioning successful") == 3
    assert "Unknown transition requested, available ones are:" in err  # 'fly', from finalized: none are


def test_ros2_param_load_sets_a_dumped_file_one_parameter_at_a_time(tmp_path):
    # the parameters tutorial: dump, then load (the node's own section, and /** unless --no-use-wildcard)
    path = tmp_path / "turtlesim.yaml"
    path.write_text("/turtlesim:\n  ros__parameters:\n    background_r: 150\n    start_type_description_service: "
                    "true\n/**:\n  ros__parameters:\n    holonomic: true\n")
    out, err, _ = run("turtlesim/turtlesim_node", f"ros2 param load /turtlesim {path}", until=1.0)
    assert "Set parameter background_r successful\nSet parameter holonomic successful\n" in out
    assert "Set parameter start_type_description_service failed: " in err  # read-only, as in Jazzy
    out, _, _ = run("turtlesim/turtlesim_node", f"ros2 param load /turtlesim {path} --no-use-wildcard", until=1.0)
    assert "Set parameter background_r successful" in out and "holonomic" not in out


def test_ros2_param_describe_prints_the_descriptor_as_ros2param_does():
    out, _, _ = run("turtlesim/turtlesim_node",
                    "ros2 param describe /turtlesim background_b start_type_description_service", until=1.0)
    assert ("Parameter name: background_b\n  Type: integer\n  Description: Blue channel of the background color\n"
            "  Constraints:\n    Min value: 0\n    Max value: 255\n    Step: 1\n"
            "Parameter name: start_type_description_service\n  Type: boolean\n  Constraints:\n"
            "    Read only: true\n") in out


def test_ros2_topic_type_and_find_and_service_find_as_the_beginner_tutorials_use_them():
    out, _, codes = run("turtlesim/turtlesim_node", "ros2 topic type /turtle1/cmd_vel",
                        "ros2 topic find geometry_msgs/msg/Twist", "ros2 service find std_srvs/srv/Empty",
                        "ros2 topic type /nothing", until=1.0)
    assert "geometry_msgs/msg/Twist\n/turtle1/cmd_vel\n/clear\n/reset\n" in out
    assert codes == [0, 0, 0, 0, 1]


def test_ros2_topic_bw_prints_the_tutorials_figures_for_the_turtles_pose():
    # "Understanding topics": ros2 topic bw /turtle1/pose -> 1.51 KB/s from 62 messages (24-byte poses at 62.5 Hz)
    out, _, _ = run("ros2 topic bw /turtle1/pose", "turtlesim/turtlesim_node", until=2.5)
    assert "WARNING: topic [/turtle1/pose] does not appear to be published yet\n" in out  # it started first
    assert ("Subscribed to [/turtle1/pose]\n1.51 KB/s from 62 messages\n\tMessage size mean: 0.02 KB min: 0.02 KB "
            "max: 0.02 KB\n") in out


def test_the_managed_nodes_demo_runs_as_its_launch_file_has_it():
    # lifecycle's demo: the service client takes lc_talker through its states 10 s apart, the listener hears
    # only while it is active, and on_exit=Shutdown() ends the launch when the client is done
    from graphsim.compat.launchfile import ros2_launch

    out, err = io.StringIO(), io.StringIO()
    commands = ros2_launch(["ros2 launch lifecycle lifecycle_demo_launch.py"], {})
    from graphsim.compat.launchfile import launch_file

    result = launch_file(commands[0], commands[1:], until=100, stdout=out, stderr=err)
    lines = [(r.t_ns / 1e9, r.name, r.text) for r in result.logs]
    client = [(t, text) for t, name, text in lines if name == "lc_client"]
    steps = [(0.0, 1, "inactive"), (12.0, 3, "active"), (22.0, 4, "inactive"), (34.0, 3, "active"),
             (44.0, 4, "inactive"), (54.0, 2, "unconfigured"), (64.0, 5, "finalized")]
    assert client == [line for t, transition, state in steps for line in (
        (t, f"Transition {transition} successfully triggered."), (t, f"Node lc_talker has current state {state}."))]
    heard = [text for _, name, text in lines if name == "lc_listener" and text.startswith("data_callback")]
    assert heard[0] == "data_callback: Lifecycle HelloWorld #11" and len(heard) == 22  # active 12-22 s and 34-44 s
    assert (10.0, "lc_talker", "on_activate() is called.") in lines  # and 2 s of work before it is active
    assert (12.0, "lc_listener", "notify callback: Transition from state activating to active") in lines
    warned = [t for t, name, _ in lines if name == "LifecyclePublisher"]
    assert warned == [1.0, 23.0, 45.0]  # rclcpp's warning: once each time it is asked to publish inactive
    assert result.ended_at == 64.0 and [p.exit_code for p in result.programs] == [0, 0, 0]


def test_subclasses_may_use_any_helper_names(tmp_path):
    # a program's own _run, _move, _call, _release, _adopt, _check_alive, and attributes _graph, _world, _ids,
    # _remap, _rosout: graphsim's internals are not theirs
    path = tmp_path / "helpers.py"
    path.write_text(
        "import rclpy\nfrom rclpy.lifecycle import Node as LifecycleNode, TransitionCallbackReturn\n"
        "from std_msgs.msg import String\n"
        "class Busy(LifecycleNode):\n"
        "    def __init__(self):\n        super().__init__('busy')\n        self.pub = None\n"
        "        self._graph, self._world, self._ids, self._remap, self._rosout = {}, 'mars', set(), None, 'x'\n"
        "    def _run(self, *a): raise AssertionError('graphsim called the program\\'s _run')\n"
        "    def _move(self, *a): raise AssertionError('graphsim called the program\\'s _move')\n"
        "    def _call(self, *a): raise AssertionError('graphsim called the program\\'s _call')\n"
        "    def _release(self, *a): raise AssertionError('graphsim called the program\\'s _release')\n"
        "    def _adopt(self, *a): raise AssertionError('graphsim called the program\\'s _adopt')\n"
        "    def _check_alive(self, *a): raise AssertionError('graphsim called the program\\'s _check_alive')\n"
        "    def on_configure(self, state):\n"
        "        self.pub = self.create_lifecycle_publisher(String, 'x', 10)\n"
        "        self.t = self.create_timer(0.5, lambda: None)\n"
        "        return TransitionCallbackReturn.SUCCESS\n"
        "    def on_cleanup(self, state):\n"
        "        self.destroy_timer(self.t)\n        self.destroy_lifecycle_publisher(self.pub)\n"
        "        self.get_logger().info('cleaned up')\n        return TransitionCallbackReturn.SUCCESS\n"
        "rclpy.init()\nnode = Busy()\nnode.trigger_configure()\n"
        "node.get_logger().info(f\"{node.count_publishers('x')} {node.get_node_names()} {node._world}\")\n"
        "node.trigger_cleanup()\nnode.destroy_node()\n")
    out, err, codes = run(str(path), until=1)
    assert codes == [0], out + err
    assert "cleaned up" in out and "1 ['busy'] mars" in out


def test_param_delete_undeclares_through_set_parameters_as_ros2param_does():
    # turtlesim's background_r is statically typed: rclpy refuses to undeclare it, in its words
    _, err, codes = run("turtlesim/turtlesim_node", "ros2 param delete /turtlesim background_r",
                        "ros2 param delete /turtlesim never_declared", "ros2 param delete /nobody x", until=2.0)
    assert "Deleting parameter failed: Static parameter cannot be undeclared\n" in err
    assert "Deleting parameter failed: Invalid access to undeclared parameter(s): ['never_declared']\n" in err
    assert "Node not found\n" in err and codes[1:] == [1, 1, 1]


def test_action_type_and_the_interface_catalogue_verbs():
    out, err, codes = run("turtlesim/turtlesim_node", "ros2 action type /turtle1/rotate_absolute",
                          "ros2 action type /nothing", "ros2 interface package turtlesim -s",
                          "ros2 interface proto geometry_msgs/msg/Twist", "ros2 interface list -a",
                          "ros2 interface package no_such_pkg", until=1.0)
    assert "turtlesim/action/RotateAbsolute\n" in out and codes[2] == 1  # an unknown action prints nothing
    assert ("turtlesim/srv/Kill\nturtlesim/srv/SetPen\nturtlesim/srv/Spawn\nturtlesim/srv/TeleportAbsolute\n"
            "turtlesim/srv/TeleportRelative\n") in out and "turtlesim/msg/Pose" not in out  # -s: services only
    assert '"linear:\n  x: 0.0\n  y: 0.0\n  z: 0.0\nangular:\n  x: 0.0\n  y: 0.0\n  z: 0.0\n"\n' in out
    assert "Actions:\n    action_tutorials_interfaces/action/Fibonacci\n    example_interfaces/action/Fibonacci\n" \
        in out
    assert "Messages:" not in out and "Unknown package 'no_such_pkg'\n" in err and codes[-1] == 1
