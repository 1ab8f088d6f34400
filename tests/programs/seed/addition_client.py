"""
Service client that requests integer addition
"""
import sys

import rclpy
from example_interfaces.srv import AddTwoInts
from rclpy.node import Node


class AdditionClient(Node):
    """
    Service client that calls the addition service
    """

    def __init__(self):
        super().__init__('addition_client')
        # Create a client
        self.client = self.create_client(AddTwoInts, 'add_two_ints')
        # Wait for the service to be available
        while not self.client.wait_for_service(timeout_sec=1.0):
            self.get_logger().info('Waiting for service to be available...')

    def send_request(self, a, b):
        """
        Send an addition request
        Args:
            a: First integer
            b: Second integer
        Returns:
            Future object that will contain the response
        """
        request = AddTwoInts.Request()
        request.a = a
        request.b = b
        self.get_logger().info(f'Sending request: {a} + {b}')
        # Call the service asynchronously
        future = self.client.call_async(request)
        return future


def main(args=None):
    rclpy.init(args=args)
    # Get numbers from command line arguments
    if len(sys.argv) != 3:
        print('Usage: addition_client <a> <b>')
        return
    a = int(sys.argv[1])
    b = int(sys.argv[2])
    node = AdditionClient()
    future = node.send_request(a, b)
    # Wait for the result
    rclpy.spin_until_future_complete(node, future)
    if future.result() is not None:
        response = future.result()
        node.get_logger().info(f'Result: {response.sum}')
    else:
        node.get_logger().error('Service call failed!')
    node.destroy_node()
    rclpy.shutdown()


if __name__ == '__main__':
    main()
