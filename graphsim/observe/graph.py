"""Layer 6: the computational graph as ROS users see it, as networkx, and as text, DOT, Mermaid, JSON or a
drawing (PNG/SVG through matplotlib, the `plot` extra).

Vertices are ROS nodes, topics, services and actions; edges are endpoints: publisher (node -> topic),
subscription (topic -> node), client (node -> service), server (service -> node), action client
(node -> action) and action server (action -> node). An action's hidden services and topics
(`<action>/_action/...`) are folded into the action, and every rclpy node's /rosout, /parameter_events and
parameter services are left out, unless `expand=True`. A graph comes from a World (a
scenario, a launch) or from a trace's `create` events (any trace `graphsim run` or `launch` wrote).
networkx and matplotlib are imported inside the functions so that `import graphsim` stays fast.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

from graphsim.kernel_errors import GraphsimError, InvalidArgumentError
from graphsim.names import INFRASTRUCTURE_TOPICS
from graphsim.transport.actions import ActionServer

if TYPE_CHECKING:
    import networkx as nx

    from graphsim.world import World

FORMATS = ("text", "dot", "mermaid", "json", "png", "svg")
_HIDDEN = "/_action/"
# What every rclpy node has for ROS's own tools: left out, as rqt_graph leaves it out, unless expand=True.
_PARAMETER_SERVICES = ("/describe_parameters", "/get_parameters", "/get_parameter_types", "/list_parameters",
                       "/set_parameters", "/set_parameters_atomically")
# endpoint kind -> (which end is the ROS node, the vertex kind on the other end)
_EDGES = {"publisher": ("from", "topic"), "subscription": ("to", "topic"), "client": ("from", "service"),
          "server": ("to", "service"), "action_client": ("from", "action"), "action_server": ("to", "action")}


class _Builder:
    def __init__(self, expand: bool) -> None:
        import networkx as nx

        self.g = nx.MultiDiGraph()
        self.expand = expand

    def node(self, fqn: str, **data: Any) -> None:
        self.g.add_node(fqn, kind="node", **data)

    def endpoint(self, kind: str, node: str, name: str, type_name: str, **data: Any) -> None:
        if not self.expand and (_HIDDEN in name or name in INFRASTRUCTURE_TOPICS
                                or name.endswith(_PARAMETER_SERVICES)):
            return  # folded into its action, or ROS's own plumbing
        side, vertex = _EDGES[kind]
        if name not in self.g:
            self.g.add_node(name, kind=vertex, type=type_name)
        a, b = (node, name) if side == "from" else (name, node)
        self.g.add_edge(a, b, kind=kind, **data)


def to_networkx(world: World, *, expand: bool = False, domain: int | None = None) -> nx.MultiDiGraph:
    """The World's graph (with `domain`, only that ROS domain's nodes and endpoints, as a node in it sees the
    graph); a subscription edge says how many publishers it is connected to and how many it is not
    (incompatible QoS or type)."""
    def seen(owner: Any) -> bool:
        return domain is None or owner.domain_id == domain

    b = _Builder(expand)
    for node in world.nodes:
        if not node.gone and seen(node):  # a crashed node is dropped by discovery after its participant lease
            b.node(node.fqn, crashed=node.crashed)
    for name, topic in world.topics.topics.items():
        for pub in topic.publishers:
            if seen(pub.owner):
                b.endpoint("publisher", pub.owner.fqn, name, topic.type_name, qos=pub.qos_profile.short(),
                           matched=pub.get_subscription_count(), type=pub.type_name)
        for sub in topic.subscriptions:
            if seen(sub.owner):
                unmatched = sum(1 for p in topic.publishers for s, _ in p.incompatible_readers if s is sub)
                b.endpoint("subscription", sub.owner.fqn, name, topic.type_name, qos=sub.qos_profile.short(),
                           matched=sub.get_publisher_count(), unmatched=unmatched, type=sub.type_name)
    for name, channel in world.services.requests.topics.items():
        for client in channel.publishers:
            if seen(client.owner):
                b.endpoint("client", client.owner.fqn, name, channel.type_name)
        for server in channel.subscriptions:
            if seen(server.owner):
                b.endpoint("server", server.owner.fqn, name, channel.type_name)
    for node in world.nodes:
        if not seen(node):
            continue
        for waitable in node.actions:
            kind = "action_server" if isinstance(waitable, ActionServer) else "action_client"
            b.endpoint(kind, node.fqn, waitable.action_name, _type_name(waitable.action_type))
    return b.g


def from_trace_events(events: Iterable[dict[str, Any]], *, expand: bool = False,
                      at_ns: int | None = None) -> nx.MultiDiGraph:
    """The graph a trace records: everything its `create` events made (a launch destroys it all at the end),
    or, with `at_ns`, what existed at that instant (created by then, not yet destroyed)."""
    b = _Builder(expand)
    alive: dict[tuple[str, str], dict[str, Any]] = {}
    for e in events:
        if at_ns is not None and e.get("t", 0) > at_ns:
            break
        if e.get("kind") == "create":
            alive[(e["node"], e["entity"])] = e
        elif e.get("kind") == "destroy" and at_ns is not None:
            alive.pop((e["node"], e["entity"]), None)
            if e.get("entity") == "node":
                alive = {k: v for k, v in alive.items() if k[0] != e["node"]}
    for (node, _), e in alive.items():
        if e.get("what") == "node":
            b.node(node, crashed=False)
    for (node, entity), e in alive.items():
        what = e.get("what")
        name = entity.split(":", 1)[1] if ":" in entity else entity
        if what in ("publisher", "subscription"):
            b.endpoint(what, node, name, e.get("type", "?"), qos=e.get("qos", "?"), matched=None,
                       type=e.get("type", "?"))
        elif what in ("service", "client"):
            b.endpoint("server" if what == "service" else "client", node, name, e.get("type", "?"))
        elif what in ("action_server", "action_client"):
            b.endpoint(what, node, name, e.get("type", "?"))
    return b.g


def _type_name(action_type: Any) -> str:
    from graphsim.msgs import type_name_of

    try:
        return type_name_of(action_type)
    except Exception:
        return getattr(action_type, "_type", "?")


def render(world_or_graph: Any, fmt: str = "text", *, expand: bool = False, output: str | None = None) -> str:
    """The graph in `fmt`; png and svg are drawn to `output` (and the text says where)."""
    g = world_or_graph if hasattr(world_or_graph, "edges") else to_networkx(world_or_graph, expand=expand)
    if fmt == "json":
        import networkx as nx

        return json.dumps(nx.node_link_data(g, edges="edges"), sort_keys=True, indent=1, default=str)
    if fmt == "dot":
        return _dot(g)
    if fmt == "mermaid":
        return _mermaid(g)
    if fmt == "text":
        return _text(g)
    if fmt in ("png", "svg"):
        return _draw(g, fmt, output)
    raise InvalidArgumentError(f"unknown graph format {fmt!r}; use one of {', '.join(FORMATS)}")


_SHAPES = {"node": ("ellipse", "((", "))"), "topic": ("box", "[", "]"), "service": ("diamond", "{", "}"),
           "action": ("hexagon", "{{", "}}")}


def _label(data: dict[str, Any]) -> str:
    return str(data.get("qos") or data["kind"].replace("_", " "))


def _unmatched(data: dict[str, Any]) -> bool:
    return bool(data.get("unmatched")) and not data.get("matched")


def _dot(g: nx.MultiDiGraph) -> str:
    out = ["digraph graphsim {", "  rankdir=LR;"]
    for n, data in g.nodes(data=True):
        out.append(f'  "{n}" [shape={_SHAPES[data["kind"]][0]}];')
    for a, b, data in g.edges(data=True):
        style = ",style=dashed,color=red" if _unmatched(data) else ""
        out.append(f'  "{a}" -> "{b}" [label="{_label(data)}"{style}];')
    out.append("}")
    return "\n".join(out)


def _mermaid(g: nx.MultiDiGraph) -> str:
    ids = {n: f"n{i}" for i, n in enumerate(g.nodes)}
    out = ["flowchart LR"]
    for n, data in g.nodes(data=True):
        _, left, right = _SHAPES[data["kind"]]
        out.append(f'  {ids[n]}{left}"{n}"{right}')
    for a, b, data in g.edges(data=True):
        arrow = "-.->" if _unmatched(data) else "-->"
        out.append(f"  {ids[a]} {arrow}|{_label(data)}| {ids[b]}")
    return "\n".join(out)


def _text(g: nx.MultiDiGraph) -> str:
    out = []
    for kind, title in (("topic", None), ("service", "service"), ("action", "action")):
        for n, data in g.nodes(data=True):
            if data["kind"] != kind:
                continue
            out.append(f"{n} [{data['type']}]" if title is None else f"{title} {n} [{data['type']}]")
            for a, _, e in g.in_edges(n, data=True):
                matched = f"  (matched {e['matched']})" if e.get("matched") is not None else ""
                qos = f"  {e['qos']}" if e.get("qos") else ""
                out.append(f"  {_ROLE[e['kind']]:<12}{a}{qos}{matched}")
            for _, b, e in g.out_edges(n, data=True):
                note = f", NOT connected to {e['unmatched']}" if e.get("unmatched") else ""
                matched = f"  (matched {e['matched']}{note})" if e.get("matched") is not None else ""
                qos = f"  {e['qos']}" if e.get("qos") else ""
                out.append(f"  {_ROLE[e['kind']]:<12}{b}{qos}{matched}")
    for n, d in g.nodes(data=True):
        if d["kind"] == "node" and g.degree(n) == 0:
            out.append(f"{n} (no topics, services or actions)")
    return "\n".join(out)


_ROLE = {"publisher": "publisher", "subscription": "subscriber", "client": "client", "server": "server",
         "action_client": "client", "action_server": "server"}


def _draw(g: nx.MultiDiGraph, fmt: str, output: str | None) -> str:
    if not output:
        raise GraphsimError(f"a {fmt} drawing needs a file: pass --output graph.{fmt}")
    try:
        import matplotlib

        matplotlib.use("Agg")  # no display needed
        import matplotlib.pyplot as plt
    except ImportError:
        raise GraphsimError(f"drawing a {fmt} needs matplotlib: pip install 'graphsim[plot]'") from None
    import networkx as nx

    colours = {"node": "#9ecae1", "topic": "#fdd0a2", "service": "#c7e9c0", "action": "#dadaeb"}
    shapes = {"node": "o", "topic": "s", "service": "D", "action": "h"}
    pos = nx.spring_layout(g, seed=0)  # seeded: one graph, one drawing
    fig, ax = plt.subplots(figsize=(10, 7))
    for kind, shape in shapes.items():
        members = [n for n, d in g.nodes(data=True) if d["kind"] == kind]
        nx.draw_networkx_nodes(g, pos, nodelist=members, node_shape=shape, node_color=colours[kind],
                               node_size=1600, ax=ax)
    nx.draw_networkx_labels(g, pos, font_size=7, ax=ax)
    nx.draw_networkx_edges(g, pos, arrows=True, ax=ax, node_size=1600,
                           style=["dashed" if _unmatched(d) else "solid" for _, _, d in g.edges(data=True)])
    ax.set_axis_off()
    fig.savefig(output, format=fmt, bbox_inches="tight", metadata={"Date": None} if fmt == "svg" else None)
    plt.close(fig)
    return f"drew the graph ({g.number_of_nodes()} vertices, {g.number_of_edges()} edges) to {output}"


def describe_edges(world: World) -> list[dict[str, Any]]:
    g = to_networkx(world)
    return [{"from": a, "to": b, **d} for a, b, d in g.edges(data=True)]
