"""tf2_ros.transform_listener: /tf and /tf_static into a Buffer, on a reentrant callback group."""

from __future__ import annotations

from typing import Any

from graphsim.compat.rclpy.callback_groups import ReentrantCallbackGroup
from graphsim.compat.rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from graphsim.compat.rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile
from graphsim.compat.threads import Thread
from graphsim.msgs.tf2_msgs import TFMessage

DEFAULT_TF_TOPIC = "/tf"
DEFAULT_STATIC_TF_TOPIC = "/tf_static"


class TransformListener:
    def __init__(self, buffer: Any, node: Any, *, spin_thread: bool = False, qos: QoSProfile | int | None = None,
                 static_qos: QoSProfile | int | None = None, tf_topic: str = DEFAULT_TF_TOPIC,
                 tf_static_topic: str = DEFAULT_STATIC_TF_TOPIC, static_only: bool = False) -> None:
        if static_qos is None:
            static_qos = QoSProfile(depth=100, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                                    history=HistoryPolicy.KEEP_LAST)
        if node is None:
            from graphsim.compat.rclpy.node import Node
            from graphsim.compat.rclpy.parameter import Parameter

            node = Node(f"transform_listener_impl_{id(self):010x}", enable_rosout=False,
                        start_parameter_services=False, parameter_overrides=[Parameter("use_sim_time", value=False)])
        self.buffer = buffer
        self.node = node
        # The default group is mutually exclusive: a callback waiting for a transform would block its arrival.
        self.group = ReentrantCallbackGroup()
        if not static_only:
            if qos is None:
                qos = QoSProfile(depth=100, durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)
            self.tf_sub = node.create_subscription(TFMessage, tf_topic, self.callback, qos, callback_group=self.group)
        self.tf_static_sub = node.create_subscription(TFMessage, tf_static_topic, self.static_callback, static_qos,
                                                      callback_group=self.group)
        if spin_thread:  # as tf2_ros: a thread spins this node on an executor of its own
            self.executor = SingleThreadedExecutor()

            def run() -> None:
                self.executor.add_node(self.node)
                try:
                    self.executor.spin()
                except ExternalShutdownException:
                    pass
                self.executor.remove_node(self.node)

            self.dedicated_listener_thread = Thread(target=run, daemon=True)
            self.dedicated_listener_thread.start()

    def unregister(self) -> None:
        if hasattr(self, "tf_sub"):
            self.node.destroy_subscription(self.tf_sub)
        self.node.destroy_subscription(self.tf_static_sub)

    def callback(self, data: Any) -> None:
        for transform in data.transforms:
            self.buffer.set_transform(transform, "default_authority")

    def static_callback(self, data: Any) -> None:
        for transform in data.transforms:
            self.buffer.set_transform_static(transform, "default_authority")
