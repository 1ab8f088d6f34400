"""rclpy.qos."""

from enum import Enum

from graphsim.errors import QoSError
from graphsim.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSPolicyKind,
    QoSProfile,
    ReliabilityPolicy,
    check_compatibility,
    qos_profile_action_status_default,
    qos_profile_parameter_events,
    qos_profile_parameters,
    qos_profile_rosout_default,
    qos_profile_sensor_data,
    qos_profile_services_default,
    qos_profile_system_default,
    qos_profile_unknown,
)
from graphsim.qos import qos_profile_default as _default

# rclpy raises InvalidQoSProfileException for a profile it cannot use; graphsim raises its QoSError there.
InvalidQoSProfileException = QoSError


def qos_policy_name_from_kind(policy_kind: QoSPolicyKind | int | str) -> str:
    """The policy's name as rclpy's warnings spell it."""
    if isinstance(policy_kind, str):
        return policy_kind
    return QoSPolicyKind(policy_kind).name


class QoSPresetProfiles(Enum):
    SYSTEM_DEFAULT = qos_profile_system_default
    SENSOR_DATA = qos_profile_sensor_data
    SERVICES_DEFAULT = qos_profile_services_default
    PARAMETERS = qos_profile_parameters
    PARAMETER_EVENTS = qos_profile_parameter_events
    ACTION_STATUS_DEFAULT = qos_profile_action_status_default
    ROSOUT_DEFAULT = qos_profile_rosout_default
    DEFAULT = _default
    UNKNOWN = qos_profile_unknown

    @classmethod
    def get_from_short_key(cls, name: str) -> QoSProfile:
        # A copy, where rclpy hands out the preset itself: ros2cli's verbs change what they get in place,
        # and here they share the process with every other program of the launch.
        profile: QoSProfile = cls[name.upper()].value
        return profile.copy()


class QoSCompatibility(Enum):
    OK = 0
    WARNING = 1
    ERROR = 2


def qos_check_compatible(publisher_qos: QoSProfile, subscription_qos: QoSProfile) -> tuple[QoSCompatibility, str]:
    """ERROR if they cannot match; WARNING if a SYSTEM_DEFAULT policy may turn out not to (rmw's rule: the
    middleware's default is not known up front); else OK."""
    from graphsim.qos import resolve_offered, resolve_requested

    c = check_compatibility(resolve_offered(publisher_qos), resolve_requested(subscription_qos, [publisher_qos]))
    if not c.compatible:
        return QoSCompatibility.ERROR, c.reason
    default = 0  # SYSTEM_DEFAULT in every policy
    maybe = []
    for policy, clash_pub, clash_sub in (("reliability", ReliabilityPolicy.BEST_EFFORT, ReliabilityPolicy.RELIABLE),
                                         ("durability", DurabilityPolicy.VOLATILE, DurabilityPolicy.TRANSIENT_LOCAL),
                                         ("liveliness", LivelinessPolicy.AUTOMATIC, LivelinessPolicy.MANUAL_BY_TOPIC)):
        pub, sub = getattr(publisher_qos, policy), getattr(subscription_qos, policy)
        if (pub == default and sub == clash_sub) or (sub == default and pub == clash_pub):
            maybe.append(f"Publisher {policy} is {pub.name} and subscription {policy} is {sub.name}")
    if maybe:
        return QoSCompatibility.WARNING, "; ".join(maybe)
    return QoSCompatibility.OK, ""


# rclpy's older names
QoSHistoryPolicy = HistoryPolicy
QoSReliabilityPolicy = ReliabilityPolicy
QoSDurabilityPolicy = DurabilityPolicy
QoSLivelinessPolicy = LivelinessPolicy

__all__ = [
    "DurabilityPolicy",
    "HistoryPolicy",
    "InvalidQoSProfileException",
    "LivelinessPolicy",
    "QoSCompatibility",
    "QoSDurabilityPolicy",
    "QoSHistoryPolicy",
    "QoSLivelinessPolicy",
    "QoSPolicyKind",
    "QoSPresetProfiles",
    "QoSProfile",
    "QoSReliabilityPolicy",
    "ReliabilityPolicy",
    "qos_check_compatible",
    "qos_profile_action_status_default",
    "qos_profile_parameter_events",
    "qos_profile_parameters",
    "qos_profile_rosout_default",
    "qos_profile_sensor_data",
    "qos_profile_services_default",
    "qos_profile_system_default",
    "qos_profile_unknown",
]
