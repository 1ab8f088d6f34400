import sys

import rclpy
from rclpy.duration import Duration
from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.time import Time
from tf2_ros import Buffer, TransformException, TransformListener

mode = sys.argv[1]
rclpy.init()
n = Node(f"waiter_{mode}")
buf = Buffer()
lis = TransformListener(buf, n, spin_thread=(mode == "thread"))
def once():
    timer.cancel()
    t0 = n.get_clock().now()

    def waited():
        return (n.get_clock().now() - t0).nanoseconds / 1e9

    try:
        t = buf.lookup_transform("world", "robot", Time(), timeout=Duration(seconds=2.0))
        n.get_logger().info(f"{mode}: got it after {waited():.2f} s: x={t.transform.translation.x:.2f}")
    except TransformException as ex:
        n.get_logger().info(f"{mode}: failed after {waited():.2f} s: {type(ex).__name__}")
    f = buf.wait_for_transform_async("world", "robot", Time())
    f.add_done_callback(lambda f: n.get_logger().info(f"{mode}: async done {f.result().transform.translation.x:.2f}"))
timer = n.create_timer(0.05, once)
if mode == "thread":
    import time
    time.sleep(3.0)
else:
    ex = MultiThreadedExecutor() if mode == "mt" else SingleThreadedExecutor()
    ex.add_node(n)
    try:
        ex.spin()
    except KeyboardInterrupt:
        pass
