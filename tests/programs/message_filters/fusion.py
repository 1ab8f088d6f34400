"""Pairs IMU and range messages whose stamps are within 50 ms; exact pairs of IMU with itself; a cache."""
import message_filters
import rclpy
from rclpy.node import Node
from rclpy.time import Time
from sensor_msgs.msg import Imu, Range


class Fusion(Node):
    def __init__(self):
        super().__init__("fusion")
        imu = message_filters.Subscriber(self, Imu, "imu")
        rng = message_filters.Subscriber(self, Range, "range", qos_profile=5)
        self.sync = message_filters.ApproximateTimeSynchronizer([imu, rng], queue_size=10, slop=0.05)
        self.sync.registerCallback(self.fused)
        self.cache = message_filters.Cache(imu, cache_size=3)
        twin = message_filters.Subscriber(self, Imu, "imu")
        exact = message_filters.TimeSynchronizer([imu, twin], 5)
        exact.registerCallback(self.exact, "tag")
        self.exact_pairs = 0
        self.create_timer(1.0, self.report)

    def fused(self, imu, rng):
        t_imu = Time.from_msg(imu.header.stamp).nanoseconds / 1e9
        t_rng = Time.from_msg(rng.header.stamp).nanoseconds / 1e9
        self.get_logger().info(f"fused imu@{t_imu:.2f} with range@{t_rng:.2f}")

    def exact(self, a, b, tag):
        self.exact_pairs += 1

    def report(self):
        latest = self.cache.getLastestTime()
        kept = len(self.cache.getInterval(self.cache.getOldestTime(), latest))
        self.get_logger().info(f"cache holds {kept}, newest at {latest.nanoseconds / 1e9:.2f}; "
                               f"exact pairs {self.exact_pairs}; on {self.sync.queues[0].__len__()} imu stamps")


rclpy.init()
try:
    rclpy.spin(Fusion())
except KeyboardInterrupt:
    pass
