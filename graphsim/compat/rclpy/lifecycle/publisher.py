"""rclpy.lifecycle.publisher: a publisher that publishes only while its lifecycle node is active."""

from __future__ import annotations

from typing import Any

from graphsim.compat.rclpy.lifecycle.managed_entity import SimpleManagedEntity
from graphsim.transport.topics import Publisher


class LifecyclePublisher(SimpleManagedEntity, Publisher):
    """publish() while inactive does nothing, as in rclpy (node.create_lifecycle_publisher makes one)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        Publisher.__init__(self, *args, **kwargs)
        SimpleManagedEntity.__init__(self)

    def publish(self, msg: Any) -> None:
        if self._enabled:
            Publisher.publish(self, msg)


__all__ = ["LifecyclePublisher"]
