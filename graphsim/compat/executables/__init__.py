"""Programs of standard ROS packages that launch files start by name, written as rclpy programs.

A launch file's Node(package=..., executable=...) runs one of these when no package of that name is beside
the launch file (or given with --package): tf2_ros's static_transform_publisher, turtlesim's turtlesim_node
(without its window) and mimic, the talker and listener of demo_nodes_py and demo_nodes_cpp,
demo_nodes_cpp's parameter_blackboard, and
robot_state_publisher and joint_state_publisher (over graphsim.compat.urdf). Each behaves
as the original does on the graph: its node names, topics, services, actions, QoS, parameters and log lines.
"""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).parent
# The ros2 verbs the ros2cli program runs (ros2cli/ros2.py)
LIVE_VERBS = tuple(tuple(verb.split()) for verb in (
    "topic pub", "topic echo", "topic hz", "topic bw", "topic list", "topic info", "topic type", "topic find",
    "node list", "node info", "service call", "service list", "service type", "service find",
    "action send_goal", "action list", "action info", "param set", "param get", "param list", "param dump",
    "param load", "param describe", "param delete", "action type", "interface show", "interface list",
    "interface packages", "interface package", "interface proto", "lifecycle nodes", "lifecycle get",
    "lifecycle list", "lifecycle set"))
BAG_VERBS = (("bag", "record"), ("bag", "play"), ("bag", "info"))  # rosbag2's (ros2cli/bag.py)


def ros2_verbs() -> str:
    """The ros2 commands graphsim runs, in words for an error message."""
    by_command: dict[str, list[str]] = {}
    for command, verb in (*LIVE_VERBS, *BAG_VERBS):
        by_command.setdefault(command, []).append(verb)
    return "ros2 run PACKAGE EXECUTABLE, " + ", ".join(f"ros2 {c} {'/'.join(v)}" for c, v in by_command.items())


def builtin_program(package: str, executable: str) -> Path | None:
    """The file of a standard package's program graphsim ships, or None."""
    path = HERE / package / f"{executable}.py"
    return path if package.isidentifier() and executable.isidentifier() and path.is_file() else None


def builtin_programs() -> list[str]:
    return sorted(f"{p.parent.name}/{p.stem}" for p in HERE.glob("*/*.py") if p.parent.name != "ros2cli")


def ros2_command(words: list[str]) -> tuple[Path, list[str]] | None:
    """(program, its arguments) for a `ros2 ...` command line: `ros2 run PACKAGE EXECUTABLE ARGS` runs a
    standard program, the LIVE_VERBS run ros2cli's verbs and the BAG_VERBS rosbag2's; None for anything else."""
    if not words or words[0].rsplit("/", 1)[-1] != "ros2":
        return None
    if len(words) >= 4 and words[1] == "run":
        program = builtin_program(words[2], words[3])
        return (program, words[4:]) if program is not None else None
    if len(words) >= 3 and (words[1], words[2]) in LIVE_VERBS:
        return HERE / "ros2cli" / "ros2.py", words[1:]
    if len(words) >= 3 and (words[1], words[2]) in BAG_VERBS:
        return HERE / "ros2cli" / "bag.py", words[1:]
    return None
