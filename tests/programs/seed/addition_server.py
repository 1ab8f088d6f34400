"""
Service server that adds two integers
"""
import rclpy
from example_interfaces.srv import AddTwoInts
from rclpy.node import Node


class AdditionServer(Node):
    """
    Service server that provides integer addition
    """

    def __init__(self):
        super().__init__('addition_server')
        # Create a service
        # - Service type: AddTwoInts (request has a and b, response has sum)
        # - Service name: 'add_two_ints'
        # - Callback function: add_callback
        self.srv = self.create_service(
            AddTwoInts,
            'add_two_ints',
            self.add_callback
        )
        self.get_logger().info('Addition service ready!')

    def add_callback(self, request, response):
        """
        Called when a client makes a request
        Args:
            request: Contains 'a' and 'b' integers
            response: Object to fill with result
        Returns:
            response: Contains 'sum' field
        """
        # Perform the addition
        response.sum = request.a + request.b
        self.get_logger().info(
            f'Request: {request.a} + {request.b} = {response.sum}'
        )
        return response


def main(args=None):
    rclpy.init(args=args)
    node = AdditionServer()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.shutdown()


if __name__ == '__main__':
    main()
