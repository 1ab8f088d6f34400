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


@pytest.mark.parametrize("bad, shown, index, rule", [
    ("a//b", "/a//b", 3, "topic name must not contain repeated '/'"),  # found in the expanded name, as rcl does
    ("2fast", "2fast", 0, "topic name token must not start with a number"),
    ("a/9b", "a/9b", 2, "topic name token must not start with a number"),
    ("ta lk", "ta lk", 2, "topic name must not contain characters other than alphanumerics, '_', '~', '{', or '}'"),
    ("ok/", "ok/", 2, "topic name must not end with a forward slash"),
    ("~x", "~x", 1, "topic name must not have a tilde '~' that is not followed by a forward slash '/'"),
    ("a~b", "a~b", 1, "topic name must not have tilde '~' unless it is the first character"),
    ("{node", "{node", 0, "topic name must not have unmatched (unbalanced) curly braces '{}'"),
    ("{no-de}/x", "{no-de}/x", 3, "substitution name must not contain characters other than alphanumerics or '_'"),
])
def test_invalid_names_show_the_position_and_rcls_words(bad, shown, index, rule):  # ROS2-BEHAVIOUR H8
    with pytest.raises(InvalidNameError) as info:
        expand_topic_name(bad, "node", "/")
    err = info.value
    assert err.index == index
    lines = str(err).splitlines()
    assert lines[0].endswith(rule) and lines[1] == f" '{shown}'" and lines[2].index("^") == index + 2


def test_substitutions():  # rcl_expand_topic_name
    assert expand_topic_name("{node}/state", "arm", "/robot") == "/robot/arm/state"
    assert expand_topic_name("{ns}/x", "arm", "/robot") == "/robot/x"
    assert expand_topic_name("{namespace}/x", "arm", "/") == "/x"
    with pytest.raises(InvalidNameError, match=r"unknown substitution '\{foo\}'"):
        expand_topic_name("{foo}/x", "arm", "/robot")


def test_node_factories_validate_names():  # ROS2-BEHAVIOUR H8
    world = World()
    with pytest.raises(InvalidNameError, match="node name must not start with a number"):
        world.create_node("1node")
    with pytest.raises(InvalidNameError, match="node name must not contain characters other than alphanumerics"):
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
