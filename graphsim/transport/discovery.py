"""Layer 3: what a node can ask of the graph (rclpy's graph queries), over the World's topic and service graphs.

Names and types by topic or service, by remote node, endpoint counts and infos,
the nodes themselves. Node's get_*/count_* methods are one line each onto a
GraphView; it reads the graphs, never changes them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from enum import IntEnum
from typing import Any, Final

from graphsim.errors import NodeNotFoundError
from graphsim.qos import HistoryPolicy, QoSProfile, qos_profile_unknown
from graphsim.transport.topics import TopicGraph

NamesAndTypes = list[tuple[str, list[str]]]


class TopicEndpointTypeEnum(IntEnum):
    """rmw's endpoint types."""

    INVALID = 0
    PUBLISHER = 1
    SUBSCRIPTION = 2


GID_BYTES: Final = 16  # rmw's gid storage size (Jazzy): an endpoint's gid as that many bytes


class _Text:
    """A str field of TopicEndpointInfo, checked when set (AssertionError, as rclpy's)."""

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name
        self.slot = "_" + name

    def __get__(self, obj: Any, owner: type | None = None) -> Any:
        return self if obj is None else getattr(obj, self.slot)

    def __set__(self, obj: Any, value: str) -> None:
        assert isinstance(value, str), f"{self.name} must be a str, got {value!r}"
        setattr(obj, self.slot, value)


class TopicEndpointInfo:
    """One endpoint of a topic, as rclpy's get_publishers_info_by_topic returns it: fields checked when set
    (AssertionError, as rclpy), equal when all fields are. graphsim hashes no type descriptions, so
    topic_type_hash stays what it is given ("INVALID", as an unset TypeHash prints)."""

    __slots__ = ("_endpoint_gid", "_endpoint_type", "_node_name", "_node_namespace", "_qos_profile",
                 "_topic_type", "topic_type_hash")
    node_name = _Text()
    node_namespace = _Text()
    topic_type = _Text()

    def __init__(self, node_name: str = "", node_namespace: str = "", topic_type: str = "",
                 topic_type_hash: Any = "INVALID", endpoint_type: TopicEndpointTypeEnum | int =
                 TopicEndpointTypeEnum.INVALID, endpoint_gid: list[int] | None = None,
                 qos_profile: QoSProfile | dict[str, Any] = qos_profile_unknown) -> None:
        self.node_name = node_name
        self.node_namespace = node_namespace
        self.topic_type = topic_type
        self.topic_type_hash = topic_type_hash
        self.endpoint_type = endpoint_type
        self.endpoint_gid = [] if endpoint_gid is None else endpoint_gid
        self.qos_profile = qos_profile

    @classmethod
    def of(cls, endpoint: Any, endpoint_type: TopicEndpointTypeEnum) -> TopicEndpointInfo:
        node = endpoint.owner
        return cls(node.get_name(), node.get_namespace(), endpoint.type_name, endpoint_type=endpoint_type,
                   endpoint_gid=list(endpoint.gid.to_bytes(GID_BYTES, "big")), qos_profile=endpoint.qos_profile)

    @property
    def endpoint_type(self) -> TopicEndpointTypeEnum:
        return self._endpoint_type

    @endpoint_type.setter
    def endpoint_type(self, value: TopicEndpointTypeEnum | int) -> None:
        assert isinstance(value, int) and not isinstance(value, bool), \
            f"endpoint_type must be a TopicEndpointTypeEnum, got {value!r}"
        self._endpoint_type = TopicEndpointTypeEnum(value)

    @property
    def endpoint_gid(self) -> list[int]:
        return self._endpoint_gid

    @endpoint_gid.setter
    def endpoint_gid(self, value: list[int]) -> None:
        assert all(isinstance(x, int) for x in value), f"endpoint_gid must be a list of ints, got {value!r}"
        self._endpoint_gid = value

    @property
    def qos_profile(self) -> QoSProfile:
        return self._qos_profile

    @qos_profile.setter
    def qos_profile(self, value: QoSProfile | dict[str, Any]) -> None:
        assert isinstance(value, (QoSProfile, dict)), f"qos_profile must be a QoSProfile, got {value!r}"
        self._qos_profile = value if isinstance(value, QoSProfile) else QoSProfile(**value)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, TopicEndpointInfo):
            return False
        return all(getattr(self, slot) == getattr(other, slot) for slot in self.__slots__)

    __hash__ = None  # type: ignore[assignment]  # mutable, and equal by value

    def __repr__(self) -> str:
        return (f"TopicEndpointInfo(node_name={self.node_name!r}, node_namespace={self.node_namespace!r}, "
                f"topic_type={self.topic_type!r}, endpoint_type={self.endpoint_type.name})")

    def __str__(self) -> str:
        qos = self.qos_profile
        history = (f"{qos.history.name} ({qos.depth})" if qos.history == HistoryPolicy.KEEP_LAST
                   else qos.history.name)
        return "\n".join([
            f"Node name: {self.node_name}",
            f"Node namespace: {self.node_namespace}",
            f"Topic type: {self.topic_type}",
            f"Topic type hash: {self.topic_type_hash}",
            f"Endpoint type: {self.endpoint_type.name}",
            "GID: " + ".".join(format(x, "02x") for x in self.endpoint_gid),
            "QoS profile:",
            f"  Reliability: {qos.reliability.name}",
            f"  History (Depth): {history}",
            f"  Durability: {qos.durability.name}",
            f"  Lifespan: {qos.lifespan}",
            f"  Deadline: {qos.deadline}",
            f"  Liveliness: {qos.liveliness.name}",
            f"  Liveliness lease duration: {qos.liveliness_lease_duration}",
        ])


def names_and_types(graph: TopicGraph, sides: tuple[str, ...], owner: Any = None,
                    domain: int | None = None) -> NamesAndTypes:
    """(name, [type]) of each topic of `graph` with an endpoint on `sides` (of `owner`, if given; in ROS domain
    `domain`, if given), by name."""
    out = []
    for name, topic in sorted(graph.topics.items()):
        ends = [e for side in sides for e in getattr(topic, side)]
        if owner is not None:
            ends = [e for e in ends if e.owner is owner]
        if domain is not None:
            ends = [e for e in ends if e.owner.domain_id == domain]
        if ends:
            out.append((name, [topic.type_name]))
    return out


class GraphView:
    """The graph as one World's nodes see it: topics, service requests (servers read them, clients write)."""

    def __init__(self, topics: TopicGraph, requests: TopicGraph, nodes: Callable[[], Sequence[Any]]) -> None:
        self.topics = topics
        self.requests = requests
        self._nodes = nodes

    # -- names and types (each as seen from ROS domain `domain`; None: every domain) -------------------------
    def topic_names_and_types(self, domain: int | None = None) -> NamesAndTypes:
        return names_and_types(self.topics, ("publishers", "subscriptions"), domain=domain)

    def service_names_and_types(self, domain: int | None = None) -> NamesAndTypes:
        return names_and_types(self.requests, ("subscriptions",), domain=domain)

    def by_node(self, what: str, node_name: str, node_namespace: str, domain: int | None = None) -> NamesAndTypes:
        """A remote node's publishers, subscriptions, services or clients, by name."""
        graph, side = {"publishers": (self.topics, "publishers"), "subscriptions": (self.topics, "subscriptions"),
                       "services": (self.requests, "subscriptions"), "clients": (self.requests, "publishers")}[what]
        return names_and_types(graph, (side,), self.node(node_name, node_namespace, domain))

    # -- counts and endpoint infos ---------------------------------------------------------
    def count(self, graph: TopicGraph, name: str, side: str, domain: int | None = None) -> int:
        topic = graph.topics.get(name)
        return len([e for e in getattr(topic, side) if domain is None or e.owner.domain_id == domain]) if topic else 0

    def endpoints_info(self, topic_name: str, side: str, domain: int | None = None) -> list[TopicEndpointInfo]:
        topic = self.topics.topics.get(topic_name)
        kind = TopicEndpointTypeEnum.PUBLISHER if side == "publishers" else TopicEndpointTypeEnum.SUBSCRIPTION
        return [TopicEndpointInfo.of(e, kind) for e in getattr(topic, side)
                if domain is None or e.owner.domain_id == domain] if topic else []

    # -- nodes ---------------------------------------------------------------------------
    def nodes(self, domain: int | None = None) -> Sequence[Any]:
        every = self._nodes()
        return every if domain is None else [n for n in every if n.domain_id == domain]

    def node(self, node_name: str, node_namespace: str, domain: int | None = None) -> Any:
        """The node a by-node graph query names."""
        namespace = node_namespace if node_namespace.startswith("/") else "/" + node_namespace
        for node in self.nodes(domain):
            if node.get_name() == node_name and node.get_namespace() == namespace and not node.gone:
                return node
        known = ", ".join(n.fqn for n in self.nodes(domain)) or "none"
        raise NodeNotFoundError(f"node {node_name!r} in namespace {namespace!r} is not in the graph (nodes: {known})")

    def fully_qualified_node_names(self, domain: int | None = None) -> list[str]:
        return [n.fqn for n in self.nodes(domain) if not n.gone]
