"""
Action server that computes Fibonacci sequence with feedback
"""
import time

import rclpy
from action_tutorials_interfaces.action import Fibonacci
from rclpy.action import ActionServer
from rclpy.node import Node


class FibonacciActionServer(Node):
    """
    Action server that generates Fibonacci sequences
    """

    def __init__(self):
        super().__init__('fibonacci_action_server')
        # Create an action server
        self._action_server = ActionServer(
            self,
            Fibonacci,
            'fibonacci',
            self.execute_callback
        )
        self.get_logger().info('Fibonacci action server ready!')

    def execute_callback(self, goal_handle):
        """
        Execute the Fibonacci sequence generation
        Args:
            goal_handle: Contains the goal and allows sending feedback
        """
        self.get_logger().info('Executing goal...')
        # Get the requested sequence length from goal
        order = goal_handle.request.order
        # Initialize the sequence
        sequence = [0, 1]
        # Generate the sequence
        for i in range(1, order):
            # Check if cancellation was requested
            if goal_handle.is_cancel_requested:
                goal_handle.canceled()
                self.get_logger().info('Goal canceled')
                return Fibonacci.Result()
            # Calculate next number
            sequence.append(sequence[i] + sequence[i-1])
            # Send feedback
            feedback = Fibonacci.Feedback()
            feedback.partial_sequence = sequence
            goal_handle.publish_feedback(feedback)
            self.get_logger().info(f'Feedback: {sequence}')
            # Simulate computation time
            time.sleep(1)
        # Goal completed successfully
        goal_handle.succeed()
        # Return the result
        result = Fibonacci.Result()
        result.sequence = sequence
        self.get_logger().info(f'Result: {sequence}')
        return result


def main(args=None):
    rclpy.init(args=args)
    node = FibonacciActionServer()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.shutdown()


if __name__ == '__main__':
    main()
