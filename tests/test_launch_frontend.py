"""XML and YAML launch files: read as data into the same actions a Python launch file makes."""

from __future__ import annotations

from pathlib import Path

import pytest

from graphsim.compat.launch_frontend import parse_substitutions, split_command
from graphsim.compat.launchfile import (
    FindExecutable,
    LaunchConfiguration,
    LaunchFileError,
    PythonExpression,
    is_launch_file,
    launch_file,
)

TURTLES = Path(__file__).parent / "programs" / "turtles"
FRONTEND = TURTLES / "frontend"


def digest(path: Path, *args: str, until: float = 2.0) -> str:
    return launch_file(str(path), list(args), until=until, echo=False).trace.digest()


def test_the_mimic_tutorial_in_xml_and_yaml_runs_the_graph_its_python_version_runs():
    python = digest(TURTLES / "launch" / "turtlesim_mimic_launch.py")
    assert digest(FRONTEND / "turtlesim_mimic_launch.xml") == python
    assert digest(FRONTEND / "turtlesim_mimic_launch.yaml") == python


def test_the_substitutions_tutorial_in_xml_and_yaml(capsys):
    # $(var), $(find-exec), an executable's cmd split as launch splits it, a timer, and `if` over $(eval)
    for name in ("example_substitutions_launch.xml", "example_substitutions_launch.yaml"):
        plain = launch_file(str(FRONTEND / name), until=3.0, echo=False)
        assert [p.name for p in plain.programs] == ["sim", "ros2 service call", "ros2 param set"]
        red = launch_file(str(FRONTEND / name), ["use_provided_red:=True"], until=3.0, echo=False)
        assert [p.name for p in red.programs][-1] == "ros2 param set" and len(red.programs) == 4
        assert red.programs[3].ended_at >= 2.0  # inside the 2 s timer
    out = capsys.readouterr().out
    assert "requester: making request: turtlesim.srv.Spawn_Request(x=2.0, y=2.0, theta=0.2, name='')" in out
    assert digest(FRONTEND / "example_substitutions_launch.xml", until=3.0) == digest(
        FRONTEND / "example_substitutions_launch.yaml", until=3.0)


def test_an_include_passes_let_children_as_arguments():
    result = launch_file(str(FRONTEND / "example_main_launch.xml"), until=3.0, echo=False)
    assert result.lines()[0] == ("[INFO] [0.000000000] [turtlesim2.sim]: Starting turtlesim with node name "
                                 "/turtlesim2/sim")
    assert len(result.programs) == 4  # use_provided_red True and new_background_r 200 through <let>


def test_node_parameters_remaps_arguments_conditions_and_groups(tmp_path):
    (tmp_path / "show.py").write_text(
        "import sys\nimport rclpy\nfrom rcl_interfaces.msg import ParameterDescriptor\n"
        "rclpy.init()\nnode = rclpy.create_node('show')\n"
        "for name in ('rate', 'flag', 'gains.p', 'label', 'from_file'):\n"
        "    node.declare_parameter(name, descriptor=ParameterDescriptor(dynamic_typing=True))\n"
        "    node.get_logger().info(f'{name}={node.get_parameter(name).value!r}')\n"
        "node.get_logger().info(f'args={sys.argv[1:sys.argv.index(\"--ros-args\")]}')\n"
        "node.get_logger().info(f'ns={node.get_namespace()}')\n")
    (tmp_path / "params.yaml").write_text("/**:\n  ros__parameters:\n    from_file: 7\n")
    (tmp_path / "show_launch.xml").write_text(
        "<?xml version='1.0'?>\n<!-- a comment -->\n<launch>\n"
        "  <arg name='label' default='hi there'/>\n"
        "  <let name='who' value='show'/>\n"
        "  <group>\n"
        "    <push-ros-namespace namespace='robot'/>\n"
        "    <node pkg='pkg' exec='$(var who)' args='one &quot;two three&quot;'>\n"
        "      <param name='rate' value='2.5'/>\n"
        "      <param name='flag' value='true'/>\n"
        "      <param name='gains'><param name='p' value='3'/></param>\n"
        "      <param name='label' value='$(var label)'/>\n"
        "      <param from='$(dirname)/params.yaml'/>\n"
        "    </node>\n"
        "  </group>\n"
        "  <node pkg='pkg' exec='show' name='never' unless='true'/>\n"
        "  <log message='launched $(var who)'/>\n"
        "</launch>\n")
    result = launch_file(str(tmp_path / "show_launch.xml"), packages={"pkg": str(tmp_path)}, until=1.0,
                         echo=False)
    text = [line.split("]: ", 1)[1] for line in result.lines() if "[robot.show]" in line or "launch.user" in line]
    assert text == ["launched show", "rate=2.5", "flag=True", "gains.p=3", "label='hi there'", "from_file=7",
                    "args=['one', 'two three']", "ns=/robot"]
    yaml_file = tmp_path / "show_launch.yaml"
    yaml_file.write_text(
        "launch:\n- arg: {name: label, default: hi there}\n"
        "- node:\n    pkg: pkg\n    exec: show\n    namespace: robot\n    args: one 'two three'\n"
        "    param:\n    - {name: rate, value: 2.5}\n    - {name: flag, value: true}\n"
        "    - name: gains\n      param:\n      - {name: p, value: 3}\n"
        "    - {name: label, value: $(var label)}\n    - {from: $(dirname)/params.yaml}\n")
    again = launch_file(str(yaml_file), packages={"pkg": str(tmp_path)}, until=1.0, echo=False)
    assert [line.split("]: ", 1)[1] for line in again.lines() if "[robot.show]" in line] == text[1:]


def test_substitutions_parse_nested_and_quoted_as_launch_parses_them():
    import graphsim.compat.launchfile as lib

    parts = parse_substitutions("$(eval '$(var a) == 200 and $(var b)')", lib, "f")
    assert len(parts) == 1 and isinstance(parts[0], PythonExpression)
    inner = parts[0].expression
    assert isinstance(inner[0], LaunchConfiguration) and inner[1] == " == 200 and "
    assert isinstance(inner[2], LaunchConfiguration) and inner[2].variable_name == ["b"]
    cmd = split_command(parse_substitutions('$(find-exec ros2) service call $(var ns)/spawn x "{a: 1}"', lib, "f"))
    assert len(cmd) == 6 and isinstance(cmd[0][0], FindExecutable) and cmd[1:3] == [["service"], ["call"]]
    assert isinstance(cmd[3][0], LaunchConfiguration) and cmd[3][1] == "/spawn" and cmd[5] == ["{a: 1}"]
    assert parse_substitutions("plain $ text (with parens)", lib, "f") == ["plain $ text (with parens)"]


@pytest.mark.parametrize("name, text, message", [
    ("bad_launch.xml", "<launch><node pkg='p'", "not well-formed XML"),
    ("bad_launch.xml", "<robot/>", "the root element is <robot>; a launch file's is <launch>"),
    ("bad_launch.xml", "<launch><rosparam/></launch>", "<rosparam> is not mirrored by graphsim"),
    ("bad_launch.xml", "<launch><node pkg='p' exec='e' colour='red'/></launch>",
     "<node> attribute\\(s\\) colour not mirrored"),
    ("bad_launch.xml", "<launch><node exec='e'/></launch>", "<node> needs the attribute 'pkg'"),
    ("bad_launch.xml", "<launch><log message='$(command ls)'/></launch>",
     r"substitution \$\(command\) is not mirrored by graphsim"),
    ("bad_launch.xml", "<launch><log message='$(var x'/></launch>", r"substitution \$\(var ... is not closed"),
    ("bad_launch.xml", "<launch><node pkg='p' exec='e'><topic name='A'/></node></launch>",
     "<topic> inside <node> is not mirrored"),
    ("bad_launch.yaml", "launch: 3", "a YAML launch file is one key, launch:, holding a list of actions"),
    ("bad_launch.yaml", "launch:\n- node: 3\n", "node: expected a mapping of attributes, got 3"),
    ("bad_launch.yaml", "launch: [\n", "not valid YAML"),
    ("bad_launch.yaml", "launch:\n- !!python/object:os.system {}\n", "not valid YAML"),  # data, never code
])
def test_frontend_mistakes_are_one_clear_line(tmp_path, name, text, message):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(LaunchFileError, match=message):
        launch_file(str(path), until=1.0, echo=False)


def test_an_entity_expansion_bomb_is_refused_not_expanded(tmp_path):
    bomb = "<?xml version='1.0'?>\n<!DOCTYPE l [<!ENTITY a 'aaaaaaaaaa'>" + "".join(
        f"<!ENTITY {chr(98 + i)} '{('&' + chr(97 + i) + ';') * 10}'>" for i in range(8)) + "]>\n" \
        "<launch><log message='&i;'/></launch>\n"
    path = tmp_path / "bomb_launch.xml"
    path.write_text(bomb)
    with pytest.raises(LaunchFileError, match="not well-formed XML"):
        launch_file(str(path), until=1.0, echo=False)


def test_launch_files_are_told_by_name_or_by_their_root(tmp_path):
    (tmp_path / "robot.xml").write_text("<?xml version='1.0'?>\n<!-- hi -->\n<launch/>\n")
    (tmp_path / "robot.yaml").write_text("# robot\nlaunch:\n- log: {message: hi}\n")
    (tmp_path / "other.xml").write_text("<robot/>\n")
    assert is_launch_file(str(FRONTEND / "turtlesim_mimic_launch.xml"))
    assert is_launch_file(str(tmp_path / "robot.xml")) and is_launch_file(str(tmp_path / "robot.yaml"))
    assert not is_launch_file(str(tmp_path / "other.xml"))


def test_python_launch_files_include_xml_ones_and_an_xml_run_replays(tmp_path, capsys):
    from graphsim.tools.cli import main

    path = tmp_path / "driven_launch.py"
    path.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import IncludeLaunchDescription\n"
        "from launch_xml.launch_description_sources import XMLLaunchDescriptionSource\n"
        "from launch_ros.actions import Node\n"
        "def generate_launch_description():\n"
        f"    return LaunchDescription([IncludeLaunchDescription(XMLLaunchDescriptionSource("
        f"{str(FRONTEND / 'turtlesim_mimic_launch.xml')!r})),\n"
        "        Node(package='drivers', executable='circle')])\n")
    packages = {"drivers": str(TURTLES / "drivers")}
    ours = launch_file(str(path), packages=packages, until=2.0, echo=False).trace.digest()
    theirs = launch_file(str(TURTLES / "launch" / "mimic_driven_launch.py"), until=2.0, echo=False).trace.digest()
    assert ours == theirs
    trace = tmp_path / "mimic.jsonl"
    xml = str(FRONTEND / "turtlesim_mimic_launch.xml")
    assert main(["launch", xml, "--until", "1", "--quiet", "--trace", str(trace)]) == 0
    assert main(["replay", str(trace), xml]) == 0
    assert "identical" in capsys.readouterr().out


def test_python_launch_parameters_typed_as_launch_ros_types_them(tmp_path, capsys):
    # lists keep their items' type (they were joined into one string); a list with a substitution in it is
    # joined, then read as YAML; ParameterValue(value_type=str) is never read as YAML; ParameterFile with
    # allow_substs performs the file's $(var ...) first
    (tmp_path / "show.py").write_text(
        "import rclpy\nfrom rcl_interfaces.msg import ParameterDescriptor\nrclpy.init()\n"
        "n = rclpy.create_node('show')\n"
        "for name in ('gains', 'names', 'mixed', 'text', 'yaml', 'from_file'):\n"
        "    n.declare_parameter(name, descriptor=ParameterDescriptor(dynamic_typing=True))\n"
        "    print(name, repr(n.get_parameter(name).value))\n")
    (tmp_path / "params.yaml").write_text("/**:\n  ros__parameters:\n    from_file: [\"$(var n)\", b]\n")
    path = tmp_path / "typed_launch.py"
    path.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import DeclareLaunchArgument\n"
        "from launch.substitutions import LaunchConfiguration, PathJoinSubstitution, ThisLaunchFileDir\n"
        "from launch_ros.actions import Node\n"
        "from launch_ros.parameter_descriptions import ParameterFile, ParameterValue\n"
        "def generate_launch_description():\n"
        "    n, g = LaunchConfiguration('n'), LaunchConfiguration('g')\n"
        "    return LaunchDescription([DeclareLaunchArgument('n', default_value='joint'),\n"
        "        DeclareLaunchArgument('g', default_value='[1, 2]'),\n"
        "        Node(package='pkg', executable='show', parameters=[\n"
        "            ParameterFile(PathJoinSubstitution([ThisLaunchFileDir(), 'params.yaml']), allow_substs=True),\n"
        "            {'gains': [1, 2.5], 'names': ['a', 'b'], 'mixed': [n, '_1'],\n"
        "             'text': ParameterValue(g, value_type=str), 'yaml': ParameterValue(g)}])])\n")
    launch_file(str(path), packages={"pkg": str(tmp_path)}, until=1.0, echo=False)
    out = capsys.readouterr().out
    assert ("gains [1.0, 2.5]\nnames ['a', 'b']\nmixed 'joint_1'\ntext '[1, 2]'\nyaml [1, 2]\n"
            "from_file ['joint', 'b']\n") in out


def test_a_command_substitution_says_what_to_do_instead(tmp_path):
    path = tmp_path / "xacro_launch.py"
    path.write_text("from launch.substitutions import Command\ndef generate_launch_description():\n    pass\n")
    with pytest.raises(LaunchFileError, match=r"a Command runs a process .* \(xacro robot.urdf.xacro > robot.urdf\)"):
        launch_file(str(path), until=1.0, echo=False)


def test_set_parameter_takes_substitutions_and_lists_in_python_and_xml(tmp_path, capsys):
    (tmp_path / "show.py").write_text(
        "import rclpy\nfrom rcl_interfaces.msg import ParameterDescriptor\nrclpy.init()\n"
        "n = rclpy.create_node('show')\n"
        "for name in ('flag', 'gains'):\n"
        "    n.declare_parameter(name, descriptor=ParameterDescriptor(dynamic_typing=True))\n"
        "    print(name, repr(n.get_parameter(name).value))\n")
    (tmp_path / "set_launch.py").write_text(
        "from launch import LaunchDescription\nfrom launch.actions import DeclareLaunchArgument, GroupAction\n"
        "from launch.substitutions import LaunchConfiguration\nfrom launch_ros.actions import Node, SetParameter\n"
        "def generate_launch_description():\n"
        "    return LaunchDescription([DeclareLaunchArgument('sim', default_value='true'), GroupAction([\n"
        "        SetParameter(name='flag', value=LaunchConfiguration('sim')),\n"
        "        SetParameter(name='gains', value=[1.0, 2.0]), Node(package='pkg', executable='show')])])\n")
    (tmp_path / "set_launch.xml").write_text("<launch><set_parameter name='flag' value='true'/>"
                                             "<set_parameter name='gains' value='[1.0, 2.0]'/>"
                                             "<node pkg='pkg' exec='show'/></launch>\n")
    for name in ("set_launch.py", "set_launch.xml"):
        launch_file(str(tmp_path / name), packages={"pkg": str(tmp_path)}, until=1.0, echo=False)
        assert "flag True\ngains [1.0, 2.0]\n" in capsys.readouterr().out


def test_launch_conditions_and_boolean_substitutions_and_python_processes():
    # LaunchConfigurationEquals/NotEquals, Equals/And/Or/NotSubstitution, and ExecuteProcess of a Python file
    # (relative to cwd=), all of launch's own
    path = Path(__file__).parent / "programs" / "launch_conditions" / "cond_launch.py"
    for args, expected in (([], ["sim mode", "not real", "rate is 10", "and/or/not"]),
                           (["mode:=real", "rate:=10.5"], [])):
        result = launch_file(str(path), args, until=1.0, echo=False)
        assert [line.split("]: ", 1)[1] for line in result.lines() if "[launch.user]" in line] == expected
        assert [p.name for p in result.programs] == ["hello.py"] and result.programs[0].exit_code == 0


def test_hostile_launch_and_parameter_files_are_refused_in_one_line_not_expanded(tmp_path):
    from graphsim.compat.rosargs import RosArgsError, read_params_file

    bomb = "launch:\n- group: {children: &g0 [{log: {message: hi}}]}\n" + "".join(
        f"- group: {{children: &g{i} [{{group: {{children: *g{i - 1}}}}}, {{group: {{children: *g{i - 1}}}}}]}}\n"
        for i in range(1, 40))
    (tmp_path / "bomb_launch.yaml").write_text(bomb)  # 2^39 groups by aliases, a few lines of text
    with pytest.raises(LaunchFileError, match="more than 10000 elements"):
        launch_file(str(tmp_path / "bomb_launch.yaml"), until=1.0, echo=False)
    (tmp_path / "deep_launch.xml").write_text("<launch>" + "<group>" * 500 + "</group>" * 500 + "</launch>")
    with pytest.raises(LaunchFileError, match="nested more than 64 deep"):
        launch_file(str(tmp_path / "deep_launch.xml"), until=1.0, echo=False)
    (tmp_path / "nested_launch.yaml").write_text("launch:\n- node: {pkg: p, exec: e, param: [{name: a, value: "
                                                 "[[1, 2], [3]]}]}\n")
    with pytest.raises(LaunchFileError, match="a parameter's value is a number, a string, a boolean or a flat list"):
        launch_file(str(tmp_path / "nested_launch.yaml"), until=1.0, echo=False)
    params = "/**:\n  ros__parameters:\n    p0: &p0 {x: 1, y: 2}\n" + "".join(
        f"    p{i}: &p{i} {{a: *p{i - 1}, b: *p{i - 1}}}\n" for i in range(1, 40))
    (tmp_path / "bomb.yaml").write_text(params)
    with pytest.raises(RosArgsError, match="more than 100000 parameters"):
        read_params_file(str(tmp_path / "bomb.yaml"))
