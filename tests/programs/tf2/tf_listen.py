import rclpy
import tf2_geometry_msgs  # noqa: F401
from geometry_msgs.msg import PointStamped
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.time import Time
from tf2_ros import TransformException
from tf2_ros.buffer import Buffer
from tf2_ros.transform_listener import TransformListener


class Listen(Node):
    def __init__(self):
        super().__init__("tf_listen")
        self.tf_buffer = Buffer()
        self.tf_listener = TransformListener(self.tf_buffer, self)
        self.create_timer(1.0, self.on_timer)

    def on_timer(self):
        try:
            t = self.tf_buffer.lookup_transform("world", "laser", Time())
        except TransformException as ex:
            self.get_logger().info(f"Could not transform laser to world: {ex}")
            return
        tr = t.transform.translation
        self.get_logger().info(f"laser in world at stamp {t.header.stamp.sec}.{t.header.stamp.nanosec:09d}: "
                               f"({tr.x:.3f}, {tr.y:.3f}, {tr.z:.3f})")
        p = PointStamped()
        p.header.frame_id = "laser"
        p.header.stamp = t.header.stamp
        p.point.x = 1.0
        out = self.tf_buffer.transform(p, "world")
        self.get_logger().info(
            f"1 m ahead of the laser is ({out.point.x:.3f}, {out.point.y:.3f}) in {out.header.frame_id}")
        try:
            self.tf_buffer.lookup_transform("world", "laser", self.get_clock().now() + Duration(seconds=5))
        except TransformException as ex:
            self.get_logger().info(f"future: {type(ex).__name__}: {ex}")
        try:
            self.tf_buffer.lookup_transform("world", "nowhere", Time())
        except TransformException as ex:
            self.get_logger().info(f"{type(ex).__name__}: {ex}")


rclpy.init()
try:
    rclpy.spin(Listen())
except KeyboardInterrupt:
    pass
