"""Layer 2: ROS 2 names: validation, expansion and remapping (ROS2-BEHAVIOUR H8).

    >>> expand_topic_name("ping", "node", "/ns")
    '/ns/ping'
    >>> expand_topic_name("~/ping", "node", "/ns")
    '/ns/node/ping'
    >>> expand_topic_name("/ping", "node", "/ns")
    '/ping'
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from graphsim.errors import (
    InvalidNameError,
    InvalidNamespaceError,
    InvalidNodeNameError,
    InvalidServiceNameError,
    InvalidTopicNameError,
)
from graphsim.kernel import InvalidArgumentError, InvalidArgumentTypeError

# rmw's limits (rmw/validate_node_name.h, validate_full_topic_name.h, validate_namespace.h): a fully
# qualified topic or service name leaves room for the DDS prefixes and suffixes rmw adds.
NODE_NAME_MAX_LENGTH = 255
TOPIC_NAME_MAX_LENGTH = 255 - 8
NAMESPACE_MAX_LENGTH = TOPIC_NAME_MAX_LENGTH - 2


def _too_long(what: str, name: str, limit: int) -> None:
    if len(name) > limit:
        raise _error(what)(what, name, limit, f"is {len(name)} characters long; rmw allows at most {limit}")


def _error(what: str) -> type[InvalidNameError]:
    if what.startswith("node"):
        return InvalidNodeNameError
    if what.startswith("namespace"):
        return InvalidNamespaceError
    if what.startswith("service"):
        return InvalidServiceNameError
    if what.startswith("topic") or what.startswith("remapping"):
        return InvalidTopicNameError
    return InvalidNameError


def _token_error(token: str, start: int) -> tuple[int, str] | None:
    if not token:
        return start, "must not contain an empty token (no '//' and no trailing '/')"
    if token[0].isdigit():
        return start, f"token {token!r} must not start with a digit"
    for i, ch in enumerate(token):
        if not (ch.isascii() and (ch.isalnum() or ch == "_")):
            return start + i, f"character {ch!r} is not allowed (use letters, digits and '_')"
    return None


def validate_node_name(name: str) -> str:
    if not isinstance(name, str):
        raise InvalidArgumentTypeError(f"node name must be a str, got {type(name).__name__} {name!r}")
    if not name:
        raise InvalidNodeNameError("node name", name, 0, "must not be empty")
    err = _token_error(name, 0)
    if err:
        raise InvalidNodeNameError("node name", name, *err)
    _too_long("node name", name, NODE_NAME_MAX_LENGTH)
    return name


def validate_namespace(namespace: str) -> str:
    """Return the absolute form ('' and '/' mean the root)."""
    if not isinstance(namespace, str):
        raise InvalidArgumentTypeError(f"namespace must be a str, got {type(namespace).__name__} {namespace!r}")
    if namespace in ("", "/"):
        return "/"
    ns = namespace if namespace.startswith("/") else "/" + namespace
    offset = 0 if namespace.startswith("/") else -1
    _validate_tokens("namespace", ns, 1, offset, namespace)
    _too_long("namespace", ns, NAMESPACE_MAX_LENGTH)
    return ns


def _validate_tokens(what: str, name: str, start: int, offset: int, shown: str) -> None:
    pos = start
    for token in name[start:].split("/"):
        err = _token_error(token, pos)
        if err:
            raise _error(what)(what, shown, max(0, err[0] + offset), err[1])
        pos += len(token) + 1


def validate_topic_name(name: str, *, what: str = "topic name") -> None:
    """Validate a relative, absolute or private (~) topic or service name."""
    if not isinstance(name, str):
        raise InvalidArgumentTypeError(f"{what} must be a str, got {type(name).__name__} {name!r}")
    if not name:
        raise _error(what)(what, name, 0, "must not be empty")
    if name.startswith("~"):
        if name == "~":
            return
        if name[1] != "/":
            raise _error(what)(what, name, 1, "'~' must be followed by '/'")
        _validate_tokens(what, name, 2, 0, name)
    elif name.startswith("/"):
        if name == "/":
            raise _error(what)(what, name, 0, "must name something below '/'")
        _validate_tokens(what, name, 1, 0, name)
    else:
        _validate_tokens(what, name, 0, 0, name)


def expand_topic_name(name: str, node_name: str, namespace: str, *, what: str = "topic name") -> str:
    """The fully qualified form of `name` for a node `node_name` in `namespace`."""
    validate_topic_name(name, what=what)
    ns = "" if namespace in ("", "/") else namespace
    if name.startswith("/"):
        full = name
    elif name.startswith("~"):
        full = f"{ns}/{node_name}{name[1:]}"
    else:
        full = f"{ns}/{name}"
    _too_long(what, full, TOPIC_NAME_MAX_LENGTH)
    return full


def fully_qualified_node_name(name: str, namespace: str) -> str:
    return f"/{name}" if namespace in ("", "/") else f"{namespace}/{name}"


class Remapping:
    """Remap rules `from:=to`; the first rule that matches wins (H8)."""

    __slots__ = ("_rules",)

    def __init__(self, rules: Iterable[tuple[str, str]] | Sequence[str] = ()) -> None:
        parsed: list[tuple[str, str]] = []
        for rule in rules:
            if isinstance(rule, str):
                if ":=" not in rule:
                    raise InvalidArgumentError(f"remapping {rule!r} must have the form 'from:=to'")
                src, dst = rule.split(":=", 1)
            else:
                src, dst = rule
            parsed.append((src, dst))
        self._rules = tuple(parsed)

    def __bool__(self) -> bool:
        return bool(self._rules)

    def apply(self, fqn: str, node_name: str, namespace: str) -> str:
        for src, dst in self._rules:
            if expand_topic_name(src, node_name, namespace, what="remapping source") == fqn:
                return expand_topic_name(dst, node_name, namespace, what="remapping target")
        return fqn
