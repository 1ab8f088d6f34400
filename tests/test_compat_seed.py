"""The textbook's programs, unmodified, under the launcher (issue: rclpy compatibility)."""

from tests.compat_helpers import run_programs, seed

FIB_CLIENT = """
import rclpy
from rclpy.action import ActionClient
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from action_tutorials_interfaces.action import Fibonacci


class FibonacciClient(Node):
    def __init__(self, cancel_at):
        super().__init__('fibonacci_client')
        self._client = ActionClient(self, Fibonacci, 'fibonacci')
        self._cancel_at = cancel_at

    def send(self, order):
        self._client.wait_for_server()
        goal = Fibonacci.Goal()
        goal.order = order
        fut = self._client.send_goal_async(goal, feedback_callback=self.on_feedback)
        fut.add_done_callback(self.on_goal)

    def on_goal(self, future):
        self._gh = future.result()
        self.get_logger().info('Goal accepted' if self._gh.accepted else 'Goal rejected')
        self._gh.get_result_async().add_done_callback(self.on_result)
        if self._cancel_at:
            self._timer = self.create_timer(self._cancel_at, self.cancel)

    def cancel(self):
        self._timer.cancel()
        self._gh.cancel_goal_async().add_done_callback(self.on_cancel)

    def on_cancel(self, future):
        n = len(future.result().goals_canceling)
        self.get_logger().info('Cancel accepted' if n else 'Cancel rejected')

    def on_feedback(self, msg):
        self.get_logger().info(f'Feedback: {list(msg.feedback.partial_sequence)}')

    def on_result(self, future):
        r = future.result()
        self.get_logger().info(f'Result: {list(r.result.sequence)} status {r.status}')
        rclpy.shutdown()


def main():
    import sys
    cancel_at = float(sys.argv[1]) if len(sys.argv) > 1 else 0.0
    try:
        rclpy.init()
        node = FibonacciClient(cancel_at)
        node.send(5)
        rclpy.spin(node)
    except ExternalShutdownException:
        pass


if __name__ == '__main__':
    main()
"""


def test_greeting_pair(tmp_path):  # seed: 1 Hz, #0..#4 published at 1..5 s and received
    result, logs, out = run_programs(
        tmp_path, {"greeting_publisher.py": seed("greeting_publisher.py"),
                   "greeting_subscriber.py": seed("greeting_subscriber.py")},
        ["greeting_publisher.py", "greeting_subscriber.py"], until=5.5)
    assert logs[:2] == [(0.0, "greeting_publisher", "Greeting Publisher started!"),
                        (0.0, "greeting_subscriber", "Greeting Subscriber started!")]
    assert logs[2:] == [x for i in range(5) for x in (
        (i + 1.0, "greeting_publisher", f'Publishing: "Hello ROS 2! Message #{i}"'),
        (i + 1.0, "greeting_subscriber", f'Received: "Hello ROS 2! Message #{i}"'))]
    assert result.exit_code == 0 and "Traceback" not in out
    assert '[INFO] [1.000000000] [greeting_publisher]: Publishing: "Hello ROS 2! Message #0"' in out.splitlines()


def test_addition_client_and_server(tmp_path):
    result, logs, _ = run_programs(
        tmp_path, {"addition_server.py": seed("addition_server.py"), "addition_client.py": seed("addition_client.py")},
        ["addition_server.py", "addition_client.py 2 3"], until=5)
    assert (0.0, "addition_client", "Sending request: 2 + 3") in logs
    assert (0.0, "addition_server", "Request: 2 + 3 = 5") in logs
    assert (0.0, "addition_client", "Result: 5") in logs
    assert [p.status for p in result.programs] == ["exited", "exited"] and result.exit_code == 0
    assert result.programs[1].ended_at == 0.0  # the client finished; the server ran until the launch's end


def test_addition_client_usage_message(tmp_path):
    result, _, out = run_programs(tmp_path, {"addition_client.py": seed("addition_client.py")},
                                  ["addition_client.py 2"], until=1)
    assert "Usage: addition_client <a> <b>" in out and result.exit_code == 0


def test_addition_client_waits_for_a_late_server(tmp_path):
    late_server = """
    import time
    time.sleep(2.5)
    exec(open('addition_server.py').read())
    """
    _, logs, _ = run_programs(tmp_path, {"addition_server.py": seed("addition_server.py"), "late.py": late_server,
                                         "addition_client.py": seed("addition_client.py")},
                              ["late.py", "addition_client.py 4 5"], until=5)
    waiting = [t for t, n, text in logs if text == "Waiting for service to be available..."]
    assert waiting == [1.0, 2.0] and (2.5, "addition_client", "Result: 9") in logs  # E2 in sim time


def test_fibonacci_action(tmp_path):
    result, logs, _ = run_programs(
        tmp_path, {"fibonacci_action_server.py": seed("fibonacci_action_server.py"), "fib_client.py": FIB_CLIENT},
        ["fibonacci_action_server.py", "fib_client.py"], until=10)
    client = [(t, text) for t, n, text in logs if n == "fibonacci_client"]
    assert client == [(0.0, "Goal accepted"), (0.0, "Feedback: [0, 1, 1]"), (1.0, "Feedback: [0, 1, 1, 2]"),
                      (2.0, "Feedback: [0, 1, 1, 2, 3]"), (3.0, "Feedback: [0, 1, 1, 2, 3, 5]"),
                      (4.0, "Result: [0, 1, 1, 2, 3, 5] status 4")]
    assert result.exit_code == 0


def test_fibonacci_cancel_is_rejected_by_default(tmp_path):  # ROS2-BEHAVIOUR F3
    _, logs, out = run_programs(
        tmp_path, {"fibonacci_action_server.py": seed("fibonacci_action_server.py"), "fib_client.py": FIB_CLIENT},
        ["fibonacci_action_server.py", "fib_client.py 2.5"], until=10)
    client = [(t, text) for t, n, text in logs if n == "fibonacci_client"]
    # single-threaded server: busy in time.sleep until the goal ends, then it rejects the cancel
    assert (4.0, "Cancel rejected") in client and (4.0, "Result: [0, 1, 1, 2, 3, 5] status 4") in client
    assert "Goal canceled" not in out


def test_launch_is_deterministic(tmp_path):
    programs = {"greeting_publisher.py": seed("greeting_publisher.py"),
                "greeting_subscriber.py": seed("greeting_subscriber.py")}
    a, _, _ = run_programs(tmp_path, programs, ["greeting_publisher.py", "greeting_subscriber.py"], until=3)
    b, _, _ = run_programs(tmp_path, programs, ["greeting_publisher.py", "greeting_subscriber.py"], until=3)
    assert a.trace.digest() == b.trace.digest() and len(a.trace) > 50
