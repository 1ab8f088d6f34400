import rclpy
from geometry_msgs.msg import TransformStamped
from rclpy.node import Node
from tf2_ros import TransformBroadcaster

rclpy.init()
n = Node("late_bcast")
br = TransformBroadcaster(n)
def tick():
    t = TransformStamped()
    t.header.stamp = n.get_clock().now().to_msg()
    t.header.frame_id = "world"
    t.child_frame_id = "robot"
    t.transform.translation.x = 7.0
    t.transform.rotation.w = 1.0
    br.sendTransform(t)
n.create_timer(1.0, tick)
rclpy.spin(n)
