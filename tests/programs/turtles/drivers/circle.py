"""As the launch tutorial's ros2 topic pub: turtlesim1's turtle1 drives in a circle; both poses reported."""
import rclpy
from geometry_msgs.msg import Twist
from turtlesim.msg import Pose

rclpy.init()
node = rclpy.create_node("circle")
pub = node.create_publisher(Twist, "/turtlesim1/turtle1/cmd_vel", 10)
twist = Twist()
twist.linear.x, twist.angular.z = 2.0, -1.8
node.create_timer(1.0, lambda: pub.publish(twist))
poses = {}
for i in (1, 2):
    node.create_subscription(Pose, f"/turtlesim{i}/turtle1/pose", lambda m, i=i: poses.__setitem__(i, m), 10)
node.create_timer(2.0, lambda: node.get_logger().info(
    " | ".join(f"sim{i}: {p.x:.2f},{p.y:.2f},{p.theta:.2f}" for i, p in sorted(poses.items()))))
rclpy.spin(node)
