"""robot_state_publisher: a robot's URDF (parameter robot_description) on the TF tree.

As the C++ node: fixed joints go once to the latched /tf_static at start (and again when the description
changes), moving joints to /tf whenever /joint_states (SensorDataQoS) moves them, at most publish_frequency
times a second per joint by the message's stamps unless ignore_timestamp; mimic joints follow theirs;
frame_prefix goes before every frame; the description is republished on the latched /robot_description.
Floating joints are skipped and planar ones are fixed, as KDL has them. A missing or broken description ends
the process as the C++ node's uncaught exception does (exit code -6).
"""

import sys

import rclpy
from geometry_msgs.msg import TransformStamped
from rcl_interfaces.msg import SetParametersResult
from rclpy.duration import Duration
from rclpy.exceptions import InvalidParameterValueException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, qos_profile_sensor_data
from rclpy.time import Time
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from tf2_ros import StaticTransformBroadcaster, TransformBroadcaster

from graphsim.compat.urdf import MOVING, UrdfError, parse_urdf


def valid_frequency(value):
    return 0.0 < value <= 1000.0


FREQUENCY_RANGE = "publish_frequency must be between 0.0 (exclusive) and 1000.0"


def abort(what, kind="std::runtime_error"):
    """An uncaught C++ exception in the node: the process aborts (SIGABRT)."""
    print(f"terminate called after throwing an instance of '{kind}'\n  what():  {what}", file=sys.stderr)
    sys.exit(-6)


class RobotStatePublisher(Node):
    def __init__(self):
        super().__init__("robot_state_publisher")
        description = self.declare_parameter("robot_description", "").value
        if not description:
            abort("robot_description parameter must not be empty")
        self.description_pub = self.create_publisher(
            String, "robot_description", QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.setup(description)
        self.add_on_set_parameters_callback(self.check_update)
        self.add_post_set_parameters_callback(self.apply_update)
        try:  # the check above runs on declaring it too, as rclcpp's does
            self.publish_frequency = self.declare_parameter("publish_frequency", 20.0).value
        except InvalidParameterValueException:
            abort(f"parameter 'publish_frequency' could not be set: {FREQUENCY_RANGE}",
                  "rclcpp::exceptions::InvalidParameterValueException")
        self.frame_prefix = self.declare_parameter("frame_prefix", "").value
        self.ignore_timestamp = self.declare_parameter("ignore_timestamp", False).value
        self.tf = TransformBroadcaster(self)
        self.tf_static = StaticTransformBroadcaster(self)
        self.last_publish = {}  # joint name -> the stamp its transform was last published for (ns)
        self.last_callback = 0
        self.create_subscription(JointState, "joint_states", self.on_joint_state, qos_profile_sensor_data)
        self.publish_fixed()

    def setup(self, description):
        try:
            robot = parse_urdf(description)
        except UrdfError as exc:
            self.get_logger().error(f"Failed to parse urdf: {exc}")
            abort("Unable to initialize urdf::model from robot description")
        self.robot = robot
        for joint in robot.joints:  # KDL's segments: every link but the root
            self.get_logger().debug(f"Got segment {joint.child}")
        self.moving = {j.name: j for j in robot.joints if j.type in MOVING}
        self.fixed = {j.name: j for j in robot.joints if j.type in ("fixed", "planar")}
        self.mimic = {j.name: j.mimic for j in robot.joints if j.mimic is not None}
        self.description_pub.publish(String(data=description))
        self.get_logger().info("Robot initialized")

    def stamped(self, joint, q, stamp):
        (x, y, z), (qx, qy, qz, qw) = joint.transform(q)
        t = TransformStamped()
        t.header.stamp = stamp
        t.header.frame_id = self.frame_prefix + joint.parent
        t.child_frame_id = self.frame_prefix + joint.child
        t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = x, y, z
        t.transform.rotation.x, t.transform.rotation.y = qx, qy
        t.transform.rotation.z, t.transform.rotation.w = qz, qw
        return t

    def publish_fixed(self):
        stamp = self.get_clock().now().to_msg()
        self.tf_static.sendTransform([self.stamped(self.fixed[name], 0.0, stamp) for name in sorted(self.fixed)])

    def on_joint_state(self, state):
        if len(state.name) != len(state.position):
            if not state.position:
                self.get_logger().warn(
                    "Robot state publisher ignored a JointState message about joint(s) "
                    f"\"{state.name[0]}\"(,...) whose position member was empty.")
            else:
                self.get_logger().error("Robot state publisher ignored an invalid JointState message")
            return
        now = self.get_clock().now().nanoseconds
        if self.last_callback > now:
            self.get_logger().warn("Moved backwards in time, re-publishing joint transforms!")
            self.last_publish.clear()
        self.last_callback = now
        last = min([now, *(self.last_publish.get(name, 0) for name in state.name)])
        stamp = Time.from_msg(state.header.stamp).nanoseconds
        interval = Duration(seconds=int(1000.0 / self.publish_frequency) / 1000.0).nanoseconds
        if not (self.ignore_timestamp or stamp >= last + interval):
            return
        positions = {}
        for name, position in zip(state.name, state.position, strict=False):
            positions.setdefault(name, position)
        for name, mimic in self.mimic.items():
            if mimic.joint in positions:
                positions.setdefault(name, positions[mimic.joint] * mimic.multiplier + mimic.offset)
        self.tf.sendTransform([self.stamped(self.moving[name], positions[name], state.header.stamp)
                               for name in sorted(positions) if name in self.moving])
        for name in state.name:
            self.last_publish[name] = stamp

    def check_update(self, parameters):
        for p in parameters:
            if p.name == "robot_description":
                if not p.value:
                    return SetParametersResult(successful=False, reason="Empty URDF is not allowed")
                try:
                    parse_urdf(p.value)
                except UrdfError as exc:
                    self.get_logger().warn(f"Unable to initialize urdf::model from robot description: {exc}")
                    return SetParametersResult(successful=False,
                                               reason="Unable to initialize urdf::model from robot description")
            elif p.name == "publish_frequency" and not valid_frequency(p.value):
                return SetParametersResult(successful=False, reason=FREQUENCY_RANGE)
        return SetParametersResult(successful=True)

    def apply_update(self, parameters):
        for p in parameters:
            if p.name == "robot_description":
                self.setup(p.value)
                self.publish_fixed()
            elif p.name in ("publish_frequency", "frame_prefix", "ignore_timestamp"):
                setattr(self, p.name, p.value)


def main():
    rclpy.init(args=sys.argv)
    node = RobotStatePublisher()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
