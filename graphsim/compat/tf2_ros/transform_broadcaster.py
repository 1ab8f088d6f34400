"""tf2_ros.transform_broadcaster: transforms onto /tf."""

from __future__ import annotations

from typing import Any

from graphsim.compat.rclpy.qos import QoSProfile
from graphsim.msgs.geometry_msgs import TransformStamped
from graphsim.msgs.tf2_msgs import TFMessage


def _as_list(transform: Any) -> list[Any]:
    items = transform if isinstance(transform, (list, tuple)) else [transform]
    for item in items:
        if not isinstance(item, TransformStamped):
            raise TypeError(f"sendTransform takes a geometry_msgs.msg.TransformStamped or a list of them, got "
                            f"{type(item).__name__}")
    return list(items)


class TransformBroadcaster:
    def __init__(self, node: Any, qos: QoSProfile | int | None = None) -> None:
        self.pub_tf = node.create_publisher(TFMessage, "/tf", qos if qos is not None else QoSProfile(depth=100))

    def sendTransform(self, transform: Any) -> None:  # tf2_ros's name
        self.pub_tf.publish(TFMessage(transforms=_as_list(transform)))
