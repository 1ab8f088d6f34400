"""The ros2 command line's live verbs, as a program: `ros2 topic pub`, `echo` and `hz`, `ros2 service call`,
`ros2 action send_goal`, `ros2 param set`, `get`, `list` and `dump`, `ros2 lifecycle nodes`, `get`, `list` and
`set`, and the graph's snapshots at the instant
the command runs (`node list/info`, `topic list/info`, `service list/type`, `action list/info`,
`interface show`), with ros2cli's arguments, defaults and output.

Its node is hidden (_ros2cli_ and a seeded number). `topic pub` publishes at once and then every 1/RATE s
(-r, default 1), -t N times or for ever, --once once; with --once or -t it first waits for -w matching
subscriptions (default 1, else 0), then lingers --keep-alive s (0.1). `service call` waits for its service,
then calls it (-r: again at that rate). Values are YAML, as ros2cli reads them. `topic echo` subscribes with
ros2cli's QoS (sensor_data, made RELIABLE or TRANSIENT_LOCAL when every publisher is) and prints each message
as YAML and '---' (--once, --timeout, --field, --csv, --no-arr, --no-str, --truncate-length, --full-length,
--flow-style); `topic hz` prints its figures each second a new message came, over the last --window
messages (10000). The snapshots are `graphsim ros2`'s (graphsim.tools.ros2) of the graph at that instant.
"""

import argparse
import math
import random
import re
import sys
from collections import deque

import rclpy
import yaml
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.action import ActionClient
from rclpy.qos import DurabilityPolicy, QoSPresetProfiles, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rclpy.task import Future
from rosidl_runtime_py.convert import message_to_csv, message_to_yaml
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
    try:
        parsed = yaml.safe_load(text)
    except yaml.YAMLError:
        parsed = text
    return typed_value(parsed, text)


def typed_value(parsed, text):
    """A ParameterValue of a YAML value (`text`: what to keep when it is none of rcl's types)."""
    value = ParameterValue()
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


def set_one_parameter(args, value, succeeded, failed):
    """Set NODE's parameter through its set_parameters service; ros2param's words for the outcome."""
    request = SetParameters.Request(parameters=[ParameterMsg(name=args.parameter_name, value=value)])
    response = call_parameter_service(args.node_name, SetParameters, "set_parameters", request)
    if response is None:
        return 1
    result = response.results[0]
    reason = f": {result.reason}" if result.reason else ""
    if result.successful:
        print(succeeded + reason)
        return 0
    print(failed + reason, file=sys.stderr)
    return 1


def param_set(args):
    return set_one_parameter(args, parameter_value(args.value), "Set parameter successful", "Setting parameter failed")


def param_delete(args):
    """ros2param's delete: the parameter set to NOT_SET."""
    return set_one_parameter(args, ParameterValue(type=ParameterType.PARAMETER_NOT_SET),
                             "Deleted parameter successfully", "Deleting parameter failed")


# each parameter type: ros2 param dump's word, ros2 param get's words, and its field in ParameterValue
PARAMETER_FIELDS = {ParameterType.PARAMETER_BOOL: ("BOOL", "Boolean", "bool_value"),
                    ParameterType.PARAMETER_INTEGER: ("INTEGER", "Integer", "integer_value"),
                    ParameterType.PARAMETER_DOUBLE: ("DOUBLE", "Double", "double_value"),
                    ParameterType.PARAMETER_STRING: ("STRING", "String", "string_value"),
                    ParameterType.PARAMETER_BYTE_ARRAY: ("BYTE_ARRAY", "Byte array", "byte_array_value"),
                    ParameterType.PARAMETER_BOOL_ARRAY: ("BOOL_ARRAY", "Boolean array", "bool_array_value"),
                    ParameterType.PARAMETER_INTEGER_ARRAY: ("INTEGER_ARRAY", "Integer array", "integer_array_value"),
                    ParameterType.PARAMETER_DOUBLE_ARRAY: ("DOUBLE_ARRAY", "Double array", "double_array_value"),
                    ParameterType.PARAMETER_STRING_ARRAY: ("STRING_ARRAY", "String array", "string_array_value")}


def param_load(args):
    """The node's parameters from an rcl parameter file (its node's section, and /** unless --no-use-wildcard),
    set one by one as ros2param does."""
    from graphsim.compat.rosargs import RosArgsError, read_params_file

    fqn = args.node_name if args.node_name.startswith("/") else "/" + args.node_name
    try:
        entries = read_params_file(args.parameter_file)
    except RosArgsError as exc:
        print(str(exc).replace("--params-file", "ros2 param load"), file=sys.stderr)
        return 1
    chosen = {}
    for pattern, name, value in entries:
        if pattern.fullmatch(fqn) and (not args.no_use_wildcard or pattern.pattern == re.escape(fqn)):
            chosen[name] = value  # later sections win, as rcl reads them
    parameters = [ParameterMsg(name=name, value=typed_value(value, str(value))) for name, value in chosen.items()]
    response = call_parameter_service(fqn, SetParameters, "set_parameters", SetParameters.Request(
        parameters=parameters))
    if response is None:
        return 1
    for parameter, result in zip(parameters, response.results, strict=False):
        verdict = "successful" if result.successful else "failed"
        print(f"Set parameter {parameter.name} {verdict}" + (f": {result.reason}" if result.reason else ""),
              file=sys.stdout if result.successful else sys.stderr)
    return 0


def param_describe(args):
    from rcl_interfaces.srv import DescribeParameters

    got = call_parameter_service(args.node_name, DescribeParameters, "describe_parameters",
                                 DescribeParameters.Request(names=args.parameter_names))
    if got is None:
        return 1
    for d in got.descriptors:
        word = PARAMETER_FIELDS[d.type][1].lower() if d.type in PARAMETER_FIELDS else "not set"
        print(f"Parameter name: {d.name}\n  Type: {word}")
        if d.description:
            print(f"  Description: {d.description}")
        print("  Constraints:")
        if d.read_only:
            print("    Read only: true")
        ranges = [*d.floating_point_range, *d.integer_range]
        if ranges:
            print(f"    Min value: {ranges[0].from_value}\n    Max value: {ranges[0].to_value}")
            if ranges[0].step:
                print(f"    Step: {ranges[0].step}")
        if d.additional_constraints:
            print(f"    Additional constraints: {d.additional_constraints}")
    return 0


def param_get(args):
    response = call_parameter_service(args.node_name, GetParameters, "get_parameters",
                                      GetParameters.Request(names=[args.parameter_name]))
    if response is None:
        return 1
    values = response.values
    if not values or values[0].type == ParameterType.PARAMETER_NOT_SET:
        print("Parameter not set.")
        return 0
    _, label, field = PARAMETER_FIELDS[values[0].type]
    value = getattr(values[0], field)
    print(f"{label} value is: {list(value) if label.endswith('array') else value}")
    return 0


def topic_type(n, topic):
    """The topic's one type from the graph (hidden topics too), or ros2cli's error."""
    name = topic if topic.startswith("/") else "/" + topic
    for found, types in n.get_topic_names_and_types():
        if found == name:
            if len(types) > 1:
                raise RuntimeError(f"Cannot echo topic '{topic}', as it contains more than one type: "
                                   f"[{', '.join(types)}]")
            return get_message(types[0])
    print(f"WARNING: topic [{name}] does not appear to be published yet")
    raise RuntimeError("Could not determine the type for the passed topic")


def echo_qos(n, args):
    """ros2cli's choice: the profile asked for, else sensor_data matched to what every publisher offers."""
    qos = QoSPresetProfiles.get_from_short_key(args.qos_profile)
    if args.qos_reliability or args.qos_durability or args.qos_depth is not None:
        if args.qos_reliability:
            qos.reliability = ReliabilityPolicy[args.qos_reliability.upper()]
        if args.qos_durability:
            qos.durability = DurabilityPolicy[args.qos_durability.upper()]
        if args.qos_depth is not None:
            qos.depth = args.qos_depth
        return qos
    infos = n.get_publishers_info_by_topic(args.topic_name)
    if not infos:
        return qos
    for policy, strong, weak in (("Reliability", ReliabilityPolicy.RELIABLE, ReliabilityPolicy.BEST_EFFORT),
                                 ("Durability", DurabilityPolicy.TRANSIENT_LOCAL, DurabilityPolicy.VOLATILE)):
        offering = sum(getattr(i.qos_profile, policy.lower()) == strong for i in infos)
        if offering == len(infos):
            setattr(qos, policy.lower(), strong)
            continue
        if offering:
            print(f"Some, but not all, publishers are offering QoS{policy}Policy.{strong.name}. Falling back to "
                  f"QoS{policy}Policy.{weak.name} as it will connect to all publishers")
        setattr(qos, policy.lower(), weak)
    return qos


def topic_echo(args):
    fields = [f for f in (args.field or "").split(".") if f]
    if args.field is not None and not fields:
        raise RuntimeError(f"Invalid field value '{args.field}'")
    n = node()
    qos = echo_qos(n, args)
    msg_type = get_message(args.message_type) if args.message_type else topic_type(n, args.topic_name)
    truncate = None if args.full_length else args.truncate_length
    done = Future() if (args.once or args.timeout) else None

    def on_message(msg):
        value = msg
        for field in fields:
            if not hasattr(value, "get_fields_and_field_types") or field not in value.get_fields_and_field_types():
                raise RuntimeError(f"Invalid field '{'.'.join(fields)}': '{type(value).__name__}' object has no "
                                   f"attribute '{field}'")
            value = getattr(value, field)
        if done is not None and args.once:
            done.set_result(True)
        if not hasattr(value, "get_fields_and_field_types"):
            print(value, end="\n---\n")
        elif args.csv:
            print(message_to_csv(value, truncate_length=truncate, no_arr=args.no_arr, no_str=args.no_str))
        else:
            print(message_to_yaml(value, truncate_length=truncate, no_arr=args.no_arr, no_str=args.no_str,
                                  flow_style=args.flow_style), end="---\n")

    n.create_subscription(msg_type, args.topic_name, on_message, qos)
    if args.timeout:
        n.create_timer(args.timeout, lambda: done.done() or done.set_result(True))
    if done is not None:
        rclpy.spin_until_future_complete(n, done)
    else:
        rclpy.spin(n)
    return 0


def topic_hz(args):
    if args.window <= 0:
        print("ros2 topic hz: error: argument --window/-w: value must be a positive integer", file=sys.stderr)
        return 2
    n = node()
    msg_type = get_message(args.message_type) if args.message_type else topic_type(n, args.topic_name)
    clock = n.get_clock()
    gaps = deque(maxlen=args.window)
    state = {"last": None, "printed": 0}

    def on_message(_):
        now = clock.now().nanoseconds
        if state["last"] is not None:
            gaps.append(now - state["last"])
        state["last"] = now

    def show():  # each second, once a second has passed since the last figures
        if not gaps:
            return
        if state["printed"] == 0:
            state["printed"] = state["last"]
            return
        if state["last"] < state["printed"] + 1_000_000_000:
            return
        mean = sum(gaps) / len(gaps)
        std = math.sqrt(sum((g - mean) ** 2 for g in gaps) / len(gaps))
        state["printed"] = state["last"]
        print(f"average rate: {1e9 / mean if mean else 0:.3f}\n\tmin: {min(gaps) / 1e9:.3f}s max: "
              f"{max(gaps) / 1e9:.3f}s std dev: {std / 1e9:.5f}s window: {len(gaps)}")

    n.create_subscription(msg_type, args.topic_name, on_message, qos_profile_sensor_data)
    n.create_timer(1.0, show)
    rclpy.spin(n)
    return 0


def topic_bw(args):
    """ros2topic's bw: each second, the bytes a second received over the last --window messages (their CDR
    size, as a raw subscription measures them)."""
    if args.window <= 0:
        print("ros2 topic bw: error: argument --window/-w: value must be a positive integer", file=sys.stderr)
        return 2
    n = node()
    name = args.topic if args.topic.startswith("/") else "/" + args.topic
    msg_type = None
    warned = False
    while msg_type is None and rclpy.ok():  # as ros2cli: wait for the topic to be published
        types = next((t for found, t in n.get_topic_names_and_types() if found == name), None)
        if types:
            msg_type = get_message(types[0])
            break
        if not warned:
            print(f"WARNING: topic [{args.topic}] does not appear to be published yet")
            warned = True
        rclpy.spin_once(n, timeout_sec=0.1)
    clock = n.get_clock()
    times = deque(maxlen=args.window)
    sizes = deque(maxlen=args.window)

    def on_message(msg):
        times.append(clock.now().nanoseconds)
        sizes.append(msg.serialized_size())

    def show():
        if len(times) < 2:
            return
        span = (clock.now().nanoseconds - times[0]) / 1e9
        if span <= 0:
            times.clear()
            sizes.clear()
            return
        total = sum(sizes)
        per_s, mean = total / span, total / len(sizes)
        if per_s < 1000:
            words = [f"{v:.0f} B" for v in (per_s, mean, min(sizes), max(sizes))]
        else:
            unit, scale = ("KB", 1e3) if per_s < 1e6 else ("MB", 1e6)
            words = [f"{v / scale:.2f} {unit}" for v in (per_s, mean, min(sizes), max(sizes))]
        print(f"{words[0]}/s from {len(sizes)} messages\n\tMessage size mean: {words[1]} min: {words[2]} "
              f"max: {words[3]}")

    n.create_subscription(msg_type, args.topic, on_message, qos_profile_sensor_data)
    print(f"Subscribed to [{args.topic}]")
    n.create_timer(1.0, show)
    rclpy.spin(n)
    return 0


def names_and_types(args):
    """topic type/find and service find, from the graph as rclpy reports it (hidden names too)."""
    n = node()
    if args.command == "topic":
        found = n.get_topic_names_and_types()
    else:
        found = n.get_service_names_and_types()
    if args.verb == "type":
        name = args.topic_name if args.topic_name.startswith("/") else "/" + args.topic_name
        types = next((t for found_name, t in found if found_name == name), None)
        if types is None:
            return 1  # as ros2topic: nothing printed
        for t in types:
            print(t)
        return 0
    for name, types in found:  # find: the names of that type, sorted as the graph lists them
        if args.type_name in types:
            print(name)
    return 0


def snapshot(args):
    """node/topic/service/action list and info, interface show: the graph as it is at this instant."""
    from graphsim.compat.program import current_program
    from graphsim.errors import GraphsimError
    from graphsim.observe.graph import to_networkx
    from graphsim.tools import ros2 as views

    # as `graphsim ros2` reads a graph (ROS's own too), as seen from this command's ROS domain
    g = to_networkx(current_program().world, expand=True, domain=rclpy.get_default_context().get_domain_id())
    hidden = getattr(args, "include_hidden_topics", False) or getattr(args, "include_hidden_services", False)
    show = {
        ("node", "list"): lambda: views.node_list(g, args.all),
        ("node", "info"): lambda: views.node_info(g, args.node_name, args.include_hidden),
        ("topic", "list"): lambda: views.topic_list(g, args.show_types, hidden),
        ("topic", "info"): lambda: views.topic_info(g, args.topic_name, args.verbose),
        ("service", "list"): lambda: views.service_list(g, args.show_types, hidden),
        ("service", "type"): lambda: views.service_type(g, args.service_name),
        ("action", "list"): lambda: views.action_list(g, args.show_types),
        ("action", "info"): lambda: views.action_info(g, args.action_name, args.show_types),
        ("action", "type"): lambda: views.action_type(g, args.action_name),
        ("interface", "show"): lambda: views.interface_show(args.type_name),
        ("interface", "list"): lambda: interface_list(args),
        ("interface", "packages"): lambda: interface_packages(args),
        ("interface", "package"): lambda: interface_package(args),
        ("interface", "proto"): lambda: [views.interface_proto(args.type_name) if args.no_quotes
                                         else f'"{views.interface_proto(args.type_name)}"'],
    }[(args.command, args.verb)]
    try:
        lines = show()
    except (GraphsimError, LookupError) as exc:
        print(str(exc), file=sys.stderr)
        return 1
    if lines is None:  # as ros2cli: an unknown name prints nothing
        return 1
    for line in lines:
        print(line)
    return 0


def interface_list(args):
    from graphsim.tools import ros2 as views

    found = views.interfaces()
    chosen = [kind for kind, flag in (("msg", args.only_msgs), ("srv", args.only_srvs), ("action", args.only_actions))
              if flag] or ["msg", "srv", "action"]
    lines = []
    for kind, title in (("msg", "Messages:"), ("srv", "Services:"), ("action", "Actions:")):
        if kind in chosen:
            lines.append(title)
            lines += [f"    {package}/{name}" for package, names in found.items() for name in names
                      if name.startswith(kind + "/")]
    return lines


def interface_packages(args):
    from graphsim.tools import ros2 as views

    kind = "msg/" if args.only_msgs else "srv/" if args.only_srvs else ""
    return [package for package, names in views.interfaces().items() if any(n.startswith(kind) for n in names)]


def interface_package(args):
    from graphsim.tools import ros2 as views

    wanted = [kind for kind, flag in (("msg", args.only_msgs), ("srv", args.only_srvs), ("action", args.only_actions))
              if flag]
    names = views.interfaces([args.package_name])[args.package_name]
    return [f"{args.package_name}/{name}" for name in names if not wanted or name.split("/")[0] in wanted]


def node_parameters(fqn):
    """{name: (type word, value)} of a node, through its list_parameters and get_parameters services; None
    (said) if there is no such node."""
    from rcl_interfaces.srv import ListParameters

    listing = call_parameter_service(fqn, ListParameters, "list_parameters", ListParameters.Request())
    if listing is None:
        return None
    names = sorted(listing.result.names)
    got = call_parameter_service(fqn, GetParameters, "get_parameters", GetParameters.Request(names=names))
    out = {}
    for name, value in zip(names, got.values if got is not None else [], strict=False):
        word, _, field = PARAMETER_FIELDS.get(value.type, ("NOT_SET", "", None))
        found = getattr(value, field) if field else None
        out[name] = (word, list(found) if field and field.endswith("array_value") else found)
    return out


def param_list(args):
    from graphsim.tools import ros2 as views

    n = node()
    if args.node_name:
        fqns = [args.node_name]
    else:
        fqns = sorted(f"{ns.rstrip('/')}/{name}" for name, ns in n.get_node_names_and_namespaces()
                      if not name.startswith("_"))
    params = {}
    for fqn in fqns:
        found = node_parameters(fqn)
        if found is None:
            if args.node_name:
                return 1
            continue
        params[fqn] = found
    for line in views.param_list(params, args.node_name):
        print(line)
    return 0


def param_dump(args):
    from graphsim.tools import ros2 as views

    found = node_parameters(args.node_name)
    if found is None:
        return 1
    for line in views.param_dump({args.node_name: found}, args.node_name):
        print(line)
    return 0


def lifecycle_nodes(args):
    n = node()
    names = sorted(f"{ns.rstrip('/')}/{name}" for name, ns in n.get_node_names_and_namespaces()
                   if args.all or not name.startswith("_"))
    services = {name for name, types in n.get_service_names_and_types() if "lifecycle_msgs/srv/GetState" in types}
    for fqn in names:
        if f"{fqn}/get_state" in services:
            print(fqn)
    return 0


def lifecycle_get(args):
    from lifecycle_msgs.srv import GetState

    got = call_parameter_service(args.node_name, GetState, "get_state", GetState.Request())
    if got is None:
        return 1
    print(f"{got.current_state.label} [{got.current_state.id}]")
    return 0


def lifecycle_transitions(node_name, every):
    from lifecycle_msgs.srv import GetAvailableTransitions

    verb = "get_transition_graph" if every else "get_available_transitions"
    got = call_parameter_service(node_name, GetAvailableTransitions, verb, GetAvailableTransitions.Request())
    return None if got is None else list(got.available_transitions)


def lifecycle_list(args):
    transitions = lifecycle_transitions(args.node_name, args.all)
    if transitions is None:
        return 1
    for t in transitions:
        print(f"- {t.transition.label} [{t.transition.id}]\n\tStart: {t.start_state.label}\n\t"
              f"Goal: {t.goal_state.label}")
    return 0


def lifecycle_set(args):
    from lifecycle_msgs.srv import ChangeState

    transitions = lifecycle_transitions(args.node_name, False)
    if transitions is None:
        return 1
    chosen = next((t.transition for t in transitions if t.transition.label == args.transition), None) or next(
        (t.transition for t in transitions if str(t.transition.id) == args.transition), None)
    if chosen is None:
        print("Unknown transition requested, available ones are:"
              + "".join(f"\n- {t.transition.label} [{t.transition.id}]" for t in transitions), file=sys.stderr)
        return 1
    got = call_parameter_service(args.node_name, ChangeState, "change_state", ChangeState.Request(transition=chosen))
    if got is None:
        return 1
    if got.success:
        print("Transitioning successful")
        return 0
    print("Transitioning failed", file=sys.stderr)
    return 1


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
    echo = topic.add_parser("echo")
    echo.add_argument("topic_name")
    echo.add_argument("message_type", nargs="?")
    echo.add_argument("--once", action="store_true")
    echo.add_argument("--timeout", type=float, default=None)
    echo.add_argument("--field", default=None)
    echo.add_argument("--csv", action="store_true")
    echo.add_argument("--full-length", "-f", action="store_true")
    echo.add_argument("--truncate-length", "-l", type=int, default=128)
    echo.add_argument("--no-arr", action="store_true")
    echo.add_argument("--no-str", action="store_true")
    echo.add_argument("--flow-style", action="store_true")
    echo.add_argument("--no-lost-messages", action="store_true")
    echo.add_argument("--qos-profile", default="sensor_data")
    echo.add_argument("--qos-depth", type=int, default=None)
    echo.add_argument("--qos-reliability")
    echo.add_argument("--qos-durability")
    hz = topic.add_parser("hz")
    hz.add_argument("topic_name")
    hz.add_argument("message_type", nargs="?")
    hz.add_argument("--window", "-w", type=int, default=10000)
    topic_list = topic.add_parser("list")
    topic_list.add_argument("--show-types", "-t", action="store_true")
    topic_list.add_argument("--include-hidden-topics", action="store_true")
    bw = topic.add_parser("bw")
    bw.add_argument("topic")
    bw.add_argument("--window", "-w", type=int, default=100)
    topic.add_parser("type").add_argument("topic_name")
    topic.add_parser("find").add_argument("type_name")
    topic_info = topic.add_parser("info")
    topic_info.add_argument("topic_name")
    topic_info.add_argument("--verbose", "-v", action="store_true")
    nodes = verbs.add_parser("node").add_subparsers(dest="verb", required=True)
    nodes.add_parser("list").add_argument("--all", "-a", action="store_true")
    info = nodes.add_parser("info")
    info.add_argument("node_name")
    info.add_argument("--include-hidden", action="store_true")
    listing = service.add_parser("list")
    listing.add_argument("--show-types", "-t", action="store_true")
    listing.add_argument("--include-hidden-services", action="store_true")
    service.add_parser("type").add_argument("service_name")
    service.add_parser("find").add_argument("type_name")
    action.add_parser("list").add_argument("--show-types", "-t", action="store_true")
    action_info = action.add_parser("info")
    action_info.add_argument("action_name")
    action_info.add_argument("--show-types", "-t", action="store_true")
    action.add_parser("type").add_argument("action_name")
    interface = verbs.add_parser("interface").add_subparsers(dest="verb", required=True)
    show = interface.add_parser("show")
    show.add_argument("type_name")
    comments = show.add_mutually_exclusive_group()  # graphsim keeps no comments: both print the fields alone
    comments.add_argument("--all-comments", action="store_true")
    comments.add_argument("--no-comments", action="store_true")
    for verb in ("list", "package"):
        only = interface.add_parser(verb)
        if verb == "package":
            only.add_argument("package_name")
        only.add_argument("-m", "--only-msgs", action="store_true")
        only.add_argument("-s", "--only-srvs", action="store_true")
        only.add_argument("-a", "--only-actions", action="store_true")
    packages = interface.add_parser("packages")
    packages.add_argument("-m", "--only-msgs", action="store_true")
    packages.add_argument("-s", "--only-srvs", action="store_true")
    proto = interface.add_parser("proto")
    proto.add_argument("type_name")
    proto.add_argument("--no-quotes", action="store_true")
    lifecycle = verbs.add_parser("lifecycle").add_subparsers(dest="verb", required=True)
    lifecycle.add_parser("nodes").add_argument("--all", "-a", action="store_true")
    lifecycle.add_parser("get").add_argument("node_name")
    lifecycle_list = lifecycle.add_parser("list")
    lifecycle_list.add_argument("node_name")
    lifecycle_list.add_argument("--all", "-a", action="store_true")
    lifecycle_set = lifecycle.add_parser("set")
    lifecycle_set.add_argument("node_name")
    lifecycle_set.add_argument("transition")
    param = verbs.add_parser("param").add_subparsers(dest="verb", required=True)

    set_ = param.add_parser("set")
    set_.add_argument("node_name")
    set_.add_argument("parameter_name")
    set_.add_argument("value")
    get = param.add_parser("get")
    get.add_argument("node_name")
    get.add_argument("parameter_name")
    param.add_parser("list").add_argument("node_name", nargs="?")
    param.add_parser("dump").add_argument("node_name")
    describe = param.add_parser("describe")
    describe.add_argument("node_name")
    describe.add_argument("parameter_names", nargs="+")
    delete = param.add_parser("delete")
    delete.add_argument("node_name")
    delete.add_argument("parameter_name")
    load = param.add_parser("load")
    load.add_argument("node_name")
    load.add_argument("parameter_file")
    load.add_argument("--no-use-wildcard", action="store_true")
    return p


def main():
    from rclpy.utilities import remove_ros_args

    args = parser().parse_args(remove_ros_args(sys.argv)[1:])
    rclpy.init()
    verb = {("topic", "pub"): topic_pub, ("topic", "echo"): topic_echo, ("topic", "hz"): topic_hz,
            ("topic", "bw"): topic_bw, ("topic", "type"): names_and_types, ("topic", "find"): names_and_types,
            ("service", "find"): names_and_types,
            ("service", "call"): service_call, ("action", "send_goal"): action_send_goal,
            ("param", "set"): param_set, ("param", "get"): param_get, ("param", "list"): param_list,
            ("param", "dump"): param_dump, ("param", "load"): param_load, ("param", "describe"): param_describe,
            ("param", "delete"): param_delete,
            ("lifecycle", "nodes"): lifecycle_nodes, ("lifecycle", "get"): lifecycle_get,
            ("lifecycle", "list"): lifecycle_list, ("lifecycle", "set"): lifecycle_set,
            }.get((args.command, args.verb), snapshot)
    try:
        return verb(args)
    except (ValueError, AttributeError) as exc:  # ros2cli's words for a bad type or value
        print(f"Failed to populate field: {exc}" if isinstance(exc, AttributeError) else str(exc), file=sys.stderr)
        return 1
    except RuntimeError as exc:  # ros2cli prints a verb's RuntimeError and exits 1
        print(str(exc), file=sys.stderr)
        return 1
    finally:
        rclpy.try_shutdown()


sys.exit(main())
