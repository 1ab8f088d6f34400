"""Looks up a transform through robot_state_publisher's TF tree and logs it."""
import sys

import rclpy
from rclpy.time import Time
from sensor_msgs.msg import JointState
from tf2_ros import Buffer, TransformListener

rclpy.init()
node = rclpy.create_node("look")
buffer = Buffer()
listener = TransformListener(buffer, node)
pub = node.create_publisher(JointState, "joint_states", 10)
target, source = sys.argv[1], sys.argv[2]


def send():
    msg = JointState()
    msg.header.stamp = node.get_clock().now().to_msg()
    msg.name = ["tilt", "swivel", "periscope"]
    msg.position = [-0.3, 1.5707963267948966, 0.1]
    pub.publish(msg)


def look():
    t = buffer.lookup_transform(target, source, Time())
    p, q = t.transform.translation, t.transform.rotation
    node.get_logger().info(f"{target}->{source} {p.x:.6f} {p.y:.6f} {p.z:.6f} {q.x:.6f} {q.y:.6f} {q.z:.6f} {q.w:.6f}")


node.create_timer(0.1, send)
node.create_timer(1.0, look)
try:
    rclpy.spin(node)
except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
    pass
