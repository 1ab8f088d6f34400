"""Logs the first /joint_states message it takes."""
import rclpy
from sensor_msgs.msg import JointState

rclpy.init()
node = rclpy.create_node("echo_states")
seen = []


def on_state(msg):
    if not seen:
        seen.append(msg)
        node.get_logger().info(f"{list(msg.name)} {[round(p, 6) for p in msg.position]} {list(msg.velocity)}")


node.create_subscription(JointState, "joint_states", on_state, 10)
try:
    rclpy.spin(node)
except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
    pass
