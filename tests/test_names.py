import pytest

from graphsim import InvalidNameError, World
from graphsim.names import Remapping, expand_topic_name, validate_namespace


@pytest.mark.parametrize("name, fqn", [("ping", "/ns/ping"), ("/ping", "/ping"), ("~/ping", "/ns/node/ping"),
                                       ("a/b", "/ns/a/b"), ("~", "/ns/node")])
def test_expansion(name, fqn):  # ROS2-BEHAVIOUR H8
    assert expand_topic_name(name, "node", "/ns") == fqn


def test_root_namespace():  # ROS2-BEHAVIOUR H8
    assert expand_topic_name("ping", "node", "/") == "/ping"
    assert validate_namespace("") == "/"
    assert validate_namespace("robot") == "/robot"


@pytest.mark.parametrize("bad, index", [("a//b", 2), ("2fast", 0), ("a/9b", 2), ("ta lk", 2), ("ok/", 3), ("~x", 1)])
def test_invalid_names_show_the_position(bad, index):  # ROS2-BEHAVIOUR H8
    with pytest.raises(InvalidNameError) as info:
        expand_topic_name(bad, "node", "/")
    err = info.value
    assert err.index == index
    lines = str(err).splitlines()
    assert lines[1] == f" '{bad}'" and lines[2].index("^") == index + 2


def test_node_factories_validate_names():  # ROS2-BEHAVIOUR H8
    world = World()
    with pytest.raises(InvalidNameError, match="must not start with a digit"):
        world.create_node("1node")
    with pytest.raises(InvalidNameError, match="character '-'"):
        world.create_node("my-node")
    node = world.create_node("n", namespace="/robot")
    from graphsim.msgs.std_msgs import String
    with pytest.raises(InvalidNameError):
        node.create_publisher(String, "bad//topic", 10)
    assert node.create_publisher(String, "~/state", 10).topic_name == "/robot/n/state"


def test_remapping_first_match_wins():  # ROS2-BEHAVIOUR H8
    r = Remapping(["chatter:=talk", "chatter:=other", "/abs:=/moved"])
    assert r.apply("/chatter", "n", "/") == "/talk"
    assert r.apply("/abs", "n", "/") == "/moved"
    assert r.apply("/else", "n", "/") == "/else"
    world = World()
    from graphsim.msgs.std_msgs import String
    node = world.create_node("n", remappings=[("chatter", "talk")])
    assert node.create_subscription(String, "chatter", lambda m: None, 1).topic_name == "/talk"
    with pytest.raises(ValueError, match="from:=to"):
        Remapping(["nonsense"])
