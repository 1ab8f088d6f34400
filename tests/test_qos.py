import warnings

import pytest

from graphsim import QoSError
from graphsim.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
    check_compatibility,
    qos_from,
    qos_profile_action_status_default,
    qos_profile_parameters,
    qos_profile_rosout_default,
    qos_profile_sensor_data,
    qos_profile_services_default,
    resolve_offered,
    resolve_requested,
)


def test_enum_values_are_ros_values():  # ROS2-BEHAVIOUR A1
    assert [HistoryPolicy.SYSTEM_DEFAULT, HistoryPolicy.KEEP_LAST, HistoryPolicy.KEEP_ALL, HistoryPolicy.UNKNOWN] \
        == [0, 1, 2, 3]
    assert (ReliabilityPolicy.RELIABLE, ReliabilityPolicy.BEST_EFFORT, ReliabilityPolicy.BEST_AVAILABLE) == (1, 2, 4)
    assert (DurabilityPolicy.TRANSIENT_LOCAL, DurabilityPolicy.VOLATILE, DurabilityPolicy.BEST_AVAILABLE) == (1, 2, 4)
    assert (LivelinessPolicy.AUTOMATIC, LivelinessPolicy.MANUAL_BY_TOPIC, LivelinessPolicy.UNKNOWN,
            LivelinessPolicy.BEST_AVAILABLE) == (1, 3, 4, 5)
    assert QoSProfile(depth=1).deadline.nanoseconds == 0  # unspecified = infinite


def test_int_means_keep_last_reliable_volatile():  # ROS2-BEHAVIOUR A2
    q = qos_from(7)
    assert (q.history, q.depth, q.reliability, q.durability) == (
        HistoryPolicy.KEEP_LAST, 7, ReliabilityPolicy.RELIABLE, DurabilityPolicy.VOLATILE)


def test_bad_profiles():  # ROS2-BEHAVIOUR A2
    with pytest.raises(ValueError, match="depth must be greater than or equal to zero"):
        qos_from(-1)
    with pytest.raises(TypeError, match="Expected QoSProfile or int"):
        qos_from("10")  # type: ignore[arg-type]
    with pytest.raises(QoSError, match="history and/or a depth"):
        QoSProfile()
    with pytest.raises(ValueError):
        QoSProfile(depth=-3)
    with pytest.raises(QoSError, match="unknown reliability policy 9"):
        QoSProfile(depth=1, reliability=9)


def test_presets():  # ROS2-BEHAVIOUR A3
    assert qos_profile_sensor_data.short() == "KEEP_LAST(5) BEST_EFFORT VOLATILE"
    assert qos_profile_services_default.short() == "KEEP_LAST(10) RELIABLE VOLATILE"
    assert qos_profile_parameters.depth == 1000
    assert qos_profile_action_status_default.short() == "KEEP_LAST(1) RELIABLE TRANSIENT_LOCAL"
    assert qos_profile_rosout_default.lifespan.nanoseconds == 10 * 10**9


@pytest.mark.parametrize(
    "offered, requested, policy, reason",
    [
        (dict(reliability=ReliabilityPolicy.BEST_EFFORT), dict(), "RELIABILITY",
         "Best effort publisher and reliable subscription"),
        (dict(), dict(durability=DurabilityPolicy.TRANSIENT_LOCAL), "DURABILITY",
         "Volatile publisher and transient local subscription"),
        (dict(), dict(deadline=1.0), "DEADLINE", "Subscription has a deadline, but publisher does not"),
        (dict(deadline=2.0), dict(deadline=1.0), "DEADLINE", "Subscription deadline is less than publisher deadline"),
        (dict(liveliness=LivelinessPolicy.AUTOMATIC), dict(liveliness=LivelinessPolicy.MANUAL_BY_TOPIC),
         "LIVELINESS", "Publisher's liveliness is automatic and subscription's is manual by topic"),
        (dict(), dict(liveliness_lease_duration=1.0), "LIVELINESS",
         "Subscription has a liveliness lease duration, but publisher does not"),
        (dict(liveliness_lease_duration=3.0), dict(liveliness_lease_duration=1.0), "LIVELINESS",
         "Subscription liveliness lease duration is less than publisher"),
    ],
)
def test_incompatible_pairs(offered, requested, policy, reason):  # ROS2-BEHAVIOUR A7
    c = check_compatibility(resolve_offered(QoSProfile(depth=1, **offered)),
                            resolve_requested(QoSProfile(depth=1, **requested), []))
    assert (c.compatible, c.policy, c.reason) == (False, policy, reason)


def test_history_and_depth_never_make_a_pair_incompatible():  # ROS2-BEHAVIOUR A7
    pub = QoSProfile(history=HistoryPolicy.KEEP_ALL)
    sub = QoSProfile(depth=1)
    assert check_compatibility(resolve_offered(pub), resolve_requested(sub, [])).compatible
    strong = QoSProfile(depth=3, durability=DurabilityPolicy.TRANSIENT_LOCAL, deadline=0.5)
    assert check_compatibility(strong, QoSProfile(depth=100, deadline=1.0)).compatible


def test_best_available_and_system_default_resolution():
    pub = resolve_offered(QoSProfile(depth=4, reliability=ReliabilityPolicy.BEST_AVAILABLE,
                                     durability=DurabilityPolicy.BEST_AVAILABLE))
    assert (pub.reliability, pub.durability) == (ReliabilityPolicy.RELIABLE, DurabilityPolicy.TRANSIENT_LOCAL)
    be = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
    sub = resolve_requested(QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_AVAILABLE), [be, pub])
    assert sub.reliability == ReliabilityPolicy.BEST_EFFORT
    sys = resolve_offered(QoSProfile(history=HistoryPolicy.SYSTEM_DEFAULT, reliability=ReliabilityPolicy.SYSTEM_DEFAULT,
                                     durability=DurabilityPolicy.SYSTEM_DEFAULT))
    assert sys.short() == "KEEP_LAST(10) RELIABLE VOLATILE"
    with pytest.warns(UserWarning, match="A zero depth with KEEP_LAST doesn't make sense"):
        zero = QoSProfile(depth=0)  # rclpy warns here; graphsim refuses it when an endpoint is made
    with pytest.raises(QoSError, match="depth 0 keeps no samples"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        resolve_offered(zero)
