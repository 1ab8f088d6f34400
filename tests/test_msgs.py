from array import array
from typing import ClassVar

import pytest

from graphsim.errors import MessageFieldError
from graphsim.msgs import define_message, lookup_type
from graphsim.msgs.std_msgs import Header, Int32, String


def test_default_and_keyword_construction():
    assert String().data == ""
    assert Int32(data=5).data == 5
    assert Header().stamp.sec == 0
    with pytest.raises(TypeError, match="has no field 'dat'"):
        String(dat="x")
    with pytest.raises(AssertionError, match="has no field 'dat'"):  # what rclpy raises, for `except` clauses
        String(dat="x")


def test_assignment_is_checked():
    m = Int32()
    with pytest.raises(MessageFieldError, match="'data' field of std_msgs/msg/Int32 must be of type 'int'"):
        m.data = "3"
    with pytest.raises(AssertionError):  # rclpy raises AssertionError; ours is both
        m.data = 2**40
    with pytest.raises(AttributeError):
        m.other = 1
    from graphsim.msgs.geometry_msgs import Point

    with pytest.raises(MessageFieldError, match=r"got str 'x'$"):
        Point().y = "x"
    with pytest.raises(MessageFieldError, match=r"must be of type 'int', got float 3\.0; write 3$"):
        m.data = 3.0  # Jazzy's publish refuses it too (no __index__); the error says the fix


def test_equality_repr_and_size():
    assert String(data="a") == String(data="a") != String(data="b")
    assert repr(String(data="hi")) == "std_msgs.msg.String(data='hi')"
    assert String(data="hi").serialized_size() == 4 + 4 + 3  # header, length, 'hi\0'
    assert Int32().serialized_size() == 8


def test_user_types_with_sequences_and_nesting():
    Point = define_message("demo/msg/Point", {"x": "float64", "y": "float64"})
    Path = define_message("demo/msg/Path", {"points": "sequence<demo/msg/Point>", "ids": "int32[3]"})
    p = Path(points=[Point(x=1.0)])
    assert p.ids.tolist() == [0, 0, 0] and str(p.ids.dtype) == "int32"  # a numpy array, as in rclpy
    assert lookup_type("demo/msg/Path") is Path
    with pytest.raises(MessageFieldError, match="exactly 3"):
        p.ids = [1]
    assert p.serialized_size() > Point().serialized_size()
    with pytest.raises(MessageFieldError, match="'_src' is not an identifier of its own"):
        define_message("demo/msg/Bad", {"_src": "int32", "items": "sequence<int32>"})  # a view's own slot


def test_numeric_fields_take_what_jazzy_converts_and_refuse_the_rest():
    # Jazzy's setters check nothing unless ROS_PYTHON_CHECK_FIELDS=1 and publish converts in C: an int or
    # a numpy number goes into a float field, a numpy integer into an integer field, a numpy array into a
    # sequence. What that conversion refuses, or would get silently wrong, is refused where it is made.
    import numpy as np

    from graphsim.msgs.geometry_msgs import Point, Quaternion
    from graphsim.msgs.sensor_msgs import Imu
    from graphsim.msgs.std_msgs import Float32MultiArray, Int64MultiArray, UInt8MultiArray

    p = Point(x=1, y=np.float32(2.5), z=np.int64(-3))
    assert (p.x, p.y, p.z) == (1.0, 2.5, -3.0) and all(type(v) is float for v in (p.x, p.y, p.z))
    assert Quaternion().w == 1.0 and isinstance(Quaternion().w, float)
    assert Int32(data=np.int32(7)).data == 7 and type(Int32(data=np.int32(7)).data) is int
    assert Float32MultiArray(data=np.array([1.0, 2.5], dtype=np.float32)).data == array("f", [1.0, 2.5])
    assert Float32MultiArray(data=[1, 2]).data == array("f", [1.0, 2.0])
    assert Int64MultiArray(data=np.arange(3, dtype=np.int8)).data == array("q", [0, 1, 2])
    imu = Imu(orientation_covariance=np.ones(9, dtype=np.float32))
    assert imu.orientation_covariance.dtype == np.float64 and imu.orientation_covariance.sum() == 9.0
    for make, error in [(lambda: Point(x=True), "of type 'float', got bool True"),
                        (lambda: Point(x="1"), "of type 'float', got str '1'"),
                        (lambda: Point(x=10**400), "a number a float can hold"),
                        (lambda: Int32(data=1.5), "of type 'int', got float 1.5"),
                        (lambda: Int32(data=np.int64(2**40)), r"an integer in \[-2147483648, 2147483647\]"),
                        (lambda: UInt8MultiArray(data=np.array([300])), r"an integer in \[0, 255\]"),
                        (lambda: Int64MultiArray(data=np.array([[1, 2]])), "of type 'int', got ndarray")]:
        with pytest.raises(MessageFieldError, match=error):
            make()


def test_numeric_sequences_are_arrays():
    from array import array

    from graphsim.msgs.sensor_msgs import LaserScan

    scan = LaserScan(ranges=[1.0, 2.0])
    assert scan.ranges == array("f", [1.0, 2.0]) and repr(scan).count("array('f', [1.0, 2.0])") == 1
    with pytest.raises(MessageFieldError):
        scan.ranges = ["far"]


def test_interface_text_with_services_and_actions():
    from graphsim.msgs.idl import InterfaceSyntaxError, define_action_from_text, define_service_from_text

    srv = define_service_from_text("demo/srv/Move", "float64 distance\nbool fast false\n---\nbool ok\nstring why")
    act = define_action_from_text("demo/action/Dock", "string station\n---\nbool docked\n---\nfloat32 progress")
    assert srv.Request().fast is False and act.Feedback().progress == 0.0 and act.Goal(station="a").station == "a"
    with pytest.raises(InterfaceSyntaxError, match="has 3 parts"):
        define_action_from_text("demo/action/Bad", "int32 x\n---\nint32 y")
    with pytest.raises(InterfaceSyntaxError, match="line 1: unknown type 'this'"):
        define_service_from_text("demo/srv/Bad", "this is not a field\n---\n")
    with pytest.raises(InterfaceSyntaxError, match="line 2: cannot read"):
        define_service_from_text("demo/srv/Bad", "int32 ok\n=nonsense\n---\n")


def test_messages_copy_and_pickle_across_processes():
    import copy
    import pickle
    import subprocess
    import sys

    from graphsim.msgs.geometry_msgs import PoseStamped

    p = PoseStamped()
    p.pose.position.x = 1.5
    q = copy.deepcopy(p)
    q.pose.position.x = 2.0
    assert p.pose.position.x == 1.5 and pickle.loads(pickle.dumps(p)) == p
    code = "import pickle, sys; print(pickle.loads(sys.stdin.buffer.read()).pose.position.x)"
    out = subprocess.run([sys.executable, "-c", code], input=pickle.dumps(p), capture_output=True, check=True)
    assert out.stdout.strip() == b"1.5"


def test_each_type_gets_its_own_constructor_on_first_use_and_it_checks_as_before():
    Odd = define_message("demo/msg/OddNames", {"self": "int32", "kwargs": "sequence<int32>", "put": "string"})
    assert "__init__" not in vars(Odd)  # nothing generated at definition (import stays cheap)
    m = Odd(self=1, kwargs=[2], put="x")  # field names that are the generator's own words still work
    assert "__init__" in vars(Odd) and (m.self, list(m.kwargs), m.put) == (1, [2], "x")
    a, b = Odd(), Odd()
    a.kwargs.append(1)
    assert list(b.kwargs) == []  # a mutable default is made per message, never shared
    with pytest.raises(TypeError, match="demo/msg/OddNames has no field 'slef'; its fields are: self, kwargs, put"):
        Odd(self=1, slef=2)
    with pytest.raises(MessageFieldError, match="'self' field of demo/msg/OddNames must be of type 'int'"):
        Odd(self="1")
    with pytest.raises(TypeError, match="positional"):
        Odd(1)  # type: ignore[misc]
    for name in ("__self", "__more", "self_"):  # the generated signature's own names are not fields either
        with pytest.raises(TypeError, match=f"has no field '{name}'"):
            Odd(**{name: 1})
    Empty = define_message("demo/msg/NoFields", {})
    assert Empty() == Empty() and repr(Empty()) == "demo.msg.NoFields()"
    with pytest.raises(TypeError, match="has no field 'x'; its fields are: none"):
        Empty(x=1)


def test_subclasses_of_a_message_type_keep_their_own_constructor():
    Point = define_message("demo/msg/Point2", {"x": "float64", "y": "float64"})

    class Labelled(Point):  # a program's own subclass, with an __init__ of its own
        __slots__ = ("label",)

        def __init__(self, label: str, **fields: float) -> None:
            super().__init__(**fields)
            object.__setattr__(self, "label", label)

    class Plain(Point):
        __slots__ = ()

    p = Labelled("here", x=1.0)
    assert (p.label, p.x, p.y) == ("here", 1.0, 0.0) and "__init__" not in vars(Plain)
    assert Plain(y=2.0).y == 2.0 and type(Plain()) is Plain and Point(x=3.0).x == 3.0
    assert "__init__" in vars(Labelled) and "__init__" in vars(Point)


def test_defaults_from_interface_text_reach_the_generated_constructor():
    from graphsim.msgs import set_defaults
    from graphsim.msgs.idl import define_service_from_text

    srv = define_service_from_text("demo/srv/Gain", 'float64 k 2.5\nstring name "left"\n---\nbool ok')
    assert (srv.Request().k, srv.Request().name) == (2.5, "left")
    set_defaults(srv.Request, {"k": 4.0})  # defaults changed after a first construction: generated again
    assert (srv.Request().k, srv.Request().name) == (4.0, "left")


def test_a_message_type_with_its_own_constructor_is_checked_by_the_generic_one():
    from graphsim.msgs import Message, set_defaults

    class Hand(Message):  # declared by hand, not by define_message: its own __init__ calls Message's
        __slots__ = ("n",)
        _type = "demo/msg/Hand"
        _fields_and_field_types: ClassVar = {"n": "int32"}
        _checks: ClassVar = {"n": int}
        _defaults: ClassVar = {"n": lambda: 7}

        def __init__(self, **fields: int) -> None:
            super().__init__(**fields)

    assert Hand().n == 7 and Hand(n=3).n == 3 and vars(Hand)["__init__"].__qualname__.endswith("Hand.__init__")
    with pytest.raises(AssertionError, match="demo/msg/Hand has no field 'm'"):  # rclpy's error, the generic path
        Hand(m=1)
    own = vars(Hand)["__init__"]
    set_defaults(Hand, {"n": 9})  # new defaults never drop a type's own constructor
    assert vars(Hand)["__init__"] is own and Hand().n == 9


def test_field_types_are_spelled_as_rclpys_generated_code_spells_them():
    from graphsim.msgs import field_types
    from graphsim.msgs.sensor_msgs import Imu, PointCloud2
    from graphsim.msgs.std_msgs import Bool, ByteMultiArray, Char

    assert Imu.get_fields_and_field_types() == {
        "header": "std_msgs/Header", "orientation": "geometry_msgs/Quaternion",
        "orientation_covariance": "double[9]", "angular_velocity": "geometry_msgs/Vector3",
        "angular_velocity_covariance": "double[9]", "linear_acceleration": "geometry_msgs/Vector3",
        "linear_acceleration_covariance": "double[9]"}
    assert PointCloud2.get_fields_and_field_types()["fields"] == "sequence<sensor_msgs/PointField>"
    assert PointCloud2.get_fields_and_field_types()["is_dense"] == "boolean"
    assert (Bool.get_fields_and_field_types(), Char.get_fields_and_field_types()) == ({"data": "boolean"},
                                                                                       {"data": "uint8"})
    assert ByteMultiArray.get_fields_and_field_types()["data"] == "sequence<octet>"
    assert field_types(Imu)["orientation_covariance"] == "float64[9]"  # graphsim's own words stay


def test_byte_constants_and_defaults_are_bytes_as_in_rclpy():
    from graphsim.msgs.diagnostic_msgs import DiagnosticStatus
    from graphsim.msgs.idl import define_from_text

    assert (DiagnosticStatus.OK, DiagnosticStatus.STALE) == (b"\x00", b"\x03")
    assert DiagnosticStatus(level=DiagnosticStatus.WARN).level == b"\x01"
    Flag = define_from_text("demo_bytes/msg/Flag", "byte SET=7\nbyte value 2")
    assert (Flag.SET, Flag().value) == (b"\x07", b"\x02")


def test_the_added_interface_packages_round_trip_through_cdr():
    from graphsim.msgs.cdr import deserialize, serialize
    from graphsim.msgs.diagnostic_msgs import DiagnosticArray, DiagnosticStatus, KeyValue
    from graphsim.msgs.tf2_msgs import TFMessage
    from graphsim.msgs.trajectory_msgs import JointTrajectory, JointTrajectoryPoint
    from graphsim.msgs.turtlesim import Pose, Spawn
    from graphsim.msgs.visualization_msgs import Marker, MarkerArray

    marker = Marker(type=Marker.SPHERE, id=3, text="hi")
    marker.points.append(marker.pose.position)
    samples = [MarkerArray(markers=[marker]), TFMessage(), Pose(x=5.5),
               DiagnosticArray(status=[DiagnosticStatus(level=DiagnosticStatus.ERROR, values=[KeyValue(key="k")])]),
               JointTrajectory(joint_names=["j"], points=[JointTrajectoryPoint(positions=[0.5])]),
               Spawn.Request(x=1.0, name="t2")]
    for msg in samples:
        assert deserialize(serialize(msg), type(msg)) == msg


def test_bounded_strings_are_checked_spelled_and_encoded_as_strings():
    from graphsim.msgs.cdr import deserialize, serialize
    from graphsim.msgs.idl import define_from_text

    Tag = define_from_text("demo_bounded/msg/Tag", 'string<=4 label "none"\nstring<=2[] names')
    assert Tag.get_fields_and_field_types() == {"label": "string<4>", "names": "sequence<string>"}
    assert Tag().label == "none"
    with pytest.raises(MessageFieldError, match=r"at most 4 characters \(string<=4\), got str 'abcde' of 5"):
        Tag(label="abcde")
    tag = Tag(label="abcd", names=["longer than two"])  # inside arrays the bound is not kept
    assert deserialize(serialize(tag), Tag) == tag and len(serialize(tag)) == tag.serialized_size()
    with pytest.raises(MessageFieldError, match=r"got str 'x{59}\.\.\. of 1000 characters"):
        Tag(label="x" * 1000)  # a huge value is shown by its start


def test_sensor_msgs_constants_and_the_rarer_types_are_jazzys():
    from graphsim.msgs.sensor_msgs import BatteryState, JoyFeedback, JoyFeedbackArray, MultiEchoLaserScan, TimeReference

    assert (BatteryState.POWER_SUPPLY_STATUS_FULL, BatteryState.POWER_SUPPLY_HEALTH_SAFETY_TIMER_EXPIRE,
            BatteryState.POWER_SUPPLY_TECHNOLOGY_TERNARY) == (4, 8, 7)
    assert (JoyFeedback.TYPE_LED, JoyFeedback.TYPE_RUMBLE, JoyFeedback.TYPE_BUZZER) == (0, 1, 2)
    assert JoyFeedbackArray(array=[JoyFeedback(type=1, intensity=0.5)]).array[0].intensity == 0.5
    assert list(TimeReference.get_fields_and_field_types()) == ["header", "time_ref", "source"]
    assert MultiEchoLaserScan.get_fields_and_field_types()["ranges"] == "sequence<sensor_msgs/LaserEcho>"
