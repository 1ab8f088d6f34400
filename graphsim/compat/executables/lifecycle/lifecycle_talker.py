"""lifecycle's lifecycle_talker (the managed-nodes demo): a lifecycle node /lc_talker that, once configured,
publishes "Lifecycle HelloWorld #N" on lifecycle_chatter every second, which leaves it only while active;
activating takes it 2 s (the demo's stand-in for work). Its log lines are the C++ demo's, with rclcpp's one
warning when an inactive lifecycle publisher is asked to publish."""

import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.lifecycle import Node, TransitionCallbackReturn
from std_msgs.msg import String


class LifecycleTalker(Node):
    def __init__(self):
        super().__init__("lc_talker")
        self.pub = None
        self.timer = None
        self.count = 0
        self.warned = False  # rclcpp's LifecyclePublisher warns once per deactivation

    def publish(self):
        self.count += 1
        msg = String(data=f"Lifecycle HelloWorld #{self.count}")
        log = self.get_logger()
        if not self.pub.is_activated:
            log.info("Lifecycle publisher is currently inactive. Messages are not published.")
            if not self.warned:
                self.warned = True
                rclpy.logging.get_logger("LifecyclePublisher").warning(
                    f"Trying to publish message on the topic '{self.pub.topic_name}', but the publisher is not "
                    "activated")
        else:
            log.info(f"Lifecycle publisher is active. Publishing: [{msg.data}]")
        self.pub.publish(msg)

    def on_configure(self, state):
        self.pub = self.create_lifecycle_publisher(String, "lifecycle_chatter", 10)
        self.timer = self.create_timer(1.0, self.publish)
        self.get_logger().info("on_configure() is called.")
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state):
        result = super().on_activate(state)
        self.warned = False
        self.get_logger().info("on_activate() is called.")
        time.sleep(2.0)  # the demo's important work while activating
        return result

    def on_deactivate(self, state):
        result = super().on_deactivate(state)
        self.get_logger().info("on_deactivate() is called.")
        return result

    def _release(self):
        if self.timer is not None:
            self.destroy_timer(self.timer)
        if self.pub is not None:
            self.destroy_lifecycle_publisher(self.pub)
        self.timer = self.pub = None

    def on_cleanup(self, state):
        self._release()
        self.get_logger().info("on cleanup is called.")
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state):
        self._release()
        self.get_logger().info(f"on shutdown is called from state {state.label}.")
        return TransitionCallbackReturn.SUCCESS


def main(args=None):
    rclpy.init(args=args)
    try:
        rclpy.spin(LifecycleTalker())
    except (KeyboardInterrupt, ExternalShutdownException):
        pass


if __name__ == "__main__":
    main()
