"""rclpy.logging."""

from __future__ import annotations

from graphsim.compat.program import current_program
from graphsim.logs import Logger, LoggingSeverity


def get_logger(name: str) -> Logger:
    return Logger(name, current_program().world)


def set_logger_level(name: str, level: LoggingSeverity | int) -> None:
    for node in current_program().context.nodes:
        if node.get_logger().name == name:
            node.get_logger().set_level(level)


def get_logging_severity_from_string(text: str) -> LoggingSeverity:
    return LoggingSeverity[text.upper().replace("WARNING", "WARN")]


__all__ = ["LoggingSeverity", "get_logger", "get_logging_severity_from_string", "set_logger_level"]
