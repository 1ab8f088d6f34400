"""rclpy's graph queries on a Node: count_*, get_*_names_and_types*, get_*_info_by_topic, node names.

Each is one call onto the transport's GraphView (graphsim.transport.discovery), which answers them for
the whole World; Node inherits these.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from graphsim.kernel import seconds_to_ns
from graphsim.transport.discovery import GraphView, NamesAndTypes, TopicEndpointInfo

if TYPE_CHECKING:
    from graphsim.kernel import Kernel


class NodeGraphQueries:
    """What a node can ask of the ROS graph it is in, as rclpy's Node asks it."""

    __slots__ = ()
    _graph_view: GraphView  # the node's World's; Node sets these
    _kernel: Kernel
    domain_id: int  # the graph it sees is its ROS domain's

    if TYPE_CHECKING:
        def resolve_topic_name(self, topic: str, *, only_expand: bool = False, what: str = "topic name") -> str:
            ...

    def count_publishers(self, topic_name: str) -> int:
        return self._graph_view.count(self._graph_view.topics, self.resolve_topic_name(topic_name), "publishers",
                                      self.domain_id)

    def count_subscribers(self, topic_name: str) -> int:
        """Every subscription on the topic, compatible or not (B2)."""
        return self._graph_view.count(self._graph_view.topics, self.resolve_topic_name(topic_name), "subscriptions",
                                 self.domain_id)

    def count_clients(self, service_name: str) -> int:
        name = self.resolve_topic_name(service_name, what="service name")
        return self._graph_view.count(self._graph_view.requests, name, "publishers", self.domain_id)

    def count_services(self, service_name: str) -> int:
        name = self.resolve_topic_name(service_name, what="service name")
        return self._graph_view.count(self._graph_view.requests, name, "subscriptions", self.domain_id)

    def get_topic_names_and_types(self, no_demangle: bool = False) -> NamesAndTypes:
        return self._graph_view.topic_names_and_types(self.domain_id)

    def get_service_names_and_types(self) -> NamesAndTypes:
        return self._graph_view.service_names_and_types(self.domain_id)

    def get_publisher_names_and_types_by_node(self, node_name: str, node_namespace: str,
                                              no_demangle: bool = False) -> NamesAndTypes:
        return self._graph_view.by_node("publishers", node_name, node_namespace, self.domain_id)

    def get_subscriber_names_and_types_by_node(self, node_name: str, node_namespace: str,
                                               no_demangle: bool = False) -> NamesAndTypes:
        return self._graph_view.by_node("subscriptions", node_name, node_namespace, self.domain_id)

    def get_service_names_and_types_by_node(self, node_name: str, node_namespace: str) -> NamesAndTypes:
        return self._graph_view.by_node("services", node_name, node_namespace, self.domain_id)

    def get_client_names_and_types_by_node(self, node_name: str, node_namespace: str) -> NamesAndTypes:
        return self._graph_view.by_node("clients", node_name, node_namespace, self.domain_id)

    def get_publishers_info_by_topic(self, topic_name: str, no_mangle: bool = False) -> list[TopicEndpointInfo]:
        name = topic_name if no_mangle else self.resolve_topic_name(topic_name)
        return self._graph_view.endpoints_info(name, "publishers", self.domain_id)

    def get_subscriptions_info_by_topic(self, topic_name: str, no_mangle: bool = False) -> list[TopicEndpointInfo]:
        name = topic_name if no_mangle else self.resolve_topic_name(topic_name)
        return self._graph_view.endpoints_info(name, "subscriptions", self.domain_id)

    def get_node_names(self) -> list[str]:
        return [n.get_name() for n in self._graph_view.nodes(self.domain_id)]

    def get_node_names_and_namespaces(self) -> list[tuple[str, str]]:
        return [(n.get_name(), n.get_namespace()) for n in self._graph_view.nodes(self.domain_id)]

    def get_node_names_and_namespaces_with_enclaves(self) -> list[tuple[str, str, str]]:
        return [(n.get_name(), n.get_namespace(), "/")  # one enclave: the root
                for n in self._graph_view.nodes(self.domain_id)]

    def get_fully_qualified_node_names(self) -> list[str]:
        return self._graph_view.fully_qualified_node_names(self.domain_id)

    def wait_for_node(self, fully_qualified_node_name: str, timeout: float) -> bool:
        """True once a node of that name exists, checking every 0.1 simulated seconds as rclpy does; False
        after `timeout` seconds."""
        name = fully_qualified_node_name
        if not name.startswith("/"):
            name = "/" + name
        deadline = self._kernel.now + seconds_to_ns(timeout, what="timeout")
        while True:
            if name in self.get_fully_qualified_node_names():
                return True
            if self._kernel.now >= deadline:
                return False
            self._kernel.sleep_ns(100_000_000)
