"""Layer 2: message, service and action types from ROS interface text (.msg/.srv/.action).

    >>> Pt = define_from_text("demo/msg/Pt", "float64 x\\nfloat64 y 2.5  # with a default\\nint32 ORIGIN=0")
    >>> Pt(), Pt.ORIGIN
    (demo.msg.Pt(x=0.0, y=2.5), 0)
"""

from __future__ import annotations

import ast
import re
from typing import Any

from graphsim.msgs import (
    ActionType,
    Message,
    ServiceType,
    define_action,
    define_message,
    define_service,
    lookup_type,
    set_defaults,
)

_PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32", "uint32",
               "int64", "uint64", "string", "wstring"}
_LINE = re.compile(r"^(?P<type>[A-Za-z_][\w/]*(?:<=\d+)?(?:\[[^\]]*\])?)\s+(?P<name>[A-Za-z_]\w*)"
                   r"(?:\s*=\s*(?P<const>.+)|\s+(?P<default>.+))?$")


_BOUNDED_STRING = re.compile(r"w?string<=\d+")


class InterfaceSyntaxError(ValueError):
    pass


def _field_type(ros: str, package: str) -> str:
    base, _, array = ros.partition("[")
    if array:
        base = re.sub(r"<=\d+$", "", base)  # in arrays, bounded strings are strings here
    elif _BOUNDED_STRING.fullmatch(base):
        return base  # a bounded string: its length is checked
    if base not in _PRIMITIVES:
        if base == "Header":
            base = "std_msgs/msg/Header"
        elif "/" not in base:
            base = f"{package}/msg/{base}"
        elif base.count("/") == 1:
            base = base.replace("/", "/msg/")
    if not array:
        return base
    inside = array.rstrip("]")
    if inside == "":
        return f"sequence<{base}>"
    if inside.startswith("<="):
        return f"sequence<{base}, {inside[2:]}>"
    return f"{base}[{inside}]"


_BOOL_WORD = re.compile(r"(?<![\w'\"])(true|false)(?![\w'\"])", re.IGNORECASE)


def _value(text: str) -> Any:
    """A default or constant's value as .msg files write them: Python-like literals, and bools spelled
    true/false (also inside arrays, `[false, true]`, as rosidl accepts them). Only literals are read."""
    text = text.strip()
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        low = text.lower()
        if low in ("true", "false"):
            return low == "true"
        if text.startswith("["):
            try:
                return ast.literal_eval(_BOOL_WORD.sub(lambda m: m.group(1).capitalize(), text))
            except (ValueError, SyntaxError):
                pass
        return text


def _as_field(ftype: str, value: Any) -> Any:
    """A written value as the field holds it: a byte's number as one byte (rclpy's DiagnosticStatus.OK is
    b'\\x00')."""
    if ftype == "byte" and isinstance(value, int) and not isinstance(value, bool) and 0 <= value <= 255:
        return bytes([value])
    return value


def parse_fields(text: str, package: str) -> tuple[dict[str, str], dict[str, Any], dict[str, Any]]:
    """(fields name -> type, defaults, constants) of one .msg body."""
    fields: dict[str, str] = {}
    defaults: dict[str, Any] = {}
    constants: dict[str, Any] = {}
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip() if not re.search(r"""["'].*#.*["']""", raw) else raw.strip()
        if not line:
            continue
        m = _LINE.match(line)
        if m is None:
            raise InterfaceSyntaxError(f"line {number}: cannot read {raw.strip()!r}; expected 'TYPE NAME [DEFAULT]' "
                                       "or 'TYPE NAME=VALUE'")
        ftype = _field_type(m["type"], package)
        inner = re.sub(r"^sequence<(.+?)(?:, ?\d+)?>$|\[\d+\]$", r"\1", ftype)
        if inner not in _PRIMITIVES and not _BOUNDED_STRING.fullmatch(inner):
            try:
                lookup_type(inner)
            except LookupError:
                raise InterfaceSyntaxError(
                    f"line {number}: unknown type {m['type']!r} (read as {inner}); define it first, or spell it "
                    "pkg/Type") from None
        if m["const"] is not None:
            constants[m["name"]] = _as_field(ftype, _value(m["const"]))
            continue
        fields[m["name"]] = ftype
        if m["default"] is not None:
            defaults[m["name"]] = _as_field(ftype, _value(m["default"]))
    return fields, defaults, constants


def define_from_text(type_name: str, text: str) -> type[Message]:
    fields, defaults, constants = parse_fields(text, type_name.split("/")[0])
    return define_message(type_name, fields, defaults=defaults, constants=constants)


def _parts(text: str, n: int, what: str) -> list[str]:
    parts = re.split(r"^---\s*$", text, flags=re.M)
    if len(parts) != n:
        raise InterfaceSyntaxError(f"a {what} has {n} parts separated by '---' lines, this one has {len(parts)}")
    return parts


def define_service_from_text(type_name: str, text: str) -> type[ServiceType]:
    pkg = type_name.split("/")[0]
    req, res = (parse_fields(p, pkg) for p in _parts(text, 2, ".srv"))
    srv = define_service(type_name, req[0], res[0], request_constants=req[2], response_constants=res[2])
    for cls, spec in ((srv.Request, req), (srv.Response, res)):
        set_defaults(cls, spec[1])
    return srv


def define_action_from_text(type_name: str, text: str) -> type[ActionType]:
    pkg = type_name.split("/")[0]
    goal, result, feedback = (parse_fields(p, pkg) for p in _parts(text, 3, ".action"))
    action = define_action(type_name, goal[0], result[0], feedback[0])
    for cls, spec in ((action.Goal, goal), (action.Result, result), (action.Feedback, feedback)):
        set_defaults(cls, spec[1])
        for k, v in spec[2].items():
            setattr(cls, k, v)
    return action


def define_package(package: str, *, msg: dict[str, str] | None = None, srv: dict[str, str] | None = None,
                   action: dict[str, str] | None = None) -> dict[str, Any]:
    """Define a whole interface package from text: name -> type for `pkg.msg`, `pkg.srv`, `pkg.action`.

    Messages are defined first, in the order given, so services and actions may use them.
    """
    made: dict[str, Any] = {}
    for name, text in (msg or {}).items():
        made[f"msg/{name}"] = define_from_text(f"{package}/msg/{name}", text)
    for name, text in (srv or {}).items():
        made[f"srv/{name}"] = define_service_from_text(f"{package}/srv/{name}", text)
    for name, text in (action or {}).items():
        made[f"action/{name}"] = define_action_from_text(f"{package}/action/{name}", text)
    return made
