"""Layer 7: XML and YAML launch files (launch's frontends), read as data into the launch file mirror.

`graphsim launch x.launch.xml` (or .launch.yaml) reads the file with
ElementTree or yaml.safe_load, never running anything from it, and builds the
same actions a Python launch file would make (graphsim.compat.launchfile):
arg, let, node (with param, remap), executable, include (with arg), group,
push_ros_namespace, timer, log and set_parameter, `if`/`unless` on any of
them, and the substitutions $(var), $(env), $(find-pkg-share), $(find-exec),
$(dirname), $(eval) in attribute values. Anything else is one line naming it.
"""

from __future__ import annotations

import os
import shlex
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

FRONTEND_SUFFIXES = (".launch.xml", "_launch.xml", ".launch.yaml", "_launch.yaml", ".launch.yml", "_launch.yml")


class FrontendError(ValueError):
    """A frontend launch file graphsim cannot read (launchfile turns it into a LaunchFileError)."""


# A launch file is a page or two of actions: these bounds stop a hostile one (deep nesting, a YAML alias
# bomb that names one list a billion times) before it exhausts the stack or the machine.
MAX_ENTITIES = 10_000
MAX_DEPTH = 64


class _Budget:
    def __init__(self, path: str) -> None:
        self.path, self.left = path, MAX_ENTITIES

    def spend(self, depth: int) -> None:
        self.left -= 1
        if self.left < 0:
            raise FrontendError(f"{self.path}: more than {MAX_ENTITIES} elements (a YAML alias repeated over and "
                                "over?); a launch file that large is not one graphsim reads")
        if depth > MAX_DEPTH:
            raise FrontendError(f"{self.path}: elements nested more than {MAX_DEPTH} deep; flatten the file")


@dataclass
class Entity:
    """One element of either frontend: its type, its attributes (text, or YAML's scalars), its children."""

    type: str
    attrs: dict[str, Any] = field(default_factory=dict)
    children: list[Entity] = field(default_factory=list)
    where: str = ""

    def take(self, name: str, default: Any = None) -> Any:
        return self.attrs.pop(name, default)

    def need(self, name: str) -> Any:
        if name not in self.attrs:
            raise FrontendError(f"{self.where}: <{self.type}> needs the attribute {name!r}")
        return self.attrs.pop(name)

    def done(self) -> None:
        if self.attrs:
            raise FrontendError(f"{self.where}: <{self.type}> attribute(s) {', '.join(sorted(self.attrs))} not "
                                "mirrored by graphsim")


def is_frontend_file(path: str) -> bool:
    return path.endswith(FRONTEND_SUFFIXES)


def read_entities(path: str) -> list[Entity]:
    """The top-level entities of an XML or YAML launch file (its root is `launch`)."""
    with open(path, "rb") as f:
        data = f.read()
    if path.endswith((".xml",)):
        return _xml_entities(data, path)
    return _yaml_entities(data, path)


def _name(raw: str) -> str:
    return raw.replace("-", "_")  # launch takes both spellings of its tags and attributes


def _xml_entities(data: bytes, path: str) -> list[Entity]:
    import xml.etree.ElementTree as ET

    try:
        root = ET.fromstring(data)  # no external entities are fetched; nothing in it runs
    except ET.ParseError as exc:
        raise FrontendError(f"{path}: not well-formed XML ({exc})") from None
    if root.tag != "launch":
        raise FrontendError(f"{path}: the root element is <{root.tag}>; a launch file's is <launch>")

    budget = _Budget(path)

    def entity(element: Any, depth: int) -> Entity:
        budget.spend(depth)
        return Entity(_name(element.tag), {_name(k): v for k, v in element.attrib.items()},
                      [entity(child, depth + 1) for child in element], path)

    return [entity(child, 1) for child in root]


def _yaml_entities(data: bytes, path: str) -> list[Entity]:
    import yaml

    try:
        doc = yaml.safe_load(data)
    except yaml.YAMLError as exc:
        raise FrontendError(f"{path}: not valid YAML ({str(exc).splitlines()[0]})") from None
    if not isinstance(doc, dict) or list(doc) != ["launch"] or not isinstance(doc["launch"], list):
        raise FrontendError(f"{path}: a YAML launch file is one key, launch:, holding a list of actions")

    budget = _Budget(path)

    def entities(items: Any, where: str, depth: int) -> list[Entity]:
        if not isinstance(items, list):
            raise FrontendError(f"{where}: expected a list of actions, got {type(items).__name__}")
        out = []
        for item in items:
            if not isinstance(item, dict) or len(item) != 1:
                raise FrontendError(f"{where}: each action is a mapping of one key (its type), got {item!r}"[:300])
            ((kind, body),) = item.items()
            out.append(entity(_name(str(kind)), body if body is not None else {}, where, depth))
        return out

    def entity(kind: str, body: Any, where: str, depth: int) -> Entity:
        budget.spend(depth)
        if not isinstance(body, dict):
            raise FrontendError(f"{where}: {kind}: expected a mapping of attributes, got {body!r}"[:300])
        attrs: dict[str, Any] = {}
        children: list[Entity] = []
        for key, value in body.items():
            key = _name(str(key))
            if key == "children":
                children += entities(value, f"{where}: {kind}", depth + 1)
            elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
                children += [entity(key, v, f"{where}: {kind}", depth + 1) for v in value]  # param:, remap:
            else:
                attrs[key] = value
        return Entity(kind, attrs, children, where)

    return entities(doc["launch"], path, 1)


# -- substitutions in attribute values -------------------------------------------------------------
def parse_substitutions(text: Any, lib: Any, where: str) -> list[Any]:
    """A value's parts: text, and $(...) substitutions as the mirror's objects (nested ones too)."""
    if not isinstance(text, str):
        return [text]
    return _parse(text, 0, lib, where, inner=False)[0]


def _parse(text: str, i: int, lib: Any, where: str, inner: bool) -> tuple[list[Any], int]:
    parts: list[Any] = []
    buf: list[str] = []
    while i < len(text):
        if text.startswith("$(", i):
            if buf:
                parts.append("".join(buf))
                buf = []
            sub, i = _substitution(text, i + 2, lib, where)
            parts.append(sub)
        elif inner and text[i] == ")":
            break
        else:
            buf.append(text[i])
            i += 1
    if buf:
        parts.append("".join(buf))
    return parts, i


def _substitution(text: str, i: int, lib: Any, where: str) -> tuple[Any, int]:
    """$(name args...) from just after '$(': the substitution and the index after its ')'."""
    args: list[list[Any]] = []
    current: list[Any] = []
    name = ""
    while i < len(text) and not text[i].isspace() and text[i] != ")":
        name += text[i]
        i += 1
    while True:
        if i >= len(text):
            raise FrontendError(f"{where}: substitution $({name} ... is not closed with ')'")
        c = text[i]
        if c == ")":
            i += 1
            break
        if c.isspace():
            if current:
                args.append(current)
                current = []
            i += 1
        elif c in "'\"":
            close = _closing_quote(text, i, where)
            inside, _ = _parse(text[i + 1:close], 0, lib, where, inner=False)
            current += inside or [""]
            i = close + 1
        elif text.startswith("$(", i):
            sub, i = _substitution(text, i + 2, lib, where)
            current.append(sub)
        else:
            start = i
            while i < len(text) and not text[i].isspace() and text[i] not in ")'\"" and not text.startswith("$(", i):
                i += 1
            current.append(text[start:i])
    if current:
        args.append(current)
    return _make(name, args, lib, where), i


def _closing_quote(text: str, i: int, where: str) -> int:
    """The index of the quote closing the one at i, past nested $(...)."""
    quote, depth, j = text[i], 0, i + 1
    while j < len(text):
        if text.startswith("$(", j):
            depth += 1
            j += 2
            continue
        if text[j] == ")" and depth:
            depth -= 1
        elif text[j] == quote and not depth:
            return j
        j += 1
    raise FrontendError(f"{where}: unclosed quote in {text!r}")


def _make(name: str, args: list[list[Any]], lib: Any, where: str) -> Any:
    def one(what: str) -> list[Any]:
        if len(args) != 1:
            raise FrontendError(f"{where}: $({name}) takes {what}, got {len(args)} argument(s)")
        return args[0]

    makers: dict[str, Callable[[], Any]] = {
        "var": lambda: lib.LaunchConfiguration(one("one name")),
        "env": lambda: lib.EnvironmentVariable(args[0], default_value=args[1] if len(args) > 1 else None)
        if 1 <= len(args) <= 2 else one("a name and an optional default"),
        "find_pkg_share": lambda: lib.FindPackageShare(one("one package")),
        "find_exec": lambda: lib.FindExecutable(name=one("one executable")),
        "dirname": lambda: lib.ThisLaunchFileDir() if not args else one("no argument"),
        "eval": lambda: lib.PythonExpression(one("one expression")),
    }
    make = makers.get(name.replace("-", "_"))
    if make is None:
        raise FrontendError(f"{where}: substitution $({name}) is not mirrored by graphsim (it has var, env, "
                            "find-pkg-share, find-exec, dirname and eval)")
    return make()


def split_command(parts: list[Any]) -> list[list[Any]]:
    """An `executable`'s cmd as arguments: its text split as a shell would, substitutions kept inside the
    argument they stand in (launch's rule)."""
    args: list[list[Any]] = []
    arg: list[Any] = []
    for part in parts:
        if not isinstance(part, str):
            arg.append(part)
            continue
        tokens = shlex.split(part)
        if not tokens:
            if arg:
                args.append(arg)
                arg = []
            continue
        if part[0].isspace() and arg:
            args.append(arg)
            arg = []
        arg.append(tokens[0])
        if len(tokens) > 1:
            args.append(arg)
            args += [[t] for t in tokens[1:-1]]
            arg = [tokens[-1]]
        if part[-1].isspace():
            args.append(arg)
            arg = []
    if arg:
        args.append(arg)
    return args


# -- entities to the mirror's actions --------------------------------------------------------------
def build_actions(entities: list[Entity], lib: Any) -> list[Any]:
    """The mirror's actions (lib: graphsim.compat.launchfile) for a frontend file's entities."""
    return [_action(e, lib) for e in entities]


def _truth(value: Any) -> Any:
    return str(value).lower() if isinstance(value, bool) else value  # YAML's true: launch's "true"


def _action(e: Entity, lib: Any) -> Any:
    def sub(value: Any) -> Any:
        return parse_substitutions(value, lib, e.where) if value is not None else None

    condition = None
    if "if" in e.attrs:
        condition = lib.IfCondition(sub(_truth(e.take("if"))))
    elif "unless" in e.attrs:
        condition = lib.UnlessCondition(sub(_truth(e.take("unless"))))
    kind = e.type
    if kind == "arg":
        choices = [str(c.need("value")) for c in e.children if c.type == "choice"]
        action = lib.DeclareLaunchArgument(str(e.need("name")), default_value=sub(e.take("default")),
                                           description=str(e.take("description", "")), choices=choices or None)
    elif kind == "let":
        action = lib.SetLaunchConfiguration(sub(e.need("name")), sub(e.need("value")))
    elif kind == "node":
        action = _node(e, lib, sub)
    elif kind == "executable":
        action = lib.ExecuteProcess(cmd=split_command(sub(e.need("cmd"))), name=sub(e.take("name")),
                                    output=e.take("output"), cwd=sub(e.take("cwd")), additional_env=_envs(e, sub))
        e.take("shell")
    elif kind == "set_env":
        action = lib.SetEnvironmentVariable(sub(e.need("name")), sub(e.need("value")))
    elif kind == "unset_env":
        action = lib.UnsetEnvironmentVariable(sub(e.need("name")))
    elif kind == "append_env":
        action = lib.AppendEnvironmentVariable(sub(e.need("name")), sub(e.need("value")),
                                               prepend=sub(_truth(e.take("prepend", False))),
                                               separator=sub(e.take("separator", os.pathsep)))
    elif kind == "include":
        args = []
        for child in e.children:  # its arguments: <arg> or <let> (launch takes both)
            if child.type not in ("arg", "let"):
                raise FrontendError(f"{child.where}: <{child.type}> inside <include> is not mirrored by graphsim "
                                    "(it has arg and let)")
            args.append((sub(child.need("name")), sub(child.need("value"))))
            child.done()
        action = lib.IncludeLaunchDescription(lib.AnyLaunchDescriptionSource(sub(e.need("file"))),
                                              launch_arguments=args)
    elif kind == "group":
        scoped = str(e.take("scoped", "true")).lower() != "false"
        forwarding = str(e.take("forwarding", "true")).lower() != "false"
        action = lib.GroupAction(build_actions(e.children, lib), scoped=scoped, forwarding=forwarding)
    elif kind == "push_ros_namespace":
        action = lib.PushRosNamespace(sub(e.take("namespace", e.take("ns"))))
    elif kind == "timer":
        action = lib.TimerAction(period=sub(e.need("period")), actions=build_actions(e.children, lib))
    elif kind == "log":
        action = lib.LogInfo(msg=sub(e.need("message")))
    elif kind == "set_parameter":
        action = lib.SetParameter(sub(e.need("name")), _value(e.need("value"), sub, lib))
    else:
        raise FrontendError(f"{e.where}: <{kind}> is not mirrored by graphsim (it has arg, let, node, executable, "
                            "include, group, push_ros_namespace, timer, log, set_parameter, set_env, unset_env and "
                            "append_env)")
    e.done()
    if condition is not None:
        action.condition = condition
    return action


def _envs(e: Entity, sub: Callable[[Any], Any]) -> dict[Any, Any] | None:
    """An <executable>'s or <node>'s <env name= value=/> children: its additional_env."""
    envs = {}
    for child in [c for c in e.children if c.type == "env"]:
        envs[tuple(sub(child.need("name")))] = sub(child.need("value"))
        child.done()
    e.children = [c for c in e.children if c.type != "env"]
    return envs or None


def _value(value: Any, sub: Callable[[Any], Any], lib: Any) -> Any:
    """A parameter's value: YAML's scalars as they are, text as rcl reads `-p name:=value` (YAML)."""
    if not isinstance(value, str):
        if isinstance(value, dict) or (isinstance(value, list) and any(isinstance(v, (list, dict)) for v in value)):
            raise FrontendError("a parameter's value is a number, a string, a boolean or a flat list of one of them, "
                                f"not {type(value).__name__}s within {type(value).__name__}s")
        return value
    parts = sub(value)
    if all(isinstance(p, str) for p in parts):
        return lib.TextSubstitution(text="".join(parts))  # text, not a list of texts
    return parts


def _node(e: Entity, lib: Any, sub: Callable[[Any], Any]) -> Any:
    def params(entities: list[Entity]) -> dict[Any, Any]:
        out: dict[Any, Any] = {}
        for p in entities:
            name = p.need("name")
            nested = [c for c in p.children if c.type == "param"]
            out[name] = params(nested) if nested else _value(p.need("value"), sub, lib)
            p.done()
        return out

    parameters: list[Any] = []
    named = []
    remaps = []
    additional_env = _envs(e, sub)
    for child in e.children:
        if child.type == "param" and "from" in child.attrs:
            path = sub(child.take("from"))
            allow = child.take("allow_substs")
            parameters.append(lib.ParameterFile(path, allow_substs=sub(_truth(allow))) if allow is not None else path)
            child.done()
        elif child.type == "param":
            named.append(child)
        elif child.type == "remap":
            remaps.append((sub(child.need("from")), sub(child.need("to"))))
            child.done()
        else:
            raise FrontendError(f"{child.where}: <{child.type}> inside <node> is not mirrored by graphsim (it has "
                                "param, remap and env)")
    if named:
        parameters.append(params(named))
    args = e.take("args")
    ros_args = e.take("ros_args")
    respawn = e.take("respawn", False)
    return lib.Node(package=sub(e.need("pkg")), executable=sub(e.need("exec")), name=sub(e.take("name")),
                    namespace=sub(e.take("namespace")), parameters=parameters, remappings=remaps,
                    arguments=split_command(sub(str(args))) if args is not None else [],
                    ros_arguments=split_command(sub(str(ros_args))) if ros_args is not None else [],
                    respawn=sub(str(respawn).lower()), respawn_delay=sub(e.take("respawn_delay")),
                    output=e.take("output"), exec_name=sub(e.take("exec_name")), additional_env=additional_env)

