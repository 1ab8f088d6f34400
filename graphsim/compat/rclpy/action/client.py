"""rclpy.action.client."""

from graphsim.transport.actions import ActionClient, ClientGoalHandle

__all__ = ["ActionClient", "ClientGoalHandle"]
