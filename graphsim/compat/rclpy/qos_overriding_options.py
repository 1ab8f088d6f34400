"""rclpy.qos_overriding_options: an endpoint's QoS policies as read-only parameters a launch can override.

With QoSOverridingOptions, creating a publisher or subscription declares
`qos_overrides.<topic>.<publisher|subscription>[_<id>].<policy>` parameters holding its QoS; values given
for them (-p, a parameter file, parameter_overrides) replace the profile's, and the options' callback
may then refuse the result (InvalidQosOverridesError).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from graphsim.msgs.rcl_interfaces import ParameterDescriptor, SetParametersResult
from graphsim.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSPolicyKind, QoSProfile, ReliabilityPolicy
from graphsim.timebase import Duration

QosCallbackResult = SetParametersResult
QosCallbackType = Callable[[QoSProfile], Any]

_ENUMS: dict[QoSPolicyKind, tuple[str, Any]] = {
    QoSPolicyKind.HISTORY: ("history", HistoryPolicy), QoSPolicyKind.RELIABILITY: ("reliability", ReliabilityPolicy),
    QoSPolicyKind.DURABILITY: ("durability", DurabilityPolicy),
    QoSPolicyKind.LIVELINESS: ("liveliness", LivelinessPolicy)}
_DURATIONS = {QoSPolicyKind.LIFESPAN: "lifespan", QoSPolicyKind.DEADLINE: "deadline",
              QoSPolicyKind.LIVELINESS_LEASE_DURATION: "liveliness_lease_duration"}


class InvalidQosOverridesError(Exception):
    """The overridden QoS was refused by the options' callback."""


class QoSOverridingOptions:
    """Which policies may be overridden, the callback that validates the result, and an id that tells
    apart several endpoints on one topic."""

    def __init__(self, policy_kinds: Sequence[QoSPolicyKind], *, callback: QosCallbackType | None = None,
                 entity_id: str | None = None) -> None:
        self.policy_kinds = list(policy_kinds)
        self.callback = callback
        self.entity_id = entity_id

    @classmethod
    def with_default_policies(cls, *, callback: QosCallbackType | None = None,
                              entity_id: str | None = None) -> QoSOverridingOptions:
        return cls([QoSPolicyKind.HISTORY, QoSPolicyKind.DEPTH, QoSPolicyKind.RELIABILITY], callback=callback,
                   entity_id=entity_id)


def _get_qos_policy_parameter(qos: QoSProfile, policy: QoSPolicyKind) -> Any:
    """The parameter value of one policy: a short key ('keep_last'), the depth, or nanoseconds."""
    if policy in _ENUMS:
        return getattr(qos, _ENUMS[policy][0]).short_key
    if policy == QoSPolicyKind.DEPTH:
        return qos.depth
    if policy in _DURATIONS:
        return getattr(qos, _DURATIONS[policy]).nanoseconds
    if policy == QoSPolicyKind.AVOID_ROS_NAMESPACE_CONVENTIONS:
        return qos.avoid_ros_namespace_conventions
    raise ValueError(f"QoS policy {policy!r} cannot be overridden")


def _override_qos_policy_with_param(qos: QoSProfile, policy: QoSPolicyKind, value: Any, name: str = "") -> None:
    try:
        if policy in _ENUMS:
            attribute, enum = _ENUMS[policy]
            if not isinstance(value, str) or value.upper() not in enum.__members__:
                raise ValueError(f"use one of {', '.join(enum.short_keys())}")
            setattr(qos, attribute, enum(enum.get_from_short_key(value)))
        elif policy == QoSPolicyKind.DEPTH:
            qos.depth = value
        elif policy in _DURATIONS:
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise ValueError("use a number of nanoseconds >= 0")
            setattr(qos, _DURATIONS[policy], Duration(nanoseconds=value))
        else:
            qos.avoid_ros_namespace_conventions = bool(value)
    except (ValueError, TypeError) as exc:
        raise InvalidQosOverridesError(f"parameter {name or policy.name.lower()!r} = {value!r} is not a QoS "
                                       f"{policy.name.lower()}: {exc}") from None


def _declare_qos_parameters(entity_type: type, node: Any, topic_name: str, qos: QoSProfile,
                            options: QoSOverridingOptions) -> None:
    """Declare (or, if declared already, read) the override parameters of one endpoint and apply them to
    `qos` in place; then run the options' callback."""
    from graphsim.transport.topics import Publisher

    kind = "publisher" if issubclass(entity_type, Publisher) else "subscription"
    suffix = f"_{options.entity_id}" if options.entity_id else ""
    prefix = f"qos_overrides.{topic_name}.{kind}{suffix}"
    description = f"{kind} QoS setting of topic {topic_name!r}{f' (id {options.entity_id!r})' if suffix else ''}"
    for policy in options.policy_kinds:
        name = f"{prefix}.{policy.name.lower()}"
        if node.has_parameter(name):
            value = node.get_parameter(name).value
        else:
            descriptor = ParameterDescriptor(description=f"{policy.name.lower()} of the {description}",
                                             read_only=True)
            value = node.declare_parameter(name, _get_qos_policy_parameter(qos, policy), descriptor).value
        _override_qos_policy_with_param(qos, policy, value, name)
    if options.callback is not None:
        result = options.callback(qos)
        if not result.successful:
            raise InvalidQosOverridesError(f"{description}: {result.reason}")


__all__ = ["InvalidQosOverridesError", "QoSOverridingOptions", "QoSPolicyKind", "QosCallbackResult",
           "QosCallbackType"]
