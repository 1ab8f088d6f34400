"""rclpy.event_handler (rclpy.qos_event in older releases)."""

from graphsim.transport.events import (
    PublisherEventCallbacks,
    QoSOfferedDeadlineMissedInfo,
    QoSOfferedIncompatibleQoSInfo,
    QoSRequestedDeadlineMissedInfo,
    QoSRequestedIncompatibleQoSInfo,
    SubscriptionEventCallbacks,
)

__all__ = ["PublisherEventCallbacks", "QoSOfferedDeadlineMissedInfo", "QoSOfferedIncompatibleQoSInfo",
           "QoSRequestedDeadlineMissedInfo", "QoSRequestedIncompatibleQoSInfo", "SubscriptionEventCallbacks"]
