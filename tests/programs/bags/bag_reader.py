"""A node that plays a bag's /chatter back, one message per timer tick, with rosbag2_py (the reading tutorial's
pattern)."""
import sys

import rclpy
import rosbag2_py
from rclpy.node import Node
from rclpy.serialization import deserialize_message
from std_msgs.msg import String


class BagReader(Node):
    def __init__(self, bag):
        super().__init__('bag_reader')
        self.reader = rosbag2_py.SequentialReader()
        self.reader.open(rosbag2_py._storage.StorageOptions(uri=bag, storage_id='mcap'),
                         rosbag2_py._storage.ConverterOptions('', ''))
        types = {t.name: t.type for t in self.reader.get_all_topics_and_types()}
        self.get_logger().info(f'topics {types}')
        self.reader.set_filter(rosbag2_py.StorageFilter(topics=['/chatter', 'chatter']))
        self.publisher = self.create_publisher(String, 'chatter_again', 10)
        self.timer = self.create_timer(0.1, self.tick)

    def tick(self):
        while self.reader.has_next():
            topic, data, stamp = self.reader.read_next()
            msg = deserialize_message(data, String)
            self.publisher.publish(msg)
            self.get_logger().info(f'{topic} at {stamp / 1e9:.1f}: {msg.data}')
            return
        self.get_logger().info('bag done')
        self.timer.cancel()
        raise SystemExit(0)


def main():
    rclpy.init()
    node = BagReader(sys.argv[1])
    try:
        rclpy.spin(node)
    except SystemExit:
        pass
    rclpy.try_shutdown()


if __name__ == '__main__':
    main()
