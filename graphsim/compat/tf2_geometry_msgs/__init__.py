"""tf2_geometry_msgs: geometry_msgs data moved by a TransformStamped (and registered for Buffer.transform).

As tf2_geometry_msgs: each result takes the transform's header (its target frame and stamp); a vector is
rotated only.
"""

from __future__ import annotations

from typing import Any

from graphsim.compat.tf2_py import compose, pose_of, rotate
from graphsim.compat.tf2_ros.buffer_interface import TransformRegistration
from graphsim.msgs.geometry_msgs import (
    Point,
    PointStamped,
    Pose,
    PoseStamped,
    Quaternion,
    Vector3,
    Vector3Stamped,
)


def _header_of(transform: Any) -> Any:
    return transform.header._copy()


def do_transform_point(point: Any, transform: Any) -> Any:
    """A PointStamped in the transform's target frame."""
    p = point.point
    x, y, z = compose(pose_of(transform.transform), ((p.x, p.y, p.z), (0.0, 0.0, 0.0, 1.0)))[0]
    return PointStamped(header=_header_of(transform), point=Point(x=x, y=y, z=z))


def do_transform_vector3(vector3: Any, transform: Any) -> Any:
    """A Vector3Stamped in the transform's target frame: rotated, never translated."""
    v = vector3.vector
    x, y, z = rotate(pose_of(transform.transform)[1], (v.x, v.y, v.z))
    return Vector3Stamped(header=_header_of(transform), vector=Vector3(x=x, y=y, z=z))


def do_transform_pose(pose: Any, transform: Any) -> Any:
    """A Pose (not stamped) in the transform's target frame."""
    p, o = pose.position, pose.orientation
    (x, y, z), (qx, qy, qz, qw) = compose(pose_of(transform.transform), ((p.x, p.y, p.z), (o.x, o.y, o.z, o.w)))
    return Pose(position=Point(x=x, y=y, z=z), orientation=Quaternion(x=qx, y=qy, z=qz, w=qw))


def do_transform_pose_stamped(pose: Any, transform: Any) -> Any:
    """A PoseStamped in the transform's target frame."""
    return PoseStamped(header=_header_of(transform), pose=do_transform_pose(pose.pose, transform))


_registry = TransformRegistration()
_registry.add(PointStamped, do_transform_point)
_registry.add(Vector3Stamped, do_transform_vector3)
_registry.add(PoseStamped, do_transform_pose_stamped)

__all__ = ["do_transform_point", "do_transform_pose", "do_transform_pose_stamped", "do_transform_vector3"]
