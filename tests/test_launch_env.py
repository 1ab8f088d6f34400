"""Each launched process has its own environment, as launch gives it: SetEnvironmentVariable and its kin,
scoped groups, a Node's or ExecuteProcess's env= and additional_env=, and the XML and YAML tags for them."""

from __future__ import annotations

import io
import os
import textwrap

from graphsim.compat.launcher import launch
from graphsim.compat.launchfile import launch_file

SHOW = """
import os, sys
import rclpy
rclpy.init()
node = rclpy.create_node('env_' + sys.argv[1])
node.get_logger().info(' '.join(f"{k}={os.environ.get(k)}" for k in ('ROBOT', 'PATHS', 'EXTRA', 'HOME_SET')))
"""


def lines(tmp_path, launch_text: str, name: str = "env_launch.py", **options) -> tuple[dict[str, str], str]:
    (tmp_path / "show.py").write_text(SHOW)
    (tmp_path / name).write_text(textwrap.dedent(launch_text))
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        result = launch_file(str(tmp_path / name), until=1, stdout=out, stderr=out, **options)
    finally:
        os.chdir(cwd)
    return {r.name: r.text for r in result.logs if r.name.startswith("env_")}, out.getvalue()


def test_environment_actions_scoped_groups_and_per_process_additions(tmp_path, monkeypatch):
    monkeypatch.setenv("PATHS", "/base")
    monkeypatch.delenv("ROBOT", raising=False)
    seen, _ = lines(tmp_path, """
        from launch import LaunchDescription
        from launch.actions import (AppendEnvironmentVariable, ExecuteProcess, GroupAction, LogInfo,
                                    SetEnvironmentVariable, UnsetEnvironmentVariable)
        from launch.substitutions import EnvironmentVariable

        def show(tag, **kwargs):
            return ExecuteProcess(cmd=['python3', 'show.py', tag], **kwargs)

        def generate_launch_description():
            return LaunchDescription([
                SetEnvironmentVariable('ROBOT', 'r2d2'),
                AppendEnvironmentVariable('PATHS', '/first', prepend=True),
                AppendEnvironmentVariable('PATHS', '/last', separator=';'),
                show('a'),
                GroupAction([SetEnvironmentVariable('ROBOT', 'inner'), UnsetEnvironmentVariable('PATHS'),
                             show('b')]),
                show('c', additional_env={'EXTRA': EnvironmentVariable('ROBOT')}),
                show('d', env={'ROBOT': 'alone'}),
            ])
        """)
    assert seen == {
        "env_a": "ROBOT=r2d2 PATHS=/first:/base;/last EXTRA=None HOME_SET=None",
        "env_b": "ROBOT=inner PATHS=None EXTRA=None HOME_SET=None",
        "env_c": "ROBOT=r2d2 PATHS=/first:/base;/last EXTRA=r2d2 HOME_SET=None",  # the group's changes ended with it
        "env_d": "ROBOT=alone PATHS=None EXTRA=None HOME_SET=None",  # env= is the whole environment
    }
    assert "ROBOT" not in os.environ and os.environ["PATHS"] == "/base"  # the launch's own is as it was


def test_xml_and_yaml_environment_tags(tmp_path):
    xml = """
        <launch>
          <set_env name="ROBOT" value="xml"/>
          <append_env name="ROBOT" value="more" separator="+"/>
          <executable cmd="python3 show.py x"><env name="EXTRA" value="$(env ROBOT)"/></executable>
          <group><unset_env name="ROBOT"/><executable cmd="python3 show.py y"/></group>
        </launch>
        """
    seen, _ = lines(tmp_path, xml, "env.launch.xml")
    assert seen == {"env_x": "ROBOT=xml+more PATHS=None EXTRA=xml+more HOME_SET=None",
                    "env_y": "ROBOT=None PATHS=None EXTRA=None HOME_SET=None"}
    yaml = """
        launch:
        - set_env: {name: ROBOT, value: yaml}
        - executable: {cmd: python3 show.py z, env: [{name: EXTRA, value: "1"}]}
        """
    seen, _ = lines(tmp_path, yaml, "env.launch.yaml")
    assert seen == {"env_z": "ROBOT=yaml PATHS=None EXTRA=1 HOME_SET=None"}


def test_a_programs_environment_is_its_own(tmp_path):
    # two processes: what one sets in os.environ the other never sees, nor does the launch afterwards
    (tmp_path / "setter.py").write_text(
        "import os, time\nos.environ['HOME_SET'] = 'mine'\ntime.sleep(0.5)\n"
        "import rclpy\nrclpy.init()\nrclpy.create_node('env_setter').get_logger().info(os.environ['HOME_SET'])\n")
    (tmp_path / "show.py").write_text("import time\ntime.sleep(0.2)\n" + SHOW)
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        result = launch(["setter.py", "show.py reader"], until=1, stdout=out, stderr=out)
    finally:
        os.chdir(cwd)
    seen = {r.name: r.text for r in result.logs if r.name.startswith("env_")}
    assert seen["env_setter"] == "mine" and "HOME_SET=None" in seen["env_reader"]
    assert "HOME_SET" not in os.environ


def test_a_programs_console_format_comes_from_its_environment(tmp_path):
    _, out = lines(tmp_path, """
        from launch import LaunchDescription
        from launch.actions import ExecuteProcess, SetEnvironmentVariable

        def generate_launch_description():
            return LaunchDescription([
                SetEnvironmentVariable('RCUTILS_CONSOLE_OUTPUT_FORMAT', '{severity} {name}: {message}'),
                ExecuteProcess(cmd=['python3', 'show.py', 'a']),
                ExecuteProcess(cmd=['python3', 'show.py', 'b'],
                               additional_env={'RCUTILS_CONSOLE_OUTPUT_FORMAT': '<{name}> {message}'}),
            ])
        """)
    assert "INFO env_a: ROBOT=" in out and "<env_b> ROBOT=" in out


def test_ros_domains_keep_their_nodes_apart(tmp_path):
    # ROS_DOMAIN_ID per process: a talker and a listener in domain 3 talk, a listener in domain 4 hears nothing
    # and sees only its own domain's graph, and the run says why
    (tmp_path / "domains_launch.py").write_text(textwrap.dedent("""
        from launch import LaunchDescription
        from launch.actions import ExecuteProcess
        from launch_ros.actions import Node

        def generate_launch_description():
            three, four = {'ROS_DOMAIN_ID': '3'}, {'ROS_DOMAIN_ID': '4'}
            return LaunchDescription([
                Node(package='demo_nodes_py', executable='talker', additional_env=three),
                Node(package='demo_nodes_py', executable='listener', name='same', additional_env=three),
                Node(package='demo_nodes_py', executable='listener', name='other', additional_env=four),
                ExecuteProcess(cmd=['ros2', 'node', 'list'], additional_env=four),
                ExecuteProcess(cmd=['ros2', 'topic', 'info', '/chatter'], additional_env=three),
            ])
        """))
    out = io.StringIO()
    result = launch_file(str(tmp_path / "domains_launch.py"), until=2.5, stdout=out, stderr=out)
    heard = [(r.name, r.text) for r in result.logs if r.name in ("same", "other")]
    assert heard == [("same", "I heard: [Hello World: 0]"), ("same", "I heard: [Hello World: 1]")]
    text = out.getvalue()
    assert text.startswith("/other\n")  # ros2 node list in domain 4: its node alone
    assert "Publisher count: 1\nSubscription count: 1\n" in text  # domain 3's /chatter
    assert ("lint other-domain: /other (ROS domain 4) subscribes to /chatter, which only /talker publish(es), "
            "in ROS domain 3: nodes of two domains never see each other; give them one ROS_DOMAIN_ID") in result.story


def test_a_node_sees_only_its_domains_graph():
    from graphsim.msgs.std_msgs import Int32
    from graphsim.node import Node
    from graphsim.world import World

    world = World()
    a = world.create_node("a")
    b = Node(world, "b", domain_id=7)
    world._register_node(b)
    a.create_publisher(Int32, "x", 10)
    sub = b.create_subscription(Int32, "x", lambda m: None, 10)
    assert sub.get_publisher_count() == 0 and b.count_publishers("x") == 0 and a.count_subscribers("x") == 0
    assert b.get_node_names() == ["b"] and sorted(a.get_node_names()) == ["a"]
    b.create_subscription(Int32, "y", lambda m: None, 10)
    assert "/y" in dict(b.get_topic_names_and_types()) and "/y" not in dict(a.get_topic_names_and_types())
