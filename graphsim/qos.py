"""Layer 2: QoS profiles, policies, presets and offered-vs-requested matching.

Enum values are ROS 2's (ROS2-BEHAVIOUR A1); presets are A3; matching is A7.
"""

from __future__ import annotations

import contextlib
import warnings
from collections.abc import Iterator
from enum import IntEnum
from typing import Any, NamedTuple

from graphsim.errors import QoSError
from graphsim.kernel_errors import InvalidArgumentTypeError
from graphsim.timebase import Duration, as_duration


class _Policy(IntEnum):
    """rclpy's QoSPolicyEnum: short keys are the lowercase names (the old RMW_ aliases left out)."""

    @classmethod
    def short_keys(cls) -> list[str]:
        return [name.lower() for name in cls.__members__ if not name.startswith("RMW_")]

    @classmethod
    def get_from_short_key(cls, name: str) -> int:
        return cls[name.upper()].value

    @property
    def short_key(self) -> str:
        return self.name.lower()


class HistoryPolicy(_Policy):
    SYSTEM_DEFAULT = 0
    KEEP_LAST = 1
    KEEP_ALL = 2
    UNKNOWN = 3
    # rclpy still accepts the old rmw names
    RMW_QOS_POLICY_HISTORY_SYSTEM_DEFAULT = 0
    RMW_QOS_POLICY_HISTORY_KEEP_LAST = 1
    RMW_QOS_POLICY_HISTORY_KEEP_ALL = 2


class ReliabilityPolicy(_Policy):
    SYSTEM_DEFAULT = 0
    RELIABLE = 1
    BEST_EFFORT = 2
    UNKNOWN = 3
    BEST_AVAILABLE = 4
    RMW_QOS_POLICY_RELIABILITY_SYSTEM_DEFAULT = 0
    RMW_QOS_POLICY_RELIABILITY_RELIABLE = 1
    RMW_QOS_POLICY_RELIABILITY_BEST_EFFORT = 2


class DurabilityPolicy(_Policy):
    SYSTEM_DEFAULT = 0
    TRANSIENT_LOCAL = 1
    VOLATILE = 2
    UNKNOWN = 3
    BEST_AVAILABLE = 4
    RMW_QOS_POLICY_DURABILITY_SYSTEM_DEFAULT = 0
    RMW_QOS_POLICY_DURABILITY_TRANSIENT_LOCAL = 1
    RMW_QOS_POLICY_DURABILITY_VOLATILE = 2


class LivelinessPolicy(_Policy):
    SYSTEM_DEFAULT = 0
    AUTOMATIC = 1
    MANUAL_BY_TOPIC = 3
    UNKNOWN = 4
    BEST_AVAILABLE = 5
    RMW_QOS_POLICY_LIVELINESS_SYSTEM_DEFAULT = 0
    RMW_QOS_POLICY_LIVELINESS_AUTOMATIC = 1
    RMW_QOS_POLICY_LIVELINESS_MANUAL_BY_TOPIC = 3


_UNSPECIFIED = Duration()


MAX_DEPTH = 2**31 - 1  # DDS HistoryQosPolicy.depth and ResourceLimits are int32


class QoSProfile:
    """A QoS profile as in rclpy: QoSProfile(depth=10), QoSProfile(history=..., ...).

    Durations accept a Duration or seconds; 0 means unspecified (infinite).
    """

    __slots__ = (
        "_depth",
        "avoid_ros_namespace_conventions",
        "deadline",
        "durability",
        "history",
        "lifespan",
        "liveliness",
        "liveliness_lease_duration",
        "reliability",
    )

    def __init__(
        self,
        *,
        history: HistoryPolicy | int | None = None,
        depth: int | None = None,
        reliability: ReliabilityPolicy | int = ReliabilityPolicy.RELIABLE,
        durability: DurabilityPolicy | int = DurabilityPolicy.VOLATILE,
        deadline: Duration | float = _UNSPECIFIED,
        lifespan: Duration | float = _UNSPECIFIED,
        liveliness: LivelinessPolicy | int = LivelinessPolicy.SYSTEM_DEFAULT,
        liveliness_lease_duration: Duration | float = _UNSPECIFIED,
        avoid_ros_namespace_conventions: bool = False,
    ) -> None:
        if history is None:
            if depth is None:
                raise QoSError(
                    "QoSProfile needs a history and/or a depth: pass depth=N for KEEP_LAST(N) "
                    "or history=HistoryPolicy.KEEP_ALL"
                )
            history = HistoryPolicy.KEEP_LAST
        self.history = _policy(HistoryPolicy, history, "history")
        if depth is None:
            if self.history == HistoryPolicy.KEEP_LAST:
                raise QoSError("QoSProfile(history=KEEP_LAST) needs a depth: pass depth=N")
            depth = 0
        self.depth = depth
        self.reliability = _policy(ReliabilityPolicy, reliability, "reliability")
        self.durability = _policy(DurabilityPolicy, durability, "durability")
        self.liveliness = _policy(LivelinessPolicy, liveliness, "liveliness")
        self.deadline = as_duration(deadline, what="QoS deadline")
        self.lifespan = as_duration(lifespan, what="QoS lifespan")
        self.liveliness_lease_duration = as_duration(liveliness_lease_duration, what="QoS liveliness_lease_duration")
        self.avoid_ros_namespace_conventions = bool(avoid_ros_namespace_conventions)

    @property
    def depth(self) -> int:
        return self._depth

    @depth.setter
    def depth(self, depth: int) -> None:
        if isinstance(depth, bool) or not isinstance(depth, int):
            raise InvalidArgumentTypeError(f"QoS depth must be an int, got {type(depth).__name__} {depth!r}")
        if depth < 0 or depth > MAX_DEPTH:
            raise QoSError(f"QoS depth must be in [0, {MAX_DEPTH}] (DDS's history depth is an int32), got {depth}; "
                           "use e.g. depth=10")
        if depth == 0 and self.history == HistoryPolicy.KEEP_LAST:
            warnings.warn("A zero depth with KEEP_LAST doesn't make sense; no data could be stored. This will be "
                          "interpreted as SYSTEM_DEFAULT", UserWarning, stacklevel=3)
        self._depth = depth

    def _fields(self) -> tuple[Any, ...]:
        return tuple(getattr(self, s) for s in self.__slots__)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, QoSProfile) and self._fields() == other._fields()

    def __hash__(self) -> int:
        return hash(self._fields())

    def __repr__(self) -> str:
        return (
            f"QoSProfile(history={self.history.name}, depth={self.depth}, reliability={self.reliability.name}, "
            f"durability={self.durability.name}, deadline={self.deadline.nanoseconds}ns, "
            f"lifespan={self.lifespan.nanoseconds}ns, liveliness={self.liveliness.name}, "
            f"liveliness_lease_duration={self.liveliness_lease_duration.nanoseconds}ns)"
        )

    def copy(self, **changes: Any) -> QoSProfile:
        values: dict[str, Any] = {s.lstrip("_"): getattr(self, s) for s in self.__slots__}
        values.update(changes)
        return QoSProfile(**values)

    def get_c_qos_profile(self) -> _RmwProfile:
        """rclpy's view of the profile as rmw holds it; `to_dict()` gives QoSProfile(**...) back."""
        return _RmwProfile({s.lstrip("_"): getattr(self, s) for s in self.__slots__})

    def short(self) -> str:
        """Compact text for tables and traces, e.g. 'KEEP_LAST(10) RELIABLE VOLATILE'."""
        hist = f"KEEP_LAST({self.depth})" if self.history == HistoryPolicy.KEEP_LAST else self.history.name
        text = f"{hist} {self.reliability.name} {self.durability.name}"
        if self.deadline.nanoseconds:
            text += f" deadline={self.deadline.seconds():g}s"
        if self.lifespan.nanoseconds:
            text += f" lifespan={self.lifespan.seconds():g}s"
        return text


class _RmwProfile:
    """A QoS profile's values, frozen (what rclpy's rmw_qos_profile_t is to Python code)."""

    __slots__ = ("_values",)

    def __init__(self, values: dict[str, Any]) -> None:
        self._values = values

    def to_dict(self) -> dict[str, Any]:
        return dict(self._values)


def _policy(enum: type[IntEnum], value: int, what: str) -> Any:
    try:
        return enum(value)
    except ValueError:
        names = ", ".join(m.name for m in enum)
        raise QoSError(f"unknown {what} policy {value!r}; use one of {names}") from None


def qos_from(qos: QoSProfile | int, *, what: str = "qos_profile") -> QoSProfile:
    """An int means QoSProfile(depth=N) (ROS2-BEHAVIOUR A2)."""
    if isinstance(qos, QoSProfile):
        return qos
    if isinstance(qos, int) and not isinstance(qos, bool):
        if qos < 0:
            raise QoSError(f"{what}: history depth must be greater than or equal to zero, got {qos}; use e.g. 10")
        return QoSProfile(depth=qos)  # (its own range check names the upper bound)
    raise InvalidArgumentTypeError(f"{what}: Expected QoSProfile or int, but received {type(qos)!r} ({qos!r}); pass "
                                   "a QoSProfile or a history depth such as 10")


# -- presets (ROS2-BEHAVIOUR A3) --------------------------------------------
qos_profile_system_default = QoSProfile(
    history=HistoryPolicy.SYSTEM_DEFAULT,
    reliability=ReliabilityPolicy.SYSTEM_DEFAULT,
    durability=DurabilityPolicy.SYSTEM_DEFAULT,
)
qos_profile_default = QoSProfile(depth=10)
qos_profile_sensor_data = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT)
qos_profile_services_default = QoSProfile(depth=10)
qos_profile_parameters = QoSProfile(depth=1000)
qos_profile_parameter_events = QoSProfile(depth=1000)
qos_profile_action_status_default = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
qos_profile_rosout_default = QoSProfile(depth=1000, durability=DurabilityPolicy.TRANSIENT_LOCAL, lifespan=10.0)
# rmw's "unknown" profile: what an endpoint info says before it is filled in (no endpoint may use it)
qos_profile_unknown = QoSProfile(history=HistoryPolicy.UNKNOWN, depth=0, reliability=ReliabilityPolicy.UNKNOWN,
                                 durability=DurabilityPolicy.UNKNOWN, liveliness=LivelinessPolicy.UNKNOWN)


PRESETS = (qos_profile_system_default, qos_profile_default, qos_profile_sensor_data, qos_profile_services_default,
           qos_profile_parameters, qos_profile_parameter_events, qos_profile_action_status_default,
           qos_profile_rosout_default, qos_profile_unknown)


@contextlib.contextmanager
def presets_kept() -> Iterator[None]:
    """Put the presets back as they were afterwards. The programs of a launch share this Python process's
    preset objects, as rclpy's module objects; one that changes a preset in place changes it for the others
    of its launch, but must not change it for whatever runs next in this process (a run would then depend
    on the runs before it)."""
    saved = [[getattr(p, s) for s in QoSProfile.__slots__] for p in PRESETS]
    try:
        yield
    finally:
        for profile, values in zip(PRESETS, saved, strict=True):
            for slot, value in zip(QoSProfile.__slots__, values, strict=True):
                setattr(profile, slot, value)


# -- resolution of SYSTEM_DEFAULT and BEST_AVAILABLE -------------------------
def resolve_offered(qos: QoSProfile) -> QoSProfile:
    """A publisher's effective profile.

    graphsim's model: SYSTEM_DEFAULT means the DDS defaults (KEEP_LAST 10 if no
    depth, RELIABLE, VOLATILE, AUTOMATIC); BEST_AVAILABLE on a publisher offers
    the strongest level (RELIABLE, TRANSIENT_LOCAL, AUTOMATIC).
    """
    return _resolve(qos, ReliabilityPolicy.RELIABLE, DurabilityPolicy.TRANSIENT_LOCAL)


def resolve_requested(qos: QoSProfile, offered: list[QoSProfile]) -> QoSProfile:
    """A subscription's effective profile given the publishers already there.

    BEST_AVAILABLE asks for RELIABLE / TRANSIENT_LOCAL only when every existing
    publisher offers it (and there is at least one), else the weaker level, so
    it matches them all.
    """
    rel = ReliabilityPolicy.BEST_EFFORT
    if offered and all(p.reliability == ReliabilityPolicy.RELIABLE for p in offered):
        rel = ReliabilityPolicy.RELIABLE
    dur = DurabilityPolicy.VOLATILE
    if offered and all(p.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in offered):
        dur = DurabilityPolicy.TRANSIENT_LOCAL
    return _resolve(qos, rel, dur)


def _resolve(qos: QoSProfile, best_rel: ReliabilityPolicy, best_dur: DurabilityPolicy) -> QoSProfile:
    changes: dict[str, Any] = {}
    if qos.history == HistoryPolicy.SYSTEM_DEFAULT:
        changes["history"] = HistoryPolicy.KEEP_LAST
        changes["depth"] = qos.depth or 10
    if qos.reliability == ReliabilityPolicy.SYSTEM_DEFAULT:
        changes["reliability"] = ReliabilityPolicy.RELIABLE
    elif qos.reliability == ReliabilityPolicy.BEST_AVAILABLE:
        changes["reliability"] = best_rel
    if qos.durability == DurabilityPolicy.SYSTEM_DEFAULT:
        changes["durability"] = DurabilityPolicy.VOLATILE
    elif qos.durability == DurabilityPolicy.BEST_AVAILABLE:
        changes["durability"] = best_dur
    if qos.liveliness in (LivelinessPolicy.SYSTEM_DEFAULT, LivelinessPolicy.BEST_AVAILABLE):
        changes["liveliness"] = LivelinessPolicy.AUTOMATIC
    for bad, enum in (
        ("history", HistoryPolicy.UNKNOWN),
        ("reliability", ReliabilityPolicy.UNKNOWN),
        ("durability", DurabilityPolicy.UNKNOWN),
        ("liveliness", LivelinessPolicy.UNKNOWN),
    ):
        if getattr(qos, bad) == enum:
            raise QoSError(f"QoS {bad} UNKNOWN cannot be used for an endpoint; choose a concrete policy")
    resolved = qos.copy(**changes) if changes else qos
    if resolved.history == HistoryPolicy.KEEP_LAST and resolved.depth == 0:
        raise QoSError("QoS KEEP_LAST with depth 0 keeps no samples; use depth >= 1 (e.g. 10) or KEEP_ALL")
    return resolved


# -- compatibility (ROS2-BEHAVIOUR A7) ---------------------------------------
class QoSPolicyKind(IntEnum):
    """rmw_qos_policy_kind_t (rclpy.qos.QoSPolicyKind): which policy made a pair incompatible, an
    incompatible-QoS event's last_policy_kind."""

    INVALID = 1 << 0
    DURABILITY = 1 << 1
    DEADLINE = 1 << 2
    LIVELINESS = 1 << 3
    RELIABILITY = 1 << 4
    HISTORY = 1 << 5
    LIFESPAN = 1 << 6
    DEPTH = 1 << 7
    LIVELINESS_LEASE_DURATION = 1 << 8
    AVOID_ROS_NAMESPACE_CONVENTIONS = 1 << 9


class Compatibility(NamedTuple):
    compatible: bool
    reason: str  # "" when compatible
    policy: str  # the last incompatible policy's name, "" when compatible


def check_compatibility(offered: QoSProfile, requested: QoSProfile) -> Compatibility:
    """Does a publisher's offered QoS satisfy a subscription's requested QoS?

    History and depth never make a pair incompatible. Both profiles must be
    resolved (no SYSTEM_DEFAULT / BEST_AVAILABLE left).
    """
    reasons: list[str] = []
    policy = ""
    if offered.reliability == ReliabilityPolicy.BEST_EFFORT and requested.reliability == ReliabilityPolicy.RELIABLE:
        reasons.append("Best effort publisher and reliable subscription")
        policy = "RELIABILITY"
    if (
        offered.durability == DurabilityPolicy.VOLATILE
        and requested.durability == DurabilityPolicy.TRANSIENT_LOCAL
    ):
        reasons.append("Volatile publisher and transient local subscription")
        policy = "DURABILITY"
    od, rd = offered.deadline.nanoseconds, requested.deadline.nanoseconds
    if rd and not od:
        reasons.append("Subscription has a deadline, but publisher does not")
        policy = "DEADLINE"
    elif rd and od > rd:
        reasons.append("Subscription deadline is less than publisher deadline")
        policy = "DEADLINE"
    if (
        offered.liveliness == LivelinessPolicy.AUTOMATIC
        and requested.liveliness == LivelinessPolicy.MANUAL_BY_TOPIC
    ):
        reasons.append("Publisher's liveliness is automatic and subscription's is manual by topic")
        policy = "LIVELINESS"
    ol, rl = offered.liveliness_lease_duration.nanoseconds, requested.liveliness_lease_duration.nanoseconds
    if rl and not ol:
        reasons.append("Subscription has a liveliness lease duration, but publisher does not")
        policy = "LIVELINESS"
    elif rl and ol > rl:
        reasons.append("Subscription liveliness lease duration is less than publisher")
        policy = "LIVELINESS"
    if reasons:
        return Compatibility(False, "; ".join(reasons), policy)
    return Compatibility(True, "", "")
