"""rclpy.guard_condition."""

from graphsim.transport.guards import GuardCondition

__all__ = ["GuardCondition"]
