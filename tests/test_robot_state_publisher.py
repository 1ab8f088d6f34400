"""robot_state_publisher and joint_state_publisher, the standard programs, and the URDF model they share."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from graphsim.compat.launchfile import launch_file
from graphsim.compat.urdf import UrdfError, parse_urdf

URDF = Path(__file__).parent / "programs" / "urdf"
R2D2 = URDF / "urdf_tutorial_r2d2"


def rsp_launch(tmp_path: Path, urdf: Path | str, *nodes: str, params: str = "") -> str:
    """A launch file: robot_state_publisher with this description, and the given Node(...) lines."""
    description = urdf.read_text() if isinstance(urdf, Path) else urdf
    (tmp_path / "robot.urdf").write_text(description)
    path = tmp_path / "rsp_launch.py"
    path.write_text(
        "import os\nfrom launch import LaunchDescription\nfrom launch_ros.actions import Node\n"
        "def generate_launch_description():\n"
        "    with open(os.path.join(os.path.dirname(__file__), 'robot.urdf')) as f:\n"
        "        description = f.read()\n"
        "    return LaunchDescription([\n"
        "        Node(package='robot_state_publisher', executable='robot_state_publisher',\n"
        f"             parameters=[{{'robot_description': description{params}}}]),\n"
        + "".join(f"        {node},\n" for node in nodes) + "    ])\n")
    return str(path)


def test_the_r2d2_tutorial_publishes_its_fixed_joints_once_and_its_moving_joints_at_20_hz():
    result = launch_file(str(R2D2 / "launch" / "demo_launch.py"), until=2.0, echo=False)
    assert "[INFO] [0.000000000] [robot_state_publisher]: Robot initialized" in result.lines()
    topics = result.statistics.topics
    assert topics["/tf_static"].published == 1 and topics["/robot_description"].published == 1
    assert topics["/joint_states"].published == 60  # the tutorial's 30 Hz state_publisher
    # every other joint state: 33 ms apart, and a joint's transform waits 50 ms (publish_frequency 20)
    assert topics["/tf"].published == 60 + 30  # the tutorial's odom->axis, and robot_state_publisher's
    tf_static = [e for e in result.trace.events("publish") if e["entity"] == "pub:/tf_static"]
    assert len(tf_static) == 1 and tf_static[0]["t"] == 0


def _rotation(axis: str, angle: float) -> list[list[float]]:
    c, s = math.cos(angle), math.sin(angle)
    return {"x": [[1, 0, 0], [0, c, -s], [0, s, c]], "z": [[c, -s, 0], [s, c, 0], [0, 0, 1]]}[axis]


def _apply(m: list[list[float]], v: list[float]) -> list[float]:
    return [sum(m[i][k] * v[k] for k in range(3)) for i in range(3)]


def test_moving_joints_compose_origin_then_motion_as_kdl_does(tmp_path):
    path = rsp_launch(tmp_path, R2D2 / "r2d2.urdf.xml", "Node(package='pkg', executable='look', "
                      "arguments=['axis', 'rod'])")
    result = launch_file(path, packages={"pkg": str(URDF)}, until=1.5, echo=False)
    line = next(line for line in result.lines() if "axis->rod" in line)
    x, y, z, qx, qy, qz, qw = (float(v) for v in line.rsplit("axis->rod ", 1)[1].split())
    # rod in head: origin (-.12, .12, .15) plus 0.1 along the prismatic axis x; head: z 0.3 up the body,
    # swivelled pi/2 about z; body: tilted -0.3 about x
    in_head = [-0.12 + 0.1, 0.12, 0.15]
    in_body = [a + b for a, b in zip(_apply(_rotation("z", math.pi / 2), in_head), [0, 0, 0.3], strict=True)]
    expected = _apply(_rotation("x", -0.3), in_body)
    assert (x, y, z) == pytest.approx(expected, abs=1e-6)
    # the rotation: Rx(-0.3) then Rz(pi/2), as a quaternion
    cx, sx, cz, sz = math.cos(-0.15), math.sin(-0.15), math.cos(math.pi / 4), math.sin(math.pi / 4)
    assert (qx, qy, qz, qw) == pytest.approx((sx * cz, -sx * sz, cx * sz, cx * cz), abs=1e-6)


def test_joint_state_publisher_reads_the_latched_description_and_publishes_defaults_and_mimics(tmp_path):
    path = rsp_launch(tmp_path, URDF / "mimic.urdf",
                      "Node(package='joint_state_publisher', executable='joint_state_publisher', "
                      "parameters=[{'zeros.lift_joint': 0.5, 'publish_default_velocities': True}])",
                      "Node(package='pkg', executable='echo_states')")
    result = launch_file(path, packages={"pkg": str(URDF)}, until=1.05, echo=False)
    lines = [line.split("]: ", 1)[1] for line in result.lines() if "[echo_states]" in line]
    # left_finger: 0 is outside [0.01, 0.05], so its middle; right_finger mimics it (x -1); lift: its zeros
    assert lines == ["['left_finger', 'right_finger', 'lift_joint'] [0.03, -0.03, 0.5] [0.0, 0.0, 0.0]"]
    assert ("[INFO] [0.000000000] [joint_state_publisher]: Waiting for robot_description to be published on "
            "the robot_description topic...") in result.lines()
    assert result.statistics.topics["/joint_states"].published == 10  # 10 Hz
    tf = result.statistics.topics["/tf"]
    assert tf.published == 10  # each joint state moves all three joints (20 Hz would allow more)


@pytest.mark.parametrize("urdf, params, message", [
    ("", "", "robot_description parameter must not be empty"),
    ("<robot name='r'><link name='a'/><link name='b'/></robot>", "", "Unable to initialize urdf::model"),
    (None, ", 'publish_frequency': 0.0", "'rclcpp::exceptions::InvalidParameterValueException'\n  what():  "
     "parameter 'publish_frequency' could not be set: publish_frequency must be between 0.0 (exclusive)"),
])
def test_a_missing_or_broken_description_aborts_as_the_cpp_node_does(tmp_path, capsys, urdf, params, message):
    description = (R2D2 / "r2d2.urdf.xml").read_text() if urdf is None else urdf
    result = launch_file(rsp_launch(tmp_path, description, params=params), until=1.0, echo=False)
    assert result.programs[0].exit_code == -6  # SIGABRT, as ros2 launch reports it
    err = capsys.readouterr().err
    assert "terminate called after throwing an instance of '" in err and message in err


def test_invalid_joint_states_are_refused_with_the_nodes_words(tmp_path):
    (tmp_path / "bad.py").write_text(
        "import rclpy\nfrom sensor_msgs.msg import JointState\nrclpy.init()\nnode = rclpy.create_node('bad')\n"
        "pub = node.create_publisher(JointState, 'joint_states', 10)\n"
        "def send():\n    pub.publish(JointState(name=['tilt'], position=[]))\n"
        "    pub.publish(JointState(name=['tilt'], position=[1.0, 2.0]))\n"
        "node.create_timer(0.5, send)\nrclpy.spin(node)\n")
    path = rsp_launch(tmp_path, R2D2 / "r2d2.urdf.xml", "Node(package='pkg', executable='bad')",
                      params=", 'frame_prefix': 'r2/'")
    result = launch_file(path, packages={"pkg": str(tmp_path)}, until=0.6, echo=False)
    lines = result.lines()
    assert ("[WARN] [0.500000000] [robot_state_publisher]: Robot state publisher ignored a JointState message "
            "about joint(s) \"tilt\"(,...) whose position member was empty.") in lines
    assert ("[ERROR] [0.500000000] [robot_state_publisher]: Robot state publisher ignored an invalid JointState "
            "message") in lines


def test_frame_prefix_goes_before_every_frame(tmp_path):
    path = rsp_launch(tmp_path, R2D2 / "r2d2.urdf.xml", "Node(package='pkg', executable='look', "
                      "arguments=['r2/axis', 'r2/leg1'])", params=", 'frame_prefix': 'r2/'")
    result = launch_file(path, packages={"pkg": str(URDF)}, until=1.5, echo=False)
    assert any(line.endswith("r2/axis->r2/leg1 0.220000 0.000000 0.250000 0.000000 0.000000 0.000000 1.000000")
               for line in result.lines())


@pytest.mark.parametrize("text, message", [
    ("<robot/>", "No name given for the robot"),
    ("<urdf name='r'/>", "Could not find the 'robot' element"),
    ("<robot name='r'><link name='a'/><link name='a'/></robot>", "link 'a' is not unique"),
    ("<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='revolute'><parent link='a'/>"
     "<child link='b'/></joint></robot>", "Joint \\[j\\] is of type REVOLUTE but it does not specify limits"),
    ("<robot name='r'><link name='a'/><joint name='j' type='fixed'><parent link='a'/><child link='c'/></joint>"
     "</robot>", "child link \\[c\\] of joint \\[j\\] not found"),
    ("<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='hinge'><parent link='a'/>"
     "<child link='b'/></joint></robot>", "Joint \\[j\\] has no known type \\[hinge\\]"),
    ("<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='fixed'><origin xyz='nan 0 0'/>"
     "<parent link='a'/><child link='b'/></joint></robot>", "is not three finite numbers"),
    ("<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='continuous'><axis xyz='0 0 0'/>"
     "<parent link='a'/><child link='b'/></joint></robot>", "the axis has no length"),
    ("<robot name='r'><link name='a'/><link name='b'/>"
     "<joint name='j' type='fixed'><parent link='a'/><child link='b'/></joint>"
     "<joint name='k' type='fixed'><parent link='b'/><child link='a'/></joint></robot>", "No root link found"),
    ("<robot name='r'><link name='a'", "not well-formed XML"),
])
def test_urdf_mistakes_are_named(text, message):
    with pytest.raises(UrdfError, match=message):
        parse_urdf(text)


def test_a_urdf_joint_at_zero_is_its_origin_and_revolute_joints_turn_about_their_axis():
    robot = parse_urdf((R2D2 / "r2d2.urdf.xml").read_text())
    assert robot.root == "axis" and [j.name for j in robot.joints][:2] == ["leg1connect", "leg2connect"]
    swivel = robot.joint("swivel")
    assert swivel is not None and swivel.transform(0.0) == ((0.0, 0.0, 0.3), (0.0, 0.0, 0.0, 1.0))
    (x, y, z), q = swivel.transform(math.pi)
    assert (x, y, z) == (0.0, 0.0, 0.3) and q == pytest.approx((0.0, 0.0, 1.0, 0.0), abs=1e-12)
