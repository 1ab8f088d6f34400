"""Layer 7: the --ros-args part of a program's command line.

Supported: `-p/--param name:=value`, `-r/--remap [node:]from:=to` (including
`__node:=` and `__ns:=`), `--log-level [name:=]level`. Values are read as
YAML scalars and flow lists would be: true/false, ints, floats, [a, b], strings.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from graphsim.errors import GraphsimError


class RosArgsError(GraphsimError, ValueError):
    pass


@dataclass
class RosArgs:
    params: list[tuple[str | None, str, Any]] = field(default_factory=list)  # (node or None, name, value)
    remaps: list[tuple[str | None, str, str]] = field(default_factory=list)
    node_name: str | None = None
    namespace: str | None = None
    log_level: str | None = None
    log_levels: dict[str, str] = field(default_factory=dict)

    def remaps_for(self, node_name: str) -> list[tuple[str, str]]:
        return [(src, dst) for node, src, dst in self.remaps if node in (None, node_name)]

    def params_for(self, node_name: str) -> dict[str, Any]:
        return {name: value for node, name, value in self.params if node in (None, node_name)}


def parse_value(text: str) -> Any:
    """A parameter value as ROS reads it from the command line (YAML-ish)."""
    t = text.strip()
    low = t.lower()
    if low in ("true", "yes", "on"):
        return True
    if low in ("false", "no", "off"):
        return False
    if re.fullmatch(r"[-+]?\d+", t):
        return int(t)
    if re.fullmatch(r"[-+]?(\d+\.\d*|\.\d+|\d+)([eE][-+]?\d+)?", t) or low in (".inf", "-.inf", ".nan"):
        return float(t.replace(".inf", "inf").replace(".nan", "nan"))
    if t.startswith("[") and t.endswith("]"):
        inner = t[1:-1].strip()
        return [parse_value(x) for x in inner.split(",")] if inner else []
    if len(t) >= 2 and t[0] == t[-1] and t[0] in "'\"":
        return t[1:-1]
    return t


def _split(rule: str, what: str) -> tuple[str | None, str, str]:
    if ":=" not in rule:
        raise RosArgsError(f"{what} {rule!r} must have the form name:=value")
    left, value = rule.split(":=", 1)
    node = None
    if ":" in left:
        node, left = left.split(":", 1)
    return node, left, value


def parse_ros_args(argv: list[str]) -> tuple[RosArgs, list[str]]:
    """(ROS arguments, the program's own arguments without them)."""
    ros = RosArgs()
    rest: list[str] = []
    i = 0
    inside = False
    while i < len(argv):
        arg = argv[i]
        if arg == "--ros-args":
            inside = True
        elif inside and arg == "--":
            inside = False
        elif not inside:
            rest.append(arg)
        elif arg in ("-p", "--param", "-r", "--remap", "--log-level", "--params-file", "-e", "--enclave"):
            if i + 1 >= len(argv):
                raise RosArgsError(f"--ros-args {arg} needs a value after it")
            value = argv[i + 1]
            i += 1
            if arg in ("-p", "--param"):
                node, name, text = _split(value, "parameter")
                ros.params.append((node, name, parse_value(text)))
            elif arg in ("-r", "--remap"):
                node, src, dst = _split(value, "remapping")
                if src == "__node":
                    ros.node_name = dst
                elif src == "__ns":
                    ros.namespace = dst
                else:
                    ros.remaps.append((node, src, dst))
            elif arg == "--log-level":
                if ":=" in value:
                    name, level = value.split(":=", 1)
                    ros.log_levels[name] = level
                else:
                    ros.log_level = value
            elif arg == "--params-file":
                raise RosArgsError(f"--params-file {value}: parameter files are not supported yet; pass each "
                                   "parameter as -p name:=value")
        else:
            raise RosArgsError(f"unknown --ros-args argument {arg!r}; graphsim knows -p, -r, --log-level")
        i += 1
    return ros, rest
