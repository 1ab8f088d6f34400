"""Layer 7: `graphsim ros2 SOURCE ...`: ros2cli's introspection verbs over a simulated graph, in its formats
(ROS2-BEHAVIOUR H1-H7): node list/info, topic list/info, service list/type, action list/info, interface show.

SOURCE is a scenario (run to --at, or to its end) or a trace (`--at`: the graph at that instant). Hidden
names (a token starting with `_`, e.g. an action's `/_action/` topics) are left out unless asked for, as
ros2cli does.
"""

from __future__ import annotations

import re
from typing import Any

from graphsim.errors import GraphsimError


def _hidden(name: str) -> bool:
    return any(token.startswith("_") for token in name.split("/") if token)


def _vertices(g: Any, kind: str, include_hidden: bool) -> list[str]:
    return sorted(n for n, d in g.nodes(data=True) if d["kind"] == kind and (include_hidden or not _hidden(n)))


def _split(fqn: str) -> tuple[str, str]:
    ns, _, name = fqn.rpartition("/")
    return name, ns or "/"


def node_list(g: Any, include_hidden: bool = False) -> list[str]:
    return _vertices(g, "node", include_hidden)


def topic_list(g: Any, show_types: bool = False, include_hidden: bool = False) -> list[str]:
    return [f"{n} [{g.nodes[n]['type']}]" if show_types else n for n in _vertices(g, "topic", include_hidden)]


def service_list(g: Any, show_types: bool = False, include_hidden: bool = False) -> list[str]:
    return [f"{n} [{g.nodes[n]['type']}]" if show_types else n for n in _vertices(g, "service", include_hidden)]


def action_list(g: Any, show_types: bool = False) -> list[str]:
    return [f"{n} [{g.nodes[n]['type']}]" if show_types else n for n in _vertices(g, "action", True)]


def _require(g: Any, name: str, kind: str) -> None:
    if name not in g or g.nodes[name]["kind"] != kind:
        known = ", ".join(_vertices(g, kind, True)) or "none"
        raise GraphsimError(f"unknown {kind} {name!r}; the {kind}s are: {known}")


def _qos_lines(text: str) -> list[str]:
    words = text.split()
    depth = re.match(r"KEEP_LAST\((\d+)\)", words[0]) if words else None
    history = f"KEEP_LAST ({depth.group(1)})" if depth else (words[0] if words else "UNKNOWN")
    extra = dict(w.split("=", 1) for w in words[3:] if "=" in w)
    return ["QoS profile:", f"  Reliability: {words[1] if len(words) > 1 else 'UNKNOWN'}",
            f"  History (Depth): {history}", f"  Durability: {words[2] if len(words) > 2 else 'UNKNOWN'}",
            f"  Lifespan: {extra.get('lifespan', 'Infinite')}", f"  Deadline: {extra.get('deadline', 'Infinite')}",
            "  Liveliness: AUTOMATIC", "  Liveliness lease duration: Infinite"]


def topic_info(g: Any, topic: str, verbose: bool = False) -> list[str]:
    _require(g, topic, "topic")
    pubs = [(a, e) for a, _, e in g.in_edges(topic, data=True)]
    subs = [(b, e) for _, b, e in g.out_edges(topic, data=True)]
    out = [f"Type: {g.nodes[topic]['type']}"]
    if not verbose:
        return [*out, f"Publisher count: {len(pubs)}", f"Subscription count: {len(subs)}"]
    for title, ends, role in (("Publisher", pubs, "PUBLISHER"), ("Subscription", subs, "SUBSCRIPTION")):
        out += ["", f"{title} count: {len(ends)}"]
        for node, e in ends:
            name, ns = _split(node)
            out += ["", f"Node name: {name}", f"Node namespace: {ns}", f"Topic type: {e.get('type', '?')}",
                    f"Endpoint type: {role}", *_qos_lines(e.get("qos", ""))]
    return out


def node_info(g: Any, node: str, include_hidden: bool = False) -> list[str]:
    _require(g, node, "node")

    def ends(kind: str, outgoing: bool) -> list[str]:
        edges = g.out_edges(node, data=True) if outgoing else g.in_edges(node, data=True)
        names = sorted({(b if outgoing else a) for a, b, e in edges if e["kind"] == kind})
        return [f"    {n}: {g.nodes[n]['type']}" for n in names if include_hidden or not _hidden(n)]

    out = [node]
    for title, kind, outgoing in (("Subscribers", "subscription", False), ("Publishers", "publisher", True),
                                  ("Service Servers", "server", False), ("Service Clients", "client", True),
                                  ("Action Servers", "action_server", False),
                                  ("Action Clients", "action_client", True)):
        out.append(f"  {title}:")
        out += ends(kind, outgoing)
    return out


def service_type(g: Any, service: str) -> list[str]:
    _require(g, service, "service")
    return [g.nodes[service]["type"]]


def action_info(g: Any, action: str, show_types: bool = False) -> list[str]:
    _require(g, action, "action")
    clients = sorted(a for a, _, e in g.in_edges(action, data=True))
    servers = sorted(b for _, b, e in g.out_edges(action, data=True))
    kind = f" [{g.nodes[action]['type']}]" if show_types else ""
    return [f"Action: {action}", f"Action clients: {len(clients)}", *(f"    {c}{kind}" for c in clients),
            f"Action servers: {len(servers)}", *(f"    {s}{kind}" for s in servers)]


def action_type(g: Any, action: str) -> list[str] | None:
    """ros2 action type: the action's type; None (nothing printed, exit 1) for an unknown action."""
    if action not in g or g.nodes[action]["kind"] != "action":
        return None
    return [g.nodes[action]["type"]]


def interface_show(type_name: str) -> list[str]:
    """A message, service or action type's definition, as ros2 interface show prints it: each field as its
    interface file writes it (a type of the same package by its short name), and under a field of a message
    type that type's fields, one tab deeper, all the way down. (graphsim keeps no comments to show.)"""
    from graphsim.msgs import _REGISTRY, import_package_of

    import_package_of(type_name)
    if type_name in _REGISTRY:
        return _definition_lines(_REGISTRY[type_name], 0)
    parts = {"srv": ("_Request", "_Response"), "action": ("_Goal", "_Result", "_Feedback")}
    kind = type_name.split("/")[1] if type_name.count("/") == 2 else ""
    if kind in parts and all(f"{type_name}{p}" in _REGISTRY for p in parts[kind]):
        out: list[str] = []
        for i, part in enumerate(parts[kind]):
            if i:
                out.append("---")
            out += _definition_lines(_REGISTRY[f"{type_name}{part}"], 0)
        return out
    raise GraphsimError(f"unknown interface {type_name!r}; give it as pkg/msg/Name, pkg/srv/Name or pkg/action/Name")


def interfaces(packages: list[str] | None = None) -> dict[str, list[str]]:
    """Each interface package graphsim knows (its own, and those a program registered) -> its interfaces
    as 'msg/Name', 'srv/Name' and 'action/Name', messages first; only `packages` if given (LookupError,
    in rosidl_runtime_py's words, for one it does not know)."""
    import importlib

    from graphsim.compat import _USER, INTERFACES

    modules: dict[str, list[Any]] = {}
    for ros_module, ours in INTERFACES.items():
        modules.setdefault(ros_module.split(".")[0], []).append(ours)
    for ros_module, module in _USER.items():
        modules.setdefault(ros_module.split(".")[0], []).append(module)
    for package in packages or ():
        if package not in modules:
            raise LookupError(f"Unknown package '{package}'")
    found: dict[str, list[str]] = {}
    for package in sorted(packages or modules):
        names: set[str] = set()
        for module in modules[package]:
            loaded = importlib.import_module(module) if isinstance(module, str) else module
            for value in vars(loaded).values():
                name = getattr(value, "_type", None)
                if isinstance(name, str) and name.startswith(package + "/") and name.count("/") == 2:
                    names.add(name.split("/", 1)[1])
        kinds = ("msg", "srv", "action")
        found[package] = sorted(names, key=lambda n: (kinds.index(n.split("/")[0]), n))
    return found


def interface_proto(type_name: str) -> str:
    """ros2 interface proto's YAML: a default message of the type (a service's request, an action's goal)."""
    from graphsim.compat.rosidl_runtime_py import message_to_yaml
    from graphsim.msgs import _REGISTRY, import_package_of

    import_package_of(type_name)
    kind = type_name.split("/")[1] if type_name.count("/") == 2 else ""
    cls = _REGISTRY.get({"srv": f"{type_name}_Request", "action": f"{type_name}_Goal"}.get(kind, type_name))
    if cls is None:
        raise GraphsimError(f"unknown interface {type_name!r}; give it as pkg/msg/Name, pkg/srv/Name or "
                            "pkg/action/Name")
    return str(message_to_yaml(cls()))


def _definition_lines(cls: Any, depth: int) -> list[str]:
    from graphsim.msgs import _ARRAY, _SEQ, lookup_type

    indent = "\t" * depth
    lines = []
    for name in dir(cls):
        value = getattr(cls, name)
        if name.isupper() and isinstance(value, bytes) and len(value) == 1:
            lines.append(f"{indent}byte {name}={value[0]}")
        elif name.isupper() and isinstance(value, (int, float, str, bool)):
            lines.append(f"{indent}{type(value).__name__} {name}={value!r}")
    package = cls._type.split("/")[0]
    for field, ros in cls._fields_and_field_types.items():
        seq, arr = _SEQ.match(ros), _ARRAY.match(ros)
        inner = seq.group(1) if seq else arr.group(1) if arr else ros
        spelled = inner.replace("/msg/", "/")
        if spelled.startswith(package + "/"):
            spelled = spelled[len(package) + 1:]  # as the package's own file names it
        if seq:
            bound = ros[len("sequence<"):-1].partition(",")[2].strip()
            spelled += f"[<={bound}]" if bound else "[]"
        elif arr:
            spelled += ros[len(inner):]
        lines.append(f"{indent}{spelled} {field}")
        if "/" in inner:
            lines += _definition_lines(lookup_type(inner), depth + 1)
    return lines


def parameters_from_events(events: Any, at_ns: int | None = None) -> dict[str, dict[str, tuple[str, Any]]]:
    """Each node's parameters (name -> (type, value)) from a trace's `param` events, at `at_ns` if given."""
    nodes: dict[str, dict[str, tuple[str, Any]]] = {}
    for e in events:
        if at_ns is not None and e.get("t", 0) > at_ns:
            break
        if e.get("kind") == "create" and e.get("what") == "node":
            nodes.setdefault(e["node"], {})
        elif e.get("kind") == "param":
            name = e["entity"].split(":", 1)[1]
            if e.get("change") == "deleted":
                nodes.get(e["node"], {}).pop(name, None)
            else:
                nodes.setdefault(e["node"], {})[name] = (e.get("type", "NOT_SET"), e.get("value"))
    return nodes


def param_list(params: dict[str, dict[str, tuple[str, Any]]], node: str | None = None) -> list[str]:
    if node is not None:
        _require_node(params, node)
        return [f"  {name}" for name in sorted(params[node])]
    out = []
    for fqn in sorted(params):
        out.append(f"{fqn}:")
        out += [f"  {name}" for name in sorted(params[fqn])]
    return out


_TYPE_WORDS = {"BOOL": "Boolean", "INTEGER": "Integer", "DOUBLE": "Double", "STRING": "String",
               "BYTE_ARRAY": "Byte values", "BOOL_ARRAY": "Boolean values", "INTEGER_ARRAY": "Integer values",
               "DOUBLE_ARRAY": "Double values", "STRING_ARRAY": "String values"}


def param_get(params: dict[str, dict[str, tuple[str, Any]]], node: str, name: str) -> list[str]:
    """ros2 param get's words: 'Double value is: 2.5'."""
    _require_node(params, node)
    if name not in params[node]:
        return ["Parameter not set."]
    kind, value = params[node][name]
    if kind == "BOOL":
        value = "True" if value else "False"
    words = _TYPE_WORDS.get(kind)
    if words is None:
        return ["Parameter not set."]
    return [f"{words} {'value is' if not kind.endswith('ARRAY') else 'are'}: {value}"]


def param_dump(params: dict[str, dict[str, tuple[str, Any]]], node: str) -> list[str]:
    """The node's parameters as a parameter file (rcl's layout), loadable with --params-file."""
    import yaml

    _require_node(params, node)
    body = {node: {"ros__parameters": {name: value for name, (_, value) in sorted(params[node].items())}}}
    text: str = yaml.safe_dump(body, default_flow_style=False, sort_keys=False)
    return text.rstrip("\n").splitlines()


def _require_node(params: dict[str, Any], node: str) -> None:
    if node not in params:
        raise GraphsimError(f"unknown node {node!r}; the nodes are: {', '.join(sorted(params)) or 'none'}")


def topic_hz(events: Any, topic: str, window: int = 10_000) -> list[str]:
    """ros2 topic hz's figures over the topic's last `window` publishes, in simulated time."""
    import statistics
    from collections import deque

    times: deque[int] = deque(maxlen=window + 1)
    for e in events:
        if e.get("kind") == "publish" and e.get("entity") == f"pub:{topic}":
            times.append(e["t"])
    if len(times) < 2:
        return [f"no new messages on {topic}: fewer than two were published"]
    gaps = [(b - a) / 1e9 for a, b in zip(times, list(times)[1:], strict=False)]
    mean = statistics.fmean(gaps)
    std = statistics.pstdev(gaps)
    return [f"average rate: {1 / mean:.3f}" if mean else "average rate: inf",
            f"\tmin: {min(gaps):.3f}s max: {max(gaps):.3f}s std dev: {std:.5f}s window: {len(gaps)}"]


def _published(events: Any, topic: str) -> list[dict[str, Any]]:
    found = [e for e in events if e.get("kind") == "publish" and e.get("entity") == f"pub:{topic}"]
    if found and "msg" not in found[0]:
        raise GraphsimError("this trace has no message contents: record it with --trace-messages")
    return found


def topic_echo(events: Any, topic: str, once: bool = False, field: str | None = None) -> list[str]:
    """ros2 topic echo: each message as YAML, then '---'; `field` picks one (a.b.c)."""
    import yaml

    from graphsim.kernel_errors import NotFoundError
    from graphsim.msgs import lookup_type

    found = _published(events, topic)
    types = {e["entity"]: e.get("type") for e in events if e.get("kind") == "create"}
    try:
        msg_type: Any = lookup_type(types.get(f"pub:{topic}") or "")
    except NotFoundError:
        msg_type = None
    out = []
    for e in found:
        value = _in_field_order(e["msg"], msg_type)
        if field:
            for part in field.split("."):
                if not isinstance(value, dict) or part not in value:
                    raise GraphsimError(f"{topic}'s messages have no field {field!r}")
                value = value[part]
        text: str = yaml.safe_dump(value, default_flow_style=False, sort_keys=False)
        out += [*text.rstrip("\n").removesuffix("\n...").splitlines(), "---"]
        if once:
            break
    return out


def _in_field_order(value: Any, cls: Any) -> Any:
    """A traced message (keys sorted, as trace lines are) back in its type's field order."""
    if not isinstance(value, dict) or cls is None or not hasattr(cls, "_fields_and_field_types"):
        return value
    from graphsim.kernel_errors import NotFoundError
    from graphsim.msgs import element_type, lookup_type

    out = {}
    for name, ros in cls._fields_and_field_types.items():
        if name not in value:
            continue
        element = element_type(ros)
        type_name = element or ros
        inner = None
        if "/" in type_name:
            try:
                inner = lookup_type(type_name if type_name.count("/") == 2 else type_name.replace("/", "/msg/", 1))
            except NotFoundError:
                inner = None
        if element is not None and isinstance(value[name], list):  # an array of messages: each item in its own order
            out[name] = [_in_field_order(item, inner) for item in value[name]]
        else:
            out[name] = _in_field_order(value[name], inner)
    return out


def _size(n: float) -> str:
    for unit, scale in (("MB", 1e6), ("KB", 1e3)):
        if n >= scale:
            return f"{n / scale:.2f} {unit}"
    return f"{n:.0f} B"


def topic_bw(events: Any, topic: str) -> list[str]:
    """ros2 topic bw: bytes per second over the run, and the message sizes (their CDR encoding)."""
    found = _published(events, topic)
    if len(found) < 2:
        return [f"no new messages on {topic}: fewer than two were published"]
    sizes = [e["size"] for e in found]
    span = (found[-1]["t"] - found[0]["t"]) / 1e9
    return [f"{_size(sum(sizes[1:]) / span)}/s from {len(sizes)} messages",
            f"\tMessage size mean: {_size(sum(sizes) / len(sizes))} min: {_size(min(sizes))} "
            f"max: {_size(max(sizes))}"]


def topic_delay(events: Any, topic: str) -> list[str]:
    """ros2 topic delay: from each message's header.stamp to its first delivery, in simulated time."""
    import statistics

    stamps: dict[tuple[int, int], int] = {}
    delays: list[float] = []
    for e in events:
        if e.get("kind") == "publish" and e.get("entity") == f"pub:{topic}":
            stamp = (e.get("msg") or {}).get("header", {}).get("stamp")
            if stamp is None:
                raise GraphsimError(f"{topic}'s messages have no header.stamp (or the trace no messages: "
                                    "--trace-messages)")
            stamps[(e["pub"], e["n"])] = stamp["sec"] * 1_000_000_000 + stamp["nanosec"]
        elif e.get("kind") == "deliver" and e.get("entity") == f"sub:{topic}":
            sent = stamps.pop((e["pub"], e["n"]), None)
            if sent is not None:
                delays.append((e["t"] - sent) / 1e9)
    if not delays:
        return [f"no message on {topic} was delivered"]
    return [f"average delay: {statistics.fmean(delays):.3f}",
            f"\tmin: {min(delays):.3f}s max: {max(delays):.3f}s std dev: {statistics.pstdev(delays):.5f}s "
            f"window: {len(delays)}"]
