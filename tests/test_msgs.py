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


def test_assignment_is_checked():
    m = Int32()
    with pytest.raises(MessageFieldError, match="'data' field of std_msgs/msg/Int32 must be of type 'int'"):
        m.data = "3"
    with pytest.raises(AssertionError):  # rclpy raises AssertionError; ours is both
        m.data = 2**40
    with pytest.raises(AttributeError):
        m.other = 1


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


def test_float_fields_are_strict_like_rclpy():
    from graphsim.msgs.geometry_msgs import Point, Quaternion

    with pytest.raises(MessageFieldError, match="'x' field of geometry_msgs/msg/Point must be of type 'float'"):
        Point(x=1)
    assert Quaternion().w == 1.0 and isinstance(Quaternion().w, float)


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
