"""rclpy.action."""

from graphsim.compat.rclpy.action.graph import (
    get_action_client_names_and_types_by_node,
    get_action_names_and_types,
    get_action_server_names_and_types_by_node,
)
from graphsim.transport.actions import (
    ActionClient,
    ActionServer,
    CancelResponse,
    ClientGoalHandle,
    GoalResponse,
    ServerGoalHandle,
)

__all__ = ["ActionClient", "ActionServer", "CancelResponse", "ClientGoalHandle", "GoalResponse", "ServerGoalHandle",
           "get_action_client_names_and_types_by_node", "get_action_names_and_types",
           "get_action_server_names_and_types_by_node"]
