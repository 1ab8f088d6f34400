"""rclpy.lifecycle: managed nodes (rcl_lifecycle's state machine) and their managed publishers."""

from graphsim.compat.rclpy.lifecycle.managed_entity import ManagedEntity, SimpleManagedEntity
from graphsim.compat.rclpy.lifecycle.node import (
    LifecycleNode,
    LifecycleNodeMixin,
    LifecycleState,
    TransitionCallbackReturn,
)
from graphsim.compat.rclpy.lifecycle.publisher import LifecyclePublisher

__all__ = ["LifecycleNode", "LifecycleNodeMixin", "LifecyclePublisher", "LifecycleState", "ManagedEntity",
           "SimpleManagedEntity", "TransitionCallbackReturn"]
