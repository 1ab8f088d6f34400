"""rclpy.subscription."""

from graphsim.transport.topics import Subscription

__all__ = ["Subscription"]
