"""Programs of standard ROS packages that launch files start by name, written as rclpy programs.

A launch file's Node(package=..., executable=...) runs one of these when no package of that name is beside
the launch file (or given with --package): tf2_ros's static_transform_publisher, turtlesim's turtlesim_node
(without its window) and mimic, and the talker and listener of demo_nodes_py and demo_nodes_cpp. Each behaves
as the original does on the graph: its node names, topics, services, actions, QoS, parameters and log lines.
"""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).parent


def builtin_program(package: str, executable: str) -> Path | None:
    """The file of a standard package's program graphsim ships, or None."""
    path = HERE / package / f"{executable}.py"
    return path if package.isidentifier() and executable.isidentifier() and path.is_file() else None


def builtin_programs() -> list[str]:
    return sorted(f"{p.parent.name}/{p.stem}" for p in HERE.glob("*/*.py"))
