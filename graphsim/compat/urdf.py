"""Layer 7: a robot's URDF as robot_state_publisher and joint_state_publisher read it (data, never code).

parse_urdf(text) checks what urdfdom checks (one robot, unique links and
joints, joints between existing links, one root, limits on revolute and
prismatic joints, a usable axis) and raises UrdfError naming the problem.
Joint.transform(q) is the pose of the child link in the parent's frame at
joint position q, as KDL computes it: the joint's origin, then its motion
(a rotation about its axis, or a translation along it).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

from graphsim.compat.tf2_py import compose  # a pose then another, as tf2 composes transforms

Vector = tuple[float, float, float]
Quaternion = tuple[float, float, float, float]  # x, y, z, w
JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
MOVING = ("revolute", "continuous", "prismatic")


class UrdfError(ValueError):
    """A robot description that does not parse as a URDF model."""


@dataclass(frozen=True)
class Mimic:
    joint: str
    multiplier: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class Joint:
    name: str
    type: str
    parent: str
    child: str
    xyz: Vector = (0.0, 0.0, 0.0)
    rpy: Vector = (0.0, 0.0, 0.0)
    axis: Vector = (1.0, 0.0, 0.0)
    lower: float | None = None
    upper: float | None = None
    mimic: Mimic | None = None

    def transform(self, q: float = 0.0) -> tuple[Vector, Quaternion]:
        """(translation, rotation) of the child link in the parent link's frame at position q."""
        origin = (self.xyz, quaternion_from_rpy(*self.rpy))
        if self.type in ("revolute", "continuous"):
            return compose(origin, ((0.0, 0.0, 0.0), quaternion_about(self.axis, q)))
        if self.type == "prismatic":
            return compose(origin, ((self.axis[0] * q, self.axis[1] * q, self.axis[2] * q), (0.0, 0.0, 0.0, 1.0)))
        return origin


@dataclass(frozen=True)
class Robot:
    name: str
    links: tuple[str, ...]
    joints: tuple[Joint, ...]  # in the order the description lists them
    root: str

    def joint(self, name: str) -> Joint | None:
        return next((j for j in self.joints if j.name == name), None)


def parse_urdf(text: str) -> Robot:
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise UrdfError(f"the robot description is not well-formed XML ({exc})") from None
    if root.tag != "robot":
        raise UrdfError("Could not find the 'robot' element in the xml file")
    name = root.get("name")
    if not name:
        raise UrdfError("No name given for the robot.")
    links: list[str] = []
    for link in root.findall("link"):
        link_name = link.get("name")
        if not link_name:
            raise UrdfError("No name given for the link.")
        if link_name in links:
            raise UrdfError(f"link '{link_name}' is not unique.")
        links.append(link_name)
    if not links:
        raise UrdfError("No link elements found in urdf file")
    joints: list[Joint] = []
    parent_of: dict[str, str] = {}
    for element in root.findall("joint"):
        joint = _joint(element, links)
        if any(j.name == joint.name for j in joints):
            raise UrdfError(f"joint '{joint.name}' is not unique.")
        if joint.child in parent_of:
            raise UrdfError(f"link '{joint.child}' has two parents: '{parent_of[joint.child]}' and '{joint.parent}'")
        parent_of[joint.child] = joint.parent
        joints.append(joint)
    roots = [link for link in links if link not in parent_of]
    if len(roots) != 1:
        raise UrdfError(f"Two root links found: [{roots[0]}] and [{roots[1]}]" if roots else
                        "No root link found. The robot xml is not a valid tree.")
    for start in links:  # a cycle would leave some link unreachable from the root
        seen: list[str] = []
        at = start
        while at in parent_of:
            if at in seen:
                raise UrdfError(f"the joints make a cycle through link '{at}'; the robot xml is not a valid tree.")
            seen.append(at)
            at = parent_of[at]
    for joint in joints:
        if joint.mimic is not None and all(j.name != joint.mimic.joint for j in joints):
            raise UrdfError(f"joint '{joint.name}' mimics '{joint.mimic.joint}', which does not exist")
    return Robot(name, tuple(links), tuple(joints), roots[0])


def _floats(text: str | None, default: Vector, what: str) -> Vector:
    if text is None:
        return default
    try:
        values = [float(v) for v in text.split()]
    except ValueError:
        raise UrdfError(f"{what}: {text!r} is not three numbers") from None
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise UrdfError(f"{what}: {text!r} is not three finite numbers")
    return values[0], values[1], values[2]


def _joint(element: ET.Element, links: list[str]) -> Joint:
    name = element.get("name")
    if not name:
        raise UrdfError("unnamed joint found")
    kind = element.get("type", "")
    if kind not in JOINT_TYPES:
        raise UrdfError(f"Joint [{name}] has no known type [{kind}]")
    ends = {}
    for end in ("parent", "child"):
        tag = element.find(end)
        link = tag.get("link") if tag is not None else None
        if not link:
            raise UrdfError(f"No {end} link specified for joint [{name}]")
        if link not in links:
            raise UrdfError(f"{end} link [{link}] of joint [{name}] not found")
        ends[end] = link
    origin = element.find("origin")
    xyz = _floats(origin.get("xyz") if origin is not None else None, (0.0, 0.0, 0.0), f"joint [{name}] origin xyz")
    rpy = _floats(origin.get("rpy") if origin is not None else None, (0.0, 0.0, 0.0), f"joint [{name}] origin rpy")
    axis_tag = element.find("axis")
    axis = _floats(axis_tag.get("xyz") if axis_tag is not None else None, (1.0, 0.0, 0.0), f"joint [{name}] axis")
    norm = math.sqrt(sum(a * a for a in axis))
    if kind in MOVING and norm == 0:
        raise UrdfError(f"Malformed axis element for joint [{name}]: the axis has no length")
    if norm:
        axis = (axis[0] / norm, axis[1] / norm, axis[2] / norm)
    limit = element.find("limit")
    if kind in ("revolute", "prismatic") and limit is None:
        raise UrdfError(f"Joint [{name}] is of type {kind.upper()} but it does not specify limits")
    lower = upper = None
    if limit is not None:
        try:
            lower, upper = float(limit.get("lower", 0.0)), float(limit.get("upper", 0.0))
        except ValueError:
            raise UrdfError(f"joint [{name}] limit: lower and upper must be numbers") from None
    mimic_tag = element.find("mimic")
    mimic = None
    if mimic_tag is not None:
        if not mimic_tag.get("joint"):
            raise UrdfError(f"joint [{name}] mimic: no joint named")
        try:
            mimic = Mimic(mimic_tag.get("joint", ""), float(mimic_tag.get("multiplier", 1.0)),
                          float(mimic_tag.get("offset", 0.0)))
        except ValueError:
            raise UrdfError(f"joint [{name}] mimic: multiplier and offset must be numbers") from None
    return Joint(name, kind, ends["parent"], ends["child"], xyz, rpy, axis, lower, upper, mimic)


# -- rigid transforms ----------------------------------------------------------------------------------
def quaternion_from_rpy(roll: float, pitch: float, yaw: float) -> Quaternion:
    """URDF's rpy: roll about x, then pitch about y, then yaw about z (fixed axes)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def quaternion_about(axis: Vector, angle: float) -> Quaternion:
    s = math.sin(angle / 2)
    return axis[0] * s, axis[1] * s, axis[2] * s, math.cos(angle / 2)
