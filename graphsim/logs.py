"""Layer 2: node loggers with rclpy's severities and console format.

A line reads `[INFO] [1.000000000] [talker]: text`, stamped with simulated time.
Records go to the World's log sink (kept, traced, optionally echoed).
"""

from __future__ import annotations

import re
import sys
from enum import IntEnum
from typing import Any, Protocol

from graphsim.records import record


class LoggingSeverity(IntEnum):
    UNSET = 0
    DEBUG = 10
    INFO = 20
    WARN = 30
    ERROR = 40
    FATAL = 50


@record
class LogRecord:
    t_ns: int
    severity: LoggingSeverity
    name: str
    text: str

    def line(self) -> str:
        sec, nsec = divmod(self.t_ns, 1_000_000_000)
        return f"[{self.severity.name}] [{sec}.{nsec:09d}] [{self.name}]: {self.text}"

    def formatted(self, fmt: str, caller: tuple[str, str, int] | None = None) -> str:
        """The line in an RCUTILS_CONSOLE_OUTPUT_FORMAT: {severity} {name} {message} {time}
        {time_as_nanoseconds} {date_time_with_ms} (UTC, of the simulated clock), and {function_name}
        {file_name} {line_number} of the call (`caller`); other braces stay as written."""
        sec, nsec = divmod(self.t_ns, 1_000_000_000)
        function, file, line = caller or ("", "", 0)
        values = {"severity": self.severity.name, "name": self.name, "message": self.text,
                  "time": f"{sec}.{nsec:09d}", "time_as_nanoseconds": str(self.t_ns),
                  "function_name": function, "file_name": file, "line_number": str(line)}
        if "{date_time_with_ms}" in fmt:
            import time

            values["date_time_with_ms"] = time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime(sec)) + f".{nsec // 10**6:03d}"
        return re.sub(r"\{(\w+)\}", lambda m: values.get(m.group(1), m.group(0)), fmt)


CALLER_TOKENS = ("{function_name}", "{file_name}", "{line_number}")


class LogSink(Protocol):
    def log(self, severity: LoggingSeverity, name: str, text: str) -> None: ...


class LogLevels:
    """One process's logger severities (rcutils' severity map): levels by dotted name over a default.

    A logger without a level of its own takes its nearest ancestor's ("a.b.c" -> "a.b" -> "a"), else the
    default. The empty name is the root: setting it sets the default.
    """

    __slots__ = ("_levels", "default", "version")

    def __init__(self, default: LoggingSeverity = LoggingSeverity.INFO) -> None:
        self.default = default
        self._levels: dict[str, LoggingSeverity] = {}
        self.version = 0  # bumped on every change, so loggers can cache their effective level

    def set(self, name: str, level: LoggingSeverity | int) -> None:
        level = LoggingSeverity(level)
        if not name:
            self.default = level
        elif level is LoggingSeverity.UNSET:
            self._levels.pop(name, None)  # back to inheriting
        else:
            self._levels[name] = level
        self.version += 1

    def effective(self, name: str) -> LoggingSeverity:
        while name:
            level = self._levels.get(name)
            if level is not None:
                return level
            name = name.rpartition(".")[0]
        return self.default

    def clear(self) -> None:
        """rclpy.logging.clear_config(): every level forgotten, the default INFO again."""
        self._levels.clear()
        self.default = LoggingSeverity.INFO
        self.version += 1


class _Unset:
    """The default of throttle_time_source_type: the simulated clock."""


_SIM_CLOCK = _Unset()
# rclpy's log filters in the order it applies them, each with its parameters and their defaults
# (None: required once the filter is asked for).
_FILTERS: dict[str, dict[str, Any]] = {
    "throttle": {"throttle_duration_sec": None, "throttle_time_source_type": _SIM_CLOCK},
    "skip_first": {"skip_first": None},
    "once": {"once": None},
}
_OPTIONS = [p for params in _FILTERS.values() for p in params]


class Logger:
    """rclpy's RcutilsLogger surface: debug/info/warn/error/fatal, levels by name, rclpy's log filters."""

    __slots__ = ("_cache", "_levels", "_seen", "_sink", "name")

    def __init__(self, name: str, sink: LogSink, levels: LogLevels | None = None) -> None:
        self.name = name
        self._sink = sink
        self._levels = levels if levels is not None else LogLevels()
        self._cache = (-1, LoggingSeverity.INFO)  # (levels.version, effective level)
        self._seen: dict[tuple[Any, int, int], dict[str, Any]] = {}  # call site -> its filters' state

    def set_level(self, level: LoggingSeverity | int) -> None:
        self._levels.set(self.name, level)

    def get_effective_level(self) -> LoggingSeverity:
        version, level = self._cache
        if version != self._levels.version:
            level = self._levels.effective(self.name)
            self._cache = (self._levels.version, level)
        return level

    def is_enabled_for(self, severity: LoggingSeverity | int) -> bool:
        return severity >= self.get_effective_level()

    @property
    def sink(self) -> LogSink:
        return self._sink

    def with_sink(self, sink: LogSink) -> Logger:
        """This logger (its name and levels) writing to another sink."""
        return Logger(self.name, sink, self._levels)

    def get_child(self, name: str | None) -> Logger:
        if not name:
            raise ValueError("Child logger name must not be empty.")
        return Logger(f"{self.name}.{name}" if self.name else name, self._sink, self._levels)

    def log(self, message: object, severity: LoggingSeverity | int, _depth: int = 1, **options: Any) -> bool:
        """Log unless below the level or held back by a filter (once, skip_first, throttle_duration_sec).

        As in rclpy, a call site's severity, name and filters are fixed by its first call; `name=` logs
        under another logger name. Throttling reads `throttle_time_source_type` (a Clock), else sim time.
        """
        if not self.is_enabled_for(severity):
            return False
        severity = LoggingSeverity(severity)
        name = options.pop("name", self.name)
        if not self._pass_filters(severity, name, options, _depth + 1):
            return False
        self._sink.log(severity, name, str(message))
        return True

    def _pass_filters(self, severity: LoggingSeverity, name: str, options: dict[str, Any], depth: int) -> bool:
        for option in options:
            if option not in _OPTIONS:
                raise TypeError(f'parameter "{option}" is not one of the recognized logging options {_OPTIONS}')
        chosen = [f for f, params in _FILTERS.items() if any(options.get(p) for p in params)] if options else []
        wanted: dict[str, Any] = {}
        for f in chosen:
            for param, default in _FILTERS[f].items():
                if param not in options and default is None:
                    raise TypeError(f'required parameter "{param}" not specified but is required for the '
                                    f'logging filter "{f}"')
                wanted[param] = options.get(param, default)
        frame = sys._getframe(depth)
        site = (frame.f_code, frame.f_lineno, frame.f_lasti)
        state = self._seen.get(site)
        if state is None:
            state = self._seen[site] = {"severity": severity, "name": name, "filters": chosen, **wanted,
                                        "calls": 0, "last": self._never_logged(wanted)}
        elif severity != state["severity"]:
            raise ValueError("Logger severity cannot be changed between calls.")
        elif name != state["name"]:
            raise ValueError("Logger name cannot be changed between calls.")
        elif chosen != state["filters"] or any(state[p] != v for p, v in wanted.items()):
            raise ValueError("Logging filter parameters cannot be changed between calls.")
        if "throttle" in chosen:
            clock = state["throttle_time_source_type"]
            now = clock.now().nanoseconds if clock is not _SIM_CLOCK else getattr(self._sink, "now_ns", 0)
            if now < state["last"] + round(state["throttle_duration_sec"] * 1e9):
                return False
            state["last"] = now
        state["calls"] += 1
        if "skip_first" in chosen and state["calls"] == 1:
            return False
        if "once" in chosen:
            if state.get("logged"):
                return False
            state["logged"] = True
        return True

    @staticmethod
    def _never_logged(wanted: dict[str, Any]) -> int:
        # rclpy starts a throttle at time 0, which real system and steady clocks are far past; simulated
        # ones start at 0, so only a ROS clock driven by /clock (whose readings are the real ones) keeps 0.
        clock = wanted.get("throttle_time_source_type")
        return 0 if getattr(clock, "ros_time_is_active", False) else -(1 << 62)

    def debug(self, message: object, **kwargs: Any) -> bool:
        return self.log(message, LoggingSeverity.DEBUG, 2, **kwargs)

    def info(self, message: object, **kwargs: Any) -> bool:
        return self.log(message, LoggingSeverity.INFO, 2, **kwargs)

    def warn(self, message: object, **kwargs: Any) -> bool:
        return self.log(message, LoggingSeverity.WARN, 2, **kwargs)

    def warning(self, message: object, **kwargs: Any) -> bool:
        return self.log(message, LoggingSeverity.WARN, 2, **kwargs)

    def error(self, message: object, **kwargs: Any) -> bool:
        return self.log(message, LoggingSeverity.ERROR, 2, **kwargs)

    def fatal(self, message: object, **kwargs: Any) -> bool:
        return self.log(message, LoggingSeverity.FATAL, 2, **kwargs)
