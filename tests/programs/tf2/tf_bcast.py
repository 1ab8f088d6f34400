import math

import rclpy
from geometry_msgs.msg import TransformStamped
from rclpy.node import Node
from tf2_ros import TransformBroadcaster
from tf2_ros.static_transform_broadcaster import StaticTransformBroadcaster


def quaternion_from_euler(ai, aj, ak):
    ai, aj, ak = ai / 2.0, aj / 2.0, ak / 2.0
    ci, si = math.cos(ai), math.sin(ai)
    cj, sj = math.cos(aj), math.sin(aj)
    ck, sk = math.cos(ak), math.sin(ak)
    cc, cs, sc, ss = ci * ck, ci * sk, si * ck, si * sk
    return [cj * sc - sj * cs, cj * ss + sj * cc, cj * cs - sj * sc, cj * cc + sj * ss]


class Bcast(Node):
    def __init__(self):
        super().__init__("tf_bcast")
        self.br = TransformBroadcaster(self)
        self.static = StaticTransformBroadcaster(self)
        t = TransformStamped()
        t.header.stamp = self.get_clock().now().to_msg()
        t.header.frame_id = "robot"
        t.child_frame_id = "laser"
        t.transform.translation.x = 0.5
        t.transform.rotation.w = 1.0
        self.static.sendTransform(t)
        self.create_timer(0.1, self.tick)

    def tick(self):
        now = self.get_clock().now()
        t = TransformStamped()
        t.header.stamp = now.to_msg()
        t.header.frame_id = "world"
        t.child_frame_id = "robot"
        s = now.nanoseconds / 1e9
        t.transform.translation.x = s  # drives along x at 1 m/s, facing +y (yaw 90 deg)
        q = quaternion_from_euler(0, 0, math.pi / 2)
        t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w = q
        self.br.sendTransform(t)


rclpy.init()
try:
    rclpy.spin(Bcast())
except KeyboardInterrupt:
    pass
