"""tf2_py: tf2's BufferCore and exceptions, for the tf2_ros mirror.

A frame's transforms to its parent are kept per child frame, newest last, for `cache_time` behind the newest
(static ones for ever); a lookup walks both frames up to their common ancestor and composes the links, each
one interpolated at the requested time (translation linearly, rotation by slerp). Time zero asks for the
latest time every link of the chain has data for, as tf2's getLatestCommonTime. What tf2 would refuse at
insertion (a frame its own parent, an empty id, NaN, a quaternion far from unit length, data older than the
cache) is ignored with tf2's error on the `tf2` logger, as tf2 does; a lookup raises tf2's exceptions.
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from itertools import takewhile
from typing import Any

from graphsim.msgs.geometry_msgs import Quaternion, Transform, TransformStamped, Vector3
from graphsim.timebase import Duration, Time

Vec = tuple[float, float, float]
Quat = tuple[float, float, float, float]
Pose = tuple[Vec, Quat]  # a transform: the child's origin and orientation in its parent
IDENTITY: Pose = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
MAX_GRAPH_DEPTH = 1000  # tf2's: a longer walk up means the tree has a loop


class TransformException(Exception):
    """tf2's base exception."""


class LookupException(TransformException):
    pass


class ConnectivityException(TransformException):
    pass


class ExtrapolationException(TransformException):
    pass


class InvalidArgumentException(TransformException):
    pass


class TimeoutException(TransformException):
    pass


# -- the math ----------------------------------------------------------------------------------
def quat_multiply(a: Quat, b: Quat) -> Quat:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def rotate(q: Quat, v: Vec) -> Vec:
    """v rotated by the unit quaternion q."""
    x, y, z, w = q
    tx, ty, tz = 2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])
    return (v[0] + w * tx + y * tz - z * ty, v[1] + w * ty + z * tx - x * tz, v[2] + w * tz + x * ty - y * tx)


def compose(a: Pose, b: Pose) -> Pose:
    """a then b: the pose b (given in a's frame) in a's parent."""
    ra = rotate(a[1], b[0])
    return ((a[0][0] + ra[0], a[0][1] + ra[1], a[0][2] + ra[2]), quat_multiply(a[1], b[1]))


def inverse(a: Pose) -> Pose:
    x, y, z, w = a[1]
    conj = (-x, -y, -z, w)
    t = rotate(conj, a[0])
    return ((-t[0], -t[1], -t[2]), conj)


def slerp(a: Quat, b: Quat, f: float) -> Quat:
    dot = sum(p * q for p, q in zip(a, b, strict=True))
    if dot < 0:  # the shorter way round
        b, dot = (-b[0], -b[1], -b[2], -b[3]), -dot
    if dot > 0.9995:  # nearly the same: linear, then normalised
        q = tuple(p + f * (r - p) for p, r in zip(a, b, strict=True))
    else:
        theta = math.acos(dot)
        s = math.sin(theta)
        wa, wb = math.sin((1 - f) * theta) / s, math.sin(f * theta) / s
        q = tuple(wa * p + wb * r for p, r in zip(a, b, strict=True))
    n = math.sqrt(sum(c * c for c in q))
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


def pose_of(transform: Any) -> Pose:
    t, r = transform.translation, transform.rotation
    return (t.x, t.y, t.z), (r.x, r.y, r.z, r.w)


def transform_of(pose: Pose) -> Any:
    (x, y, z), (qx, qy, qz, qw) = pose
    return Transform(translation=Vector3(x=x, y=y, z=z), rotation=Quaternion(x=qx, y=qy, z=qz, w=qw))


def _logger() -> Any:
    """tf2's console output: the program's logger named tf2."""
    from graphsim.compat.rclpy.logging import get_logger

    return get_logger("tf2")


def _ns(time: Any) -> int:
    if isinstance(time, Time):
        return time.nanoseconds
    if hasattr(time, "sec") and hasattr(time, "nanosec"):  # a builtin_interfaces Time message
        return int(time.sec) * 1_000_000_000 + int(time.nanosec)
    raise TypeError(f"time must be an rclpy.time.Time or a builtin_interfaces.msg.Time, got {time!r}")


def _secs(ns: int) -> str:
    return f"{ns / 1e9:.9f}"


def _stamp(entry: tuple[int, str, Pose]) -> int:
    return entry[0]


class _Link:
    """One child frame's transforms to its parent: (stamp ns, parent, pose), oldest first."""

    __slots__ = ("entries", "static")

    def __init__(self, static: bool) -> None:
        self.static = static
        self.entries: list[tuple[int, str, Pose]] = []

    def latest(self) -> int:
        return 0 if self.static else self.entries[-1][0]

    def at(self, t: int) -> tuple[str, Pose] | str:
        """(parent, pose) at time t (0: the newest), or why not (an extrapolation message)."""
        entries = self.entries
        if self.static or t == 0:
            return entries[-1][1], entries[-1][2]
        oldest, newest = entries[0][0], entries[-1][0]
        if len(entries) == 1:
            if t == oldest:
                return entries[0][1], entries[0][2]
            return (f"Lookup would require extrapolation at time {_secs(t)}, but only time {_secs(oldest)} is in "
                    "the buffer")
        if t > newest:
            return (f"Lookup would require extrapolation into the future.  Requested time {_secs(t)} but the "
                    f"latest data is at time {_secs(newest)}")
        if t < oldest:
            return (f"Lookup would require extrapolation into the past.  Requested time {_secs(t)} but the "
                    f"earliest data is at time {_secs(oldest)}")
        i = bisect_left(entries, t, key=_stamp)
        after = entries[i]
        if after[0] == t:
            return after[1], after[2]
        before = entries[i - 1]
        if before[1] != after[1]:  # the parent changed between them: no interpolating across that
            return before[1], before[2]
        f = (t - before[0]) / (after[0] - before[0])
        (p0, q0), (p1, q1) = before[2], after[2]
        return before[1], (tuple(a + f * (b - a) for a, b in zip(p0, p1, strict=True)),  # type: ignore[return-value]
                           slerp(q0, q1, f))


class BufferCore:
    """tf2::BufferCore: transforms set, then looked up between any two frames of one tree."""

    def __init__(self, cache_time: Duration | None = None) -> None:
        self._cache_ns = (cache_time or Duration(seconds=10)).nanoseconds
        self._links: dict[str, _Link] = {}
        self._frames: dict[str, None] = {}  # every frame named so far, parents too, in order first seen

    # -- setting ---------------------------------------------------------------------
    def set_transform(self, transform: Any, authority: str) -> bool:
        return self._set(transform, authority, static=False)

    def set_transform_static(self, transform: Any, authority: str) -> bool:
        return self._set(transform, authority, static=True)

    def _set(self, ts: Any, authority: str, *, static: bool) -> bool:
        if not isinstance(ts, TransformStamped):
            raise TypeError(f"transform must be a geometry_msgs.msg.TransformStamped, got {type(ts).__name__}")
        parent, child = ts.header.frame_id.lstrip("/"), ts.child_frame_id.lstrip("/")
        pose = pose_of(ts.transform)
        problem = ""
        if child == parent:
            problem = (f'TF_SELF_TRANSFORM: Ignoring transform from authority "{authority}" with frame_id and '
                       f'child_frame_id  "{child}" because they are the same')
        elif not child:
            problem = (f'TF_NO_CHILD_FRAME_ID: Ignoring transform from authority "{authority}" because '
                       "child_frame_id not set")
        elif not parent:
            problem = (f'TF_NO_FRAME_ID: Ignoring transform with child_frame_id "{child}"  from authority '
                       f'"{authority}" because frame_id not set')
        elif any(math.isnan(c) for c in (*pose[0], *pose[1])):
            problem = (f'TF_NAN_INPUT: Ignoring transform for child_frame_id "{child}" from authority '
                       f'"{authority}" because of a nan value in the transform')
        elif abs(sum(c * c for c in pose[1]) - 1) > 10e-3:
            q = " ".join(f"{c:f}" for c in pose[1])
            problem = (f'TF_DENORMALIZED_QUATERNION: Ignoring transform for child_frame_id "{child}" from '
                       f'authority "{authority}" because of an invalid quaternion in the transform ({q})')
        if problem:
            _logger().error(problem)
            return False
        n = math.sqrt(sum(c * c for c in pose[1]))
        pose = (pose[0], (pose[1][0] / n, pose[1][1] / n, pose[1][2] / n, pose[1][3] / n))
        stamp = _ns(ts.header.stamp)
        link = self._links.get(child)
        if link is None or link.static != static:
            link = self._links[child] = _Link(static)
        entries = link.entries
        if static:
            entries.clear()
            entries.append((stamp, parent, pose))
        else:
            if entries and stamp < entries[-1][0] - self._cache_ns:
                _logger().warning(
                    f"TF_OLD_DATA ignoring data from the past for frame {child} at time {stamp / 1e9:g} according "
                    f"to authority {authority}\nPossible reasons are listed at "
                    "http://wiki.ros.org/tf/Errors%20explained")
                return False
            i = bisect_right(entries, stamp, key=_stamp)
            if i and entries[i - 1][0] == stamp:
                entries[i - 1] = (stamp, parent, pose)  # the same stamp again: the newer data wins
            else:
                entries.insert(i, (stamp, parent, pose))
            oldest_kept = bisect_left(entries, entries[-1][0] - self._cache_ns, key=_stamp)
            if oldest_kept:  # bounded: cache_time behind the newest
                del entries[:oldest_kept]
        self._frames.setdefault(parent)
        self._frames.setdefault(child)
        return True

    def clear(self) -> None:
        """Forget every dynamic transform (static ones stay, as in tf2)."""
        for child in [c for c, link in self._links.items() if not link.static]:
            del self._links[child]

    # -- looking up ------------------------------------------------------------------
    def _check_frame(self, frame: Any, argument: str) -> str:
        if not isinstance(frame, str):
            raise TypeError(f"{argument} must be a str, got {type(frame).__name__}")
        if not frame:
            raise InvalidArgumentException(f"Invalid argument passed to lookupTransform argument {argument} in tf2 "
                                           "frame_ids cannot be empty")
        if frame.startswith("/"):
            raise InvalidArgumentException(f'Invalid argument "{frame}" passed to lookupTransform argument '
                                           f"{argument} in tf2 frame_ids cannot start with a '/' like: ")
        if frame not in self._frames:
            raise LookupException(f'"{frame}" passed to lookupTransform argument {argument} does not exist. ')
        return frame

    def _up(self, frame: str, t: int) -> list[tuple[str, Pose]]:
        """frame and its ancestors, each with its pose in `frame`'s terms: [(ancestor, T_ancestor_frame)]."""
        chain = [(frame, IDENTITY)]
        pose = IDENTITY
        while True:
            link = self._links.get(frame)
            if link is None:
                return chain
            found = link.at(t)
            if isinstance(found, str):
                raise ExtrapolationException(found)
            frame, step = found
            pose = compose(step, pose)
            chain.append((frame, pose))
            if len(chain) > MAX_GRAPH_DEPTH:
                raise LookupException("The tf tree is invalid because it contains a loop.")

    def _common_time(self, target: str, source: str) -> int:
        """tf2's latest common time of the links between two frames (0 if every one of them is static)."""
        def path(frame: str) -> list[tuple[str, _Link | None]]:  # up to the root, by each newest parent
            out: list[tuple[str, _Link | None]] = []
            while (link := self._links.get(frame)) is not None and len(out) <= MAX_GRAPH_DEPTH:
                out.append((frame, link))
                frame = link.entries[-1][1]
            return [*out, (frame, None)]

        up_source, up_target = path(source), path(target)
        in_target = {frame for frame, _ in up_target}
        meet = next((frame for frame, _ in up_source if frame in in_target), None)
        def below_meet(step: tuple[str, _Link | None]) -> bool:
            return step[0] != meet

        chain = [*takewhile(below_meet, up_source), *takewhile(below_meet, up_target)]
        stamps = [link.latest() for _, link in chain if link is not None and not link.static]
        return min(stamps) if stamps else 0

    def _lookup(self, target: str, source: str, time: Any) -> tuple[Pose, int]:
        t = _ns(time)
        self._check_frame(target, "target_frame")
        self._check_frame(source, "source_frame")
        if t == 0:
            t = self._common_time(target, source)
        where = f", when looking up transform from frame [{source}] to frame [{target}]"
        try:
            up_source, up_target = self._up(source, t), self._up(target, t)
        except ExtrapolationException as exc:
            raise ExtrapolationException(f"{exc}{where}") from None
        in_target = dict(up_target)
        for frame, pose in up_source:
            if frame in in_target:
                return compose(inverse(in_target[frame]), pose), t
        raise ConnectivityException(f"Could not find a connection between '{target}' and '{source}' because they "
                                    "are not part of the same tree.Tf has two or more unconnected trees.")

    def lookup_transform_core(self, target_frame: str, source_frame: str, time: Any) -> Any:
        """The transform that takes data in source_frame into target_frame, at `time` (0: the latest)."""
        if target_frame == source_frame and isinstance(target_frame, str) and target_frame:
            pose, t = IDENTITY, _ns(time)
        else:
            pose, t = self._lookup(target_frame, source_frame, time)
        out = TransformStamped(child_frame_id=source_frame, transform=transform_of(pose))
        out.header.frame_id = target_frame
        out.header.stamp = Time(nanoseconds=t).to_msg()
        return out

    def lookup_transform_full_core(self, target_frame: str, target_time: Any, source_frame: str, source_time: Any,
                                   fixed_frame: str) -> Any:
        """source_frame at source_time into fixed_frame, then fixed_frame into target_frame at target_time."""
        to_fixed = self.lookup_transform_core(fixed_frame, source_frame, source_time)
        to_target = self.lookup_transform_core(target_frame, fixed_frame, target_time)
        pose = compose(pose_of(to_target.transform), pose_of(to_fixed.transform))
        out = TransformStamped(child_frame_id=source_frame, transform=transform_of(pose))
        out.header.frame_id = target_frame
        out.header.stamp = to_target.header.stamp
        return out

    def can_transform_core(self, target_frame: str, source_frame: str, time: Any) -> tuple[bool, str]:
        try:
            self.lookup_transform_core(target_frame, source_frame, time)
        except TransformException as exc:
            return False, str(exc)
        return True, ""

    def can_transform_full_core(self, target_frame: str, target_time: Any, source_frame: str, source_time: Any,
                                fixed_frame: str) -> tuple[bool, str]:
        try:
            self.lookup_transform_full_core(target_frame, target_time, source_frame, source_time, fixed_frame)
        except TransformException as exc:
            return False, str(exc)
        return True, ""

    def get_latest_common_time(self, target_frame: str, source_frame: str) -> Time:
        self._check_frame(target_frame, "target_frame")
        self._check_frame(source_frame, "source_frame")
        return Time(nanoseconds=self._common_time(target_frame, source_frame))

    def _getFrameStrings(self) -> list[str]:  # tf2_py's name
        return list(self._frames)

    def all_frames_as_yaml(self) -> str:
        lines = []
        for child, link in self._links.items():
            stamps = [e[0] for e in link.entries]
            rate = 0.0 if link.static or len(stamps) < 2 else (len(stamps) - 1) / ((stamps[-1] - stamps[0]) / 1e9)
            lines += [f"{child}: ", f"  parent: '{link.entries[-1][1]}'", "  broadcaster: 'default_authority'",
                      f"  rate: {rate:.3f}", f"  most_recent_transform: {stamps[-1] / 1e9:.6f}",
                      f"  oldest_transform: {stamps[0] / 1e9:.6f}", "  buffer_length: "
                      f"{(stamps[-1] - stamps[0]) / 1e9:.3f}"]
        return "\n".join(lines) + ("\n" if lines else "")

    def all_frames_as_string(self) -> str:
        return "".join(f"Frame {child} exists with parent {link.entries[-1][1]}.\n"
                       for child, link in self._links.items())
