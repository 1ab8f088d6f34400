"""Drives turtle1 forward, into the wall, spawns and kills turtles, and rotates with the action."""
import math

import rclpy
from geometry_msgs.msg import Twist
from rclpy.action import ActionClient
from rclpy.node import Node
from turtlesim.action import RotateAbsolute
from turtlesim.msg import Pose
from turtlesim.srv import Kill, Spawn, TeleportAbsolute


class Driver(Node):
    def __init__(self):
        super().__init__("driver")
        self.cmd = self.create_publisher(Twist, "/turtle1/cmd_vel", 10)
        self.pose = None
        self.create_subscription(Pose, "/turtle1/pose", self.on_pose, 10)
        self.spawn = self.create_client(Spawn, "/spawn")
        self.kill = self.create_client(Kill, "/kill")
        self.teleport = self.create_client(TeleportAbsolute, "/turtle1/teleport_absolute")
        self.rotate = ActionClient(self, RotateAbsolute, "/turtle1/rotate_absolute")
        self.step = 0
        self.create_timer(0.5, self.tick)

    def on_pose(self, pose):
        self.pose = pose

    def say(self, text):
        self.get_logger().info(text)

    def tick(self):
        self.step += 1
        p = self.pose
        self.say(f"{self.step}: x={p.x:.3f} y={p.y:.3f} theta={p.theta:.3f} v={p.linear_velocity:.1f}")
        if self.step == 1:
            twist = Twist()
            twist.linear.x = 2.0
            self.cmd.publish(twist)
        elif self.step == 4:
            self.spawn.call_async(Spawn.Request(x=2.0, y=2.0, name="")).add_done_callback(
                lambda f: self.say(f"spawned {f.result().name}"))
            self.spawn.call_async(Spawn.Request(name="turtle1")).add_done_callback(
                lambda f: self.say(f"spawned again: {f.result().name!r}"))
            self.kill.call_async(Kill.Request(name="nobody"))
        elif self.step == 5:
            self.teleport.call_async(TeleportAbsolute.Request(x=11.0, y=1.0, theta=0.0))
        elif self.step == 6:
            twist = Twist()
            twist.linear.x = 1.0
            self.cmd.publish(twist)
        elif self.step == 8:
            self.rotate.send_goal_async(RotateAbsolute.Goal(theta=math.pi / 2)).add_done_callback(
                lambda f: f.result().get_result_async().add_done_callback(
                    lambda r: self.say(f"rotated: status {r.result().status}, delta {r.result().result.delta:.3f}")))


rclpy.init()
rclpy.spin(Driver())
