"""tf2_ros.static_transform_broadcaster: latched transforms on /tf_static, each child frame's latest."""

from __future__ import annotations

from typing import Any

from graphsim.compat.rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile
from graphsim.compat.tf2_ros.transform_broadcaster import _as_list
from graphsim.msgs.tf2_msgs import TFMessage


class StaticTransformBroadcaster:
    def __init__(self, node: Any, qos: QoSProfile | int | None = None) -> None:
        if qos is None:
            qos = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL, history=HistoryPolicy.KEEP_LAST)
        self.pub_tf = node.create_publisher(TFMessage, "/tf_static", qos)
        self._net: dict[str, Any] = {}  # child frame -> its latest transform: every send publishes them all

    def sendTransform(self, transform: Any) -> None:  # tf2_ros's name
        for item in _as_list(transform):
            self._net[item.child_frame_id] = item
        self.pub_tf.publish(TFMessage(transforms=list(self._net.values())))
