"""Pieces of rclpy's API the mirror gained for conformance (issue: rclpy conformance), each as rclpy behaves."""

import pytest

from graphsim.compat import activate


def test_names_validate_and_expand_with_rcls_words():  # ROS2-BEHAVIOUR H8
    with activate():
        from rclpy.exceptions import InvalidNamespaceException, InvalidServiceNameException, InvalidTopicNameException
        from rclpy.expand_topic_name import expand_topic_name
        from rclpy.topic_or_service_is_hidden import topic_or_service_is_hidden
        from rclpy.validate_full_topic_name import validate_full_topic_name
        from rclpy.validate_namespace import validate_namespace
        from rclpy.validate_node_name import validate_node_name
        from rclpy.validate_topic_name import validate_topic_name

        assert expand_topic_name("~/chatter", "node_name", "/ns") == "/ns/node_name/chatter"
        with pytest.raises(ValueError, match="namespace"):
            expand_topic_name("topic", "node_name", "ns")
        assert validate_topic_name("{node}/chatter") and validate_full_topic_name("/a/b")
        with pytest.raises(InvalidServiceNameException, match="token must not start with a number"):
            validate_topic_name("invalid/42service", is_service=True)
        with pytest.raises(InvalidTopicNameException, match="must be absolute"):
            validate_full_topic_name("relative")
        with pytest.raises(InvalidNamespaceException, match="must not be empty"):
            validate_namespace("")
        assert validate_node_name("my_node")
        assert topic_or_service_is_hidden("/more/_complex/chatter") and not topic_or_service_is_hidden("/chatter_")


@pytest.mark.parametrize("text, kind, value", [
    ("true", "bool_value", True), ("2", "integer_value", 2), ("2.5", "double_value", 2.5),
    ("hello", "string_value", "hello"), ("[1, 2]", "integer_array_value", [1, 2]),
    ("[1, 'a']", "string_value", "[1, 'a']"), ("{unclosed", "string_value", "{unclosed"),
])
def test_get_parameter_value_reads_yaml_as_rcl_does(text, kind, value):
    with activate():
        from rclpy.parameter import get_parameter_value

        got = getattr(get_parameter_value(text), kind)
        assert (list(got) if isinstance(value, list) else got) == value


def test_duration_infinite_constants_and_event_types():
    with activate():
        from rclpy.clock_type import ClockType
        from rclpy.constants import S_TO_NS
        from rclpy.duration import Infinite
        from rclpy.event_handler import QoSPublisherEventType, QoSSubscriptionEventType, UnsupportedEventTypeError
        from rclpy.qos import InvalidQoSProfileException
        from rclpy.utilities import get_rmw_implementation_identifier

        assert Infinite.nanoseconds == 2**63 - 1 and S_TO_NS == 10**9 and ClockType.ROS_TIME == 1
        assert str(ClockType.ROS_TIME) == "ClockType.ROS_TIME"  # a pybind11 enum, printed by name
        assert f"{ClockType.STEADY_TIME}" == "ClockType.STEADY_TIME"
        assert QoSSubscriptionEventType.RCL_SUBSCRIPTION_MESSAGE_LOST == 3
        assert QoSPublisherEventType.RCL_PUBLISHER_LIVELINESS_LOST == 1
        assert issubclass(UnsupportedEventTypeError, Exception) and issubclass(InvalidQoSProfileException, ValueError)
        assert get_rmw_implementation_identifier() == "rmw_graphsim"


def test_entities_destroy_themselves_and_with_blocks_end_them():
    with activate() as sim:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from std_msgs.msg import String

        seen = {}

        def main():
            rclpy.init()
            with rclpy.create_node("n") as node:
                pub = node.create_publisher(String, "t", 1)
                with node.create_subscription(String, "t", lambda m: None, 1):
                    seen["inside"] = node.count_subscribers("t")
                seen["after_with"] = node.count_subscribers("t")
                pub.destroy()
                seen["publishers"] = node.count_publishers("t")
                timer = node.create_timer(1.0, lambda: None)
                timer.destroy()
                with SingleThreadedExecutor() as executor:
                    executor.add_node(node)
                seen["node_alive_in_with"] = True
            context = rclpy.get_default_context()
            context.destroy()
            seen["ok_after_destroy"] = rclpy.ok()

        sim.program(main)
        sim.run(until=1.0)
        assert seen == {"inside": 1, "after_with": 0, "publishers": 0, "node_alive_in_with": True,
                        "ok_after_destroy": False}


def test_a_future_with_an_executor_runs_its_done_callbacks_as_tasks():
    from graphsim import World
    from graphsim.executor.executor import SingleThreadedExecutor
    from graphsim.transport.futures import Future

    world = World()
    executor = SingleThreadedExecutor(world)
    called = []
    future = Future(executor=executor)
    future.add_done_callback(lambda f: called.append(world.now))
    def complete() -> None:
        future.set_result(1)
        called.append("set")

    world.call_at(0.5, complete)
    world.run(until=0.5000001)
    assert called == ["set", 0.5]  # run later, by the executor as a task, at the same instant
    plain = Future()
    plain.add_done_callback(lambda f: called.append("at once"))
    plain.set_result(2)
    assert called[-1] == "at once"


def test_ros_time_from_a_time_source_and_jump_callbacks():
    with activate() as sim:
        import rclpy
        from rclpy.clock import ClockChange, JumpThreshold, ROSClock
        from rclpy.duration import Duration
        from rclpy.time import Time
        from rclpy.time_source import TimeSource

        events = []

        def main():
            rclpy.init()
            clock = ROSClock()
            threshold = JumpThreshold(min_forward=Duration(seconds=1), min_backward=None, on_clock_change=True)
            with clock.create_jump_callback(threshold, post_callback=lambda j: events.append(
                    (j.clock_change, j.delta.nanoseconds))):
                source = TimeSource()
                source.attach_clock(clock)
                source.ros_time_is_active = True  # ROS time: 0 until set
                events.append(("now", clock.now().nanoseconds))
                clock.set_ros_time_override(Time(seconds=5, clock_type=clock.clock_type))
                clock.set_ros_time_override(Time(seconds=5.5, clock_type=clock.clock_type))  # below the threshold
                source.ros_time_is_active = False
            clock.set_ros_time_override(Time(seconds=50, clock_type=clock.clock_type))  # unregistered: no callback
            events.append(("sleep", clock.sleep_for(Duration(seconds=0.25)), clock.now().nanoseconds))

        sim.program(main)
        sim.run(until=2.0)
        assert events[0][0] is ClockChange.ROS_TIME_ACTIVATED and events[1] == ("now", 0)
        assert events[2] == (ClockChange.ROS_TIME_NO_CHANGE, 5_000_000_000)
        assert events[3][0] is ClockChange.ROS_TIME_DEACTIVATED and events[4] == ("sleep", True, 250_000_000)
        with pytest.raises(ValueError, match="min_forward"):
            JumpThreshold(min_forward=Duration(seconds=-1), min_backward=None)


def test_bool_array_defaults_spelled_lowercase_define():
    from graphsim.compat import register_interfaces

    register_interfaces("bools_pkg", msg={"Flags": "bool[3] flags [false, true, false]\nstring s 'true'"})
    with activate():
        from bools_pkg.msg import Flags

        msg = Flags()
        assert list(msg.flags) == [False, True, False] and msg.s == "true"


PARAMS_PROGRAM = """
import rclpy
from rclpy.exceptions import InvalidParameterTypeException

rclpy.init()
node = rclpy.create_node("camera", namespace="/robot")
log = node.get_logger()
log.info(f"rate {node.declare_parameter('rate', 1.0).value}")
log.info(f"name {node.declare_parameter('name', 'x').value}")
log.info(f"gains {node.declare_parameter('pid.gains', [0.0]).value}")
log.info(f"flag {node.declare_parameter('flag', False).value}")
try:
    node.declare_parameter('count', 1.5)
except InvalidParameterTypeException:
    log.info("count refused: an int override for a double")
"""

PARAMS_FILE = """
/**:
  ros__parameters:
    name: everyone
    flag: true
/robot/camera:
  ros__parameters:
    rate: 30.0
    count: 3
    pid:
      gains: [1.0, 0.5]
other_node:
  ros__parameters:
    rate: 99.0
"""


def test_a_params_file_with_wildcards_nesting_and_type_checks(tmp_path):
    from tests.compat_helpers import run_programs

    (tmp_path / "params.yaml").write_text(PARAMS_FILE)
    result, logs, out = run_programs(tmp_path, {"camera.py": PARAMS_PROGRAM},
                                     ["camera.py --ros-args --params-file params.yaml -p flag:=false"], until=1)
    assert result.exit_code == 0, out
    assert [text for _, _, text in logs] == [
        "rate 30.0", "name everyone", "gains [1.0, 0.5]", "flag False",  # -p after the file wins
        "count refused: an int override for a double"]


def test_a_bad_params_file_is_one_clear_error(tmp_path):
    from tests.compat_helpers import run_programs

    (tmp_path / "bad.yaml").write_text("camera:\n  rate: 3\n")
    result, _, out = run_programs(tmp_path, {"camera.py": PARAMS_PROGRAM},
                                  ["camera.py --ros-args --params-file bad.yaml"], until=1)
    assert result.exit_code == 1 and "'camera' has no 'ros__parameters' mapping" in out
    # a file is data, never code: a python tag is one clear error, and nothing of it runs
    (tmp_path / "evil.yaml").write_text("camera:\n  ros__parameters:\n    rate: !!python/object/apply:os.getcwd []\n")
    result, _, out = run_programs(tmp_path, {"camera.py": PARAMS_PROGRAM},
                                  ["camera.py --ros-args --params-file evil.yaml"], until=1)
    assert result.exit_code == 1 and "--params-file evil.yaml: the parameters of 'camera' (line 3) are not " \
        "plain YAML values" in out
    # rcl types an array by its first item: a mixed one is refused where the file is read, naming the fix
    (tmp_path / "mixed.yaml").write_text("camera:\n  ros__parameters:\n    gains: [1, 0.5]\n")
    result, _, out = run_programs(tmp_path, {"camera.py": PARAMS_PROGRAM},
                                  ["camera.py --ros-args --params-file mixed.yaml"], until=1)
    assert result.exit_code == 1 and "parameter 'gains' of 'camera' mixes types in [1, 0.5]; an array " \
        "parameter holds one type: write e.g. [1.0, 0.5]" in out


def test_an_integer_past_int64_reads_as_a_double_as_rcl_reads_it(tmp_path):
    from tests.compat_helpers import run_programs

    program = ("import rclpy\nfrom rclpy.node import Node\nrclpy.init()\n"
               "node = Node('camera', automatically_declare_parameters_from_overrides=True)\n"
               "for name in ('big', 'small'):\n"
               "    p = node.get_parameter(name)\n"
               "    node.get_logger().info(f'{name} {p.type_.name} {p.value!r}')\n")
    (tmp_path / "p.yaml").write_text("camera:\n  ros__parameters:\n    big: 123456789012345678901234567890\n")
    result, logs, out = run_programs(tmp_path, {"camera.py": program},
                                     ["camera.py --ros-args --params-file p.yaml -p small:=-99999999999999999999"],
                                     until=1)
    assert result.exit_code == 0, out
    assert [text for _, _, text in logs] == ["big DOUBLE 1.2345678901234568e+29", "small DOUBLE -1e+20"]


def test_parameter_dict_from_yaml_file(tmp_path):
    (tmp_path / "p.yaml").write_text(PARAMS_FILE)
    with activate():
        from rclpy.parameter import parameter_dict_from_yaml_file

        params = parameter_dict_from_yaml_file(str(tmp_path / "p.yaml"), use_wildcard=True,
                                               target_nodes=["/robot/camera"])
        assert sorted(params) == ["count", "flag", "name", "pid.gains", "rate"]
        assert params["rate"].value.double_value == 30.0 and params["name"].value.string_value == "everyone"
        with pytest.raises(RuntimeError, match="does not contain parameters for nobody"):
            parameter_dict_from_yaml_file(str(tmp_path / "p.yaml"), target_nodes=["nobody"])


def test_rclpy_task_runs_its_handler_when_called():
    with activate():
        from rclpy.task import Task

        plain = Task(lambda a, b=0: a + b, args=(1,), kwargs={"b": 2})
        plain()
        assert plain.done() and plain.result() == 3 and not plain.executing()

        async def twice():
            await Task(lambda: None)  # a Task is awaitable like a Future
            return "done"

        steps = Task(twice)
        steps()
        assert not steps.done()
        failing = Task(lambda: 1 / 0)
        failing()
        assert isinstance(failing.exception(), ZeroDivisionError)


def test_node_parameter_callbacks_descriptors_and_wait_for_node():
    with activate() as sim:
        import rclpy
        from rcl_interfaces.msg import ParameterDescriptor, ParameterType
        from rclpy.exceptions import InvalidParameterValueException
        from rclpy.qos import QoSPolicyKind, qos_policy_name_from_kind

        seen = {}

        def main():
            rclpy.init()
            node = rclpy.create_node("n")
            callback = node.add_pre_set_parameters_callback(lambda params: params)
            node.remove_pre_set_parameters_callback(callback)
            with pytest.raises(ValueError):
                node.remove_pre_set_parameters_callback(callback)
            node.declare_parameter("gain", 1.0)
            double = ParameterType.PARAMETER_DOUBLE
            node.set_descriptor("gain", ParameterDescriptor(type=double, description="how much"))
            seen["description"] = node.describe_parameter("gain").description
            # As in rclpy, a descriptor the value does not fit (no type given is type NOT_SET) is refused.
            for descriptor in (ParameterDescriptor(type=ParameterType.PARAMETER_STRING), ParameterDescriptor()):
                with pytest.raises(InvalidParameterValueException):
                    node.set_descriptor("gain", descriptor)
            seen["found"] = node.wait_for_node("/later", timeout=2.0)
            seen["missing"] = node.wait_for_node("nobody", timeout=0.3)

        def later():
            import time

            time.sleep(0.5)
            rclpy.init()
            rclpy.create_node("later")
            time.sleep(10)

        sim.program(main)
        sim.program(later)
        sim.run(until=3.0)
        assert seen == {"description": "how much", "found": True, "missing": False}
        assert qos_policy_name_from_kind(QoSPolicyKind.RELIABILITY) == "RELIABILITY"


def test_logging_levels_are_hierarchical_per_program_and_filters_follow_rclpy():
    with activate():
        import rclpy.logging as logging
        from rclpy.logging import LoggingSeverity as S

        root = logging._root_logger
        assert root is logging._root_logger and root.get_effective_level() == S.INFO
        parent = logging.get_logger("a")
        child = parent.get_child("b")
        parent.set_level(S.ERROR)
        assert child.get_effective_level() == S.ERROR and logging.get_logger_effective_level("a.b.c") == S.ERROR
        child.set_level(S.DEBUG)
        assert child.get_effective_level() == S.DEBUG and parent.get_effective_level() == S.ERROR
        child.set_level(S.UNSET)  # back to inheriting
        assert child.get_effective_level() == S.ERROR
        logging.clear_config()
        assert parent.get_effective_level() == S.INFO
        with pytest.raises(ValueError, match="must not be empty"):
            logging.get_logger("")
        with pytest.raises(RuntimeError):
            logging.get_logging_severity_from_string("loud")
        # Filters in rclpy's order: throttle, then skip_first, then once.
        assert [root.info("x", skip_first=True, once=True) for _ in range(4)] == [False, True, False, False]
        with pytest.raises(TypeError, match="not one of the recognized"):
            root.info("x", every=2)
        with pytest.raises(ValueError, match="severity cannot be changed"):
            for severity in (S.INFO, S.WARN):
                root.log("same call site", severity)


def test_parameters_follow_rclpys_typing_and_undeclared_rules(tmp_path):  # ROS2-BEHAVIOUR G1, G3
    import warnings

    with activate() as sim:
        import rclpy
        from rcl_interfaces.msg import ParameterDescriptor
        from rclpy.exceptions import (
            InvalidParameterTypeException,
            ParameterNotDeclaredException,
            ParameterUninitializedException,
        )
        from rclpy.parameter import Parameter

        seen: dict[str, object] = {}

        def main():
            rclpy.init()
            node = rclpy.create_node("n", parameter_overrides=[Parameter("typed", value="text")])
            assert node.declare_parameter("rate", Parameter.Type.INTEGER).type_ == Parameter.Type.NOT_SET
            with pytest.raises(ParameterUninitializedException):
                node.get_parameter("rate")  # statically typed, never given a value
            assert node.get_parameter_or("rate", Parameter("rate", value=5)).value == 5
            with pytest.raises(InvalidParameterTypeException):
                node.declare_parameter("typed", Parameter.Type.INTEGER)  # the override is a string
            with pytest.raises(ValueError):
                node.declare_parameter("no_default", None, ParameterDescriptor())
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                node.declare_parameter("only_a_name")  # deprecated: dynamically typed, no value
            seen["warned"] = [w.category for w in caught] == [UserWarning]
            node.declare_parameter("any", 1, ParameterDescriptor(dynamic_typing=True))
            seen["dynamic"] = node.set_parameters([Parameter("any", value="now text")])[0].successful
            with pytest.raises(ParameterNotDeclaredException):
                node.set_parameters([Parameter("never_declared", value=1)])
            with pytest.raises(TypeError):
                node.set_parameters([42])
            node.declare_parameters("pid", [("p", 1.0), ("i", 0.0)])
            listed = node.list_parameters(["pid"], 0)
            seen["listed"] = (list(listed.names), list(listed.prefixes))

        sim.program(main)
        sim.run(until=1.0)
        assert seen == {"warned": True, "dynamic": True, "listed": (["pid.p", "pid.i"], ["pid"])}


def test_contexts_reinit_domain_ids_and_node_graph_queries():
    with activate() as sim:
        import rclpy
        from rclpy.action import ActionServer, get_action_server_names_and_types_by_node
        from rclpy.exceptions import NotInitializedException
        from std_srvs.srv import Trigger

        from graphsim.msgs.action_tutorials_interfaces import Fibonacci

        seen: dict[str, object] = {}

        def main():
            with pytest.raises(NotInitializedException):
                rclpy.create_node("early", context=rclpy.Context())
            with rclpy.init(domain_id=7) as init:
                seen["domain"] = init.context.get_domain_id()
            rclpy.init()  # the default context is fresh again after a shutdown
            with pytest.raises(RuntimeError):
                rclpy.init(context=rclpy.Context(), domain_id=-1)
            node = rclpy.create_node("n", namespace="/ns")
            node.create_service(Trigger, "reset", lambda req, res: res)
            node.create_client(Trigger, "other")
            ActionServer(node, Fibonacci, "fib", lambda goal: Fibonacci.Result())
            seen["counts"] = (node.count_services("reset"), node.count_clients("other"))
            seen["actions"] = get_action_server_names_and_types_by_node(node, "n", "/ns")
            seen["clients"] = [name for name, _ in node.get_client_names_and_types_by_node("n", "/ns")]
            rclpy.shutdown()

        sim.program(main)
        sim.run(until=1.0)
        assert seen == {"domain": 7, "counts": (1, 1),
                        "actions": [("/ns/fib", ["action_tutorials_interfaces/action/Fibonacci"])],
                        "clients": ["/ns/other"]}


MT_POOL = """
import threading, time
import rclpy
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor, ShutdownException
from rclpy.task import Future
from std_msgs.msg import Empty

rclpy.init()
node = rclpy.create_node('n')
executor = MultiThreadedExecutor(num_threads=2)
executor.add_node(node)
up, down, seen = Future(), Future(), []

def slow(msg):
    seen.append(('slow', threading.current_thread().name, time.monotonic()))
    up.set_result(None)
    time.sleep(2.0)  # a second ready callback must not wait for this one
    down.set_result(None)

def quick(msg):
    seen.append(('quick', threading.current_thread().name, time.monotonic()))

group = ReentrantCallbackGroup()
node.create_subscription(Empty, 'slow', slow, 1, callback_group=group)
node.create_subscription(Empty, 'quick', quick, 1, callback_group=group)
node.create_publisher(Empty, 'slow', 1).publish(Empty())
executor.spin_until_future_complete(up)
node.create_publisher(Empty, 'quick', 1).publish(Empty())
executor.spin_until_future_complete(down, timeout_sec=-1)  # negative: no timeout
names = sorted(t.name for t in threading.enumerate())
node.get_logger().info(f'{seen} {names} {threading.current_thread().name}')
executor.shutdown()
try:
    executor.wait_for_ready_callbacks()
except ShutdownException:
    node.get_logger().info('shut down')
"""


def test_multi_threaded_spin_once_hands_callbacks_to_a_named_pool(tmp_path):  # ROS2-BEHAVIOUR C4
    from tests.compat_helpers import run_programs

    _, logs, _ = run_programs(tmp_path, {"mt.py": MT_POOL}, ["mt.py"], until=5)
    texts = [text for _, _, text in logs]
    assert texts[0] == ("[('slow', 'ThreadPoolExecutor-0_0', 0.0), ('quick', 'ThreadPoolExecutor-0_1', 0.0)] "
                        "['MainThread', 'ThreadPoolExecutor-0_0', 'ThreadPoolExecutor-0_1'] MainThread")
    assert texts[1] == "shut down"


def test_time_duration_qos_and_groups_as_rclpy():
    with activate():
        from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
        from rclpy.clock_type import ClockType
        from rclpy.duration import Duration, Infinite
        from rclpy.qos import (
            HistoryPolicy,
            InvalidQoSProfileException,
            QoSCompatibility,
            QoSPresetProfiles,
            QoSProfile,
            ReliabilityPolicy,
            qos_check_compatible,
        )
        from rclpy.time import Time

        steady = Time(nanoseconds=5, clock_type=ClockType.STEADY_TIME)
        assert (Duration(nanoseconds=1) + steady).clock_type == ClockType.STEADY_TIME
        with pytest.raises(TypeError):
            steady < Time(nanoseconds=6)  # noqa: B015 -- different clock types
        with pytest.raises(OverflowError):
            Duration(nanoseconds=2**63)
        with pytest.raises(ValueError):
            Time(nanoseconds=1) - Duration(nanoseconds=2)
        assert str(Infinite) == "Infinite" and Duration(seconds=1) != 1
        with pytest.raises(InvalidQoSProfileException):
            QoSProfile(history=HistoryPolicy.KEEP_LAST)
        with pytest.warns(UserWarning, match="zero depth"):
            QoSProfile(depth=0)
        assert HistoryPolicy.short_keys() == ["system_default", "keep_last", "keep_all", "unknown"]
        verdict, _ = qos_check_compatible(QoSPresetProfiles.SYSTEM_DEFAULT.value,
                                          QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE))
        assert verdict == QoSCompatibility.WARNING
        group = MutuallyExclusiveCallbackGroup()
        assert group.beginning_execution("a") and not group.beginning_execution("b")
        group.ending_execution("a")
        assert group.can_execute("b")


LIFECYCLE_TALKER = """
import rclpy
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
from std_msgs.msg import String


class Talker(LifecycleNode):
    def __init__(self):
        super().__init__('lc_talker')
        self.pub = None

    def on_configure(self, state):
        self.pub = self.create_lifecycle_publisher(String, 'lifecycle_chatter', 10)
        self.create_timer(1.0, lambda: self.pub.publish(String(data='hi')))
        self.get_logger().info(f'on_configure() from {state.label}')
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state):
        self.get_logger().info('on_activate()')
        return super().on_activate(state)

    def on_shutdown(self, state):
        self.get_logger().info(f'on_shutdown() from {state.label}')
        return TransitionCallbackReturn.SUCCESS


rclpy.init()
rclpy.spin(Talker())
"""

LIFECYCLE_MANAGER = """
import rclpy
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetAvailableTransitions, GetState
from std_msgs.msg import String

rclpy.init()
node = rclpy.create_node('manager')
node.create_subscription(String, 'lifecycle_chatter', lambda m: node.get_logger().info('heard ' + m.data), 10)
events = []
from lifecycle_msgs.msg import TransitionEvent
node.create_subscription(TransitionEvent, '/lc_talker/transition_event',
                         lambda e: events.append(f'{e.start_state.label}->{e.goal_state.label}'), 10)
change = node.create_client(ChangeState, '/lc_talker/change_state')
get = node.create_client(GetState, '/lc_talker/get_state')
available = node.create_client(GetAvailableTransitions, '/lc_talker/get_available_transitions')
change.wait_for_service()

def call(client, request):
    future = client.call_async(request)
    rclpy.spin_until_future_complete(node, future)
    return future.result()

def go(transition_id):
    return call(change, ChangeState.Request(transition=Transition(id=transition_id))).success

log = node.get_logger().info
log(f'configure {go(Transition.TRANSITION_CONFIGURE)}')
log(f'activate again? {go(Transition.TRANSITION_CONFIGURE)}')
log(f'state {call(get, GetState.Request()).current_state.label}')
choices = call(available, GetAvailableTransitions.Request()).available_transitions
log('can ' + ' '.join(sorted(d.transition.label for d in choices)))
def spin_until(t):
    while node.get_clock().now().nanoseconds < t * 1e9:
        rclpy.spin_once(node, timeout_sec=0.1)

spin_until(1.5)  # the talker's timer ticks at 1 s while it is inactive: nothing is sent
log(f'activate {go(Transition.TRANSITION_ACTIVATE)}')
spin_until(3.2)
log(f'deactivate {go(Transition.TRANSITION_DEACTIVATE)}')
log(f'shutdown {go(Transition.TRANSITION_INACTIVE_SHUTDOWN)}')
rclpy.spin_once(node, timeout_sec=0.1)
log(' '.join(events))
"""


def test_lifecycle_node_services_events_and_managed_publisher(tmp_path):
    from tests.compat_helpers import run_programs

    _, logs, out = run_programs(tmp_path, {"talker.py": LIFECYCLE_TALKER, "manager.py": LIFECYCLE_MANAGER},
                                ["talker.py", "manager.py"], until=6)
    texts = [text for _, _, text in logs]
    assert texts[:5] == ["on_configure() from unconfigured", "configure True", "activate again? False",
                         "state inactive", "can activate cleanup shutdown"], out
    assert [(round(t, 1), text) for t, _, text in logs[5:-1]] == [
        (1.5, "on_activate()"), (1.5, "activate True"), (2.0, "heard hi"), (3.0, "heard hi"),  # not at 1.0
        (3.2, "deactivate True"), (3.2, "on_shutdown() from inactive"), (3.2, "shutdown True")]
    assert texts[-1] == ("unconfigured->configuring configuring->inactive inactive->activating activating->active "
                         "active->deactivating deactivating->inactive inactive->shuttingdown "
                         "shuttingdown->finalized")


def test_lifecycle_transitions_and_errors():
    with activate():
        import rclpy
        import rclpy.lifecycle as lifecycle
        from rclpy._rclpy_pybind11 import RCLError
        from rclpy.lifecycle import (  # rclpy's aliases, outside its __all__
            LifecycleNode,
            Node,
            Publisher,
            State,
            TransitionCallbackReturn,
        )

        assert (Node, State, Publisher) == (LifecycleNode, lifecycle.LifecycleState, lifecycle.LifecyclePublisher)
        assert "Node" not in lifecycle.__all__
        rclpy.init()

        class Fails(LifecycleNode):
            def on_configure(self, state):
                raise RuntimeError("no camera")

            def on_error(self, state):
                return TransitionCallbackReturn.FAILURE

        node = LifecycleNode("plain", enable_communication_interface=False)
        assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
        assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS
        with pytest.raises(RCLError, match="no transition 'configure' from state 'active'"):
            node.trigger_configure()
        assert node.trigger_shutdown() == TransitionCallbackReturn.SUCCESS
        assert node._state_machine.current_state == (4, "finalized")
        failing = Fails("fails", enable_communication_interface=False)
        assert failing.trigger_configure() == TransitionCallbackReturn.ERROR
        assert failing._state_machine.current_state == (4, "finalized")  # on_error failed too
        with pytest.raises(TypeError):
            LifecycleNode("bad", enable_communication_interface="yes")
        rclpy.shutdown()


PARAMS_LOGGERS_INTROSPECTION = """
import rclpy
from rcl_interfaces.msg import LoggerLevel, ParameterDescriptor
from rcl_interfaces.srv import GetLoggerLevels, SetLoggerLevels
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import qos_profile_system_default
from rclpy.service_introspection import ServiceIntrospectionState
from service_msgs.msg import ServiceEventInfo
from std_srvs.srv import Trigger

rclpy.init()
target = rclpy.create_node('target', enable_logger_service=True)
target.declare_parameter('gain', 1.5)
target.declare_parameter('mode', 'auto', ParameterDescriptor(dynamic_typing=True))
me = rclpy.create_node('me')
log = me.get_logger().info
executor = rclpy.executors.SingleThreadedExecutor()
executor.add_node(me)
executor.add_node(target)

def done(future):
    executor.spin_until_future_complete(future)
    return future.result()

client = AsyncParameterClient(me, 'target')
assert client.wait_for_services(timeout_sec=1.0)
log('get ' + str(done(client.get_parameters(['gain'])).values[0].double_value))
log('set ' + str([r.successful for r in done(client.set_parameters([Parameter('gain', value=2.5),
                                                                     Parameter('gain', value='text')])).results]))
log('now ' + str(target.get_parameter('gain').value))
log('delete ' + str([(r.successful, r.reason) for r in done(client.delete_parameters(['gain', 'mode'])).results]))
setter = me.create_client(SetLoggerLevels, '/target/set_logger_levels')
getter = me.create_client(GetLoggerLevels, '/target/get_logger_levels')
request = SetLoggerLevels.Request(levels=[LoggerLevel(name='target', level=10), LoggerLevel(name='x', level=7)])
log('levels ' + str([r.reason for r in done(setter.call_async(request)).results]))
log('debug on ' + str(target.get_logger().get_effective_level().name))
log('read ' + str(done(getter.call_async(GetLoggerLevels.Request(names=['target']))).levels[0].level))
service = target.create_service(Trigger, 'reset', lambda req, res: Trigger.Response(success=True, message='ok'))
caller = me.create_client(Trigger, '/reset')
events = []
me.create_subscription(Trigger.Event, '/reset/_service_event', events.append, 10)
service.configure_introspection(target.get_clock(), qos_profile_system_default, ServiceIntrospectionState.CONTENTS)
caller.configure_introspection(me.get_clock(), qos_profile_system_default, ServiceIntrospectionState.METADATA)
future = caller.call_async(Trigger.Request())
executor.spin_until_future_complete(future)
for _ in range(5):
    executor.spin_once(timeout_sec=0.01)
log('events ' + str(sorted((e.info.event_type, len(e.request) + len(e.response)) for e in events)))
"""


def test_parameter_client_logger_service_and_service_introspection(tmp_path):
    from tests.compat_helpers import run_programs

    _, logs, out = run_programs(tmp_path, {"p.py": PARAMS_LOGGERS_INTROSPECTION}, ["p.py"], until=3)
    assert [text for _, _, text in logs] == [
        "get 1.5", "set [True, False]", "now 2.5",
        "delete [(False, 'Static parameter cannot be undeclared'), (True, '')]",
        "levels ['', 'Failed reason: Invalid logger level.']", "debug on DEBUG", "read 10",
        # the client's events carry only metadata (METADATA), the server's its request or response (CONTENTS)
        "events [(0, 0), (1, 1), (2, 1), (3, 0)]"], out


def test_clock_kinds_thresholds_and_a_sleep_across_a_ros_time_switch():
    with activate() as sim:
        import rclpy
        from rclpy.clock import Clock, ClockType, JumpThreshold, ROSClock
        from rclpy.duration import Duration

        assert isinstance(Clock(clock_type=ClockType.ROS_TIME), ROSClock)  # as rclpy's Clock.__new__
        with pytest.raises(ValueError, match="must be enabled"):
            JumpThreshold(min_forward=None, min_backward=None, on_clock_change=False)
        seen = {}

        def main():
            rclpy.init()
            # a node's clock answers ROSClock's question: it is the simulated clock, never /clock's (D3)
            seen["node clock follows /clock"] = rclpy.create_node("n").get_clock().ros_time_is_active
            clock = ROSClock()
            seen["no wait"] = clock.sleep_for(Duration(seconds=-1))

            def flip():
                import time

                time.sleep(0.2)
                clock._set_ros_time_is_active(True)

            import threading

            threading.Thread(target=flip).start()
            seen["across the switch"] = clock.sleep_for(Duration(seconds=10))
            seen["woke at"] = sim.world.now

        sim.program(main)
        sim.run(until=1.0)
        assert seen == {"node clock follows /clock": False, "no wait": True, "across the switch": False, "woke at": 0.2}


RAW = """
import rclpy
from rclpy.serialization import deserialize_message, serialize_message
from std_msgs.msg import String

rclpy.init()
node = rclpy.create_node('raw')
got = []
node.create_subscription(String, 'chatter', got.append, 10, raw=True)
pub = node.create_publisher(String, 'chatter', 10)
pub.publish(String(data='hi'))
pub.publish(serialize_message(String(data='as bytes')))  # rclpy publishes serialised messages as they are
rclpy.spin_once(node, timeout_sec=0.1)
rclpy.spin_once(node, timeout_sec=0.1)
node.get_logger().info(f'{got[0].hex()} {deserialize_message(got[1], String).data}')
"""


def test_raw_subscriptions_get_cdr_bytes_and_bytes_can_be_published(tmp_path):
    from tests.compat_helpers import run_programs

    _, logs, out = run_programs(tmp_path, {"raw.py": RAW}, ["raw.py"], until=1)
    # CDR little-endian header 00 01 00 00, length 3, 'hi\\0'
    assert [text for _, _, text in logs] == ["0001000003000000686900 as bytes"], out


QOS_OVERRIDES = """
import rclpy
from rclpy.qos_overriding_options import QosCallbackResult, QoSOverridingOptions
from std_msgs.msg import String

def depth_at_most_20(qos):
    return QosCallbackResult(successful=qos.depth <= 20, reason='depth must be at most 20')

rclpy.init()
node = rclpy.create_node('n')
options = QoSOverridingOptions.with_default_policies(callback=depth_at_most_20)
pub = node.create_publisher(String, 'chatter', 10, qos_overriding_options=options)
node.get_logger().info(f'{pub.qos_profile.depth} {pub.qos_profile.reliability.name}')
try:
    node.create_subscription(String, 'scan', print, 10, qos_overriding_options=options)
except Exception as exc:
    node.get_logger().info(f'{type(exc).__name__}: {exc}')
"""


def test_qos_overrides_from_parameters_with_their_validation(tmp_path):
    from tests.compat_helpers import run_programs

    _, logs, out = run_programs(
        tmp_path, {"q.py": QOS_OVERRIDES},
        ["q.py --ros-args -p qos_overrides./chatter.publisher.depth:=5 "
         "-p qos_overrides./chatter.publisher.reliability:=best_effort "
         "-p qos_overrides./scan.subscription.depth:=50"], until=1)
    assert [text for _, _, text in logs] == [
        "5 BEST_EFFORT", "InvalidQosOverridesError: subscription QoS setting of topic '/scan': depth must be at "
                         "most 20"], out


def test_a_cycle_takes_waitables_after_a_nodes_subscriptions():  # ROS2-BEHAVIOUR C1, as rclpy Jazzy orders it
    with activate() as sim:
        import rclpy
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from std_msgs.msg import String

        order: list[str] = []

        def main():
            rclpy.init()
            node = rclpy.create_node("n")
            node.create_subscription(String, "a", lambda m: order.append(f"subscription, {len(sim.world.logs)} logged"),
                                     10)
            # A reliable reader and a best-effort writer: the QoS event is a waitable of the node.
            node.create_subscription(String, "b", lambda m: None, 10)
            node.create_publisher(String, "b", QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT))
            node.create_publisher(String, "a", 10).publish(String(data="x"))
            for _ in range(3):
                rclpy.spin_once(node, timeout_sec=0)
            order.extend(r.text.split(",")[0] for r in sim.world.logs)

        sim.program(main)
        sim.run(until=1.0)
        assert order == ["subscription, 0 logged", "New publisher discovered on topic 'b'",
                         "New subscription discovered on topic 'b'"]


def test_timer_info_and_bytes_parameters():  # ROS2-BEHAVIOUR D1, G1
    with activate() as sim:
        import time

        import rclpy
        from rclpy.parameter import Parameter

        seen: dict[str, object] = {}

        def main():
            rclpy.init()
            node = rclpy.create_node("n")
            infos = []

            def tick(info):
                infos.append((info.expected_call_time.nanoseconds, info.actual_call_time.nanoseconds))
                time.sleep(0.7)  # the executor is busy past the next due time: that call comes late

            node.create_timer(0.5, tick)
            for _ in range(2):
                rclpy.spin_once(node)
            seen["infos"] = infos
            node.declare_parameter("blob", b"\x01\x02")
            msg = node.get_parameter("blob").to_parameter_msg()
            seen["blob"] = (node.get_parameter("blob").type_, list(msg.value.byte_array_value))
            seen["round trip"] = Parameter.from_parameter_msg(msg).value

        sim.program(main)
        sim.run(until=3.0)
        assert seen == {"infos": [(500_000_000, 500_000_000), (1_000_000_000, 1_200_000_000)],
                        "blob": (Parameter.Type.BYTE_ARRAY, [b"\x01", b"\x02"]), "round trip": [b"\x01", b"\x02"]}


def test_nodes_without_rosout_or_parameter_services():  # ROS2-BEHAVIOUR G5 and rclpy's opt-outs
    with activate():
        import rclpy

        rclpy.init()
        bare = rclpy.create_node("bare", start_parameter_services=False, enable_rosout=False)
        full = rclpy.create_node("full")
        services = [name for name, _ in full.get_service_names_and_types()]
        assert services and all(name.startswith("/full/") for name in services)
        assert [name for name, _ in full.get_publisher_names_and_types_by_node("bare", "/")] == ["/parameter_events"]
        assert "/rosout" in [name for name, _ in full.get_publisher_names_and_types_by_node("full", "/")]
        bare.destroy_node()
        rclpy.shutdown()


def test_bad_qos_overrides_and_domain_ids_say_what_to_use(tmp_path, monkeypatch):
    from tests.compat_helpers import run_programs

    program = ("import rclpy\nfrom rclpy.qos_overriding_options import QoSOverridingOptions\n"
               "from std_msgs.msg import String\nrclpy.init()\nnode = rclpy.create_node('n')\n"
               "node.create_publisher(String, 'chatter', 10,\n"
               "                      qos_overriding_options=QoSOverridingOptions.with_default_policies())\n")
    result, _, out = run_programs(tmp_path, {"q.py": program},
                                  ["q.py --ros-args -p qos_overrides./chatter.publisher.reliability:=bogus"], until=1)
    assert result.programs[0].status == "failed"
    assert "'bogus' is not a QoS reliability: use one of system_default, reliable, best_effort" in out
    monkeypatch.setenv("ROS_DOMAIN_ID", "abc")
    result, _, out = run_programs(tmp_path, {"q.py": program}, ["q.py"], until=1)
    assert "ROS_DOMAIN_ID='abc' is not a domain id; set it to a number from 0 to 232" in out


LOGGING_SWITCHES = """
import sys
import rclpy
from rcl_interfaces.msg import Log

rclpy.init(args=sys.argv)
node = rclpy.create_node('quiet')
got = []
node.create_subscription(Log, '/rosout', lambda m: got.append(m.msg), 10)
node.get_logger().info('hello')
rclpy.spin_once(node, timeout_sec=0.1)
print(f'rosout {got}', flush=True)
"""


@pytest.mark.parametrize("args, printed, on_rosout", [
    ("", True, ["hello"]),
    ("--ros-args --disable-rosout-logs", True, []),
    ("--ros-args --disable-stdout-logs --log-file-name q --enable-external-lib-logs", False, ["hello"]),
    ("--ros-args --disable-rosout-logs --enable-rosout-logs --log-config-file none.conf", True, ["hello"]),
])
def test_rcl_logging_switches(tmp_path, args, printed, on_rosout):
    # rcl's logging arguments are ROS arguments (not unknown ones): /rosout and stdout honour theirs, and a
    # line that is not printed is still kept and traced
    from tests.compat_helpers import run_programs

    result, logs, out = run_programs(tmp_path, {"q.py": LOGGING_SWITCHES}, [f"q.py {args}"], until=1)
    assert result.exit_code == 0, out
    assert logs == [(0.0, "quiet", "hello")]
    assert ("[quiet]: hello" in out) == printed and f"rosout {on_rosout}" in out


PARAMETER_EVENTS = """
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.parameter_event_handler import ParameterEventHandler

rclpy.init()
target = rclpy.create_node('camera', namespace='/robot')
target.declare_parameter('rate', 10.0)
watcher = rclpy.create_node('watcher', namespace='/robot')
handler = ParameterEventHandler(watcher)
log = watcher.get_logger()
first = handler.add_parameter_callback('rate', 'camera', lambda p: log.info(f'first {p.name}={p.value.double_value}'))
handler.add_parameter_callback('rate', '/robot/camera', lambda p: log.info(f'second {p.value.double_value}'))
events = handler.add_parameter_event_callback(lambda e: log.info(f'event from {e.node}'))
ex = SingleThreadedExecutor()
ex.add_node(target)
ex.add_node(watcher)
target.set_parameters([Parameter('rate', value=30.0)])
ex.spin_once(timeout_sec=0.1)
handler.remove_parameter_callback(first)
handler.remove_parameter_event_callback(events)
try:
    handler.remove_parameter_callback(first)
except RuntimeError as e:
    log.info('removed twice: RuntimeError')
target.set_parameters([Parameter('rate', value=5.0)])
ex.spin_once(timeout_sec=0.1)
handler.destroy()
rclpy.shutdown()
"""


def test_a_parameter_event_handler_calls_back_on_another_nodes_changes(tmp_path):
    # rclpy's ParameterEventHandler over /parameter_events (G4): relative node names resolve in the
    # handler node's namespace, and the callback added last runs first
    from tests.compat_helpers import run_programs

    result, logs, out = run_programs(tmp_path, {"p.py": PARAMETER_EVENTS}, ["p.py"], until=1)
    assert result.exit_code == 0, out
    assert [text for _, _, text in logs] == [
        "second 30.0", "first rate=30.0", "event from /robot/camera", "removed twice: RuntimeError", "second 5.0"]


def test_with_handle_holds_and_never_destroys():
    # `with x.handle:` holds rclpy's C handle for the block: it must not destroy x (a node, a timer, a guard
    # condition, a publisher, a subscription, a service, a client), and raises InvalidHandle once x is gone
    with activate():
        import rclpy
        from rclpy.exceptions import InvalidHandle
        from std_msgs.msg import Int32
        from std_srvs.srv import Empty

        rclpy.init()
        node = rclpy.create_node("holder")
        entities = [node.create_timer(1.0, lambda: None), node.create_guard_condition(lambda: None),
                    node.create_publisher(Int32, "n", 1), node.create_subscription(Int32, "n", lambda m: None, 1),
                    node.create_service(Empty, "s", lambda rq, rs: rs), node.create_client(Empty, "s")]
        for x in (node, *entities):
            with x.handle:
                pass
        assert node.get_node_names() == ["holder"] and node.timers == [entities[0]]
        assert entities[2] in node.publishers and entities[3] in node.subscriptions
        for x in entities:
            x.destroy()
            with pytest.raises(InvalidHandle):
                with x.handle:
                    pass
        node.destroy_node()
        with pytest.raises(InvalidHandle), node.handle:
            pass
        rclpy.shutdown()


def test_waitables_guards_and_the_waitable_module():
    with activate():
        import rclpy
        from rclpy.action import ActionServer
        from rclpy.node import Node
        from rclpy.waitable import NumberOfEntities

        from graphsim.msgs.example_interfaces import Fibonacci

        assert NumberOfEntities(1, 2) + NumberOfEntities(num_timers=3) == NumberOfEntities(1, 2, 3)
        assert Node.PARAM_REL_TOL == 1e-6
        rclpy.init()
        node = rclpy.create_node("waiter")
        guard = node.create_guard_condition(lambda: None)
        server = ActionServer(node, Fibonacci, "fib", lambda gh: Fibonacci.Result())
        assert node.guards == [guard] and node.waitables == [server]
        node.add_waitable(server)  # already the node's: nothing to do

        with pytest.raises(TypeError, match=r"add_waitable needs an rclpy\.waitable\.Waitable"):
            node.add_waitable(object())
        rclpy.shutdown()


def test_a_programs_own_waitable_runs_as_rclpys_executor_runs_one():
    # each wait cycle: add_to_wait_set, is_ready(wait_set); when ready: take_data, then execute (a coroutine)
    # in the waitable's group. Its guard condition wakes the executor; a state of its own does not.
    seen: list[tuple[float, str]] = []
    with activate() as sim:
        import rclpy
        from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.waitable import NumberOfEntities, Waitable

        class GuardWaitable(Waitable):
            def __init__(self, node):
                super().__init__(MutuallyExclusiveCallbackGroup())
                self.guard = node.create_guard_condition(lambda: seen.append((now(), "guard's own callback")))
                self.index = None
                self.ready = False

            def add_to_wait_set(self, wait_set):
                self.index = wait_set.add_guard_condition(self.guard.handle)

            def is_ready(self, wait_set):
                self.ready = wait_set.is_ready("guard_condition", self.index)
                return self.ready

            def take_data(self):
                return "fired" if self.ready else None

            async def execute(self, taken_data):
                seen.append((now(), f"execute {taken_data}"))

            def get_num_entities(self):
                return NumberOfEntities(0, 1, 0, 0, 0)

        def now():
            return node.get_clock().now().nanoseconds / 1e9

        def main():
            nonlocal node
            rclpy.init()
            node = rclpy.create_node("hosting")
            waitable = GuardWaitable(node)
            node.add_waitable(waitable)
            node.add_waitable(waitable)  # twice is once
            assert node.waitables == [waitable]
            node.create_timer(1.0, lambda: waitable.guard.trigger() if now() < 2.5 else None)
            executor = SingleThreadedExecutor()
            executor.add_node(node)
            executor.spin_until_future_complete(rclpy.task.Future(), timeout_sec=3.5)
            node.remove_waitable(waitable)
            assert node.waitables == []
            waitable.guard.trigger()
            executor.spin_once(timeout_sec=0.5)  # the guard runs; the removed waitable does not
            rclpy.shutdown()

        node = None
        sim.program(main)
        sim.run(until=10.0)
    assert seen == [(1.0, "guard's own callback"), (1.0, "execute fired"), (2.0, "guard's own callback"),
                    (2.0, "execute fired"), (3.5, "guard's own callback")]


def test_a_timer_may_be_made_without_a_callback_and_fails_when_it_fires():
    # rclpy's create_timer takes None (its own tests make such timers to count and destroy them)
    seen = {}
    with activate() as sim:
        import rclpy

        def main():
            rclpy.init()
            node = rclpy.create_node("no_callback")
            timer = node.create_timer(0.1, None)
            seen["timers"] = node.timers == [timer]
            try:
                rclpy.spin_once(node, timeout_sec=1.0)
            except TypeError as exc:
                seen["raised"] = (node.get_clock().now().nanoseconds, str(exc))
            seen["destroyed"] = node.destroy_timer(timer) and node.timers == []

        sim.program(main)
        sim.run(until=2.0)
    assert seen == {"timers": True, "raised": (100_000_000, "this timer was created with callback None, which is "
                                                            "not callable"), "destroyed": True}


def test_a_nodes_clock_is_a_ros_clock_on_simulated_time():  # ROS2-BEHAVIOUR D3
    with activate() as sim:
        import rclpy
        from rclpy.clock import JumpThreshold, ROSClock
        from rclpy.duration import Duration
        from rclpy.time_source import TimeSource

        seen: dict[str, object] = {}

        def main():
            rclpy.init()
            node = rclpy.create_node("n")
            clock = node.get_clock()
            seen["ros clock"] = isinstance(clock, ROSClock) and not clock.ros_time_is_active
            jumps = []
            clock.create_jump_callback(JumpThreshold(min_forward=None, min_backward=None, on_clock_change=True),
                                       post_callback=lambda jump: jumps.append(jump.clock_change))
            seen["slept"] = (clock.sleep_for(Duration(seconds=0.5)), clock.now().nanoseconds)
            TimeSource().attach_clock(clock)  # attaching is allowed; ROS time stays off without use_sim_time
            seen["jumps"] = jumps

        sim.program(main)
        sim.run(until=1.0)
        assert seen == {"ros clock": True, "slept": (True, 500_000_000), "jumps": []}


def test_rosidl_runtime_py_converts_and_fills_messages_as_ros2_topic_does():
    with activate():
        from geometry_msgs.msg import PoseStamped, Twist
        from rosidl_runtime_py import message_to_csv, message_to_ordereddict, message_to_yaml, set_message_fields
        from rosidl_runtime_py.utilities import get_interface, get_message, get_service
        from sensor_msgs.msg import Imu, JointState
        from std_msgs.msg import String
        from visualization_msgs.msg import MarkerArray

        twist = Twist()
        twist.linear.x = 1.5
        assert message_to_ordereddict(twist) == {"linear": {"x": 1.5, "y": 0.0, "z": 0.0},
                                                 "angular": {"x": 0.0, "y": 0.0, "z": 0.0}}
        assert message_to_yaml(twist).splitlines()[:2] == ["linear:", "  x: 1.5"]
        assert message_to_csv(twist) == "1.5,0.0,0.0,0.0,0.0,0.0"
        joints = JointState(name=["a", "b", "c"], position=[1.0, 2.0, 3.0])
        assert message_to_ordereddict(joints, truncate_length=2)["position"] == [1.0, 2.0, "..."]
        assert message_to_ordereddict(Imu(), no_arr=True)["orientation_covariance"] == "<array type: double[9]>"
        assert message_to_ordereddict(String(data="hello"), no_str=True) == {"data": "<string length: <5>>"}

        filled = Twist()
        assert set_message_fields(filled, {"angular": {"z": 1}, "linear": {"x": "2.5"}}) == []
        assert (filled.angular.z, filled.linear.x) == (1.0, 2.5)
        pose = PoseStamped()
        assert set_message_fields(pose, {"header": "auto"}, expand_header_auto=True) == [pose.header]
        markers = MarkerArray()
        set_message_fields(markers, {"markers": [{"id": 1, "text": "hi"}, {"id": 2}]})
        assert [(m.id, m.text) for m in markers.markers] == [(1, "hi"), (2, "")]
        with pytest.raises(AttributeError):
            set_message_fields(Twist(), {"linear": {"w": 1.0}})
        with pytest.raises(TypeError, match="expected a dictionary"):
            set_message_fields(Twist(), {"linear": 5})

        assert get_message("std_msgs/msg/String") is String is get_message("std_msgs/String")
        assert get_service("example_interfaces/srv/AddTwoInts").__name__ == "AddTwoInts"
        assert get_interface("example_interfaces/action/Fibonacci").__name__ == "Fibonacci"
        for bad in ("nope", "std_msgs/msg/Nope", "no_such_pkg/msg/X"):
            with pytest.raises(ValueError):
                get_message(bad)


def test_serialize_message_takes_service_and_action_parts_too():
    with activate():
        from example_interfaces.action import Fibonacci
        from example_interfaces.srv import AddTwoInts
        from rclpy.serialization import deserialize_message, serialize_message

        request = AddTwoInts.Request(a=1, b=2)
        assert serialize_message(request) == b"\x00\x01\x00\x00" + (1).to_bytes(8, "little") + (2).to_bytes(8, "little")
        assert deserialize_message(serialize_message(request), AddTwoInts.Request) == request
        goal = Fibonacci.Goal(order=5)
        assert deserialize_message(serialize_message(goal), Fibonacci.Goal) == goal
        from rclpy._rclpy_pybind11 import RCLError

        with pytest.raises(RCLError, match="Failed to deserialize ROS message"):
            deserialize_message(b"\x00\x01", Fibonacci.Goal)


def test_a_spin_ended_by_an_outside_shutdown_raises_external_shutdown():  # ROS2-BEHAVIOUR C2, C3
    with activate() as sim:
        import threading

        import rclpy
        from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
        from rclpy.task import Future

        seen: list[tuple[str, float]] = []

        def main():
            rclpy.init()
            node = rclpy.create_node("n")
            threading.Timer(0.5, rclpy.shutdown).start()
            try:
                rclpy.spin(node)
                seen.append(("spin returned", node.get_clock().now().nanoseconds / 1e9))
            except ExternalShutdownException:
                seen.append(("spin raised", node.get_clock().now().nanoseconds / 1e9))
            try:
                rclpy.spin_once(node, timeout_sec=0.1)
            except ExternalShutdownException:
                seen.append(("spin_once raised", node.get_clock().now().nanoseconds / 1e9))
            rclpy.init()  # C3: spin_until_future_complete returns at shutdown and raises nothing
            node = rclpy.create_node("m")
            threading.Timer(0.5, rclpy.shutdown).start()
            rclpy.spin_until_future_complete(node, Future())
            seen.append(("spin_until_future_complete returned", node.get_clock().now().nanoseconds / 1e9))
            rclpy.init()  # the executor's own shutdown() ends a spin quietly
            executor = SingleThreadedExecutor()
            executor.add_node(rclpy.create_node("k"))
            threading.Timer(0.5, executor.shutdown).start()
            executor.spin()
            seen.append(("executor spin returned", node.get_clock().now().nanoseconds / 1e9))

        sim.program(main)
        sim.run(until=3.0)
        assert seen == [("spin raised", 0.5), ("spin_once raised", 0.5),
                        ("spin_until_future_complete returned", 1.0), ("executor spin returned", 1.5)]


def test_adding_a_node_to_another_executor_moves_it_as_in_rclpy():
    with activate() as sim:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor

        seen: dict[str, object] = {}

        def main():
            rclpy.init()
            node = rclpy.create_node("n")
            first, second = SingleThreadedExecutor(), SingleThreadedExecutor()
            first.add_node(node)
            seen["moved"] = second.add_node(node) is not False and node.executor is second
            seen["left the first"] = node not in first.get_nodes() and node in second.get_nodes()
            ran: list[str] = []
            spinning = ["first"]
            node.create_timer(0.1, lambda: ran.append(spinning[0]))
            first.spin_once(timeout_sec=0.2)
            spinning[0] = "second"
            second.spin_once(timeout_sec=0.2)
            seen["ran on"] = ran

        sim.program(main)
        sim.run(until=1.0)
        assert seen == {"moved": True, "left the first": True, "ran on": ["second"]}


def test_using_a_destroyed_entity_raises_invalid_handle():
    with activate() as sim:
        import rclpy
        from rclpy.exceptions import InvalidHandle
        from std_msgs.msg import Int32

        seen: list[str] = []

        def main():
            rclpy.init()
            node = rclpy.create_node("n")
            pub = node.create_publisher(Int32, "t", 10)
            timer = node.create_timer(1.0, lambda: None)
            node.destroy_publisher(pub)
            node.destroy_timer(timer)
            for what, use in (("publish", lambda: pub.publish(Int32())), ("reset", timer.reset)):
                try:
                    use()
                except InvalidHandle:
                    seen.append(what)
            node.destroy_node()
            try:
                node.create_timer(1.0, lambda: None)
            except InvalidHandle:
                seen.append("create_timer")

        sim.program(main)
        sim.run(until=1.0)
        assert seen == ["publish", "reset", "create_timer"]


def test_a_colcon_workspaces_interface_package_is_found_from_the_program_above_it(tmp_path, monkeypatch):
    # ws/src/tutorial_interfaces (with its package.xml) beside ws/src/py_pubsub/py_pubsub/pub.py, run from ws/
    import io

    from graphsim.compat.launcher import launch

    src = tmp_path / "ws" / "src"
    (src / "tutorial_interfaces" / "msg").mkdir(parents=True)
    (src / "tutorial_interfaces" / "msg" / "Num.msg").write_text("int64 num\n")
    (src / "tutorial_interfaces" / "package.xml").write_text("<package format='3'><name>tutorial_interfaces</name>"
                                                             "</package>\n")
    (src / "loose_msgs" / "msg").mkdir(parents=True)  # no package.xml: not a ROS package, not found up here
    (src / "loose_msgs" / "msg" / "Thing.msg").write_text("int64 x\n")
    program = src / "py_pubsub" / "py_pubsub" / "pub.py"
    program.parent.mkdir(parents=True)
    program.write_text("from tutorial_interfaces.msg import Num\nprint(Num(num=3))\n"
                       "try:\n    import loose_msgs.msg\nexcept ModuleNotFoundError:\n    print('no loose_msgs')\n")
    monkeypatch.chdir(tmp_path / "ws")
    out = io.StringIO()
    assert launch(["src/py_pubsub/py_pubsub/pub.py"], until=1.0, stdout=out).exit_code == 0
    assert "tutorial_interfaces.msg.Num(num=3)" in out.getvalue() and "no loose_msgs" in out.getvalue()


def test_ros2_run_starts_a_workspace_packages_console_script(tmp_path, monkeypatch):
    # the pub/sub tutorial after its build: `ros2 run py_pubsub talker` from the workspace, through setup.py's
    # console_scripts (read as text), calling main() of a module that has no __main__ guard
    import io

    from graphsim.compat.launcher import launch

    pkg = tmp_path / "ws" / "src" / "py_pubsub"
    (pkg / "py_pubsub").mkdir(parents=True)
    (pkg / "py_pubsub" / "__init__.py").write_text("")
    (pkg / "setup.py").write_text("from setuptools import setup\nsetup(name='py_pubsub', entry_points={"
                                  "'console_scripts': ['talker = py_pubsub.talk:main']})\n")
    (pkg / "py_pubsub" / "talk.py").write_text(
        "import sys\nimport rclpy\ndef main(args=None):\n    rclpy.init(args=args)\n"
        "    rclpy.create_node('minimal_publisher').get_logger().info(f'args {sys.argv[1:]}')\n")
    monkeypatch.chdir(tmp_path / "ws")
    out = io.StringIO()
    result = launch(["ros2 run py_pubsub talker x --ros-args -r __node:=renamed"], until=1.0, stdout=out)
    assert result.exit_code == 0 and [p.name for p in result.programs] == ["talker"]
    assert "[INFO] [0.000000000] [renamed]: args ['x', '--ros-args', '-r', '__node:=renamed']" in out.getvalue()


def test_rcutils_console_output_format_shapes_the_printed_lines(tmp_path, monkeypatch):
    # the logging tutorial's format: severity, time, name, message, and the call site; the kept records and
    # the trace are not affected
    import io

    from graphsim.compat.launcher import launch

    monkeypatch.setenv("RCUTILS_CONSOLE_OUTPUT_FORMAT",
                       "[{severity} {time}] [{name}]: {message} ({function_name}() at {file_name}:{line_number}) "
                       "{time_as_nanoseconds} {date_time_with_ms} {unknown}")
    path = tmp_path / "talk.py"
    path.write_text("import rclpy\nrclpy.init()\nnode = rclpy.create_node('talk')\n\n\ndef speak():\n"
                    "    node.get_logger().warn('careful')\n\n\nnode.create_timer(1.25, speak)\nrclpy.spin(node)\n")
    out = io.StringIO()
    result = launch([str(path)], until=1.5, stdout=out)
    assert (f"[WARN 1.250000000] [talk]: careful (speak() at {path}:7) 1250000000 1970-01-01 00:00:01.250 "
            "{unknown}\n") in out.getvalue()
    assert result.lines()[0] == "[WARN] [1.250000000] [talk]: careful"  # the record keeps rclpy's line


def test_a_program_finds_its_packages_share_directory_as_its_source_folder(tmp_path):
    # ament_index_python: graphsim runs packages unbuilt, so share/PACKAGE is the package's source folder
    from tests.compat_helpers import run_programs

    pkg = tmp_path / "src" / "my_robot"
    (pkg / "config").mkdir(parents=True)
    (pkg / "package.xml").write_text("<package format='3'><name>my_robot</name></package>")
    (pkg / "config" / "robot.yaml").write_text("speed: 2.5\n")
    _, logs, _ = run_programs(tmp_path, {"reader.py": """
        import os
        import rclpy
        from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
        rclpy.init()
        node = rclpy.create_node('reader')
        share = get_package_share_directory('my_robot')
        with open(os.path.join(share, 'config', 'robot.yaml')) as f:
            node.get_logger().info(f.read().strip())
        try:
            get_package_share_directory('no_such_pkg')
        except PackageNotFoundError as exc:
            node.get_logger().info(f"{isinstance(exc, KeyError)} {exc.args[0].split(',')[0]}")
        node.get_logger().info(os.path.basename(get_package_share_directory('turtlesim')))  # a shipped one
    """}, ["reader.py"], until=1.0)
    assert [text for _, _, text in logs] == ["speed: 2.5", "True package 'no_such_pkg' not found", "turtlesim"]


def test_rclpy_type_support_checks_the_kind_of_interface():
    from graphsim.compat import activate

    with activate():
        from example_interfaces.srv import AddTwoInts
        from rclpy.type_support import check_for_type_support, check_is_valid_msg_type, check_is_valid_srv_type
        from std_msgs.msg import String

        check_for_type_support(String)
        check_is_valid_msg_type(String)
        check_is_valid_srv_type(AddTwoInts)
        with pytest.raises(RuntimeError, match=r"message type provided is not valid .*might be a service or action"):
            check_is_valid_msg_type(AddTwoInts)
        with pytest.raises(RuntimeError, match="service type provided is not valid"):
            check_is_valid_srv_type(String)
        with pytest.raises(AttributeError, match=r"has no attribute '_TYPE_SUPPORT'\. This might be a ROS 1"):
            check_for_type_support(dict)


def test_the_c_apis_entities_serve_a_programs_waitable():
    # rclpy's C extension: _rclpy.Subscription/Client/Service/Timer/GuardCondition, taken from a Waitable's
    # take_data; nobody else dispatches them. A C-level guard condition's trigger is consumed by the wait.
    seen: list[tuple[float, str]] = []
    with activate() as sim:
        import rclpy
        from rclpy.callback_groups import ReentrantCallbackGroup
        from rclpy.clock import Clock
        from rclpy.clock_type import ClockType
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
        from rclpy.qos import QoSProfile
        from rclpy.waitable import Waitable
        from std_msgs.msg import Int32
        from std_srvs.srv import Trigger

        def now():
            return sim.world.now

        class Everything(Waitable):
            def __init__(self, node):
                super().__init__(ReentrantCallbackGroup())
                qos = QoSProfile(depth=10).get_c_qos_profile()
                with node.handle:
                    self.sub = _rclpy.Subscription(node.handle, Int32, "numbers", qos)
                    self.client = _rclpy.Client(node.handle, Trigger, "ask", qos)
                    self.server = _rclpy.Service(node.handle, Trigger, "ask", qos)
                clock = Clock(clock_type=ClockType.STEADY_TIME)
                with clock.handle, node.context.handle:
                    self.timer = _rclpy.Timer(clock.handle, node.context.handle, 1_500_000_000, True)
                    self.guard = _rclpy.GuardCondition(node.context.handle)

            def add_to_wait_set(self, wait_set):
                self.index = {"subscription": wait_set.add_subscription(self.sub),
                              "client": wait_set.add_client(self.client),
                              "service": wait_set.add_service(self.server),
                              "timer": wait_set.add_timer(self.timer),
                              "guard_condition": wait_set.add_guard_condition(self.guard)}

            def is_ready(self, wait_set):
                self.ready = [kind for kind, i in self.index.items() if wait_set.is_ready(kind, i)]
                return bool(self.ready)

            def take_data(self):
                taken = []
                for kind in self.ready:
                    if kind == "subscription":
                        msg, info = self.sub.take_message(Int32, False)
                        taken.append(f"msg {msg.data} sent {info['source_timestamp'] / 1e9:g}")
                    elif kind == "service":
                        request, header = self.server.service_take_request(Trigger.Request)
                        assert isinstance(request, Trigger.Request)
                        self.server.send_response(Trigger.Response(success=True, message="yes"), header)
                        taken.append(f"request {header.request_id.sequence_number}")
                    elif kind == "client":
                        header, response = self.client.take_response(Trigger.Response)
                        taken.append(f"response {header.request_id.sequence_number} {response.message}")
                    elif kind == "timer":
                        self.timer.call_timer()
                        taken.append("timer")
                    else:
                        taken.append("guard")
                return taken

            async def execute(self, taken):
                seen.extend((now(), t) for t in taken)

        def main():
            rclpy.init()
            node = rclpy.create_node("host")
            waitable = Everything(node)
            node.add_waitable(waitable)
            pub = node.create_publisher(Int32, "numbers", 10)
            assert node.count_subscribers("numbers") == 1  # the C-level subscription is in the graph
            node.create_timer(1.0, lambda: pub.publish(Int32(data=int(now()))))
            node.create_timer(2.0, lambda: waitable.client.send_request(Trigger.Request()))
            node.create_timer(2.5, waitable.guard.trigger_guard_condition)
            executor = SingleThreadedExecutor()
            executor.add_node(node)
            executor.spin_until_future_complete(rclpy.task.Future(), timeout_sec=3.2)
            waitable.sub.destroy_when_not_in_use()
            assert node.count_subscribers("numbers") == 0
            rclpy.shutdown()

        sim.program(main)
        sim.run(until=10.0)
    assert seen == [(1.0, "msg 1 sent 1"), (1.5, "timer"), (2.0, "msg 2 sent 2"), (2.0, "request 1"),
                    (2.0, "response 1 yes"), (2.5, "guard"), (3.0, "timer"), (3.0, "msg 3 sent 3")]
    # at 3.0 the wait saw the timer due; the message came after it, from a timer the same cycle ran first


def test_a_c_level_wait_set_waits_in_sim_time_for_an_event_handle():
    # _rclpy.WaitSet(..., context.handle).wait(timeout_ns) and _rclpy.EventHandle(endpoint.handle, type):
    # the matched status with rmw's counts; take_event() before anything happened gives zeros.
    with activate() as sim:
        import rclpy
        from rclpy.event_handler import QoSPublisherEventType, QoSSubscriptionEventType
        from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
        from rclpy.qos import QoSPolicyKind, QoSProfile, ReliabilityPolicy
        from std_msgs.msg import Empty

        out = {}

        def main():
            rclpy.init()
            node = rclpy.create_node("watcher")
            pub = node.create_publisher(Empty, "t", 10)
            matched = _rclpy.EventHandle(pub.handle, QoSPublisherEventType.RCL_PUBLISHER_MATCHED)
            wait_set = _rclpy.WaitSet(0, 0, 0, 0, 0, 1, node.context.handle)
            index = wait_set.add_event(matched)
            wait_set.wait(0)
            out["idle"] = wait_set.is_ready("event", index)
            out["zeros"] = matched.take_event()
            other = rclpy.create_node("joiner")
            sim.world.call_at(0.7, lambda: other.create_subscription(Empty, "t", lambda m: None, 10))
            wait_set.clear_entities()
            index = wait_set.add_event(matched)
            wait_set.wait(2_000_000_000)  # returns at 0.7 s, when the subscription matches
            out["woke"] = (sim.world.now, wait_set.is_ready("event", index))
            status = matched.take_event()
            out["matched"] = (status.total_count, status.total_count_change, status.current_count,
                              status.current_count_change)
            wait_set.wait(500_000_000)  # nothing more: the timeout
            out["timeout"] = sim.world.now
            with pytest.raises(TypeError, match=r"int64 nanoseconds \(negative: none, 0: only look\), got 0\.5"):
                wait_set.wait(0.5)
            reader = node.create_subscription(Empty, "t", lambda m: None,
                                              QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE))
            incompatible = _rclpy.EventHandle(
                reader.handle, QoSSubscriptionEventType.RCL_SUBSCRIPTION_REQUESTED_INCOMPATIBLE_QOS)
            out["no_policy"] = incompatible.take_event().last_policy_kind
            rclpy.shutdown()

        sim.program(main)
        sim.run(until=10.0)
    assert out["idle"] is False
    assert (out["zeros"].total_count, out["zeros"].current_count) == (0, 0)
    assert out["woke"] == (pytest.approx(0.7), True)
    assert out["matched"] == (1, 1, 1, 1)
    assert out["timeout"] == pytest.approx(1.2)
    assert out["no_policy"] == QoSPolicyKind.INVALID


def test_action_servers_and_clients_count_their_rcl_entities():  # rclpy's Waitable.get_num_entities
    with activate():
        import rclpy
        from example_interfaces.action import Fibonacci
        from rclpy.action import ActionClient, ActionServer

        rclpy.init()
        node = rclpy.create_node("counted")
        server = ActionServer(node, Fibonacci, "fib", lambda gh: Fibonacci.Result())
        client = ActionClient(node, Fibonacci, "fib")
        s, c = server.get_num_entities(), client.get_num_entities()
        assert (s.num_subscriptions, s.num_guard_conditions, s.num_timers, s.num_clients, s.num_services) == (
            0, 0, 1, 0, 3)
        assert (c.num_subscriptions, c.num_guard_conditions, c.num_timers, c.num_clients, c.num_services) == (
            2, 0, 0, 3, 0)
        rclpy.shutdown()


def test_rmw_predefined_profiles_come_back_as_qos_profiles():  # rclpy's _rclpy.rmw_qos_profile_t
    with activate():
        from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
        from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

        profile = QoSProfile(**_rclpy.rmw_qos_profile_t.predefined("qos_profile_sensor_data").to_dict())
        assert profile == qos_profile_sensor_data and profile.reliability == ReliabilityPolicy.BEST_EFFORT
        with pytest.raises(ValueError, match=r"unknown predefined QoS profile 'nope'; one of qos_profile_default"):
            _rclpy.rmw_qos_profile_t.predefined("nope")


def test_a_spin_call_with_other_arguments_runs_the_ready_tasks_first():
    # rclpy keeps one generator of wait cycles while spin calls wait with the same arguments; a call with
    # others (spin_once(0) after spin_until_future_complete) starts a new one: the ready tasks, then a wait.
    seen: list[str] = []
    with activate() as sim:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.task import Future

        def main():
            rclpy.init()
            node = rclpy.create_node("tasks")
            executor = SingleThreadedExecutor()
            executor.add_node(node)
            ready = Future()
            node.create_timer(0.3, lambda: ready.done() or ready.set_result(5))

            async def work():
                return await ready

            task = executor.create_task(work)
            task.add_done_callback(lambda f: seen.append(f"done callback {f.result()}"))  # a task of its own
            executor.spin_until_future_complete(task)
            guard = node.create_guard_condition(lambda: seen.append("guard"))
            guard.trigger()
            executor.spin_once(timeout_sec=0)
            executor.spin_once(timeout_sec=0)
            rclpy.shutdown()

        sim.program(main)
        sim.run(until=2.0)
    assert seen == ["done callback 5", "guard"]


def test_spin_until_future_complete_with_timeout_zero_spins_once_without_waiting():  # ROS2-BEHAVIOUR C3
    # rclpy's loop spins, then checks the deadline: a timeout of 0 runs what is ready now, and waits for nothing
    seen: list[tuple[str, float]] = []
    with activate() as sim:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.task import Future

        def main():
            rclpy.init()
            node = rclpy.create_node("looker")
            executor = SingleThreadedExecutor()
            executor.add_node(node)
            guard = node.create_guard_condition(lambda: seen.append(("guard", sim.world.now)))
            node.create_timer(0.5, lambda: seen.append(("timer", sim.world.now)))
            guard.trigger()
            never = Future()
            executor.spin_until_future_complete(never, timeout_sec=0)
            executor.spin_until_future_complete(never, timeout_sec=0)  # nothing ready: returns at once
            seen.append(("returned", sim.world.now))
            rclpy.shutdown()

        sim.program(main)
        sim.run(until=2.0)
    assert seen == [("guard", 0.0), ("returned", 0.0)]
