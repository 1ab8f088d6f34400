"""turtlesim mimic: drives output/cmd_vel with the velocities of the pose on input/pose."""

import rclpy
from geometry_msgs.msg import Twist
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from turtlesim.msg import Pose


class Mimic(Node):
    def __init__(self):
        super().__init__("turtle_mimic")
        self.pub = self.create_publisher(Twist, "output/cmd_vel", 1)
        self.create_subscription(Pose, "input/pose", self.on_pose, 1)

    def on_pose(self, pose):
        twist = Twist()
        twist.linear.x = pose.linear_velocity
        twist.angular.z = pose.angular_velocity
        self.pub.publish(twist)


rclpy.init()
try:
    rclpy.spin(Mimic())
except (KeyboardInterrupt, ExternalShutdownException):
    pass
