import pytest

from graphsim import World
from graphsim.msgs.rcl_interfaces import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from graphsim.transport.parameters import (
    Parameter,
    ParameterAlreadyDeclaredException,
    ParameterNotDeclaredException,
)


def node_with_events():
    world = World()
    node = world.create_node("tuner")
    events = []
    node._parameters.publish_event = events.append
    return world, node, events


def test_declare_twice_and_get_undeclared():  # ROS2-BEHAVIOUR G1, in rclpy's words (programs print them)
    _, node, _ = node_with_events()
    node.declare_parameter("speed", 1.0)
    with pytest.raises(ParameterAlreadyDeclaredException) as twice:
        node.declare_parameter("speed", 2.0)
    assert str(twice.value) == "Parameter(s) already declared: ['speed']"
    with pytest.raises(ParameterNotDeclaredException) as undeclared:
        node.get_parameter("nope")
    assert str(undeclared.value) == "Invalid access to undeclared parameter(s): nope"
    with pytest.raises(ParameterNotDeclaredException) as unset:  # rclpy's own list loses the first name
        node.set_parameters_atomically([Parameter("nope", value=1), Parameter("speed", value=2.0),
                                        Parameter("nor", value=2)])
    assert str(unset.value) == "Invalid access to undeclared parameter(s): ['nope', 'nor']"
    assert node.get_parameter("speed").value == 1.0  # atomically: none is set


def test_declare_failures_in_rclpys_words():  # ROS2-BEHAVIOUR G1
    from graphsim.transport.parameters import (
        InvalidParameterException,
        InvalidParameterTypeException,
        InvalidParameterValueException,
        ParameterImmutableException,
        ParameterUninitializedException,
    )

    _, node, _ = node_with_events()
    node._parameters.overrides["mode"] = 3
    with pytest.raises(InvalidParameterTypeException) as typed:
        node.declare_parameter("mode", "auto")  # the override is an integer
    assert str(typed.value) == ("Trying to set parameter 'mode' to '3' of type 'INTEGER', expecting type "
                                "'Type.STRING': mode")
    ranged = ParameterDescriptor(integer_range=[IntegerRange(from_value=0, to_value=10, step=1)])
    with pytest.raises(InvalidParameterValueException) as value:
        node.declare_parameter("hi", 20, ranged)
    assert str(value.value) == ("Invalid parameter value (20) for parameter. Reason: Parameter hi out of range. "
                                "Min: 0, Max: 10, value: 20: hi")
    with pytest.raises(InvalidParameterException, match=r"^Invalid parameter name: $"):
        node.declare_parameter("", 1)
    node.declare_parameter("rate", Parameter.Type.INTEGER)
    with pytest.raises(ParameterUninitializedException, match=r"^The parameter 'rate' is not initialized: rate$"):
        node.get_parameter("rate")
    node.declare_parameter("frame", "map", ParameterDescriptor(read_only=True))
    with pytest.raises(ParameterImmutableException, match=r"^Attempted to modify read-only parameter: frame$"):
        node.undeclare_parameter("frame")
    with pytest.raises(TypeError, match="not one of the allowed types"):
        Parameter("x", value=object())


def test_static_typing_and_read_only_reasons():  # ROS2-BEHAVIOUR G1
    _, node, _ = node_with_events()
    node.declare_parameter("speed", 1.0)
    node.declare_parameter("frame", "map", ParameterDescriptor(read_only=True))
    typed, ro = node.set_parameters([Parameter("speed", value="fast"), Parameter("frame", value="odom")])
    assert (typed.successful, typed.reason) == (False, "Wrong parameter type, expected 'Type.DOUBLE' got 'Type.STRING'")
    assert (ro.successful, ro.reason) == (False, "Trying to set a read-only parameter: frame.")
    assert node.get_parameter("speed").value == 1.0 and node.get_parameter("frame").value == "map"


def test_dynamic_typing_and_ranges():  # ROS2-BEHAVIOUR G1: the reasons read as rclpy's
    _, node, _ = node_with_events()
    node.declare_parameter("any", 1, ParameterDescriptor(dynamic_typing=True))
    node.declare_parameter("ratio", 0.5, ParameterDescriptor(
        floating_point_range=[FloatingPointRange(from_value=0.0, to_value=1.0, step=0.25)]))
    node.declare_parameter("rate", 10, ParameterDescriptor(
        integer_range=[IntegerRange(from_value=100, to_value=0, step=5)]))
    ok, bad_step, bad_range, edge = node.set_parameters([
        Parameter("any", value="now a string"), Parameter("ratio", value=0.3), Parameter("ratio", value=2.0),
        Parameter("ratio", value=1.0 - 1e-9)])
    assert ok.successful and edge.successful
    assert bad_step.reason == ("The parameter value for ratio is not close enough to a valid step. "
                               "Min: 0.0, max: 1.0, value: 0.3, step: 0.25")
    assert bad_range.reason == "Parameter ratio out of range Min: 0.0, Max: 1.0, value: 2.0"
    int_range, int_step, int_edge = node.set_parameters([
        Parameter("rate", value=101), Parameter("rate", value=12), Parameter("rate", value=100)])
    assert int_range.reason == "Parameter rate out of range. Min: 0, Max: 100, value: 101"
    assert int_step.reason == "The parameter value for rate is not a valid step. Min: 0, max: 100, value: 12, step: 5"
    assert int_edge.successful and node.get_parameter("rate").value == 100


def test_an_on_set_callbacks_own_reason_is_kept_even_empty():  # ROS2-BEHAVIOUR G2
    _, node, _ = node_with_events()
    node.declare_parameter("gain", 1)
    node.add_on_set_parameters_callback(lambda params: SetParametersResult(successful=False))
    (result,) = node.set_parameters([Parameter("gain", value=2)])
    assert (result.successful, result.reason) == (False, "")


def test_set_order_callbacks_first_failure_wins_no_event():  # ROS2-BEHAVIOUR G2
    _, node, events = node_with_events()
    node.declare_parameter("gain", 1)
    calls = []

    def first(params):
        calls.append("first")
        return SetParametersResult(successful=params[0].value < 10, reason="gain must stay below 10")

    def second(params):
        calls.append("second")
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(first)
    node.add_on_set_parameters_callback(second)
    events.clear()
    rejected = node.set_parameters([Parameter("gain", value=50)])[0]
    assert (rejected.successful, rejected.reason, calls, events) == (False, "gain must stay below 10", ["first"], [])
    assert node.get_parameter("gain").value == 1
    accepted = node.set_parameters([Parameter("gain", value=5)])[0]
    assert accepted.successful and calls == ["first", "first", "second"] and len(events) == 1
    assert [p.name for p in events[0].changed_parameters] == ["gain"] and events[0].node == "/tuner"


def test_set_parameters_vs_atomically():  # ROS2-BEHAVIOUR G3
    _, node, events = node_with_events()
    node.declare_parameters("", [("a", 1), ("b", 2)])
    events.clear()
    results = node.set_parameters([Parameter("a", value=10), Parameter("b", value="x")])
    assert [r.successful for r in results] == [True, False] and node.get_parameter("a").value == 10
    assert len(events) == 1
    one = node.set_parameters_atomically([Parameter("a", value=20), Parameter("b", value="x")])
    assert not one.successful and node.get_parameter("a").value == 10  # all or nothing
    ok = node.set_parameters_atomically([Parameter("a", value=30), Parameter("b", value=40)])
    assert ok.successful and len(events) == 2 and [p.name for p in events[1].changed_parameters] == ["a", "b"]


def test_parameter_events_and_by_prefix():  # ROS2-BEHAVIOUR G4
    _, node, events = node_with_events()
    node.declare_parameters("pid", [("p", 1.0), ("i", 0.1)])
    node.undeclare_parameter("pid.i")  # rclpy publishes no event for an undeclare
    node.declare_parameter("d", 0.0, ParameterDescriptor(dynamic_typing=True))
    node.set_parameters([Parameter("d", Parameter.Type.NOT_SET)])  # a NOT_SET value deletes a dynamic one
    assert [([p.name for p in e.new_parameters], [p.name for p in e.deleted_parameters]) for e in events] == [
        (["pid.p"], []), (["pid.i"], []), (["d"], []), ([], ["d"])]
    assert events[0].stamp.sec == 0 and node.get_parameters_by_prefix("pid") == {"p": node.get_parameter("pid.p")}


def test_every_rclpy_node_has_use_sim_time_services_and_standard_topics():  # ROS2-BEHAVIOUR G5, D3
    from graphsim.compat import activate

    with activate() as sim:
        import rclpy

        rclpy.init()
        node = rclpy.create_node("probe", namespace="/ns")
        assert node.get_parameter("use_sim_time").value is False
        services = [n for n, _ in node.get_service_names_and_types()]
        assert services == [f"/ns/probe/{s}" for s in ("describe_parameters", "get_parameter_types",
                                                        "get_parameters", "list_parameters", "set_parameters",
                                                        "set_parameters_atomically")]
        assert {"/parameter_events", "/rosout"} <= {n for n, _ in node.get_topic_names_and_types()}
        node.get_logger().info("hello rosout")
        rosout = next(p for p in sim.world.publishers() if p.topic_name == "/rosout")
        assert rosout.published == 1 and sim.world.logs[-1].text == "hello rosout"
        # rclpy lists the node's own publishers: /parameter_events', not rcl's /rosout one
        assert [p.topic_name for p in node.publishers] == ["/parameter_events"]


def test_parameter_type_inference():
    T = Parameter.Type
    assert [T.from_parameter_value(v) for v in (True, 3, 2.5, "s", b"x", [True], [1], [1.5], ["a"], None)] == [
        T.BOOL, T.INTEGER, T.DOUBLE, T.STRING, T.BYTE_ARRAY, T.BOOL_ARRAY, T.INTEGER_ARRAY, T.DOUBLE_ARRAY,
        T.STRING_ARRAY, T.NOT_SET]
    p = Parameter("x", value=[1, 2])
    assert Parameter.from_parameter_msg(p.to_parameter_msg()) == p


def test_parameter_types_from_the_node_and_its_service_agree():  # ROS2-BEHAVIOUR G1, G5
    from graphsim.msgs.rcl_interfaces import GetParameterTypes

    world = World()
    node = world.create_node("typed", ros_endpoints=True)
    node.declare_parameter("gain", 1.5)
    node.declare_parameter("later", Parameter.Type.STRING)  # statically typed, no value yet
    T = Parameter.Type
    assert node.get_parameter_types(["gain", "later", "use_sim_time"]) == [T.DOUBLE, T.NOT_SET, T.BOOL]
    with pytest.raises(ParameterNotDeclaredException):
        node.get_parameter_type("nobody")
    node._parameters.allow_undeclared = True  # rclpy's allow_undeclared_parameters=True
    assert node.get_parameter_type("nobody") == T.NOT_SET

    answers = []
    client = world.create_node("asker").create_client(GetParameterTypes, "/typed/get_parameter_types")
    for names in (["gain", "later", "use_sim_time"], ["gain", "nobody"]):
        client.call_async(GetParameterTypes.Request(names=names)).add_done_callback(
            lambda f: answers.append(list(f.result().types)))
    world.run(until=1.0)
    # one undeclared name empties the service's answer, as rclpy's does
    assert answers == [[int(T.DOUBLE), int(T.NOT_SET), int(T.BOOL)], []]
