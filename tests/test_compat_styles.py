"""rclpy programs in the styles of the ROS 2 tutorials, run unmodified under the launcher."""

import json
import subprocess
import sys

import pytest

from tests.compat_helpers import run_programs

OLD_SCHOOL_PUBLISHER = """
import rclpy
from std_msgs.msg import String
from time import sleep


def main(args=None):
    rclpy.init(args=args)
    node = rclpy.create_node('minimal_publisher')
    publisher = node.create_publisher(String, 'topic', 10)
    msg = String()
    i = 0
    while rclpy.ok():
        msg.data = 'Hello World: %d' % i
        i += 1
        node.get_logger().info('Publishing: "%s"' % msg.data)
        publisher.publish(msg)
        sleep(0.5)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == '__main__':
    main()
"""

LAMBDA_SUBSCRIBER = """
import rclpy
from std_msgs.msg import String


def main(args=None):
    rclpy.init(args=args)
    node = rclpy.create_node('minimal_subscriber')
    subscription = node.create_subscription(
        String, 'topic', lambda msg: node.get_logger().info('I heard: "%s"' % msg.data), 10)
    subscription  # prevent unused variable warning
    rclpy.spin(node)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == '__main__':
    main()
"""

JAZZY_PUBLISHER = """
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from std_msgs.msg import String


class MinimalPublisher(Node):
    def __init__(self):
        super().__init__('minimal_publisher')
        self.publisher_ = self.create_publisher(String, 'topic', 10)
        self.timer = self.create_timer(0.5, self.timer_callback)
        self.i = 0

    def timer_callback(self):
        msg = String()
        msg.data = 'Hello World: %d' % self.i
        self.publisher_.publish(msg)
        self.get_logger().info('Publishing: "%s"' % msg.data)
        self.i += 1


def main(args=None):
    try:
        with rclpy.init(args=args):
            minimal_publisher = MinimalPublisher()
            rclpy.spin(minimal_publisher)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    print('clean exit')


if __name__ == '__main__':
    main()
"""


def test_old_school_publisher_and_lambda_subscriber(tmp_path):
    result, logs, _ = run_programs(tmp_path, {"pub.py": OLD_SCHOOL_PUBLISHER, "sub.py": LAMBDA_SUBSCRIBER},
                                     ["pub.py", "sub.py"], until=1.2)
    # message 0 goes out at t=0, before the second program has subscribed: gone, as in ROS (traced)
    assert [(t, n, x) for t, n, x in logs if n == "minimal_subscriber"] == [
        (0.5, "minimal_subscriber", 'I heard: "Hello World: 1"'),
        (1.0, "minimal_subscriber", 'I heard: "Hello World: 2"')]
    assert [e["n"] for e in result.trace.events()
            if e.get("reason") == "no_subscribers" and e["entity"] == "pub:/topic"] == [1]
    assert [p.status for p in result.programs] == ["ended", "ended"] and result.exit_code == 0  # Ctrl-C at 1.2 s


def test_jazzy_style_publisher_with_context_manager(tmp_path):
    result, logs, out = run_programs(tmp_path, {"pub.py": JAZZY_PUBLISHER}, ["pub.py"], until=1.1)
    assert [x for _, _, x in logs] == ['Publishing: "Hello World: 0"', 'Publishing: "Hello World: 1"']
    assert "clean exit" in out and result.programs[0].status == "exited" and "Traceback" not in out


def test_remap_and_node_rename_from_the_command_line(tmp_path):
    _, logs, _ = run_programs(tmp_path, {"pub.py": JAZZY_PUBLISHER, "sub.py": LAMBDA_SUBSCRIBER},
                              ["pub.py --ros-args -r topic:=chatter",
                               "sub.py --ros-args -r topic:=/chatter -r __node:=listener -r __ns:=/robot",
                               "sub.py --ros-args -r topic:=chatter -r __node:=other -r __ns:=/robot"], until=0.7)
    assert (0.5, "robot.listener", 'I heard: "Hello World: 0"') in logs
    assert not any(n == "robot.other" for _, n, _ in logs)  # relative: /robot/chatter, another topic (H8)


SYNC_CALL_IN_CALLBACK = """
import rclpy
from rclpy.node import Node
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from example_interfaces.srv import AddTwoInts
import sys


class Caller(Node):
    def __init__(self, separate_group):
        super().__init__('caller')
        group = MutuallyExclusiveCallbackGroup() if separate_group else None
        self.cli = self.create_client(AddTwoInts, 'add_two_ints', callback_group=group)
        self.timer = self.create_timer(1.0, self.tick)

    def tick(self):
        self.timer.cancel()
        response = self.cli.call(AddTwoInts.Request(a=20, b=22))
        self.get_logger().info(f'sum {response.sum}')


def main():
    rclpy.init()
    node = Caller(separate_group=sys.argv[1] == 'separate')
    executor = MultiThreadedExecutor() if sys.argv[2] == 'multi' else None
    if executor:
        executor.add_node(node)
        executor.spin()
    else:
        rclpy.spin(node)


main()
"""

ADDER = """
import rclpy
from rclpy.node import Node
from example_interfaces.srv import AddTwoInts
import time


def add(request, response):
    time.sleep(0.25)
    response.sum = request.a + request.b
    return response


rclpy.init()
node = Node('adder')
node.create_service(AddTwoInts, 'add_two_ints', add)
rclpy.spin(node)
"""


def test_sync_call_from_a_callback_with_its_own_group_works(tmp_path):  # ROS2-BEHAVIOUR E4, C4
    result, logs, _ = run_programs(tmp_path, {"adder.py": ADDER, "caller.py": SYNC_CALL_IN_CALLBACK},
                                   ["adder.py", "caller.py separate multi"], until=3)
    assert (1.25, "caller", "sum 42") in logs and result.exit_code == 0


def test_sync_call_in_a_single_threaded_callback_is_reported_not_hung(tmp_path):  # ROS2-BEHAVIOUR E4
    result, _, out = run_programs(tmp_path, {"adder.py": ADDER, "caller.py": SYNC_CALL_IN_CALLBACK},
                                     ["adder.py", "caller.py same single"], until=3)
    assert result.exit_code == 1 and [p.status for p in result.programs] == ["ended", "failed"]
    assert "[launch]: program caller.py raised ServiceDeadlockError" in out and "at t=1.000000000 s" in out
    assert 'File "' in out and "caller.py" in out and "in tick" in out  # the user's traceback


ASYNC_CALLBACK = """
import rclpy
from rclpy.node import Node
from rclpy.callback_groups import ReentrantCallbackGroup
from example_interfaces.srv import AddTwoInts
import sys


class AsyncCaller(Node):
    def __init__(self, reentrant):
        super().__init__('async_caller')
        group = ReentrantCallbackGroup() if reentrant else None
        self.cli = self.create_client(AddTwoInts, 'add_two_ints', callback_group=group)
        self.timer = self.create_timer(1.0, self.tick, callback_group=group)

    async def tick(self):
        self.timer.cancel()
        self.get_logger().info('asking')
        response = await self.cli.call_async(AddTwoInts.Request(a=1, b=2))
        self.get_logger().info(f'got {response.sum}')


rclpy.init()
rclpy.spin(AsyncCaller(reentrant=sys.argv[1] == 'reentrant'))
"""


@pytest.mark.parametrize("mode, answered", [("reentrant", True), ("exclusive", False)])
def test_async_callback_awaiting_a_client(tmp_path, mode, answered):  # ROS2-BEHAVIOUR C7
    _, logs, _ = run_programs(tmp_path, {"adder.py": ADDER, "caller.py": ASYNC_CALLBACK},
                              ["adder.py", f"caller.py {mode}"], until=3)
    assert (1.0, "async_caller", "asking") in logs
    # same MutuallyExclusive group: the coroutine holds it, so the response is never processed
    assert ((1.25, "async_caller", "got 3") in logs) is answered


QUEUE_AND_DEFER_SERVER = """
import collections, sys, time
import rclpy
from rclpy.action import ActionServer
from rclpy.node import Node
from example_interfaces.action import Fibonacci


class Server(Node):
    def __init__(self, policy):
        super().__init__('server')
        self.queue = collections.deque()
        self.current = None
        self.policy = policy
        ActionServer(self, Fibonacci, 'fibonacci', self.execute, handle_accepted_callback=self.accepted)
        if policy == 'defer':
            self.create_timer(2.0, self.start_deferred)

    def accepted(self, goal_handle):
        if self.policy == 'queue':
            if self.current is None:
                self.current = goal_handle
                goal_handle.execute()
            else:
                self.queue.append(goal_handle)
        else:
            self.queue.append(goal_handle)

    def start_deferred(self):
        while self.queue:
            self.queue.popleft().execute()

    def execute(self, goal_handle):
        self.get_logger().info(f'executing order {goal_handle.request.order}')
        time.sleep(goal_handle.request.order * 0.1)
        goal_handle.succeed()
        if self.policy == 'queue':
            self.current = self.queue.popleft() if self.queue else None
            if self.current is not None:
                self.current.execute()
        return Fibonacci.Result(sequence=[goal_handle.request.order])


rclpy.init()
rclpy.spin(Server(sys.argv[1]))
"""

GOAL_SENDER = """
import rclpy
from rclpy.action import ActionClient
from rclpy.node import Node
from example_interfaces.action import Fibonacci

rclpy.init()
node = Node('sender')
client = ActionClient(node, Fibonacci, 'fibonacci')
client.wait_for_server()
for order in (3, 5):
    client.send_goal_async(Fibonacci.Goal(order=order)).add_done_callback(
        lambda f: f.result().get_result_async().add_done_callback(
            lambda r: node.get_logger().info(f'result {list(r.result().result.sequence)}')))
rclpy.spin(node)
"""


# Deferred goals start as executor tasks, and rclpy's executor takes the newest task first: goal 5 runs first.
@pytest.mark.parametrize("policy, first_at, first, second", [("queue", 0.0, 3, 5), ("defer", 2.0, 5, 3)])
def test_action_servers_that_queue_or_defer(tmp_path, policy, first_at, first, second):
    _, logs, _ = run_programs(tmp_path, {"server.py": QUEUE_AND_DEFER_SERVER, "sender.py": GOAL_SENDER},
                              [f"server.py {policy}", "sender.py"], until=5)
    execs = [(t, x) for t, n, x in logs if x.startswith("executing")]
    results = [(round(t, 3), x) for t, n, x in logs if x.startswith("result")]
    assert execs[0] == (first_at, f"executing order {first}")
    assert results == [(round(first_at + first / 10, 3), f"result [{first}]"),
                       (round(first_at + 0.8, 3), f"result [{second}]")]


GUARDS_AND_GROUPS = """
import rclpy
from rclpy.node import Node
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.executors import MultiThreadedExecutor
import time


class Worker(Node):
    def __init__(self):
        super().__init__('worker')
        self.guard = self.create_guard_condition(self.on_guard)
        self.create_timer(1.0, self.slow, MutuallyExclusiveCallbackGroup())
        self.create_timer(0.25, self.fast, MutuallyExclusiveCallbackGroup())
        self.n = 0

    def slow(self):
        self.get_logger().info('slow start')
        time.sleep(0.6)
        self.guard.trigger()

    def fast(self):
        self.n += 1

    def on_guard(self):
        self.get_logger().info(f'guard after {self.n} fast ticks')


rclpy.init()
executor = MultiThreadedExecutor(num_threads=2)
executor.add_node(Worker())
executor.spin()
"""


def test_multi_threaded_groups_and_a_guard_condition(tmp_path):  # ROS2-BEHAVIOUR C4, C1
    _, logs, _ = run_programs(tmp_path, {"w.py": GUARDS_AND_GROUPS}, ["w.py"], until=1.7)
    assert logs == [(1.0, "worker", "slow start"), (1.6, "worker", "guard after 6 fast ticks")]


PARAMS_PROGRAM = """
import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter
from rcl_interfaces.msg import ParameterEvent

rclpy.init()
node = Node('tuner')
node.declare_parameter('gain', 1.5)
events = []
watcher = Node('watcher')
watcher.create_subscription(ParameterEvent, '/parameter_events',
                            lambda e: events.append((e.node, [p.name for p in e.changed_parameters])), 10)
node.get_logger().info(f"gain {node.get_parameter('gain').value}")
rclpy.spin_once(watcher, timeout_sec=0.1)
node.set_parameters([Parameter('gain', value=2.5)])
result = node.set_parameters_atomically([Parameter('gain', value='x')])
node.get_logger().info(f'atomic: {result.successful} {result.reason}')
rclpy.spin_once(watcher, timeout_sec=0.1)
node.get_logger().info(f'events {events[-1]}')
"""


def test_parameters_overrides_and_events(tmp_path):  # ROS2-BEHAVIOUR G1-G4
    _, logs, _ = run_programs(tmp_path, {"p.py": PARAMS_PROGRAM}, ["p.py --ros-args -p gain:=3.0"], until=1)
    texts = [x for _, _, x in logs]
    assert texts == ["gain 3.0", "atomic: False Wrong parameter type, expected 'Type.DOUBLE' got 'Type.STRING'",
                     "events ('/tuner', ['gain'])"]


RAISES_LATER = """
import rclpy
from rclpy.node import Node

rclpy.init()
node = Node('fragile')
node.create_timer(0.5, lambda: 1 / 0)
rclpy.spin(node)
"""


def test_a_failing_program_is_isolated(tmp_path):
    result, logs, out = run_programs(tmp_path, {"bad.py": RAISES_LATER, "pub.py": JAZZY_PUBLISHER},
                                     ["bad.py", "pub.py"], until=2.1)
    assert result.exit_code == 1 and result.failures == ["bad.py"]
    assert "program bad.py raised ZeroDivisionError: division by zero at t=0.500000000 s" in out
    assert sum(n == "minimal_publisher" for _, n, _ in logs) == 4  # the other one ran on


def test_sys_exit_code_and_rate_without_spin(tmp_path):  # ROS2-BEHAVIOUR I8
    exits = "import sys\nsys.exit(3)\n"
    rate_alone = """
    import rclpy
    rclpy.init()
    node = rclpy.create_node('lonely')
    rate = node.create_rate(10)
    rate.sleep()
    node.get_logger().info('never reached: nobody spins the node')
    """
    result, logs, _ = run_programs(tmp_path, {"e.py": exits, "r.py": rate_alone}, ["e.py", "r.py"], until=1)
    assert result.programs[0].exit_code == 3 and result.programs[1].status == "ended" and logs == []


def test_spin_once_timeout_and_log_levels(tmp_path):  # ROS2-BEHAVIOUR C2
    prog = """
    import rclpy, time
    rclpy.init()
    node = rclpy.create_node('waiter')
    rclpy.spin_once(node, timeout_sec=0.75)
    node.get_logger().debug('hidden at info level')
    node.get_logger().info(f'returned at {time.monotonic()}')
    node.get_logger().warning('warned')
    """
    _, logs, out = run_programs(tmp_path, {"w.py": prog}, ["w.py"], until=2)
    assert logs == [(0.75, "waiter", "returned at 0.75"), (0.75, "waiter", "warned")]
    assert "[WARN] [0.750000000] [waiter]: warned" in out
    _, logs, _ = run_programs(tmp_path, {"w.py": prog}, ["w.py --ros-args --log-level debug"], until=2)
    assert (0.75, "waiter", "hidden at info level") in logs


def test_the_mirror_is_gone_after_a_launch(tmp_path):
    run_programs(tmp_path, {"pub.py": JAZZY_PUBLISHER}, ["pub.py"], until=0.1)
    with pytest.raises(ModuleNotFoundError):
        import rclpy  # noqa: F401
    import time

    assert time.sleep.__module__ == "time"


def test_activate_for_notebooks():
    from graphsim.compat import activate

    with activate(seed=3) as sim:
        import rclpy
        from std_msgs.msg import Int32

        heard = []

        def main():
            rclpy.init()
            node = rclpy.create_node('nb')
            pub = node.create_publisher(Int32, 'n', 10)
            node.create_subscription(Int32, 'n', lambda m: heard.append((sim.world.now, m.data)), 10)
            node.create_timer(0.5, lambda: pub.publish(Int32(data=len(heard))))
            rclpy.spin(node)

        sim.program(main)
        sim.run(until=1.6)
    assert heard == [(0.5, 0), (1.0, 1), (1.5, 2)]


def test_cli_launch_bad_input(tmp_path):
    p = subprocess.run([sys.executable, "-m", "graphsim", "launch", str(tmp_path / "missing.py")],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "not found" in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_cli_launch_writes_a_trace(tmp_path):
    (tmp_path / "pub.py").write_text(JAZZY_PUBLISHER)
    trace = tmp_path / "t.jsonl"
    p = subprocess.run([sys.executable, "-m", "graphsim", "launch", "--until", "1.1", "--trace", str(trace),
                        "pub.py"], capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 0 and p.stdout.count("Publishing") == 2
    header = json.loads(trace.read_text().splitlines()[0])
    assert [p["command"] for p in header["programs"]] == ["pub.py"]


TUTORIAL_ACTION_CLIENT = """
import rclpy
from rclpy.action import ActionClient
from rclpy.node import Node
from action_tutorials_interfaces.action import Fibonacci


class FibonacciActionClient(Node):

    def __init__(self):
        super().__init__('fibonacci_action_client')
        self._action_client = ActionClient(self, Fibonacci, 'fibonacci')

    def send_goal(self, order):
        goal_msg = Fibonacci.Goal()
        goal_msg.order = order
        self._action_client.wait_for_server()
        self._send_goal_future = self._action_client.send_goal_async(goal_msg, feedback_callback=self.feedback_callback)
        self._send_goal_future.add_done_callback(self.goal_response_callback)

    def goal_response_callback(self, future):
        goal_handle = future.result()
        if not goal_handle.accepted:
            self.get_logger().info('Goal rejected :(')
            return
        self.get_logger().info('Goal accepted :)')
        self._get_result_future = goal_handle.get_result_async()
        self._get_result_future.add_done_callback(self.get_result_callback)

    def get_result_callback(self, future):
        result = future.result().result
        self.get_logger().info('Result: {0}'.format(result.sequence))
        rclpy.shutdown()

    def feedback_callback(self, feedback_msg):
        feedback = feedback_msg.feedback
        self.get_logger().info('Received feedback: {0}'.format(feedback.partial_sequence))


def main(args=None):
    rclpy.init(args=args)
    action_client = FibonacciActionClient()
    action_client.send_goal(3)
    rclpy.spin(action_client)


if __name__ == '__main__':
    main()
"""

TUTORIAL_ACTION_SERVER = """
import time
import rclpy
from rclpy.action import ActionServer
from rclpy.node import Node
from action_tutorials_interfaces.action import Fibonacci


class FibonacciActionServer(Node):

    def __init__(self):
        super().__init__('fibonacci_action_server')
        self._action_server = ActionServer(self, Fibonacci, 'fibonacci', self.execute_callback)

    def execute_callback(self, goal_handle):
        self.get_logger().info('Executing goal...')
        feedback_msg = Fibonacci.Feedback()
        feedback_msg.partial_sequence = [0, 1]
        for i in range(1, goal_handle.request.order):
            feedback_msg.partial_sequence.append(
                feedback_msg.partial_sequence[i] + feedback_msg.partial_sequence[i-1])
            self.get_logger().info('Feedback: {0}'.format(feedback_msg.partial_sequence))
            goal_handle.publish_feedback(feedback_msg)
            time.sleep(1)
        goal_handle.succeed()
        result = Fibonacci.Result()
        result.sequence = feedback_msg.partial_sequence
        return result


def main(args=None):
    rclpy.init(args=args)
    fibonacci_action_server = FibonacciActionServer()
    rclpy.spin(fibonacci_action_server)


if __name__ == '__main__':
    main()
"""


def test_the_tutorial_action_pair(tmp_path):
    result, logs, _ = run_programs(tmp_path, {"s.py": TUTORIAL_ACTION_SERVER, "c.py": TUTORIAL_ACTION_CLIENT},
                                     ["s.py", "c.py"], until=5)
    client = [(t, x) for t, n, x in logs if n == "fibonacci_action_client"]
    assert client == [(0.0, "Goal accepted :)"), (0.0, "Received feedback: array('i', [0, 1, 1])"),
                      (1.0, "Received feedback: array('i', [0, 1, 1, 2])"),
                      (2.0, "Result: array('i', [0, 1, 1, 2])")]  # rclpy prints arrays the same way
    assert result.programs[1].status == "exited" and result.exit_code == 0


SYNC_CLIENT_WITH_SPIN_THREAD = """
import threading
import rclpy
from example_interfaces.srv import AddTwoInts

rclpy.init()
node = rclpy.create_node('sync_client')
client = node.create_client(AddTwoInts, 'add_two_ints')
spin_thread = threading.Thread(target=rclpy.spin, args=(node,), daemon=True)
spin_thread.start()
client.wait_for_service()
for a in range(3):
    response = client.call(AddTwoInts.Request(a=a, b=10))
    node.get_logger().info(f'{a} + 10 = {response.sum}')
rclpy.shutdown()
spin_thread.join()
"""


def test_sync_client_with_a_spinning_thread(tmp_path):  # ROS2-BEHAVIOUR E4 (the supported way)
    result, logs, _ = run_programs(tmp_path, {"adder.py": ADDER, "c.py": SYNC_CLIENT_WITH_SPIN_THREAD},
                                   ["adder.py", "c.py"], until=3)
    assert [(t, x) for t, n, x in logs if n == "sync_client"] == [
        (0.25, "0 + 10 = 10"), (0.5, "1 + 10 = 11"), (0.75, "2 + 10 = 12")]
    assert result.programs[1].status == "exited"


MISC_API = """
import threading
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.context import Context
from rclpy.duration import Duration
from rclpy.executors import SingleThreadedExecutor
from rclpy.time import Time
from rclpy.wait_for_message import wait_for_message
from std_msgs.msg import String, Header
from geometry_msgs.msg import Twist

rclpy.init()
node = rclpy.create_node('misc')
newsroom = rclpy.create_node('newsroom')  # wait_for_message spins nothing: the talker needs a spinner
pub = newsroom.create_publisher(String, 'news', 10)
newsroom.create_timer(0.3, lambda: pub.publish(String(data='flash')))
spinner = SingleThreadedExecutor()
spinner.add_node(newsroom)
threading.Thread(target=spinner.spin, daemon=True).start()
ok, msg = wait_for_message(String, node, 'news', time_to_wait=1.0)
t = node.get_clock().now()
h = Header(stamp=t.to_msg(), frame_id='base')
elapsed = Clock(clock_type=ClockType.STEADY_TIME).now() - Time(seconds=0.1, clock_type=ClockType.STEADY_TIME)
node.get_logger().info(f'{ok} {msg.data} at {t.nanoseconds} stamp {h.stamp.nanosec} elapsed {elapsed.nanoseconds}')
cmd = Twist()
cmd.linear.x = 0.5
ctx = Context()
rclpy.init(context=ctx)
other = rclpy.create_node('other', context=ctx)
ex = SingleThreadedExecutor(context=ctx)
ex.add_node(other)
fut = ex.create_task(lambda: 42)
ex.spin_once_until_future_complete(fut, timeout_sec=1.0)
slept = node.get_clock().sleep_for(Duration(seconds=0.2))
now = Time.from_msg(node.get_clock().now().to_msg()).nanoseconds
other.get_logger().info(f'task {fut.result()} sleep {slept} now {now}')
rclpy.shutdown(context=ctx)
rclpy.shutdown()
"""


def test_clocks_contexts_tasks_and_wait_for_message(tmp_path):
    result, logs, _ = run_programs(tmp_path, {"m.py": MISC_API}, ["m.py"], until=3)
    assert logs == [(0.3, "misc", "True flash at 300000000 stamp 300000000 elapsed 200000000"),
                    (0.5, "other", "task 42 sleep True now 500000000")]
    assert result.exit_code == 0


WAIT_FOR_MESSAGE = """
import threading
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.wait_for_message import wait_for_message
from std_msgs.msg import Int32

rclpy.init()
node = rclpy.create_node('waiter')
ticks = []
node.create_timer(0.1, lambda: ticks.append(1))
talker = rclpy.create_node('talker')
pub = talker.create_publisher(Int32, 'n', 10)
talker.create_timer(0.35, lambda: pub.publish(Int32(data=len(ticks))))
ex = SingleThreadedExecutor()
ex.add_node(talker)
threading.Thread(target=ex.spin, daemon=True).start()
ok, msg = wait_for_message(Int32, node, 'n', time_to_wait=1.0)
node.get_logger().info(f'{ok} {msg.data} ticks {len(ticks)} subscriptions {len(node.subscriptions)}')
ok, msg = wait_for_message(Int32, node, 'nobody', time_to_wait=0.5)
node.get_logger().info(f'{ok} {msg}')
ok, msg = wait_for_message(Int32, talker, 'n', time_to_wait=1.0)  # a node another executor spins
talker.get_logger().info(f'{ok} {msg.data if msg else None}')
rclpy.shutdown()
"""


def test_wait_for_message_waits_on_its_own_subscription_alone(tmp_path):
    # rclpy's wait_for_message waits on a wait set of its own holding just its subscription: the node's
    # timers do not run meanwhile, the subscription is gone after, and a node another executor spins works
    result, logs, _ = run_programs(tmp_path, {"w.py": WAIT_FOR_MESSAGE}, ["w.py"], until=5)
    assert logs[:2] == [(0.35, "waiter", "True 0 ticks 0 subscriptions 0"), (0.85, "waiter", "False None")]
    assert logs[2] == (1.05, "talker", "True 0")  # the wait takes it before the talker's executor can
    assert result.exit_code == 0


THREAD_POOLS_AND_TIMERS = """
import threading
import time
from concurrent.futures import ThreadPoolExecutor
import rclpy

rclpy.init()
node = rclpy.create_node('pool')
log = node.get_logger()

def work(i):
    time.sleep(0.5 * i)
    return i * i

with ThreadPoolExecutor(max_workers=2) as pool:
    futures = [pool.submit(work, i) for i in (1, 2, 3)]
    log.info(f'results {[f.result() for f in futures]}')
fired = threading.Event()
threading.Timer(0.3, fired.set).start()
cancelled = threading.Timer(0.1, lambda: log.info('never'))
cancelled.start()
cancelled.cancel()
log.info(f'timer fired {fired.wait(timeout=1.0)}')
"""


def test_thread_pools_and_timers_run_in_simulated_time(tmp_path):
    # ThreadPoolExecutor's workers are simulated threads (two of them: 1 and 2 in parallel, then 3), and
    # threading.Timer waits simulated seconds (Python's subclasses the real Thread: it is replaced)
    result, logs, out = run_programs(tmp_path, {"p.py": THREAD_POOLS_AND_TIMERS}, ["p.py"], until=5)
    assert result.exit_code == 0, out
    assert logs == [(2.0, "pool", "results [1, 4, 9]"), (2.3, "pool", "timer fired True")]


POOL_LEFT_OPEN = """
import sys
import time
from concurrent.futures import ThreadPoolExecutor
import rclpy
from rclpy.executors import Executor
from std_msgs.msg import String


class PoolExecutor(Executor):  # examples_rclpy_executors' pattern: handlers run on a pool never shut down
    def __init__(self):
        super().__init__()
        self.pool = ThreadPoolExecutor(max_workers=2)

    def spin_once(self, timeout_sec=None):
        try:
            handler, group, node = self.wait_for_ready_callbacks(timeout_sec=timeout_sec)
        except StopIteration:
            pass
        else:
            self.pool.submit(handler)


rclpy.init()
node = rclpy.create_node('pooled')
pub = node.create_publisher(String, 'chatter', 10)
node.create_timer(1.0, lambda: pub.publish(String(data='hi')))
node.create_subscription(String, 'chatter', lambda m: node.get_logger().info(f'heard {m.data}'), 10)
slow = ThreadPoolExecutor(max_workers=1)
def long_job():
    time.sleep(2.2)
    node.get_logger().info('long job done')
if sys.argv[1:] == ['return']:
    slow.submit(long_job)
    time.sleep(0.5)
    node.get_logger().info('main returns')
else:
    executor = PoolExecutor()
    executor.add_node(node)
    slow.submit(long_job)
    executor.spin()
"""


def test_thread_pools_left_open_end_as_at_interpreter_exit(tmp_path):
    # Python's exit hook shuts a program's pools down and waits for their workers, whose current item
    # finishes first: no "Exception in worker" traceback at the launch's end (Ctrl-C) nor at a return
    result, logs, out = run_programs(tmp_path, {"p.py": POOL_LEFT_OPEN}, ["p.py"], until=1.5)
    assert result.exit_code == 0 and "Exception" not in out, out
    assert [(t, text) for t, _, text in logs] == [(1.0, "heard hi"), (2.2, "long job done")]
    result, logs, out = run_programs(tmp_path, {"p.py": POOL_LEFT_OPEN}, ["p.py return"], until=5)
    assert result.exit_code == 0 and "Exception" not in out, out
    assert [(t, text) for t, _, text in logs] == [(0.5, "main returns"), (2.2, "long job done")]
    assert result.programs[0].ended_at == 2.2  # the process lasts until its pool's worker is done


SPIN_THREAD_OUTLIVES_MAIN = """
import sys
import threading
import time
import rclpy

rclpy.init()
node = rclpy.create_node('bg')
node.create_timer(1.0, lambda: node.get_logger().info('tick'))
threading.Thread(target=rclpy.spin, args=(node,)).start()  # not a daemon: the process waits for it
threading.Thread(target=lambda: time.sleep(100), daemon=True).start()  # a daemon: it does not
node.get_logger().info('main returns')
if sys.argv[1:] == ['exit']:
    sys.exit(3)
"""


@pytest.mark.parametrize("args, code", [("", 0), (" exit", 3)])
def test_a_program_waits_for_its_non_daemon_threads(tmp_path, args, code):
    # as Python does when the main code ends (returns or sys.exit): the spin thread keeps the program,
    # and its node, running until the launch ends it
    result, logs, out = run_programs(tmp_path, {"bg.py": SPIN_THREAD_OUTLIVES_MAIN}, ["bg.py" + args], until=2.5)
    assert logs == [(0.0, "bg", "main returns"), (1.0, "bg", "tick"), (2.0, "bg", "tick")], out
    assert (result.programs[0].status, result.programs[0].exit_code) == ("exited" if code else "ended", code)


ASYNCIO_PROGRAM = """
import asyncio
import threading
import time
import rclpy

rclpy.init()
node = rclpy.create_node('aio')
log = node.get_logger()

async def main():
    loop = asyncio.get_running_loop()
    await asyncio.sleep(0.5)
    log.info('slept')
    log.info(f'executor gave {await loop.run_in_executor(None, lambda: (time.sleep(0.3), 42)[1])}')
    got = loop.create_future()
    threading.Thread(target=lambda: (time.sleep(0.2), loop.call_soon_threadsafe(got.set_result, 'hi'))).start()
    log.info(f'from a thread: {await got}')
    try:
        await asyncio.wait_for(asyncio.sleep(5), timeout=0.25)
    except asyncio.TimeoutError:
        log.info('timed out')

asyncio.run(main())
"""


def test_asyncio_waits_in_simulated_time(tmp_path):
    # an asyncio loop in a program gets a selector that waits simulated seconds (it used to block in a real
    # select while simulated time stood still, until the wall-clock watchdog stopped the launch)
    import asyncio

    try:
        result, logs, out = run_programs(tmp_path, {"a.py": ASYNCIO_PROGRAM}, ["a.py"], until=5)
    finally:
        asyncio.set_event_loop_policy(None)  # programs share this process's asyncio policy: a fresh one after
    assert result.exit_code == 0, out
    assert logs == [(0.5, "aio", "slept"), (0.8, "aio", "executor gave 42"), (1.0, "aio", "from a thread: hi"),
                    (1.25, "aio", "timed out")]


def test_each_simulated_thread_has_its_own_asyncio_running_loop(tmp_path):
    # asyncio's running loop is per OS thread and simulated threads share one: two programs running loops at
    # once, or one launched from code under a running loop (a notebook's kernel), refused asyncio.run()
    import asyncio

    other = ASYNCIO_PROGRAM.replace("'aio'", "'aio2'")

    async def under_a_running_loop():  # as a notebook cell runs
        return run_programs(tmp_path, {"a.py": ASYNCIO_PROGRAM, "b.py": other}, ["a.py", "b.py"], until=5)

    try:
        result, logs, out = asyncio.run(under_a_running_loop())
    finally:
        asyncio.set_event_loop_policy(None)
    assert result.exit_code == 0, out
    assert [(t, text) for t, name, text in logs if name == "aio2"] == [(t, text) for t, name, text in logs
                                                                        if name == "aio"]
    assert len(logs) == 8


def test_a_launch_inside_activate_keeps_the_running_loop_per_thread(tmp_path):
    # the launch's own switch hook hands on to activate()'s, which keeps each thread's asyncio loop
    import asyncio

    from graphsim.compat import activate

    async def cell():
        with activate():
            return run_programs(tmp_path, {"a.py": ASYNCIO_PROGRAM}, ["a.py"], until=5)

    try:
        result, logs, out = asyncio.run(cell())
    finally:
        asyncio.set_event_loop_policy(None)
    assert result.exit_code == 0, out
    assert len(logs) == 4


def test_thread_pools_share_no_real_lock_between_simulated_threads():
    # ThreadPoolExecutor.submit() holds concurrent.futures' module lock while a worker starts (a simulated
    # wait): a real lock there blocked the whole process when a second program submitted meanwhile
    import concurrent.futures.thread as pools

    from graphsim.compat import activate
    from graphsim.compat.threads import SimLock

    real = pools._global_shutdown_lock
    with activate():
        assert isinstance(pools._global_shutdown_lock, SimLock)
    assert pools._global_shutdown_lock is real


@pytest.mark.parametrize("hashseed", ["1", "4242"])
def test_launch_trace_is_independent_of_pythonhashseed_and_replays(tmp_path, hashseed):
    import os

    from graphsim.observe.trace import digest_of_events, read_jsonl

    (tmp_path / "pub.py").write_text(JAZZY_PUBLISHER)
    (tmp_path / "sub.py").write_text(LAMBDA_SUBSCRIBER)
    digests = []
    for seed_env in ("0", hashseed):
        trace = tmp_path / f"t{seed_env}.jsonl"
        subprocess.run([sys.executable, "-m", "graphsim", "launch", "--until", "2", "--seed", "5", "--trace",
                        str(trace), "pub.py", "sub.py --ros-args -r topic:=/topic"], cwd=tmp_path, check=True,
                       capture_output=True, env=dict(os.environ, PYTHONHASHSEED=seed_env))
        digests.append(digest_of_events(read_jsonl(trace)[1]))
    assert digests[0] == digests[1]
    replay = subprocess.run([sys.executable, "-m", "graphsim", "replay", str(tmp_path / "t0.jsonl"),
                             "--programs-from-trace"], cwd=tmp_path, capture_output=True, text=True)
    assert replay.returncode == 0 and "identical:" in replay.stdout


EXCEPTIONS_AND_PARAM_SERVICES = """
import rclpy
from rclpy.exceptions import InvalidTopicNameException, InvalidServiceNameException, ParameterNotDeclaredException
from rclpy.parameter import Parameter
from rcl_interfaces.srv import SetParameters, GetParameters
from std_msgs.msg import String

rclpy.init()
node = rclpy.create_node('tuner')
node.declare_parameter('gain', 1.0)
log = node.get_logger()
for make in (lambda: node.create_publisher(String, 'bad name', 1),
             lambda: node.create_client(SetParameters, '9lives'),
             lambda: node.get_parameter('missing')):
    try:
        make()
    except (InvalidTopicNameException, InvalidServiceNameException, ParameterNotDeclaredException) as exc:
        log.info(type(exc).__name__)
other = rclpy.create_node('tool')
setter = other.create_client(SetParameters, '/tuner/set_parameters')
getter = other.create_client(GetParameters, '/tuner/get_parameters')
setter.wait_for_service()
future = setter.call_async(SetParameters.Request(parameters=[Parameter('gain', value=4.5).to_parameter_msg()]))
executor = rclpy.executors.SingleThreadedExecutor()
executor.add_node(node)
executor.add_node(other)
executor.spin_until_future_complete(future)
got = getter.call_async(GetParameters.Request(names=['gain']))
executor.spin_until_future_complete(got)
log.info(f'set {future.result().results[0].successful}; gain is {got.result().values[0].double_value}')
"""


def test_rclpy_exceptions_and_the_parameter_services(tmp_path):  # ROS2-BEHAVIOUR G5, H8
    _, logs, _ = run_programs(tmp_path, {"x.py": EXCEPTIONS_AND_PARAM_SERVICES}, ["x.py"], until=2)
    assert [x for _, _, x in logs] == ["InvalidTopicNameError", "InvalidServiceNameError",
                                       "ParameterNotDeclaredException", "set True; gain is 4.5"]


def test_busy_loops_do_not_hang_the_launch(tmp_path):
    polling = """
    import rclpy
    from std_msgs.msg import Int32
    rclpy.init()
    node = rclpy.create_node('poller')
    pub = node.create_publisher(Int32, 'n', 10)
    heard = []
    node.create_subscription(Int32, 'n', heard.append, 10)
    i = 0
    while rclpy.ok():
        rclpy.spin_once(node, timeout_sec=0)  # never blocks
        pub.publish(Int32(data=i))
        i += 1
        if i == 1500:
            node.get_logger().info(f'{len(heard)} heard')
    """
    result, logs, _ = run_programs(tmp_path, {"p.py": polling}, ["p.py"], until=1.0)
    assert result.programs[0].status == "ended"  # reached the launch's end instead of looping at t=0
    # 1000 polls are free; after that each rclpy.ok() of the loop costs 1 ms of simulated time
    assert [(round(t, 3), n, x) for t, n, x in logs] == [(0.501, "poller", "1499 heard")]  # 501 costly polls


def test_busy_wait_on_a_future_while_another_thread_spins(tmp_path):
    prog = """
    import threading
    import rclpy
    from example_interfaces.srv import AddTwoInts
    rclpy.init()
    node = rclpy.create_node('impatient')
    client = node.create_client(AddTwoInts, 'add_two_ints')
    threading.Thread(target=rclpy.spin, args=(node,), daemon=True).start()
    future = client.call_async(AddTwoInts.Request(a=2, b=2))
    while not future.done():
        pass
    node.get_logger().info(f'sum {future.result().sum}')
    rclpy.shutdown()
    """
    result, logs, _ = run_programs(tmp_path, {"adder.py": ADDER, "i.py": prog}, ["adder.py", "i.py"], until=2)
    # the answer arrives at 0.25 s; the busy loop, paying 1 ms a poll, sees it at its next poll
    assert [(round(t, 3), x) for t, n, x in logs if n == "impatient"] == [(0.251, "sum 4")]
    assert result.programs[1].status == "exited"


def test_a_programs_threads_end_with_it_and_thread_errors_are_reported(tmp_path):
    prog = """
    import threading, time
    import rclpy
    from std_msgs.msg import Int32
    rclpy.init()
    node = rclpy.create_node('leaver')
    pub = node.create_publisher(Int32, 'n', 10)

    def forever():
        while True:
            pub.publish(Int32(data=1))
            time.sleep(0.2)

    def broken():
        raise RuntimeError('thread trouble')

    threading.Thread(target=forever, daemon=True).start()
    threading.Thread(target=broken, name='worker-7').start()
    time.sleep(0.5)
    node.get_logger().info('main done')  # the process ends here, with its threads
    """
    result, logs, out = run_programs(tmp_path, {"l.py": prog, "pub.py": JAZZY_PUBLISHER}, ["l.py", "pub.py"],
                                     until=2.1)
    assert result.programs[0].status == "exited" and result.exit_code == 0
    assert "Exception in thread worker-7:" in out and "RuntimeError: thread trouble" in out
    assert sum(n == "minimal_publisher" for _, n, _ in logs) == 4  # the launch went on
    published = [e for e in result.trace.events() if e["kind"] == "publish" and e["node"] == "/leaver"
                 and e["entity"] == "pub:/n"]
    assert [e["t"] for e in published] == [0, 200_000_000, 400_000_000]  # nothing after main ended at 0.5 s


def test_sys_exit_in_a_multi_threaded_callback_ends_the_program(tmp_path):  # ROS2-BEHAVIOUR C5
    prog = """
    import sys
    import rclpy
    from rclpy.executors import MultiThreadedExecutor
    rclpy.init()
    node = rclpy.create_node('quitter')
    node.create_timer(0.5, lambda: sys.exit(4))
    executor = MultiThreadedExecutor(num_threads=2)
    executor.add_node(node)
    executor.spin()
    """
    result, _, _ = run_programs(tmp_path, {"q.py": prog, "pub.py": JAZZY_PUBLISHER}, ["q.py", "pub.py"], until=1.1)
    assert result.programs[0].exit_code == 4 and result.programs[0].ended_at == 0.5
    assert result.programs[1].status == "exited"


ASYNC_SERVERS = """
import rclpy
from rclpy.node import Node
from rclpy.action import ActionServer
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from example_interfaces.srv import AddTwoInts
from example_interfaces.action import Fibonacci


class Front(Node):
    def __init__(self):
        super().__init__('front')
        group = ReentrantCallbackGroup()
        self.backend = self.create_client(AddTwoInts, 'backend', callback_group=group)
        self.create_service(AddTwoInts, 'front', self.forward, callback_group=group)
        ActionServer(self, Fibonacci, 'fib', self.execute, callback_group=group)

    async def forward(self, request, response):
        answer = await self.backend.call_async(request)
        response.sum = answer.sum * 10
        return response

    async def execute(self, goal_handle):
        answer = await self.backend.call_async(AddTwoInts.Request(a=goal_handle.request.order, b=1))
        goal_handle.succeed()
        return Fibonacci.Result(sequence=[answer.sum])


def add(request, response):
    response.sum = request.a + request.b
    return response


rclpy.init()
front = Front()
back = rclpy.create_node('back')
back.create_service(AddTwoInts, 'backend', add)
executor = MultiThreadedExecutor(num_threads=2)
executor.add_node(front)
executor.add_node(back)
executor.spin()
"""

ASYNC_CALLER = """
import rclpy
from rclpy.action import ActionClient
from example_interfaces.srv import AddTwoInts
from example_interfaces.action import Fibonacci

rclpy.init()
node = rclpy.create_node('caller')
client = node.create_client(AddTwoInts, 'front')
client.wait_for_service()
future = client.call_async(AddTwoInts.Request(a=1, b=2))
rclpy.spin_until_future_complete(node, future)
node.get_logger().info(f'front says {future.result().sum}')
actions = ActionClient(node, Fibonacci, 'fib')
actions.wait_for_server()
goal = actions.send_goal_async(Fibonacci.Goal(order=7))
rclpy.spin_until_future_complete(node, goal)
result = goal.result().get_result_async()
rclpy.spin_until_future_complete(node, result)
node.get_logger().info(f'goal says {list(result.result().result.sequence)} status {result.result().status}')
"""


def test_async_service_and_execute_callbacks(tmp_path):
    _, logs, out = run_programs(tmp_path, {"s.py": ASYNC_SERVERS, "c.py": ASYNC_CALLER}, ["s.py", "c.py"], until=2)
    assert [x for _, n, x in logs if n == "caller"] == ["front says 30", "goal says [8] status 4"], out
