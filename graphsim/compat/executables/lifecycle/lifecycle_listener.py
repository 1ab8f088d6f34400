"""lifecycle's lifecycle_listener: /lc_listener prints what lifecycle_chatter carries and each of /lc_talker's
transitions (its ~/transition_event), as the C++ demo does."""

import rclpy
from lifecycle_msgs.msg import TransitionEvent
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from std_msgs.msg import String


class LifecycleListener(Node):
    def __init__(self):
        super().__init__("lc_listener")
        self.create_subscription(String, "lifecycle_chatter", self.data_callback, 10)
        self.create_subscription(TransitionEvent, "/lc_talker/transition_event", self.notification_callback, 10)

    def data_callback(self, msg):
        self.get_logger().info(f"data_callback: {msg.data}")

    def notification_callback(self, msg):
        self.get_logger().info(
            f"notify callback: Transition from state {msg.start_state.label} to {msg.goal_state.label}")


def main(args=None):
    rclpy.init(args=args)
    try:
        rclpy.spin(LifecycleListener())
    except (KeyboardInterrupt, ExternalShutdownException):
        pass


if __name__ == "__main__":
    main()
