"""A node that records what it hears on /chatter into a bag with rosbag2_py (the Jazzy tutorial's pattern)."""
import rclpy
import rosbag2_py
from rclpy.node import Node
from rclpy.serialization import serialize_message
from std_msgs.msg import String


class BagRecorder(Node):
    def __init__(self):
        super().__init__('bag_recorder')
        self.writer = rosbag2_py.SequentialWriter()
        storage = rosbag2_py.StorageOptions(uri='my_bag', storage_id='mcap')
        self.writer.open(storage, rosbag2_py.ConverterOptions('', ''))
        self.writer.create_topic(rosbag2_py.TopicMetadata(
            id=0, name='chatter', type='std_msgs/msg/String', serialization_format='cdr'))
        self.create_subscription(String, 'chatter', self.heard, 10)

    def heard(self, msg):
        self.writer.write('chatter', serialize_message(msg), self.get_clock().now().nanoseconds)


def main():
    rclpy.init()
    node = BagRecorder()
    rclpy.spin(node)  # the launch's end (Ctrl-C) ends it; the writer closes with the process
    rclpy.shutdown()


if __name__ == '__main__':
    main()
