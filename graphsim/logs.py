"""Layer 2: node loggers with rclpy's severities and console format.

A line reads `[INFO] [1.000000000] [talker]: text`, stamped with simulated time.
Records go to the World's log sink (kept, traced, optionally echoed).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum
from typing import Protocol


class LoggingSeverity(IntEnum):
    UNSET = 0
    DEBUG = 10
    INFO = 20
    WARN = 30
    ERROR = 40
    FATAL = 50


@dataclass(frozen=True)
class LogRecord:
    t_ns: int
    severity: LoggingSeverity
    name: str
    text: str

    def line(self) -> str:
        sec, nsec = divmod(self.t_ns, 1_000_000_000)
        return f"[{self.severity.name}] [{sec}.{nsec:09d}] [{self.name}]: {self.text}"


class LogSink(Protocol):
    def log(self, severity: LoggingSeverity, name: str, text: str) -> None: ...


class Logger:
    """rclpy's RcutilsLogger surface: debug/info/warn/error/fatal, set_level."""

    __slots__ = ("_level", "_sink", "name")

    def __init__(self, name: str, sink: LogSink, level: LoggingSeverity = LoggingSeverity.INFO) -> None:
        self.name = name
        self._sink = sink
        self._level = level

    def set_level(self, level: LoggingSeverity | int) -> None:
        self._level = LoggingSeverity(level)

    def get_effective_level(self) -> LoggingSeverity:
        return self._level

    def is_enabled_for(self, severity: LoggingSeverity | int) -> bool:
        return severity >= self._level

    def get_child(self, name: str) -> Logger:
        return Logger(f"{self.name}.{name}", self._sink, self._level)

    def log(self, message: object, severity: LoggingSeverity | int) -> bool:
        if severity < self._level:
            return False
        self._sink.log(LoggingSeverity(severity), self.name, str(message))
        return True

    def debug(self, message: object) -> bool:
        return self.log(message, LoggingSeverity.DEBUG)

    def info(self, message: object) -> bool:
        return self.log(message, LoggingSeverity.INFO)

    def warn(self, message: object) -> bool:
        return self.log(message, LoggingSeverity.WARN)

    warning = warn

    def error(self, message: object) -> bool:
        return self.log(message, LoggingSeverity.ERROR)

    def fatal(self, message: object) -> bool:
        return self.log(message, LoggingSeverity.FATAL)
