import rclpy
from rclpy.node import Node
from std_msgs.msg import String


class Talker(Node):
    def __init__(self):
        super().__init__("talker")
        self.declare_parameter("rate_hz", 2.0)
        self.declare_parameter("greeting", "hello")
        rate = self.get_parameter("rate_hz").value
        self.pub = self.create_publisher(String, "chatter", 10)
        self.count = 0
        self.timer = self.create_timer(1.0 / rate, self.tick)

    def tick(self):
        self.count += 1
        msg = String()
        msg.data = f"{self.get_parameter('greeting').value} {self.count}"
        self.pub.publish(msg)
        self.get_logger().info(f"Publishing: {msg.data}")


def main(args=None):
    rclpy.init(args=args)
    node = Talker()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
