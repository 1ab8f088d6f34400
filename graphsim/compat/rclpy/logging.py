"""rclpy.logging: named loggers over the program's severities (rcutils' are per process)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from graphsim.compat.program import current_program
from graphsim.logs import Logger, LoggingSeverity


def get_logger(name: str) -> Logger:
    if not name:
        raise ValueError("Logger name must not be empty.")
    program = current_program()
    return Logger(name, program.world, program.log_levels)


def set_logger_level(name: str, level: LoggingSeverity | int, detailed_error: bool = False) -> None:
    current_program().log_levels.set(name, LoggingSeverity(level))


def get_logger_effective_level(name: str) -> LoggingSeverity:
    return current_program().log_levels.effective(name)


def get_logging_severity_from_string(log_severity: str) -> LoggingSeverity:
    key = log_severity.upper()
    key = "WARN" if key == "WARNING" else key
    if key not in LoggingSeverity.__members__:
        raise RuntimeError(f"Failed to get log severity from name {log_severity!r}: use one of "
                           f"{', '.join(LoggingSeverity.__members__)}")
    return LoggingSeverity[key]


def clear_config() -> None:
    current_program().log_levels.clear()


def initialize() -> None:
    """rcutils' logging is ready from the start in graphsim."""


def shutdown() -> None:
    """Nothing to release."""


def get_logging_directory() -> Path:
    """Where ROS 2 would write log files: $ROS_LOG_DIR, else $ROS_HOME/log, else ~/.ros/log (rcl_logging's rule)."""
    if os.environ.get("ROS_LOG_DIR"):
        return Path(os.path.expanduser(os.environ["ROS_LOG_DIR"]))
    if os.environ.get("ROS_HOME"):
        return Path(os.path.expanduser(os.environ["ROS_HOME"])) / "log"
    home = os.environ.get("HOME") or os.environ.get("USERPROFILE") or os.path.expanduser("~")
    return Path(home) / ".ros" / "log"


def __getattr__(name: str) -> Any:
    # rclpy.logging._root_logger: the unnamed root of the current program's loggers.
    if name == "_root_logger":
        program = current_program()
        root: Logger | None = program._root_logger
        if root is None:
            root = program._root_logger = Logger("", program.world, program.log_levels)
        return root
    raise AttributeError(f"module 'rclpy.logging' has no attribute {name!r}")


__all__ = ["LoggingSeverity", "clear_config", "get_logger", "get_logger_effective_level",
           "get_logging_directory", "get_logging_severity_from_string", "set_logger_level"]
