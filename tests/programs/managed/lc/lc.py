import rclpy
from rclpy.lifecycle import Node, State, TransitionCallbackReturn
from std_msgs.msg import String


class LcTalker(Node):
    def __init__(self):
        super().__init__('lc_talker')
        self.pub = None
        self.timer = None
        self.count = 0

    def on_configure(self, state: State) -> TransitionCallbackReturn:
        self.pub = self.create_lifecycle_publisher(String, 'lifecycle_chatter', 10)
        self.timer = self.create_timer(1.0, self.publish)
        self.get_logger().info('on_configure() is called.')
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: State) -> TransitionCallbackReturn:
        self.get_logger().info('on_activate() is called.')
        return super().on_activate(state)

    def publish(self):
        self.count += 1
        msg = String(data=f'Lifecycle HelloWorld #{self.count}')
        if self.pub is not None and self.pub.is_activated:
            self.get_logger().info(f'Lifecycle publisher is active. Publishing: [{msg.data}]')
        else:
            self.get_logger().info('Lifecycle publisher is currently inactive. Messages are not published.')
        self.pub.publish(msg)


rclpy.init()
rclpy.spin(LcTalker())
