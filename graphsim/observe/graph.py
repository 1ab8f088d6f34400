"""Layer 6: the computational graph as networkx, and as text, DOT or Mermaid.

networkx is imported inside the functions so that `import graphsim` stays fast.
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING, Any

from graphsim.kernel import InvalidArgumentError

if TYPE_CHECKING:
    import networkx as nx

    from graphsim.world import World


def to_networkx(world: World) -> nx.MultiDiGraph:
    """Nodes are ROS nodes (kind='node') and topics (kind='topic'); edges are endpoints.

    A publisher is an edge node -> topic, a subscription an edge topic -> node;
    each carries its QoS, and a subscription edge says how many publishers it
    is connected to and how many it is not (incompatible QoS or type).
    """
    import networkx as nx

    g = nx.MultiDiGraph()
    for node in world.nodes:
        if node.gone:
            continue  # crashed, and dropped by discovery after its participant lease
        g.add_node(node.fqn, kind="node", crashed=node.crashed)
    for name, topic in world.topics.topics.items():
        if not (topic.publishers or topic.subscriptions):
            continue
        g.add_node(name, kind="topic", type=topic.type_name)
        for pub in topic.publishers:
            g.add_edge(pub.owner.fqn, name, kind="publisher", qos=pub.qos_profile.short(),
                       matched=pub.get_subscription_count())
        for sub in topic.subscriptions:
            unmatched = sum(1 for p in topic.publishers for s, _ in p._incompatible if s is sub)
            g.add_edge(name, sub.owner.fqn, kind="subscription", qos=sub.qos_profile.short(),
                       matched=sub.get_publisher_count(), unmatched=unmatched)
    return g


def render(world: World, fmt: str = "text") -> str:
    g = to_networkx(world)
    if fmt == "json":
        import networkx as nx

        return json.dumps(nx.node_link_data(g, edges="edges"), sort_keys=True, indent=1)
    if fmt == "dot":
        out = ["digraph graphsim {", "  rankdir=LR;"]
        for n, data in g.nodes(data=True):
            shape = "box" if data["kind"] == "topic" else "ellipse"
            out.append(f'  "{n}" [shape={shape}];')
        for a, b, data in g.edges(data=True):
            style = ",style=dashed,color=red" if data.get("unmatched") and not data.get("matched") else ""
            out.append(f'  "{a}" -> "{b}" [label="{data["qos"]}"{style}];')
        out.append("}")
        return "\n".join(out)
    if fmt == "mermaid":
        ids: dict[str, str] = {n: f"n{i}" for i, n in enumerate(g.nodes)}
        out = ["flowchart LR"]
        for n, data in g.nodes(data=True):
            out.append(f'  {ids[n]}["{n}"]' if data["kind"] == "topic" else f'  {ids[n]}(("{n}"))')
        for a, b, data in g.edges(data=True):
            arrow = "-.->" if data.get("unmatched") and not data.get("matched") else "-->"
            out.append(f'  {ids[a]} {arrow}|{data["qos"]}| {ids[b]}')
        return "\n".join(out)
    if fmt == "text":
        out = []
        for n, data in g.nodes(data=True):
            if data["kind"] != "topic":
                continue
            out.append(f"{n} [{data['type']}]")
            for a, _, e in g.in_edges(n, data=True):
                out.append(f"  publisher   {a}  {e['qos']}  (matched {e['matched']})")
            for _, b, e in g.out_edges(n, data=True):
                note = f", NOT connected to {e['unmatched']}" if e["unmatched"] else ""
                out.append(f"  subscriber  {b}  {e['qos']}  (matched {e['matched']}{note})")
        lonely = [n for n, d in g.nodes(data=True) if d["kind"] == "node" and g.degree(n) == 0]
        for n in lonely:
            out.append(f"{n} (no topics)")
        return "\n".join(out)
    raise InvalidArgumentError(f"unknown graph format {fmt!r}; use text, dot, mermaid or json")


def describe_edges(world: World) -> list[dict[str, Any]]:
    g = to_networkx(world)
    return [{"from": a, "to": b, **d} for a, b, d in g.edges(data=True)]
