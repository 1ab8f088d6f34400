"""Two sensors: an IMU at 10 Hz stamped on the tick, a range finder at 4 Hz stamped 20 ms late."""
import rclpy
from rclpy.duration import Duration
from rclpy.node import Node
from sensor_msgs.msg import Imu, Range


class Sensors(Node):
    def __init__(self):
        super().__init__("sensors")
        self.imu = self.create_publisher(Imu, "imu", 10)
        self.range = self.create_publisher(Range, "range", 10)
        self.create_timer(0.1, self.tick_imu)
        self.create_timer(0.25, self.tick_range)

    def tick_imu(self):
        msg = Imu()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = "imu"
        self.imu.publish(msg)

    def tick_range(self):
        msg = Range()
        msg.header.stamp = (self.get_clock().now() - Duration(nanoseconds=20_000_000)).to_msg()
        msg.range = 1.5
        self.range.publish(msg)


rclpy.init()
try:
    rclpy.spin(Sensors())
except KeyboardInterrupt:
    pass
