"""rclpy.action.graph: actions in the graph, found by their hidden send_goal services."""

from __future__ import annotations

from typing import Any

from graphsim.transport.discovery import names_and_types

_SUFFIX = "/_action/send_goal"


def _actions(services: list[tuple[str, list[str]]]) -> list[tuple[str, list[str]]]:
    # '<action>/_action/send_goal' of type 'pkg/action/Name_SendGoal' is action '<action>' of 'pkg/action/Name'
    return [(name[: -len(_SUFFIX)], [t.removesuffix("_SendGoal") for t in types])
            for name, types in services if name.endswith(_SUFFIX)]


def get_action_client_names_and_types_by_node(node: Any, remote_node_name: str,
                                              remote_node_namespace: str) -> list[tuple[str, list[str]]]:
    return _actions(node.get_client_names_and_types_by_node(remote_node_name, remote_node_namespace))


def get_action_server_names_and_types_by_node(node: Any, remote_node_name: str,
                                              remote_node_namespace: str) -> list[tuple[str, list[str]]]:
    return _actions(node.get_service_names_and_types_by_node(remote_node_name, remote_node_namespace))


def get_action_names_and_types(node: Any) -> list[tuple[str, list[str]]]:
    """Every action with a server or a client."""
    return _actions(names_and_types(node._graph_view.requests, ("publishers", "subscriptions"),
                                    domain=node.domain_id))


__all__ = ["get_action_client_names_and_types_by_node", "get_action_names_and_types",
           "get_action_server_names_and_types_by_node"]
