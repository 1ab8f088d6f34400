"""tf2_ros.static_transform_listener: a TransformListener of /tf_static alone."""

from __future__ import annotations

from typing import Any

from graphsim.compat.tf2_ros.transform_listener import TransformListener


class StaticTransformListener(TransformListener):
    def __init__(self, buffer: Any, node: Any, *, spin_thread: bool = False, static_qos: Any = None,
                 tf_static_topic: str = "/tf_static") -> None:
        super().__init__(buffer, node, spin_thread=spin_thread, static_qos=static_qos,
                         tf_static_topic=tf_static_topic, static_only=True)
