"""The ros2 command line's live verbs, as a program: `ros2 topic pub`, `ros2 service call`,
`ros2 action send_goal`, `ros2 param set` and `ros2 param get`, with ros2cli's arguments, defaults and output.

Its node is hidden (_ros2cli_ and a seeded number). `topic pub` publishes at once and then every 1/RATE s
(-r, default 1), -t N times or for ever, --once once; with --once or -t it first waits for -w matching
subscriptions (default 1, else 0), then lingers --keep-alive s (0.1). `service call` waits for its service,
then calls it (-r: again at that rate). Values are YAML, as ros2cli reads them.
"""

import argparse
import random
import sys

import rclpy
import yaml
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.action import ActionClient
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosidl_runtime_py.convert import message_to_yaml
from rosidl_runtime_py.set_message import set_message_fields
from rosidl_runtime_py.utilities import get_action, get_message, get_service

STATUS = {1: "ACCEPTED", 2: "EXECUTING", 3: "CANCELING", 4: "SUCCEEDED", 5: "CANCELED", 6: "ABORTED"}


def filled(message_type, text):
    """A message of the type with the YAML values given (ros2cli's rule: a mapping, or nothing)."""
    msg = message_type()
    values = yaml.safe_load(text) if text else {}
    if values is None:
        values = {}
    if not isinstance(values, dict):
        raise ValueError("The passed value needs to be a dictionary in YAML format")
    set_message_fields(msg, values)
    return msg


def node():
    return rclpy.create_node(f"_ros2cli_{random.randrange(10000, 100000)}")


def topic_pub(args):
    msg_type = get_message(args.message_type)
    msg = filled(msg_type, args.values)
    once = args.once or args.times == 1
    times = 1 if once else args.times
    wait = args.wait_matching_subscriptions
    if wait is None:
        wait = 1 if (once or times) else 0
    n = node()
    qos = QoSProfile(depth=args.qos_depth)
    if args.qos_reliability:
        qos.reliability = ReliabilityPolicy[args.qos_reliability.upper()]
    if args.qos_durability:
        qos.durability = DurabilityPolicy[args.qos_durability.upper()]
    pub = n.create_publisher(msg_type, args.topic_name, qos)
    if wait and pub.get_subscription_count() < wait:
        print(f"Waiting for at least {wait} matching subscription(s)...")
        while pub.get_subscription_count() < wait:
            rclpy.spin_once(n, timeout_sec=0.1)
    print("publisher: beginning loop")
    count = [0]

    def publish():
        pub.publish(msg)
        count[0] += 1
        if args.print_nth and count[0] % args.print_nth == 0:
            print(f"publishing #{count[0]}: {msg!r}\n")

    publish()
    if times != 1:
        n.create_timer(1.0 / args.rate, publish)
        while rclpy.ok() and (not times or count[0] < times):
            rclpy.spin_once(n)
    deadline = n.get_clock().now().nanoseconds + int(args.keep_alive * 1e9)
    while rclpy.ok() and n.get_clock().now().nanoseconds < deadline:  # lingers, as ros2cli does
        rclpy.spin_once(n, timeout_sec=(deadline - n.get_clock().now().nanoseconds) / 1e9)
    return 0


def service_call(args):
    srv_type = get_service(args.service_type)
    request = filled(srv_type.Request, args.values)
    n = node()
    client = n.create_client(srv_type, args.service_name)
    if not client.service_is_ready():
        print("waiting for service to become available...")
        client.wait_for_service()
    while True:
        print(f"requester: making request: {request!r}\n")
        future = client.call_async(request)
        rclpy.spin_until_future_complete(n, future)
        print(f"response:\n{future.result()!r}\n")
        if not args.rate:
            return 0
        end = n.get_clock().now().nanoseconds + int(1e9 / args.rate)
        while n.get_clock().now().nanoseconds < end:
            rclpy.spin_once(n, timeout_sec=(end - n.get_clock().now().nanoseconds) / 1e9)


def action_send_goal(args):
    action_type = get_action(args.action_type)
    goal = filled(action_type.Goal, args.goal)
    n = node()
    client = ActionClient(n, action_type, args.action_name)
    print("Waiting for an action server to become available...")
    client.wait_for_server()
    print(f"Sending goal:\n     {message_to_yaml(goal)}")
    feedback = (lambda m: print(f"Feedback:\n    {message_to_yaml(m.feedback)}")) if args.feedback else None
    future = client.send_goal_async(goal, feedback_callback=feedback)
    rclpy.spin_until_future_complete(n, future)
    handle = future.result()
    if not handle.accepted:
        print("Goal was rejected.")
        return 1
    print(f"Goal accepted with ID: {bytes(handle.goal_id.uuid).hex()}\n")
    result = handle.get_result_async()
    rclpy.spin_until_future_complete(n, result)
    print(f"Result:\n    {message_to_yaml(result.result().result)}")
    print(f"Goal finished with status: {STATUS.get(result.result().status, 'UNKNOWN')}")
    return 0


def parameter_value(text):
    """ros2param's reading of a value: YAML's type, a homogeneous list as an array, else a string."""
    value = ParameterValue()
    try:
        parsed = yaml.safe_load(text)
    except yaml.YAMLError:
        parsed = text
    kinds = [(bool, ParameterType.PARAMETER_BOOL, "bool_value"), (int, ParameterType.PARAMETER_INTEGER,
             "integer_value"), (float, ParameterType.PARAMETER_DOUBLE, "double_value")]
    for kind, type_id, field in kinds:
        if type(parsed) is kind:
            value.type = type_id
            setattr(value, field, parsed)
            return value
    if isinstance(parsed, list) and parsed:
        arrays = [(bool, ParameterType.PARAMETER_BOOL_ARRAY, "bool_array_value"),
                  (int, ParameterType.PARAMETER_INTEGER_ARRAY, "integer_array_value"),
                  (float, ParameterType.PARAMETER_DOUBLE_ARRAY, "double_array_value"),
                  (str, ParameterType.PARAMETER_STRING_ARRAY, "string_array_value")]
        for kind, type_id, field in arrays:
            if all(type(v) is kind for v in parsed):
                value.type = type_id
                setattr(value, field, parsed)
                return value
    value.type = ParameterType.PARAMETER_STRING
    value.string_value = text if not isinstance(parsed, str) else parsed
    return value


def call_parameter_service(node_name, srv_type, verb, request):
    """The response of NODE's parameter service VERB to the request; None (said) if there is no such node."""
    n = node()
    client = n.create_client(srv_type, f"{node_name.rstrip('/')}/{verb}")
    if not client.wait_for_service(timeout_sec=1.0):
        print("Node not found", file=sys.stderr)
        return None
    future = client.call_async(request)
    rclpy.spin_until_future_complete(n, future)
    return future.result()


def param_set(args):
    request = SetParameters.Request(parameters=[ParameterMsg(name=args.parameter_name,
                                                             value=parameter_value(args.value))])
    response = call_parameter_service(args.node_name, SetParameters, "set_parameters", request)
    if response is None:
        return 1
    result = response.results[0]
    if result.successful:
        print("Set parameter successful" + (f": {result.reason}" if result.reason else ""))
        return 0
    print("Setting parameter failed" + (f": {result.reason}" if result.reason else ""), file=sys.stderr)
    return 1


NAMES = {ParameterType.PARAMETER_BOOL: ("Boolean", "bool_value"),
         ParameterType.PARAMETER_INTEGER: ("Integer", "integer_value"),
         ParameterType.PARAMETER_DOUBLE: ("Double", "double_value"),
         ParameterType.PARAMETER_STRING: ("String", "string_value"),
         ParameterType.PARAMETER_BYTE_ARRAY: ("Byte array", "byte_array_value"),
         ParameterType.PARAMETER_BOOL_ARRAY: ("Boolean array", "bool_array_value"),
         ParameterType.PARAMETER_INTEGER_ARRAY: ("Integer array", "integer_array_value"),
         ParameterType.PARAMETER_DOUBLE_ARRAY: ("Double array", "double_array_value"),
         ParameterType.PARAMETER_STRING_ARRAY: ("String array", "string_array_value")}


def param_get(args):
    response = call_parameter_service(args.node_name, GetParameters, "get_parameters",
                                      GetParameters.Request(names=[args.parameter_name]))
    if response is None:
        return 1
    values = response.values
    if not values or values[0].type == ParameterType.PARAMETER_NOT_SET:
        print("Parameter not set.")
        return 0
    label, field = NAMES[values[0].type]
    value = getattr(values[0], field)
    print(f"{label} value is: {list(value) if label.endswith('array') else value}")
    return 0


def parser():
    p = argparse.ArgumentParser(prog="ros2")
    verbs = p.add_subparsers(dest="command", required=True)
    topic = verbs.add_parser("topic").add_subparsers(dest="verb", required=True)
    pub = topic.add_parser("pub")
    pub.add_argument("topic_name")
    pub.add_argument("message_type")
    pub.add_argument("values", nargs="?", default="{}")
    pub.add_argument("-r", "--rate", type=float, default=1.0)
    pub.add_argument("-p", "--print", dest="print_nth", type=int, default=1)
    pub.add_argument("-1", "--once", action="store_true")
    pub.add_argument("-t", "--times", type=int, default=0)
    pub.add_argument("-w", "--wait-matching-subscriptions", type=int, default=None)
    pub.add_argument("--keep-alive", type=float, default=0.1)
    pub.add_argument("-n", "--node-name")
    pub.add_argument("--qos-profile", default="default")
    pub.add_argument("--qos-depth", type=int, default=10)
    pub.add_argument("--qos-history")
    pub.add_argument("--qos-reliability")
    pub.add_argument("--qos-durability")
    service = verbs.add_parser("service").add_subparsers(dest="verb", required=True)
    call = service.add_parser("call")
    call.add_argument("service_name")
    call.add_argument("service_type")
    call.add_argument("values", nargs="?", default="{}")
    call.add_argument("-r", "--rate", type=float, default=None)
    action = verbs.add_parser("action").add_subparsers(dest="verb", required=True)
    send = action.add_parser("send_goal")
    send.add_argument("action_name")
    send.add_argument("action_type")
    send.add_argument("goal")
    send.add_argument("-f", "--feedback", action="store_true")
    param = verbs.add_parser("param").add_subparsers(dest="verb", required=True)
    set_ = param.add_parser("set")
    set_.add_argument("node_name")
    set_.add_argument("parameter_name")
    set_.add_argument("value")
    get = param.add_parser("get")
    get.add_argument("node_name")
    get.add_argument("parameter_name")
    return p


def main():
    from rclpy.utilities import remove_ros_args

    args = parser().parse_args(remove_ros_args(sys.argv)[1:])
    rclpy.init()
    verb = {("topic", "pub"): topic_pub, ("service", "call"): service_call, ("action", "send_goal"): action_send_goal,
            ("param", "set"): param_set, ("param", "get"): param_get}[(args.command, args.verb)]
    try:
        return verb(args)
    except (ValueError, AttributeError) as exc:  # ros2cli's words for a bad type or value
        print(f"Failed to populate field: {exc}" if isinstance(exc, AttributeError) else str(exc), file=sys.stderr)
        return 1
    finally:
        rclpy.try_shutdown()


sys.exit(main())
