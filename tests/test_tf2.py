"""tf2_ros mirror: tf2's buffer (chains, interpolation, latest common time, errors) and the broadcaster and
listener programs of the tf2 tutorials, run unmodified."""

import math
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from graphsim.compat.tf2_py import (
    BufferCore,
    ConnectivityException,
    ExtrapolationException,
    InvalidArgumentException,
    LookupException,
    compose,
    inverse,
)
from graphsim.msgs.geometry_msgs import TransformStamped
from graphsim.timebase import Duration, Time
from tests.compat_helpers import run_programs

PROGRAMS = Path(__file__).parent / "programs" / "tf2"
S = 1_000_000_000


def stamped(parent, child, t_ns=0, x=0.0, y=0.0, yaw=0.0):
    ts = TransformStamped(child_frame_id=child)
    ts.header.frame_id = parent
    ts.header.stamp = Time(nanoseconds=t_ns).to_msg()
    ts.transform.translation.x, ts.transform.translation.y = x, y
    ts.transform.rotation.z, ts.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return ts


def xyz(ts):
    t = ts.transform.translation
    return (round(t.x, 9), round(t.y, 9), round(t.z, 9))


def test_a_chain_composes_through_the_common_ancestor():
    core = BufferCore()
    core.set_transform(stamped("world", "robot", S, x=1.0, yaw=math.pi / 2), "test")
    core.set_transform_static(stamped("robot", "laser", 0, x=0.5), "test")
    core.set_transform_static(stamped("world", "dock", 0, y=2.0), "test")
    assert xyz(core.lookup_transform_core("world", "laser", Time())) == (1.0, 0.5, 0.0)
    # laser seen from the dock: both walk up to world
    assert xyz(core.lookup_transform_core("dock", "laser", Time())) == (1.0, -1.5, 0.0)
    back = core.lookup_transform_core("laser", "world", Time())
    assert xyz(back) == (-0.5, 1.0, 0.0)
    assert back.header.frame_id == "laser" and back.child_frame_id == "world"


def test_time_zero_is_the_latest_common_time_and_other_times_interpolate():
    core = BufferCore()
    for i, x in ((1, 0.0), (2, 2.0), (3, 4.0)):
        core.set_transform(stamped("world", "robot", i * S, x=x, yaw=0.0 if i < 3 else math.pi / 2), "test")
    core.set_transform(stamped("robot", "arm", 2 * S, x=1.0), "test")
    latest = core.lookup_transform_core("world", "arm", Time())
    assert latest.header.stamp.sec == 2 and xyz(latest) == (3.0, 0.0, 0.0)  # arm's newest is at 2 s
    assert xyz(core.lookup_transform_core("world", "robot", Time(nanoseconds=S + S // 2))) == (1.0, 0.0, 0.0)
    half_turn = core.lookup_transform_core("world", "robot", Time(nanoseconds=2 * S + S // 2)).transform.rotation
    assert math.isclose(2 * math.atan2(half_turn.z, half_turn.w), math.pi / 4)  # slerp half way to 90 degrees
    with pytest.raises(ExtrapolationException, match=r"into the future.  Requested time 5\.000000000 but the "
                                                     r"latest data is at time 3\.000000000, when looking up"):
        core.lookup_transform_core("world", "robot", Time(seconds=5))
    with pytest.raises(ExtrapolationException, match="into the past"):
        core.lookup_transform_core("world", "robot", Time(nanoseconds=S // 2))
    with pytest.raises(ExtrapolationException, match=r"only time 2\.000000000 is in the buffer"):
        core.lookup_transform_core("world", "arm", Time(seconds=3))


def test_lookup_errors_are_tf2s():
    core = BufferCore()
    core.set_transform_static(stamped("a", "b"), "test")
    core.set_transform_static(stamped("c", "d"), "test")
    with pytest.raises(LookupException, match='"z" passed to lookupTransform argument source_frame does not exist'):
        core.lookup_transform_core("a", "z", Time())
    with pytest.raises(ConnectivityException, match="Could not find a connection between 'a' and 'd'"):
        core.lookup_transform_core("a", "d", Time())
    with pytest.raises(InvalidArgumentException, match="cannot be empty"):
        core.lookup_transform_core("", "b", Time())
    assert core.lookup_transform_core("q", "q", Time(seconds=1)).transform.rotation.w == 1.0  # identity, unchecked
    assert core.can_transform_core("a", "b", Time()) == (True, "")
    assert core.can_transform_core("a", "d", Time())[0] is False


def test_what_tf2_refuses_is_ignored_and_the_cache_is_bounded(monkeypatch):
    logged: list[str] = []

    class Logger:
        def error(self, text):
            logged.append(text)

        warning = error

    monkeypatch.setattr("graphsim.compat.tf2_py._logger", lambda: Logger())
    core = BufferCore(cache_time=Duration(seconds=2))
    bad = stamped("w", "r")
    bad.transform.rotation.w = 2.0
    assert not core.set_transform(bad, "me") and not core.set_transform(stamped("w", "w"), "me")
    assert not core.set_transform(stamped("w", "r", x=float("nan")), "me")
    assert [t.split(":")[0] for t in logged] == ["TF_DENORMALIZED_QUATERNION", "TF_SELF_TRANSFORM", "TF_NAN_INPUT"]
    for i in range(100):
        core.set_transform(stamped("w", "r", i * S // 10, x=float(i)), "me")
    assert len(core._links["r"].entries) == 21  # 2 s of 10 Hz behind the newest, never more
    assert not core.set_transform(stamped("w", "r", 0), "me") and logged[-1].startswith("TF_OLD_DATA")


poses = st.tuples(st.floats(-10, 10), st.floats(-10, 10), st.floats(-math.pi, math.pi))


@settings(max_examples=60, deadline=None)
@given(st.lists(poses, min_size=1, max_size=6), st.lists(poses, min_size=1, max_size=6))
def test_a_lookup_and_its_reverse_compose_to_identity(left, right):
    """Two branches under one root: source->target then target->source is the identity."""
    core = BufferCore()
    for branch, chain in (("l", left), ("r", right)):
        parent = "root"
        for i, (x, y, yaw) in enumerate(chain):
            child = f"{branch}{i}"
            core.set_transform_static(stamped(parent, child, x=x, y=y, yaw=yaw), "test")
            parent = child
    source, target = f"l{len(left) - 1}", f"r{len(right) - 1}"
    there = core.lookup_transform_core(target, source, Time())
    back = core.lookup_transform_core(source, target, Time())
    from graphsim.compat.tf2_py import pose_of

    (p, q) = compose(pose_of(there.transform), pose_of(back.transform))
    assert all(abs(c) < 1e-6 for c in p) and abs(abs(q[3]) - 1) < 1e-6
    (p2, _) = compose(inverse(pose_of(there.transform)), pose_of(there.transform))
    assert all(abs(c) < 1e-6 for c in p2)


def test_the_tutorials_broadcaster_and_listener_run_unmodified(tmp_path):
    result, logs, _ = run_programs(tmp_path, {"tf_bcast.py": f"@{PROGRAMS / 'tf_bcast.py'}",
                                           "tf_listen.py": f"@{PROGRAMS / 'tf_listen.py'}"},
                                ["tf_bcast.py", "tf_listen.py"], until=2.5)
    heard = [(t, text) for t, name, text in logs if name == "tf_listen"]
    assert heard[:2] == [(1.0, "laser in world at stamp 0.900000000: (0.900, 0.500, 0.000)"),
                         (1.0, "1 m ahead of the laser is (0.900, 1.500) in world")]
    assert heard[3] == (1.0, 'LookupException: "nowhere" passed to lookupTransform argument source_frame does '
                             "not exist. ")
    topics = result.statistics.topics  # transforms are a topic like any other: counted, traced
    assert (topics["/tf_static"].published, topics["/tf"].published, topics["/tf"].dropped) == (1, 24, 0)


@pytest.mark.parametrize(("mode", "expected"), [
    ("st", (2.05, "st: failed after 2.00 s: LookupException")),  # the listener cannot run while the timer waits
    ("mt", (1.01, "mt: got it after 0.96 s: x=7.00")),  # another thread takes /tf; polled every 20 ms
])
def test_a_lookup_with_a_timeout_waits_in_simulated_time(tmp_path, mode, expected):
    _, logs, _ = run_programs(tmp_path, {"tf_wait.py": f"@{PROGRAMS / 'tf_wait.py'}",
                                         "tf_late.py": f"@{PROGRAMS / 'tf_late.py'}"},
                              [f"tf_wait.py {mode}", "tf_late.py"], until=3.0)
    mine = [(t, text) for t, name, text in logs if name == f"waiter_{mode}"]
    assert mine[0] == (pytest.approx(expected[0]), expected[1])
    assert mine[1][1] == f"{mode}: async done 7.00"


def test_now_minus_a_duration_before_it_has_passed_says_why_and_what_to_do():
    # the tf2 time-travel tutorial's `now - 5 s`: on a robot's wall clock never negative, on graphsim's
    # clock (from 0, as ROS time from a simulator is) negative for 5 s; rclpy raises ValueError there too
    from graphsim.timebase import Duration, Time

    with pytest.raises(ValueError, match=r"subtraction leads to negative time: 1 s - 5 s; graphsim's clocks start "
                                         r"at 0.*use Time\(\) \(0; for tf2, the latest transform\)"):
        Time(seconds=1) - Duration(seconds=5)
    assert (Time(seconds=5) - Duration(seconds=5)).nanoseconds == 0
