"""Layer 7: the --ros-args part of a program's command line.

Supported: `-p/--param [node:]name:=value`, `--params-file FILE` (rcl's layout:
a node name, possibly with `*` and `**` wildcards such as `/**`, then
`ros__parameters`, nested keys joined with '.'), `-r/--remap [node:]from:=to`
(including `__node:=` and `__ns:=`), `--log-level [name:=]level`. Values are
read with YAML's rules, as rcl reads them (through PyYAML): true/false, ints,
floats, [a, b], strings. Later arguments win over earlier ones.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from graphsim.errors import GraphsimError


class RosArgsError(GraphsimError, ValueError):
    pass


class InvalidRosArgsError(RosArgsError):
    """rclpy's RCLInvalidROSArgsError: a ROS argument that does not parse."""


class UnknownRosArgsError(RosArgsError):
    """rclpy's UnknownROSArgsError: arguments after --ros-args that are not ROS arguments."""


Matcher = str | re.Pattern[str] | None  # a node name (node:name:=value), a params file's node pattern, or all


@dataclass
class RosArgs:
    params: list[tuple[Matcher, str, Any]] = field(default_factory=list)  # in command-line order
    remaps: list[tuple[str | None, str, str]] = field(default_factory=list)
    node_name: str | None = None
    namespace: str | None = None
    log_level: str | None = None
    log_levels: dict[str, str] = field(default_factory=dict)
    # rcl's logging switches (process-wide, from the first rclpy.init): /rosout and stdout are honoured;
    # graphsim writes no log files and loads no logging library, so the rest is recorded only.
    rosout_logs: bool = True
    stdout_logs: bool = True
    external_lib_logs: bool = True
    log_config_file: str | None = None
    log_file_name: str | None = None

    def remaps_for(self, node_name: str) -> list[tuple[str, str]]:
        return [(src, dst) for node, src, dst in self.remaps if node in (None, node_name)]

    def params_for(self, node_name: str, fqn: str | None = None) -> dict[str, Any]:
        """The overrides for one node, later ones winning (fqn: its fully qualified name, for file patterns)."""
        out: dict[str, Any] = {}
        for matcher, name, value in self.params:
            if matcher is None or matcher == node_name or (
                    isinstance(matcher, re.Pattern) and matcher.fullmatch(fqn or "/" + node_name)):
                out[name] = value
        return out


_INT64 = (-(2**63), 2**63 - 1)


def _as_rcl_reads(value: Any) -> Any:
    """A YAML value as rcl's parser takes it: an integer past int64 does not parse as one, so rcl reads it
    as a double (strtoll fails, strtod does not)."""
    if isinstance(value, int) and not isinstance(value, bool) and not _INT64[0] <= value <= _INT64[1]:
        return float(value)
    if isinstance(value, list):
        return [_as_rcl_reads(v) for v in value]
    return value


def parse_value(text: str) -> Any:
    """A parameter value as rcl reads it from the command line: YAML (a mapping stays the text)."""
    import yaml

    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        return text
    if value is None or isinstance(value, dict):
        return text
    return _as_rcl_reads(value)


def node_pattern(key: str) -> re.Pattern[str]:
    """A params file's node key as a pattern over fully qualified names: `*` is one token, `**` any number."""
    key = key if key.startswith("/") else "/" + key
    parts = []
    for token in key.split("/")[1:]:
        if token == "**":
            parts.append("(/[^/]+)*")
        else:
            parts.append("/" + "[^/]*".join(re.escape(piece) for piece in token.split("*")))
    return re.compile("".join(parts) or "/")


# A parameters file names hundreds of parameters, not millions: a YAML alias repeated inside itself (an
# "alias bomb") would otherwise flatten into more names than the machine holds.
MAX_PARAMETERS = 100_000
MAX_NESTING = 64


def _flatten(params: dict[str, Any], prefix: str, out: list[tuple[str, Any]] | None = None,
             depth: int = 0) -> list[tuple[str, Any]]:
    out = [] if out is None else out
    if depth > MAX_NESTING:
        raise RosArgsError(f"parameter names nest more than {MAX_NESTING} deep (at {prefix.rstrip('.')!r})")
    for key, value in params.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            _flatten(value, name + ".", out, depth + 1)
        else:
            if isinstance(value, list) and any(isinstance(v, (list, dict)) for v in value):
                raise RosArgsError(f"parameter {name!r} is a list of lists or mappings; a parameter's value is a "
                                   "number, a string, a boolean or a flat list of one of them")
            out.append((name, _as_rcl_reads(value)))
            if len(out) > MAX_PARAMETERS:
                raise RosArgsError(f"more than {MAX_PARAMETERS} parameters (a YAML alias repeated inside itself?)")
    return out


def read_params_file(path: str) -> list[tuple[re.Pattern[str], str, Any]]:
    """Every (node pattern, parameter, value) of an rcl parameter file, in file order."""
    import yaml

    try:
        with open(path, encoding="utf-8") as f:
            root = yaml.compose(f, Loader=yaml.SafeLoader)  # nodes, not dicts: repeated keys all count
    except OSError as exc:
        raise RosArgsError(f"--params-file {path}: cannot read it ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        raise RosArgsError(f"--params-file {path}: not YAML: {str(exc).splitlines()[0]}") from None
    loader = yaml.SafeLoader("")
    out: list[tuple[re.Pattern[str], str, Any]] = []

    def walk(node: Any, keys: list[str]) -> None:
        # rcl's layout: namespace and node keys nest (`/ns:` then `node:`) down to `ros__parameters`.
        where = "/".join(keys) or "the top level"
        if not isinstance(node, yaml.MappingNode):
            raise RosArgsError(f"--params-file {path}: {where!r} has no 'ros__parameters' mapping; write "
                               f"'{where}:\n  ros__parameters:\n    name: value'")
        for key_node, value_node in node.value:
            key = str(key_node.value)
            if key != "ros__parameters":
                if not isinstance(value_node, yaml.MappingNode):
                    where = "/".join(keys) or key  # the section that should have held ros__parameters
                    raise RosArgsError(f"--params-file {path}: {where!r} has no 'ros__parameters' mapping; write "
                                       f"'{where}:\n  ros__parameters:\n    name: value'")
                walk(value_node, [*keys, key])
                continue
            if not keys or not isinstance(value_node, yaml.MappingNode):
                raise RosArgsError(f"--params-file {path}: 'ros__parameters' at {where} must be a mapping under "
                                   "a node name (or /**)")
            try:
                params = loader.construct_object(value_node, deep=True)
            except yaml.YAMLError as exc:  # a tag SafeLoader refuses (!!python/...): data only, never code
                mark = getattr(exc, "problem_mark", None)
                at = f" (line {mark.line + 1})" if mark is not None else ""
                raise RosArgsError(f"--params-file {path}: the parameters of {where!r}{at} are not plain YAML "
                                   f"values: {getattr(exc, 'problem', None) or exc}; write numbers, strings, "
                                   "booleans or lists of them") from None
            pattern = node_pattern("/" + "/".join(k.strip("/") for k in keys))
            try:
                flat = _flatten(params, "")
            except RosArgsError as exc:
                raise RosArgsError(f"--params-file {path}: {exc}") from None
            for name, value in flat:
                if isinstance(value, list) and len({type(v) for v in value}) > 1:
                    # rcl types an array by its first item and refuses the file at any other
                    numbers = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
                    fix = [float(v) for v in value] if numbers else [str(v) for v in value]
                    raise RosArgsError(f"--params-file {path}: parameter {name!r} of {where!r} mixes types in "
                                       f"{value!r}; an array parameter holds one type: write e.g. {fix!r}")
                out.append((pattern, name, value))

    walk(root, [])
    return out


def _split(rule: str, what: str) -> tuple[str | None, str, str]:
    if ":=" not in rule:
        raise InvalidRosArgsError(f"Failed to parse ROS arguments: {what} {rule!r} must have the form name:=value")
    left, value = rule.split(":=", 1)
    node = None
    if ":" in left:
        node, left = left.split(":", 1)
    return node, left, value


_LOG_SWITCHES: dict[str, str] = {f"--{on}-{what}-logs": f"{what.replace('-', '_')}_logs"
                                 for on in ("enable", "disable") for what in ("rosout", "stdout", "external-lib")}


def parse_ros_args(argv: list[str]) -> tuple[RosArgs, list[str]]:
    """(ROS arguments, the program's own arguments without them)."""
    ros = RosArgs()
    rest: list[str] = []
    unknown: list[str] = []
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
        elif arg in _LOG_SWITCHES:
            setattr(ros, _LOG_SWITCHES[arg], arg.startswith("--enable-"))
        elif arg in ("-p", "--param", "-r", "--remap", "--log-level", "--params-file", "-e", "--enclave",
                     "--log-config-file", "--log-file-name"):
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
                ros.params += read_params_file(value)
            elif arg == "--log-config-file":
                ros.log_config_file = value
            elif arg == "--log-file-name":
                ros.log_file_name = value
        else:
            unknown.append(arg)
        i += 1
    if unknown:
        raise UnknownRosArgsError(f"Found unknown ROS arguments: {unknown!r}; the ROS arguments are -p, "
                                  "--params-file, -r, --log-level, -e, --log-config-file, --log-file-name "
                                  "and --enable-/--disable-rosout-logs, -stdout-logs, -external-lib-logs")
    return ros, rest
