"""Layer 2: node loggers with rclpy's severities and console format.

A line reads `[INFO] [1.000000000] [talker]: text`, stamped with simulated time.
Records go to the World's log sink (kept, traced, optionally echoed).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from enum import IntEnum
from typing import Any, Protocol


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

    __slots__ = ("_level", "_seen", "_sink", "name")

    def __init__(self, name: str, sink: LogSink, level: LoggingSeverity = LoggingSeverity.INFO) -> None:
        self.name = name
        self._sink = sink
        self._level = level
        self._seen: dict[tuple[str, int], list[int]] = {}  # call site -> [calls, last emitted ns]

    def set_level(self, level: LoggingSeverity | int) -> None:
        self._level = LoggingSeverity(level)

    def get_effective_level(self) -> LoggingSeverity:
        return self._level

    def is_enabled_for(self, severity: LoggingSeverity | int) -> bool:
        return severity >= self._level

    def get_child(self, name: str) -> Logger:
        return Logger(f"{self.name}.{name}", self._sink, self._level)

    def log(self, message: object, severity: LoggingSeverity | int, *, once: bool = False,
            skip_first: bool = False, throttle_duration_sec: float | None = None,
            throttle_time_source_type: Any = None, _depth: int = 1) -> bool:
        """rclpy's options: once, skip_first and throttle_duration_sec (simulated time), per call site."""
        if severity < self._level:
            return False
        if once or skip_first or throttle_duration_sec:
            frame = sys._getframe(_depth)
            site = self._seen.setdefault((frame.f_code.co_filename, frame.f_lineno), [0, -1])
            site[0] += 1
            if (once and site[0] > 1) or (skip_first and site[0] == 1):
                return False
            if throttle_duration_sec:
                t = getattr(self._sink, "now_ns", 0)
                if site[1] >= 0 and t - site[1] < round(throttle_duration_sec * 1e9):
                    return False
                site[1] = t
        self._sink.log(LoggingSeverity(severity), self.name, str(message))
        return True

    def debug(self, message: object, **kwargs: Any) -> bool:
        return self.log(message, LoggingSeverity.DEBUG, _depth=2, **kwargs)

    def info(self, message: object, **kwargs: Any) -> bool:
        return self.log(message, LoggingSeverity.INFO, _depth=2, **kwargs)

    def warn(self, message: object, **kwargs: Any) -> bool:
        return self.log(message, LoggingSeverity.WARN, _depth=2, **kwargs)

    def warning(self, message: object, **kwargs: Any) -> bool:
        return self.log(message, LoggingSeverity.WARN, _depth=2, **kwargs)

    def error(self, message: object, **kwargs: Any) -> bool:
        return self.log(message, LoggingSeverity.ERROR, _depth=2, **kwargs)

    def fatal(self, message: object, **kwargs: Any) -> bool:
        return self.log(message, LoggingSeverity.FATAL, _depth=2, **kwargs)
