"""joint_state_publisher: /joint_states for a robot's movable joints, at `rate` Hz (10).

The description comes from the robot_description parameter, else from the latched robot_description topic
(robot_state_publisher publishes it). Each free joint (revolute, continuous, prismatic; not a mimic one)
holds its zeros.NAME parameter, or 0, or the middle of its limits when 0 is outside them; a joint named on a
topic of source_list takes the latest position published there. Mimic joints follow theirs (use_mimic_tags).
Positions always (publish_default_positions), velocities and efforts as zeros when asked.
"""

import math
import sys

import rclpy
from rclpy.exceptions import ParameterUninitializedException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from graphsim.compat.urdf import MOVING, UrdfError, parse_urdf


class JointStatePublisher(Node):
    def __init__(self):
        super().__init__("joint_state_publisher", automatically_declare_parameters_from_overrides=True)
        self.rate = self.parameter("rate", 10)
        self.use_mimic_tags = self.parameter("use_mimic_tags", True)
        self.publish_positions = self.parameter("publish_default_positions", True)
        self.publish_velocities = self.parameter("publish_default_velocities", False)
        self.publish_efforts = self.parameter("publish_default_efforts", False)
        self.sources = {}  # joint name -> position from a source_list topic
        if not self.has_parameter("source_list"):
            self.declare_parameter("source_list", Parameter.Type.STRING_ARRAY)
        try:
            sources = self.get_parameter("source_list").value
        except ParameterUninitializedException:  # declared by type only: no topics
            sources = []
        for topic in sources:
            self.create_subscription(JointState, topic, self.on_source, 10)
        self.joints = []
        self.publisher = self.create_publisher(JointState, "joint_states", 10)
        description = self.parameter("robot_description", "")
        if description:
            self.configure(description)
        else:
            self.get_logger().info("Waiting for robot_description to be published on the robot_description topic...")
            self.create_subscription(String, "robot_description", lambda msg: self.configure(msg.data),
                                     QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.create_timer(1.0 / self.rate, self.publish)

    def parameter(self, name, default):
        if not self.has_parameter(name):
            self.declare_parameter(name, default)
        return self.get_parameter(name).value

    def configure(self, description):
        try:
            robot = parse_urdf(description)
        except UrdfError as exc:
            self.get_logger().error(f"Failed to parse the robot description: {exc}")
            return
        self.joints = [j for j in robot.joints if j.type in MOVING]
        self.values = {}
        for joint in self.joints:
            lower, upper = (-math.pi, math.pi) if joint.type == "continuous" else (joint.lower, joint.upper)
            zero = 0.0 if lower is None or upper is None or lower <= 0.0 <= upper else (lower + upper) / 2
            if self.has_parameter(f"zeros.{joint.name}"):
                zero = float(self.get_parameter(f"zeros.{joint.name}").value)
            self.values[joint.name] = zero

    def on_source(self, msg):
        for name, position in zip(msg.name, msg.position, strict=False):
            self.sources[name] = position

    def position(self, joint, seen=()):
        mimic = joint.mimic if self.use_mimic_tags else None
        if mimic is not None and mimic.joint in self.values and joint.name not in seen:  # a mimic cycle ends
            leader = next(j for j in self.joints if j.name == mimic.joint)
            return self.position(leader, (*seen, joint.name)) * mimic.multiplier + mimic.offset
        return self.sources.get(joint.name, self.values[joint.name])

    def publish(self):
        if not self.joints:
            return
        msg = JointState()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.name = [j.name for j in self.joints]
        if self.publish_positions:
            msg.position = [float(self.position(j)) for j in self.joints]
        if self.publish_velocities:
            msg.velocity = [0.0] * len(self.joints)
        if self.publish_efforts:
            msg.effort = [0.0] * len(self.joints)
        self.publisher.publish(msg)


def main():
    rclpy.init(args=sys.argv)
    node = JointStatePublisher()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
