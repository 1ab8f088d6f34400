"""Real CDR bytes (rosbags' encoder) against graphsim's computed sizes, and round trips."""

from hypothesis import given
from hypothesis import strategies as st

from graphsim.msgs import geometry_msgs, rcl_interfaces, sensor_msgs, std_msgs
from graphsim.msgs.cdr import deserialize, serialize

texts = st.text(st.characters(codec="utf-8", exclude_characters="\x00"), max_size=40)
floats = st.floats(allow_nan=False, allow_infinity=False)
int64s = st.integers(-(2**63), 2**63 - 1)


@st.composite
def messages(draw):
    """A mix of graphsim's shipped types with drawn contents: strings, nested, sequences, fixed arrays."""
    kind = draw(st.sampled_from(["string", "pose", "image", "value", "event", "imu"]))
    if kind == "string":
        return std_msgs.String(data=draw(texts))
    if kind == "pose":
        return geometry_msgs.Pose(position=geometry_msgs.Point(x=draw(floats), y=draw(floats), z=draw(floats)))
    if kind == "image":
        return sensor_msgs.Image(encoding=draw(texts), height=draw(st.integers(0, 2**32 - 1)),
                                 data=draw(st.lists(st.integers(0, 255), max_size=64)))
    if kind == "imu":
        return sensor_msgs.Imu(orientation_covariance=draw(st.lists(floats, min_size=9, max_size=9)))
    value = rcl_interfaces.ParameterValue(
        type=draw(st.integers(0, 9)), integer_array_value=draw(st.lists(int64s, max_size=5)),
        byte_array_value=[bytes([b]) for b in draw(st.lists(st.integers(0, 255), max_size=5))],
        string_array_value=draw(st.lists(texts, max_size=3)), bool_value=draw(st.booleans()))
    if kind == "value":
        return value
    return rcl_interfaces.ParameterEvent(node=draw(texts), new_parameters=[
        rcl_interfaces.Parameter(name=draw(texts), value=value) for _ in range(draw(st.integers(0, 3)))])


@given(messages())
def test_computed_size_is_the_real_encodings_and_bytes_round_trip(msg):
    raw = serialize(msg)
    assert msg.serialized_size() == len(raw)  # what the link model charges is what rmw would send
    assert deserialize(raw, type(msg)) == msg
