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
from graphsim.kernel_errors import InvalidArgumentError, InvalidArgumentTypeError

# rmw's limits (rmw/validate_node_name.h, validate_full_topic_name.h, validate_namespace.h): a fully
# qualified topic or service name leaves room for the DDS prefixes and suffixes rmw adds.
NODE_NAME_MAX_LENGTH = 255
TOPIC_NAME_MAX_LENGTH = 255 - 8
NAMESPACE_MAX_LENGTH = TOPIC_NAME_MAX_LENGTH - 2

# What every rclpy node publishes for ROS's own tools, not the user's graph: views of a graph leave them out.
INFRASTRUCTURE_TOPICS = ("/rosout", "/parameter_events")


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


def _kind(what: str) -> str:
    """rcl's word for the name in its messages: 'topic name', 'service name', 'node name', 'namespace'."""
    return "service name" if what.startswith("service") else "topic name" if "name" not in what else what


def validate_node_name(name: str) -> str:
    """rmw's node name rules (rmw_validate_node_name), with its words."""
    if not isinstance(name, str):
        raise InvalidArgumentTypeError(f"node name must be a str, got {type(name).__name__} {name!r}")
    if not name:
        raise InvalidNodeNameError("node name", name, 0, "node name must not be empty string")
    for i, ch in enumerate(name):
        if not (ch.isascii() and (ch.isalnum() or ch == "_")):
            raise InvalidNodeNameError("node name", name, i,
                                       "node name must not contain characters other than alphanumerics or '_'")
    if name[0].isdigit():
        raise InvalidNodeNameError("node name", name, 0, "node name must not start with a number")
    _too_long("node name", name, NODE_NAME_MAX_LENGTH)
    return name


def check_namespace(namespace: str) -> None:
    """rmw's rules for an absolute namespace (rmw_validate_namespace), with its words."""
    if not isinstance(namespace, str):
        raise InvalidArgumentTypeError(f"namespace must be a str, got {type(namespace).__name__} {namespace!r}")
    problem = _absolute_problem(namespace, "namespace")
    if problem:
        raise InvalidNamespaceError("namespace", namespace, *problem)
    _too_long("namespace", namespace, NAMESPACE_MAX_LENGTH)


def validate_namespace(namespace: str) -> str:
    """A node's namespace in its absolute form: '' means the root, and a relative one is made absolute
    (as rcl_node_init does); then rmw's rules."""
    if not isinstance(namespace, str):
        raise InvalidArgumentTypeError(f"namespace must be a str, got {type(namespace).__name__} {namespace!r}")
    ns = "/" if namespace == "" else namespace if namespace.startswith("/") else "/" + namespace
    offset = 0 if namespace.startswith("/") else -1
    problem = _absolute_problem(ns, "namespace")
    if problem:
        raise InvalidNamespaceError("namespace", namespace, max(0, problem[0] + offset), problem[1])
    _too_long("namespace", ns, NAMESPACE_MAX_LENGTH)
    return ns


def _absolute_problem(name: str, kind: str) -> tuple[int, str] | None:
    """rmw's rules for a fully qualified name (topic, service) or a namespace: (index, message) or None."""
    if not name:
        return 0, f"{kind} must not be empty"
    if name[0] != "/":
        return 0, f"{kind} must be absolute, it must lead with a '/'"
    if len(name) > 1 and name.endswith("/"):
        return len(name) - 1, (f"{kind} must not end with a '/', unless only a '/'" if kind == "namespace"
                               else f"{kind} must not end with a '/'")
    for i, ch in enumerate(name):
        if not (ch.isascii() and (ch.isalnum() or ch in "_/")):
            return i, f"{kind} must not contain characters other than alphanumerics, '_', or '/'"
    for i in range(len(name) - 1):
        if name[i] == "/" and name[i + 1] == "/":
            return i + 1, f"{kind} must not contain repeated '/'"
        if name[i] == "/" and name[i + 1].isdigit():
            return i + 1, f"{kind} must not have a token that starts with a number"
    if kind != "namespace" and name == "/":
        return 0, f"{kind} must name something below '/'"
    return None


def _relative_problem(name: str, kind: str) -> tuple[int, str] | None:
    """rcl's rules for a topic or service name as written (rcl_validate_topic_name): relative, absolute or
    private (~), with {node}, {ns} and {namespace} substitutions."""
    if not name:
        return 0, f"{kind} must not be empty string"
    if name.endswith("/"):
        return len(name) - 1, f"{kind} must not end with a forward slash"
    open_at = -1
    for i, ch in enumerate(name):
        if ch == "{":
            if open_at >= 0:
                return i, f"{kind} must not have unmatched (unbalanced) curly braces '{{}}'"
            open_at = i
        elif ch == "}":
            if open_at < 0:
                return i, f"{kind} must not have unmatched (unbalanced) curly braces '{{}}'"
            inner = name[open_at + 1:i]
            for j, c in enumerate(inner):
                if not (c.isascii() and (c.isalnum() or c == "_")):
                    return (open_at + 1 + j,
                            "substitution name must not contain characters other than alphanumerics or '_'")
            if inner[:1].isdigit():
                return open_at + 1, "substitution name must not start with a number"
            open_at = -1
        elif open_at >= 0:
            continue
        elif ch == "~":
            if i != 0:
                return i, f"{kind} must not have tilde '~' unless it is the first character"
        elif not (ch.isascii() and (ch.isalnum() or ch in "_/")):
            return i, f"{kind} must not contain characters other than alphanumerics, '_', '~', '{{', or '}}'"
    if open_at >= 0:
        return open_at, f"{kind} must not have unmatched (unbalanced) curly braces '{{}}'"
    if name[0].isdigit():
        return 0, f"{kind} token must not start with a number"
    for i in range(len(name) - 1):
        if name[i] == "/" and name[i + 1].isdigit():
            return i + 1, f"{kind} token must not start with a number"
    if name[0] == "~" and len(name) > 1 and name[1] != "/":
        return 1, f"{kind} must not have a tilde '~' that is not followed by a forward slash '/'"
    return None


def validate_topic_name(name: str, *, what: str = "topic name") -> None:
    """Validate a relative, absolute or private (~) topic or service name as rcl does."""
    if not isinstance(name, str):
        raise InvalidArgumentTypeError(f"{what} must be a str, got {type(name).__name__} {name!r}")
    problem = _relative_problem(name, _kind(what))
    if problem:
        raise _error(what)(what, name, *problem)


def validate_full_topic_name(name: str, *, what: str = "topic name") -> None:
    """Validate a fully qualified topic or service name as rmw does."""
    if not isinstance(name, str):
        raise InvalidArgumentTypeError(f"{what} must be a str, got {type(name).__name__} {name!r}")
    problem = _absolute_problem(name, _kind(what))
    if problem:
        raise _error(what)(what, name, *problem)
    _too_long(what, name, TOPIC_NAME_MAX_LENGTH)


_SUBSTITUTIONS = ("node", "ns", "namespace")


def expand_topic_name(name: str, node_name: str, namespace: str, *, what: str = "topic name") -> str:
    """The fully qualified form of `name` for a node `node_name` in `namespace` (rcl_expand_topic_name):
    `~` is the node's own name, {node}, {ns} and {namespace} are substituted; the result must be a valid
    fully qualified name."""
    validate_topic_name(name, what=what)
    ns = "" if namespace in ("", "/") else namespace
    full = name
    if "{" in full:
        for key in _SUBSTITUTIONS:
            full = full.replace("{" + key + "}", node_name if key == "node" else ns)
        if "{" in full:
            at = full.index("{")
            raise _error(what)(what, name, at, f"unknown substitution {full[at:full.index('}', at) + 1]!r}; "
                                               "rcl knows {node}, {ns} and {namespace}")
    if full.startswith("~"):
        full = f"{ns}/{node_name}{full[1:]}"
    elif not full.startswith("/"):
        full = f"{ns}/{full}"
    validate_full_topic_name(full, what=what)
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
