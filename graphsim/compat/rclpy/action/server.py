"""rclpy.action.server."""

from graphsim.transport.actions import (
    ActionServer,
    CancelResponse,
    GoalEvent,
    GoalResponse,
    ServerGoalHandle,
    default_cancel_callback,
    default_goal_callback,
    default_handle_accepted_callback,
)

__all__ = ["ActionServer", "CancelResponse", "GoalEvent", "GoalResponse", "ServerGoalHandle",
           "default_cancel_callback", "default_goal_callback", "default_handle_accepted_callback"]
