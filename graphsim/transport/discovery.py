"""Layer 3: what a node can ask of the graph (rclpy's graph queries), over the World's topic and service graphs.

Names and types by topic or service, by remote node, endpoint counts and infos,
the nodes themselves. Node's get_*/count_* methods are one line each onto a
GraphView; it reads the graphs, never changes them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from graphsim.errors import NodeNotFoundError
from graphsim.qos import QoSProfile
from graphsim.transport.topics import TopicGraph

NamesAndTypes = list[tuple[str, list[str]]]


@dataclass(frozen=True)
class TopicEndpointInfo:
    """One endpoint of a topic, as rclpy's get_publishers_info_by_topic returns it."""

    node_name: str
    node_namespace: str
    topic_type: str
    endpoint_type: str
    endpoint_gid: int
    qos_profile: QoSProfile

    @classmethod
    def of(cls, endpoint: Any, kind: str) -> TopicEndpointInfo:
        node = endpoint.owner
        return cls(node.get_name(), node.get_namespace(), endpoint.type_name, kind, endpoint.gid,
                   endpoint.qos_profile)


def names_and_types(graph: TopicGraph, sides: tuple[str, ...], owner: Any = None) -> NamesAndTypes:
    """(name, [type]) of each topic of `graph` with an endpoint on `sides` (of `owner`, if given), by name."""
    out = []
    for name, topic in sorted(graph.topics.items()):
        ends = [e for side in sides for e in getattr(topic, side)]
        if owner is not None:
            ends = [e for e in ends if e.owner is owner]
        if ends:
            out.append((name, [topic.type_name]))
    return out


class GraphView:
    """The graph as one World's nodes see it: topics, service requests (servers read them, clients write)."""

    def __init__(self, topics: TopicGraph, requests: TopicGraph, nodes: Callable[[], Sequence[Any]]) -> None:
        self.topics = topics
        self.requests = requests
        self._nodes = nodes

    # -- names and types ------------------------------------------------------------------
    def topic_names_and_types(self) -> NamesAndTypes:
        return names_and_types(self.topics, ("publishers", "subscriptions"))

    def service_names_and_types(self) -> NamesAndTypes:
        return names_and_types(self.requests, ("subscriptions",))

    def by_node(self, what: str, node_name: str, node_namespace: str) -> NamesAndTypes:
        """A remote node's publishers, subscriptions, services or clients, by name."""
        graph, side = {"publishers": (self.topics, "publishers"), "subscriptions": (self.topics, "subscriptions"),
                       "services": (self.requests, "subscriptions"), "clients": (self.requests, "publishers")}[what]
        return names_and_types(graph, (side,), self.node(node_name, node_namespace))

    # -- counts and endpoint infos ---------------------------------------------------------
    def count(self, graph: TopicGraph, name: str, side: str) -> int:
        topic = graph.topics.get(name)
        return len(getattr(topic, side)) if topic else 0

    def endpoints_info(self, topic_name: str, side: str, kind: str) -> list[TopicEndpointInfo]:
        topic = self.topics.topics.get(topic_name)
        return [TopicEndpointInfo.of(e, kind) for e in getattr(topic, side)] if topic else []

    # -- nodes ---------------------------------------------------------------------------
    def nodes(self) -> Sequence[Any]:
        return self._nodes()

    def node(self, node_name: str, node_namespace: str) -> Any:
        """The node a by-node graph query names."""
        namespace = node_namespace if node_namespace.startswith("/") else "/" + node_namespace
        for node in self._nodes():
            if node.get_name() == node_name and node.get_namespace() == namespace and not node.gone:
                return node
        known = ", ".join(n.fqn for n in self._nodes()) or "none"
        raise NodeNotFoundError(f"node {node_name!r} in namespace {namespace!r} is not in the graph (nodes: {known})")

    def fully_qualified_node_names(self) -> list[str]:
        return [n.fqn for n in self._nodes() if not n.gone]
