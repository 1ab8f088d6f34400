"""tf2_ros static_transform_publisher: one latched transform on /tf_static, from its command line.

New-style flags (--x --y --z, --qx --qy --qz --qw or --roll --pitch --yaw, --frame-id, --child-frame-id) or
the deprecated positional forms (x y z yaw pitch roll frame child, or x y z qx qy qz qw frame child). Its
node is static_transform_publisher_ and 16 random characters (seeded, as every program's random is), with
the transform as parameters (translation.x ... rotation.w, frame_id, child_frame_id).
"""

import math
import random
import string
import sys

import rclpy
from geometry_msgs.msg import TransformStamped
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.utilities import remove_ros_args
from tf2_ros.static_transform_broadcaster import StaticTransformBroadcaster

USAGE = ("usage: static_transform_publisher [--x X] [--y Y] [--z Z] [--qx QX] [--qy QY] [--qz QZ] [--qw QW] "
         "[--roll ROLL] [--pitch PITCH] [--yaw YAW] --frame-id FRAME_ID --child-frame-id CHILD_FRAME_ID")
FLOATS = ("--x", "--y", "--z", "--qx", "--qy", "--qz", "--qw", "--roll", "--pitch", "--yaw")


def quaternion_from_rpy(roll, pitch, yaw):
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def parse(args):
    """{x, y, z, qx, qy, qz, qw, frame_id, child_frame_id}, or raises ValueError with tf2_ros's words."""
    values = {"x": 0.0, "y": 0.0, "z": 0.0, "qx": 0.0, "qy": 0.0, "qz": 0.0, "qw": 1.0}
    rpy, frames, positional, seen = {}, {}, [], set()
    i = 0
    while i < len(args):
        arg = args[i]
        if arg in ("-h", "--help"):
            return None
        if arg in FLOATS or arg in ("--frame-id", "--child-frame-id"):
            if i == len(args) - 1:
                raise ValueError(f"Not enough arguments for {arg}")
            i += 1
            if arg in ("--frame-id", "--child-frame-id"):
                frames[arg[2:].replace("-", "_")] = args[i]
            else:
                try:
                    number = float(args[i])
                except ValueError:
                    raise ValueError(f"Failed to parse {arg} argument as float") from None
                (rpy if arg in ("--roll", "--pitch", "--yaw") else values)[arg[2:]] = number
                seen.add("rpy" if arg in ("--roll", "--pitch", "--yaw") else
                         "quat" if arg.startswith("--q") else "trans")
        else:
            positional.append(arg)
        i += 1
    if "rpy" in seen and "quat" in seen:
        raise ValueError("Cannot specify both quaternion and Euler rotations")
    if "rpy" in seen:
        values["qx"], values["qy"], values["qz"], values["qw"] = quaternion_from_rpy(
            rpy.get("roll", 0.0), rpy.get("pitch", 0.0), rpy.get("yaw", 0.0))
    if len(positional) in (8, 9):
        rclpy.logging.get_logger("static_transform_publisher").warning(
            "Old-style arguments are deprecated; see --help for new-style arguments")
        if frames or seen:
            raise ValueError("Cannot specify both new-style (flags) and old-style (arguments)")
        try:
            numbers = [float(a) for a in positional[:len(positional) - 2]]
        except ValueError:
            raise ValueError("Failed to parse an old-style argument as float") from None
        values["x"], values["y"], values["z"] = numbers[:3]
        if len(positional) == 8:
            yaw, pitch, roll = numbers[3:6]
            values["qx"], values["qy"], values["qz"], values["qw"] = quaternion_from_rpy(roll, pitch, yaw)
        else:
            values["qx"], values["qy"], values["qz"], values["qw"] = numbers[3:7]
        frames = {"frame_id": positional[-2], "child_frame_id": positional[-1]}
    elif positional:
        raise ValueError("Extra unparsed arguments on command-line")
    if not frames.get("frame_id"):
        raise ValueError("Frame id must not be empty")
    if not frames.get("child_frame_id"):
        raise ValueError("Child frame id must not be empty")
    return {**values, **frames}


def main():
    rclpy.init(args=sys.argv)
    try:
        spec = parse(remove_ros_args(sys.argv)[1:])
    except ValueError as exc:
        rclpy.logging.get_logger("static_transform_publisher").error(
            f"error parsing command line arguments: {exc}")
        print(USAGE)
        return 1
    if spec is None:
        print(USAGE)
        return 0
    suffix = "".join(random.choice(string.ascii_letters + string.digits) for _ in range(16))
    overrides = [Parameter(f"translation.{k}", value=spec[k]) for k in "xyz"]
    overrides += [Parameter(f"rotation.{k}", value=spec[f"q{k}"]) for k in "xyzw"]
    overrides += [Parameter("frame_id", value=spec["frame_id"]), Parameter("child_frame_id",
                                                                           value=spec["child_frame_id"])]
    node = Node(f"static_transform_publisher_{suffix}", parameter_overrides=overrides,
                automatically_declare_parameters_from_overrides=True)
    t = TransformStamped()
    t.header.stamp = node.get_clock().now().to_msg()
    t.header.frame_id, t.child_frame_id = spec["frame_id"], spec["child_frame_id"]
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = spec["x"], spec["y"], spec["z"]
    r = t.transform.rotation
    r.x, r.y, r.z, r.w = spec["qx"], spec["qy"], spec["qz"], spec["qw"]
    broadcaster = StaticTransformBroadcaster(node)
    broadcaster.sendTransform(t)
    node.get_logger().info(
        "Spinning until stopped - publishing transform\n"
        f"translation: ('{spec['x']:f}', '{spec['y']:f}', '{spec['z']:f}')\n"
        f"rotation: ('{spec['qx']:f}', '{spec['qy']:f}', '{spec['qz']:f}', '{spec['qw']:f}')\n"
        f"from '{spec['frame_id']}' to '{spec['child_frame_id']}'")
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    return 0


sys.exit(main())
