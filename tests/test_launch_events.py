"""Launch files' event handlers: OnProcessStart, OnProcessExit, OnExecutionComplete, OnProcessIO and
OnShutdown, EmitEvent(Shutdown), LocalSubstitution and EnvironmentVariable, as ros2 launch runs them."""

from __future__ import annotations

from pathlib import Path

import pytest

from graphsim.compat.launcher import LaunchError
from graphsim.compat.launchfile import LaunchFileError, launch_file

PROGRAMS = Path(__file__).parent / "programs"
EVENTS = PROGRAMS / "launch_events" / "events_launch.py"
TUTORIAL = PROGRAMS / "turtles" / "event_handlers" / "example_event_handlers_launch.py"


def user_lines(result) -> list[str]:
    return [line for line in result.lines() if "[launch.user]" in line]


def test_handlers_see_each_process_start_its_output_in_pipe_chunks_its_exit_and_the_end():
    result = launch_file(str(EVENTS), until=4.0, echo=False)
    assert user_lines(result) == [
        "[INFO] [0.000000000] [launch.user]: started chatty-1 pid 1001",  # every process: no target_action
        "[INFO] [0.000000000] [launch.user]: started spinner-2 pid 1002",
        "[INFO] [0.000000000] [launch.user]: stdout 'first\\n'",  # print(..., flush=True): a chunk at once
        # rcutils logs to stderr, a line at a time
        "[INFO] [1.000000000] [launch.user]: stderr '[INFO] [1.000000000] [chatty]: hello\\n'",
        # unflushed prints wait in Python's pipe buffer until the process ends
        "[INFO] [2.000000000] [launch.user]: stdout 'second\\nthird\\n'",
        "[INFO] [2.000000000] [launch.user]: chatty exited with 0",  # LocalSubstitution('event.returncode')
        "[INFO] [2.000000000] [launch.user]: complete",  # OnExecutionComplete comes after OnProcessExit
        "[INFO] [4.000000000] [launch.user]: shutdown: ctrl-c (SIGINT)",  # the launch's end is its Ctrl-C
    ]
    assert [p.exit_code for p in result.programs] == [0, 0]


def test_emit_event_shutdown_ends_the_launch_then_and_starts_nothing_more():
    result = launch_file(str(EVENTS), ["code:=3", "stop:=true"], until=4.0, echo=False)
    lines = user_lines(result)
    assert lines[-3:] == [
        "[INFO] [2.000000000] [launch.user]: chatty exited with 3",
        "[INFO] [2.000000000] [launch.user]: complete",  # events before the Shutdown are handled first
        "[INFO] [2.000000000] [launch.user]: shutdown: chatty is done",
    ]
    assert not any("exited with code 3" in line for line in lines)  # the launch's own line is no output
    assert result.ended_at == 2.0
    spinner = result.programs[1]
    assert (spinner.exit_code, spinner.ended_at) == (0, 2.0)  # ended as a Ctrl-C ends it (it catches that)


def test_a_launch_with_nothing_left_to_run_shuts_down_idle(tmp_path):
    (tmp_path / "quick.py").write_text("import rclpy\nrclpy.init()\nrclpy.shutdown()\n")
    path = tmp_path / "idle_launch.py"
    path.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import ExecuteProcess, LogInfo, RegisterEventHandler\n"
        "from launch.event_handlers import OnProcessExit, OnShutdown\n"
        "from launch_ros.actions import Node\n"
        "def generate_launch_description():\n"
        "    quick = Node(package='pkg', executable='quick')\n"
        "    return LaunchDescription([quick,\n"
        "        RegisterEventHandler(OnProcessExit(target_action=quick, on_exit=lambda event, context: [\n"
        "            LogInfo(msg=f'{event.name} returned {event.returncode}'),\n"
        "            ExecuteProcess(cmd=['ros2', 'param', 'get', '/nobody', 'x'])])),\n"
        "        RegisterEventHandler(OnShutdown(on_shutdown=lambda event, context: LogInfo(\n"
        "            msg='reason ' + event.reason)))])\n")
    result = launch_file(str(path), packages={"pkg": str(tmp_path)}, until=30.0, echo=False)
    assert user_lines(result)[0] == "[INFO] [0.000000000] [launch.user]: quick-1 returned 0"
    assert user_lines(result)[-1].endswith("[launch.user]: reason idle")
    assert len(result.programs) == 2 and result.ended_at < 30.0  # the ros2 command a handler started ran


def test_the_event_handlers_tutorial_runs_as_written(monkeypatch):
    monkeypatch.setenv("USER", "student")
    result = launch_file(str(TUTORIAL), ["use_provided_red:=True", "new_background_r:=200"], until=5.0, echo=False)
    lines = user_lines(result)
    assert lines[0] == "[INFO] [0.000000000] [launch.user]: Turtlesim started, spawning turtle"
    # ros2 service call's output, one chunk at its exit (stdout to a pipe is block-buffered)
    assert lines[1] == (
        "[INFO] [0.000000000] [launch.user]: Spawn request says \"requester: making request: "
        "turtlesim.srv.Spawn_Request(x=2.0, y=2.0, theta=0.2, name='')\n\n"
        "response:\nturtlesim.srv.Spawn_Response(name='turtle2')\"")
    assert lines[2] == "[INFO] [0.000000000] [launch.user]: Spawn finished"
    assert lines[3:] == [
        "[INFO] [5.000000000] [launch.user]: Launch was asked to shutdown: ctrl-c (SIGINT)",
        "[INFO] [5.000000000] [launch.user]: student closed the turtlesim window",  # EnvironmentVariable
        # the handler's EmitEvent(Shutdown) is handled too, while the launch shuts down
        "[INFO] [5.000000000] [launch.user]: Launch was asked to shutdown: Window closed",
    ]
    names = [p.name for p in result.programs]
    assert names == ["sim", "ros2 service call", "ros2 param set", "ros2 param set"]
    assert result.programs[3].ended_at >= 2.0  # the conditioned one, a TimerAction's 2 s after the spawn
    again = launch_file(str(TUTORIAL), until=5.0, echo=False)
    assert len(again.programs) == 3  # use_provided_red is False: the conditioned ExecuteProcess is skipped
    assert result.trace.digest() == launch_file(str(TUTORIAL), ["use_provided_red:=True"], until=5.0,
                                                echo=False).trace.digest()  # replays exactly


def test_a_respawned_node_starts_again_and_completes_only_at_the_end(tmp_path):
    (tmp_path / "brief.py").write_text("import time\ntime.sleep(1.0)\n")
    path = tmp_path / "respawn_launch.py"
    path.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import LogInfo, RegisterEventHandler\n"
        "from launch.event_handlers import OnExecutionComplete, OnProcessStart\n"
        "from launch_ros.actions import Node\n"
        "def generate_launch_description():\n"
        "    brief = Node(package='pkg', executable='brief', respawn=True, respawn_delay=0.5)\n"
        "    return LaunchDescription([brief,\n"
        "        RegisterEventHandler(OnProcessStart(target_action=brief, on_start=[LogInfo(msg='up')])),\n"
        "        RegisterEventHandler(OnExecutionComplete(target_action=brief,\n"
        "                                                 on_completion=[LogInfo(msg='done')]))])\n")
    result = launch_file(str(path), packages={"pkg": str(tmp_path)}, until=4.0, echo=False)
    stamps = [line.split("]")[1].strip(" [") for line in user_lines(result) if line.endswith(": up")]
    assert stamps == ["0.000000000", "1.500000000", "3.000000000"]
    done = [line for line in user_lines(result) if line.endswith(": done")]
    assert done == ["[INFO] [4.000000000] [launch.user]: done"]  # it ended with the launch: no respawn after


@pytest.mark.parametrize("actions, message", [
    ("[LogInfo(msg=LocalSubstitution('event.reason'))]",
     r"LocalSubstitution\('event.reason'\): there is no local 'event' outside an event handler's actions"),
    ("[RegisterEventHandler(OnExecutionComplete(target_action=LogInfo(msg='x'), on_completion=[]))]",
     "OnExecutionComplete's target_action is a LogInfo; graphsim's event handlers watch processes"),
    ("[EmitEvent(event=object())]", "EmitEvent of object: graphsim's launch files emit launch.events.Shutdown and "
     "launch_ros's ChangeState"),
    ("[LogInfo(msg=EnvironmentVariable('GRAPHSIM_SURELY_UNSET'))]",
     "environment variable 'GRAPHSIM_SURELY_UNSET' does not exist; set it, or give EnvironmentVariable a default"),
])
def test_event_handler_mistakes_are_one_clear_line(tmp_path, actions, message):
    path = tmp_path / "bad_launch.py"
    path.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import EmitEvent, LogInfo, RegisterEventHandler\n"
        "from launch.event_handlers import OnExecutionComplete\n"
        "from launch.substitutions import EnvironmentVariable, LocalSubstitution\n"
        f"def generate_launch_description():\n    return LaunchDescription({actions})\n")
    with pytest.raises(LaunchFileError, match=message):
        launch_file(str(path), until=1.0, echo=False)


def _handler_launch(tmp_path, handler: str) -> str:
    (tmp_path / "quick.py").write_text("print('hi')\n")
    path = tmp_path / "handler_launch.py"
    path.write_text(
        "from launch import LaunchDescription\n"
        "from launch.actions import EmitEvent, LogInfo, RegisterEventHandler\n"
        "from launch.event_handlers import OnProcessExit, OnProcessIO, OnShutdown\n"
        "from launch.events import Shutdown\n"
        "from launch.substitutions import LocalSubstitution\n"
        "from launch_ros.actions import Node\n"
        "def generate_launch_description():\n"
        "    quick = Node(package='pkg', executable='quick')\n"
        f"    return LaunchDescription([quick, RegisterEventHandler({handler})])\n")
    return str(path)


def test_a_handler_function_that_raises_or_a_shutdown_loop_stops_the_launch_with_one_line(tmp_path):
    path = _handler_launch(tmp_path, "OnProcessIO(target_action=quick, on_stdout=lambda event: 1 / 0)")
    with pytest.raises(LaunchFileError, match="the OnProcessIO handler's function raised ZeroDivisionError"):
        launch_file(path, packages={"pkg": str(tmp_path)}, until=1.0, echo=False)
    path = _handler_launch(tmp_path, "OnShutdown(on_shutdown=[EmitEvent(event=Shutdown(reason='again'))])")
    with pytest.raises(LaunchError, match="an OnShutdown handler emits Shutdown again each time"):
        launch_file(path, packages={"pkg": str(tmp_path)}, until=1.0, echo=False)
    path = _handler_launch(tmp_path, "OnProcessExit(target_action=quick, on_exit=[LogInfo(msg=LocalSubstitution("
                                     "'event.__class__'))])")
    with pytest.raises(LaunchFileError, match="ProcessExited has no attribute '__class__'"):
        launch_file(path, packages={"pkg": str(tmp_path)}, until=1.0, echo=False)


def test_the_cli_runs_the_tutorial_and_prints_the_handlers_lines(capsys, monkeypatch):
    from graphsim.tools.cli import main

    monkeypatch.setenv("USER", "student")
    assert main(["launch", str(TUTORIAL), "--until", "3", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "[INFO] [0.000000000] [launch.user]: Spawn finished" in out
    assert out.rstrip().endswith("[INFO] [3.000000000] [launch.user]: Launch was asked to shutdown: Window closed")


def test_a_timer_can_shut_the_launch_down_and_a_handler_must_answer_with_actions(tmp_path):
    path = tmp_path / "timer_launch.py"
    body = ("from launch import LaunchDescription\n"
            "from launch.actions import EmitEvent, LogInfo, RegisterEventHandler, TimerAction\n"
            "from launch.event_handlers import OnProcessStart, OnShutdown\n"
            "from launch.events import Shutdown\nfrom launch_ros.actions import Node\n"
            "def generate_launch_description():\n"
            "    t = Node(package='turtlesim', executable='turtlesim_node')\n"
            "    return LaunchDescription([t, TimerAction(period=1.5, actions=[EmitEvent(event=Shutdown("
            "reason='timer'))]),\n"
            "        RegisterEventHandler(OnShutdown(on_shutdown=[LogInfo(msg='bye')])), EXTRA])\n")
    path.write_text(body.replace(", EXTRA", ""))
    result = launch_file(str(path), until=5.0, echo=False)
    assert result.ended_at == 1.5 and user_lines(result) == ["[INFO] [1.500000000] [launch.user]: bye"]
    path.write_text(body.replace("EXTRA", "RegisterEventHandler(OnProcessStart(target_action=t, "
                                          "on_start=lambda event, context: 'not an action'))"))
    with pytest.raises(LaunchFileError, match=r"unknown launch action builtins\.str"):
        launch_file(str(path), until=5.0, echo=False)


LIFECYCLE = PROGRAMS / "launch_events" / "lifecycle_pub_sub_launch.py"


def test_on_state_transition_and_change_state_drive_a_lifecycle_node():
    # launch_ros's lifecycle example: ChangeState(configure) at the start (sent once the node's change_state
    # service is up), OnStateTransition(goal_state='inactive') asks for activate, and the transition
    # activating -> active starts the listener
    result = launch_file(str(LIFECYCLE), until=5.0, echo=False)
    lines = [(r.t_ns / 1e9, r.name, r.text) for r in result.logs]
    assert user_lines(result) == [
        "[INFO] [0.250000000] [launch.user]: node 'talker' reached the 'inactive' state, 'activating'.",
        "[INFO] [2.250000000] [launch.user]: node 'talker' reached the 'active' state, launching 'listener'."]
    assert (0.25, "lc_talker", "on_configure() is called.") in lines  # wait_for_service found it at 0.25 s
    assert (2.25, "lc_talker", "Lifecycle publisher is active. Publishing: [Lifecycle HelloWorld #1]") in lines
    assert [t for t, name, _ in lines if name == "lc_listener"] == [3.25, 4.25]  # started at 2.25 s
    clients = result.statistics.clients
    assert [(c.node, c.service, c.sent) for c in clients] == [("/launch_ros_1000", "/lc_talker/change_state", 2)]


def test_lifecycle_launch_events_refuse_what_launch_ros_refuses(tmp_path):
    path = tmp_path / "bad_launch.py"
    for body, message in [
        ("launch_ros.events.lifecycle.ChangeState(lifecycle_node_matcher=lambda a: True, transition_id=42)",
         "given transition_id of '42', expected one of"),
        ("launch_ros.event_handlers.OnStateTransition(target_lifecycle_node=launch_ros.actions.Node("
         "package='demo_nodes_py', executable='talker'), entities=[])", "requires a \"LifecycleNode\" action"),
    ]:
        path.write_text("import launch_ros.actions, launch_ros.events.lifecycle, launch_ros.event_handlers\n"
                        f"def generate_launch_description():\n    {body}\n")
        with pytest.raises(LaunchFileError, match=message):
            launch_file(str(path), until=1.0, echo=False)
