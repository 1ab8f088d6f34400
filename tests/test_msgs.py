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
    assert p.ids == [0, 0, 0]
    assert lookup_type("demo/msg/Path") is Path
    with pytest.raises(MessageFieldError, match="exactly 3"):
        p.ids = [1]
    assert p.serialized_size() > Point().serialized_size()
