"""turtlesim_node and mimic, run by name from launch files as the ROS 2 tutorials do (no window)."""

from pathlib import Path

from graphsim.compat.launchfile import launch_file

LAUNCH = Path(__file__).parent / "programs" / "turtles" / "launch"


def said(result, name):
    return [(r.t_ns / 1e9, r.text) for r in result.logs if r.name == name]


def test_a_turtle_drives_hits_the_wall_spawns_and_rotates():
    result = launch_file(str(LAUNCH / "drive_launch.py"), [], until=6.1, echo=False)
    assert said(result, "turtlesim")[:2] == [
        (0.0, "Starting turtlesim with node name /turtlesim"),
        (0.0, "Spawning turtle [turtle1] at x=[5.544444], y=[5.544444], theta=[0.000000]")]
    driver = said(result, "driver")
    texts = [text for _, text in driver]
    # 2 m/s from 0.5 s; one 16 ms step per update, and a stop once the command is a second old
    assert [text for t, text in said(result, "driver") if t in (1.0, 1.5, 2.0) and ":" in text[:3]] == [
        "2: x=6.536 y=5.544 theta=0.000 v=2.0", "3: x=7.528 y=5.544 theta=0.000 v=2.0",
        "4: x=7.528 y=5.544 theta=0.000 v=0.0"]
    assert "spawned turtle2" in texts and "spawned again: ''" in texts
    errors = [text for _, text in said(result, "turtlesim") if "kill" in text or "already" in text]
    assert errors == ["Tried to kill turtle [nobody], which does not exist", "A turtle named [turtle1] already exists"]
    walls = [text for _, text in said(result, "turtlesim") if text.startswith("Oh no! I hit the wall!")]
    assert walls[:2] == ["Oh no! I hit the wall! (Clamping from [x=11.096000, y=10.088889])",  # screen y: down
                         "Oh no! I hit the wall! (Clamping from [x=11.104889, y=10.088889])"]
    assert driver[-1] == (6.0, "12: x=11.089 y=1.000 theta=1.552 v=0.0")  # rotated to within 0.02 rad of pi/2
    assert [text for text in texts if text.startswith("rotated")] == ["rotated: status 4, delta -1.552"]


def test_the_launch_tutorials_mimic_follows_the_first_turtle():
    result = launch_file(str(LAUNCH / "mimic_driven_launch.py"), [], until=6.1, echo=False)
    rows = [text for _, text in said(result, "circle")]
    assert len(rows) == 3
    for row in rows:
        (x1, y1, _), (x2, y2, _) = (tuple(map(float, part.split(": ")[1].split(","))) for part in row.split(" | "))
        assert abs(x1 - x2) < 0.1 and abs(y1 - y2) < 0.1  # one pose behind, no more
    assert rows[0] != rows[1]  # and both move


def test_the_tf2_tutorials_turtle_chases_the_other():
    # the Jazzy tf2 tutorials' broadcaster and listener (the listener logs its distance too), with their
    # launch file: turtle2 is spawned and steered along the world -> turtle transforms towards turtle1
    demo = LAUNCH.parent / "turtle_tf2_py" / "launch" / "turtle_tf2_demo_launch.py"
    result = launch_file(str(demo), [], until=9.5, echo=False)
    lines = said(result, "listener")
    assert lines[0] == (2.0, "Successfully spawned turtle2")
    distances = [float(text.rsplit(" ", 1)[1]) for _, text in lines[1:]]
    assert distances == sorted(distances, reverse=True) and distances[0] > 3.5 and distances[-1] < 0.1


def test_a_standard_program_runs_from_the_command_line_as_package_slash_executable(tmp_path, capsys):
    from graphsim.tools.cli import main

    (tmp_path / "go.py").write_text(
        "import rclpy\nfrom geometry_msgs.msg import Twist\nrclpy.init()\nnode = rclpy.create_node('go')\n"
        "pub = node.create_publisher(Twist, '/turtle1/cmd_vel', 1)\ntwist = Twist()\ntwist.angular.z = 1.0\n"
        "node.create_timer(0.5, lambda: pub.publish(twist))\nrclpy.spin(node)\n")
    assert main(["launch", "turtlesim/turtlesim_node", str(tmp_path / "go.py"), "--until", "1", "--quiet"]) == 0
    assert "[INFO] [0.000000000] [turtlesim]: Starting turtlesim with node name /turtlesim" in capsys.readouterr().out
    assert main(["launch", "turtlesim/turtle_teleop_key"]) == 2
    assert "or a standard program as PACKAGE/EXECUTABLE (demo_nodes_cpp/listener" in capsys.readouterr().err


SUBSTITUTIONS = LAUNCH.parent / "substitutions" / "example_substitutions_launch.py"


def test_the_substitutions_tutorial_runs_its_ros2_commands(capsys):
    # ExecuteProcess of `ros2 service call` and `ros2 param set` (FindExecutable, shell=True), and one under
    # an IfCondition of a PythonExpression over launch arguments, as the Jazzy tutorial has them
    from graphsim.tools.cli import main

    assert main(["launch", str(SUBSTITUTIONS), "--until", "3", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "requester: making request: turtlesim.srv.Spawn_Request(x=2.0, y=2.0, theta=0.2, name='')" in out
    assert "response:\nturtlesim.srv.Spawn_Response(name='turtle2')" in out
    assert out.count("Set parameter successful") == 1 and "Integer value is: 120" in out
    assert main(["launch", str(SUBSTITUTIONS), "use_provided_red:=True", "--until", "3", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert out.count("Set parameter successful") == 2 and "Integer value is: 200" in out


def test_ros2_commands_drive_a_turtle_from_the_command_line(capsys):
    from graphsim.tools.cli import main

    twist = "'{linear: {x: 2.0}, angular: {z: 1.8}}'"
    assert main(["launch", "turtlesim/turtlesim_node", f"ros2 topic pub -t 3 /turtle1/cmd_vel "
                 f"geometry_msgs/msg/Twist {twist}", "ros2 param get /turtlesim holonomic", "--until", "4",
                 "--quiet"]) == 0
    out = capsys.readouterr().out
    assert out.count("publishing #") == 3 and "publisher: beginning loop" in out
    assert "publishing #1: geometry_msgs.msg.Twist(linear=geometry_msgs.msg.Vector3(x=2.0, y=0.0, z=0.0), " \
           "angular=geometry_msgs.msg.Vector3(x=0.0, y=0.0, z=1.8))" in out
    assert "Boolean value is: False" in out
    assert main(["launch", "ros2 doctor --report"]) == 2
    assert "graphsim runs these ros2 commands: ros2 run PACKAGE EXECUTABLE" in capsys.readouterr().err


def test_launch_conditions_and_expressions_refuse_what_launch_would_not_run(tmp_path):
    import pytest

    from graphsim.compat.launchfile import LaunchFileError, plan_launch_file

    for body, message in [
        ("ExecuteProcess(cmd=['ls', '-l'])", "graphsim runs the ros2 commands"),
        ("LogInfo(msg='x', condition=IfCondition('maybe'))", "must be true, false, 1 or 0, got 'maybe'"),
        ("LogInfo(msg=PythonExpression(['().__class__']))", "without '__' names"),
        ("LogInfo(msg=PythonExpression(['1 +']))", r"PythonExpression '1 \+' failed: SyntaxError"),
    ]:
        path = tmp_path / "bad_launch.py"
        path.write_text("from launch import LaunchDescription\nfrom launch.actions import ExecuteProcess, LogInfo\n"
                        "from launch.conditions import IfCondition\nfrom launch.substitutions import PythonExpression\n"
                        f"def generate_launch_description():\n    return LaunchDescription([{body}])\n")
        with pytest.raises(LaunchFileError, match=message):
            plan_launch_file(str(path))


def test_ros2_action_send_goal_as_in_the_actions_tutorial(capsys):
    # the Jazzy actions tutorial's command and its output, float32 digits included
    from graphsim.tools.cli import main

    goal = "ros2 action send_goal /turtle1/rotate_absolute turtlesim/action/RotateAbsolute '{theta: 1.57}' --feedback"
    assert main(["launch", "turtlesim/turtlesim_node", goal, "--until", "3", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "Waiting for an action server to become available...\nSending goal:\n     theta: 1.57\n\n" in out
    assert "Feedback:\n    remaining: 1.5700000524520874\n\nFeedback:\n    remaining: 1.5540000200271606\n" in out
    assert out.endswith("Result:\n    delta: -1.5520000457763672\n\nGoal finished with status: SUCCEEDED\n")


def test_ros2_launch_runs_a_packages_launch_file_as_the_cli_tutorial_does(capsys, tmp_path, monkeypatch):
    # `ros2 launch turtlesim multisim.launch.py` (the beginner tutorials' "Launching nodes"), and a package of
    # one's own in the working directory
    from graphsim.tools.cli import main

    assert main(["launch", "ros2 launch turtlesim multisim.launch.py", "--until", "1", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "Starting turtlesim with node name /turtlesim1/turtlesim" in out
    assert "Starting turtlesim with node name /turtlesim2/turtlesim" in out
    (tmp_path / "mine" / "launch").mkdir(parents=True)
    (tmp_path / "mine" / "launch" / "two_launch.py").write_text(
        "from launch import LaunchDescription\nfrom launch.actions import DeclareLaunchArgument, LogInfo\n"
        "from launch.substitutions import LaunchConfiguration\nfrom launch_ros.actions import Node\n"
        "def generate_launch_description():\n    return LaunchDescription([DeclareLaunchArgument('who'),\n"
        "        LogInfo(msg=['hi ', LaunchConfiguration('who')]),\n"
        "        Node(package='turtlesim', executable='turtlesim_node')])\n")
    monkeypatch.chdir(tmp_path)
    assert main(["launch", "ros2", "launch", "mine", "two_launch.py", "who:=you", "--until", "1", "--quiet"]) == 0
    assert "[launch.user]: hi you" in capsys.readouterr().out
    # ros2launch's single-file mode: a launch file's path, with no package
    assert main(["launch", "ros2 launch mine/launch/two_launch.py who:=me", "--until", "1", "--quiet"]) == 0
    assert "[launch.user]: hi me" in capsys.readouterr().out
    assert main(["launch", "ros2 launch mine nothing.launch.py"]) == 2
    assert "ros2 launch: no launch file 'nothing.launch.py' in package 'mine'" in capsys.readouterr().err
