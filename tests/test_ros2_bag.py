"""`ros2 bag record`, `play` and `info` as live processes (the Jazzy tutorial "Recording and playing back
data"): real rosbag2 bags, read back by rosbags, in rosbag2's formats."""

from __future__ import annotations

import io
import os

import pytest

from graphsim.compat.launcher import launch

pytest.importorskip("rosbags")

SPIN = "try:\n    rclpy.spin(node)\nexcept (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):\n    pass\n"
TWIST = "ros2 topic pub -r 1 /turtle1/cmd_vel geometry_msgs/msg/Twist '{linear: {x: 2.0}, angular: {z: 1.8}}'"


def run(tmp_path, *commands: str, until: float = 2.0, **options) -> tuple[str, list[int | None], object]:
    out, err = io.StringIO(), io.StringIO()
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        result = launch(list(commands), until=until, stdout=out, stderr=err, **options)
    finally:
        os.chdir(cwd)
    return out.getvalue() + err.getvalue(), [p.exit_code for p in result.programs], result


def messages(bag):
    from rosbags.rosbag2 import Reader

    with Reader(bag) as reader:
        return [(c.topic, c.msgtype, t) for c, t, _ in reader.messages()]


def test_record_writes_a_rosbag2_bag_of_the_topics_asked_for(tmp_path):
    out, codes, _ = run(tmp_path, "turtlesim/turtlesim_node", "ros2 bag record /turtle1/cmd_vel -o subset", TWIST,
                        until=3.5)
    assert codes == [0, 0, 0], out
    assert sorted(os.listdir(tmp_path / "subset")) == ["metadata.yaml", "subset_0.mcap"]  # rosbag2's names
    for line in ("[rosbag2_recorder]: Listening for topics...", "[rosbag2_recorder]: Recording...",
                 "[rosbag2_recorder]: Subscribed to topic '/turtle1/cmd_vel'",
                 "[rosbag2_recorder]: All requested topics are subscribed. Stopping discovery..."):
        assert line in out
    # the publisher's first message (t=0) came before the recorder's first look for the topic had found it
    # (every 100 ms): as with rosbag2, it is not in the bag; the others are, stamped when they arrived
    assert messages(tmp_path / "subset") == [("/turtle1/cmd_vel", "geometry_msgs/msg/Twist", t * 10**9)
                                             for t in (1, 2, 3)]


def test_record_all_skips_hidden_and_unpublished_topics_and_honours_exclusions(tmp_path):
    out, codes, _ = run(tmp_path, "turtlesim/turtlesim_node", "ros2 bag record -a --exclude-regex pose -o everything",
                        until=0.5)
    assert codes == [0, 0], out
    topics = {topic for topic, _, _ in messages(tmp_path / "everything")}
    assert "/turtle1/color_sensor" in topics and "/rosout" in topics
    assert not any("pose" in t or "/_action/" in t for t in topics)
    assert "/turtle1/cmd_vel" not in topics  # no publisher: rosbag2 leaves it out (--include-unpublished-topics)


def test_info_prints_rosbag2s_summary(tmp_path):
    run(tmp_path, "turtlesim/turtlesim_node", "ros2 bag record /turtle1/cmd_vel -o subset", TWIST, until=3.5)
    out, codes, _ = run(tmp_path, "ros2 bag info subset", until=0.1)
    size = sum(os.path.getsize(tmp_path / "subset" / n) for n in os.listdir(tmp_path / "subset"))
    assert codes == [0]
    expected = ["", "Files:             subset_0.mcap", f"Bag size:          {size / 1024:.1f} KiB",
                "Storage id:        mcap", "ROS Distro:        rosbags", "Duration:          2.0s",
                "Start:             Jan  1 1970 00:00:01.0 (1.0)", "End:               Jan  1 1970 00:00:03.0 (3.0)",
                "Messages:          3",
                "Topic information: Topic: /turtle1/cmd_vel | Type: geometry_msgs/msg/Twist | Count: 3 | "
                "Serialization Format: cdr", "Service:           0", "Service information: "]
    if os.environ.get("TZ", "UTC") in ("UTC", "") and __import__("time").timezone == 0:
        assert out.splitlines()[:len(expected)] == expected
    else:  # the times are local, as rosbag2 prints them
        assert out.splitlines()[:3] == expected[:3]
    out, codes, _ = run(tmp_path, "ros2 bag info nothing_here", until=0.1)
    assert "Bag file 'nothing_here' does not exist!" in out and codes == [2]


def test_play_publishes_at_the_recorded_times_into_the_graph(tmp_path):
    run(tmp_path, "turtlesim/turtlesim_node", "ros2 bag record /turtle1/cmd_vel -o subset", TWIST, until=3.5)
    listener = tmp_path / "listener.py"
    listener.write_text(
        "import rclpy\nfrom geometry_msgs.msg import Twist\nrclpy.init()\nnode = rclpy.create_node('listener')\n"
        "node.create_subscription(Twist, '/turtle1/cmd_vel', lambda m: node.get_logger().info("
        "f'{m.linear.x}'), 10)\n"
        + SPIN)
    _, codes, result = run(tmp_path, "listener.py", "ros2 bag play subset -d 0.5", until=5)
    heard = [(r.t_ns, r.text) for r in result.logs if r.name == "listener"]
    assert heard == [(500_000_000, "2.0"), (1_500_000_000, "2.0"), (2_500_000_000, "2.0")]
    assert codes == [0, 0]  # the player ends when the bag does
    _, _, result = run(tmp_path, "listener.py", "ros2 bag play subset -r 2 --loop", until=2.6)
    assert [r.t_ns for r in result.logs if r.name == "listener"] == [0, 500_000_000, 10**9, 10**9,
                                                                     1_500_000_000, 2 * 10**9, 2 * 10**9,
                                                                     2_500_000_000]
    _, _, result = run(tmp_path, "listener.py", "ros2 bag play subset --start-offset 1.5 -m /turtle1/cmd_vel:=/x",
                       "ros2 topic echo /x --once", until=2)
    assert [r.t_ns for r in result.logs if r.name == "listener"] == []  # remapped away
    assert result.programs[2].exit_code == 0  # /x got the message at 2 s (offset 1.5 s into a bag from 1 s)


def test_record_refuses_what_it_cannot_do(tmp_path):
    (tmp_path / "taken").mkdir()
    out, codes, _ = run(tmp_path, "ros2 bag record /a -o taken", until=0.1)
    assert "[ERROR] [ros2bag]: Output folder 'taken' already exists." in out and codes == [1]
    out, codes, _ = run(tmp_path, "ros2 bag record -o empty", until=0.1)
    assert "Need to specify at least one option out of --all" in out and codes == [1]
    out, codes, _ = run(tmp_path, "ros2 bag record -a --max-bag-size 1000 -o split", until=0.1)
    assert "splitting" in out and codes == [1] and not (tmp_path / "split").exists()
    out, codes, _ = run(tmp_path, "ros2 bag record -e '(' -o bad", until=0.1)
    assert "invalid regular expression" in out and codes == [1]
    out, codes, _ = run(tmp_path, "ros2 bag record -a -p 0 -o busy", until=0.1)
    assert "--polling-interval is milliseconds > 0" in out and codes == [1]
    for hostile in ("-r nan", "-r -1", "--delay nan", "--start-offset inf", "--clock 0"):
        out, codes, _ = run(tmp_path, f"ros2 bag play taken {hostile}", until=0.1)
        assert codes == [1] and "[ERROR] [ros2bag]:" in out, (hostile, out)


def test_play_skips_a_type_graphsim_does_not_know_and_publishes_the_clock(tmp_path):
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    store.register(get_types_from_msg("int32 level", "my_robot/msg/Thing"))
    with Writer(tmp_path / "robot", version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        thing = writer.add_connection("/thing", "my_robot/msg/Thing", typestore=store)
        text = writer.add_connection("/chatter", "std_msgs/msg/String", typestore=store)
        String = store.types["std_msgs/msg/String"]
        Thing = store.types["my_robot/msg/Thing"]
        for i in range(3):
            stamp = 10**12 + i * 10**9  # a real bag's times: 1000 s after the epoch and on
            writer.write(thing, stamp, store.serialize_cdr(Thing(level=i), "my_robot/msg/Thing"))
            writer.write(text, stamp, store.serialize_cdr(String(data=f"hello {i}"), "std_msgs/msg/String"))
    clock = tmp_path / "clock.py"
    clock.write_text(
        "import rclpy\nfrom rosgraph_msgs.msg import Clock\nfrom std_msgs.msg import String\nrclpy.init()\n"
        "node = rclpy.create_node('watcher')\nlog = node.get_logger()\n"
        "node.create_subscription(String, '/chatter', lambda m: log.info(m.data), 10)\n"
        "node.create_subscription(Clock, '/clock', lambda m: log.info(f'clock {m.clock.sec}'), 10)\n"
        + SPIN)
    out, codes, result = run(tmp_path, "clock.py", "ros2 bag play robot --clock 1", until=3)
    assert "Ignoring a topic '/thing', reason: graphsim does not know its type 'my_robot/msg/Thing'" in out
    heard = [(r.t_ns, r.text) for r in result.logs if r.name == "watcher"]
    assert [h for h in heard if not h[1].startswith("clock")] == [(0, "hello 0"), (10**9, "hello 1"),
                                                                 (2 * 10**9, "hello 2")]
    assert (10**9, "clock 1001") in heard  # the bag's time where playing is, each second
    assert codes == [0, 0]


def test_record_to_sqlite3_reads_back(tmp_path):
    out, codes, _ = run(tmp_path, "turtlesim/turtlesim_node",
                        "ros2 bag record -s sqlite3 --topics /turtle1/color_sensor -o colors", until=0.2)
    assert codes == [0, 0], out
    assert sorted(os.listdir(tmp_path / "colors")) == ["colors_0.db3", "metadata.yaml"]
    assert {m[:2] for m in messages(tmp_path / "colors")} == {("/turtle1/color_sensor", "turtlesim/msg/Color")}


def test_a_malformed_bag_is_one_error_line(tmp_path):
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "metadata.yaml").write_text("rosbag2_bagfile_information: [not, a, mapping")
    (tmp_path / "fake.mcap").write_bytes(b"\x89MCAP0\r\n not really")
    for command in ("ros2 bag play broken", "ros2 bag info broken", "ros2 bag play fake.mcap",
                    "ros2 bag info fake.mcap"):
        out, codes, _ = run(tmp_path, command, until=0.5)
        assert codes == [1] and "[ERROR] [ros2bag]:" in out and "Traceback" not in out, (command, out)


PROGRAMS = os.path.join(os.path.dirname(__file__), "programs", "bags")


def test_rosbag2_py_records_from_a_node_and_reads_back(tmp_path):
    # the tutorials "Recording a bag from a node" and "Reading from a bag file": the writer closes (metadata.yaml)
    # when its process ends, as rosbag2's does
    out, codes, _ = run(tmp_path, os.path.join(PROGRAMS, "bag_recorder.py"), "demo_nodes_py/talker", until=3.5)
    assert codes == [0, 0], out
    assert sorted(os.listdir(tmp_path / "my_bag")) == ["metadata.yaml", "my_bag_0.mcap"]
    assert messages(tmp_path / "my_bag") == [("chatter", "std_msgs/msg/String", t * 10**9) for t in (1, 2, 3)]
    out, codes, result = run(tmp_path, f"{os.path.join(PROGRAMS, 'bag_reader.py')} my_bag", until=1)
    assert [r.text for r in result.logs if r.name == "bag_reader"] == [
        "topics {'chatter': 'std_msgs/msg/String'}", "chatter at 1.0: Hello World: 0",
        "chatter at 2.0: Hello World: 1", "chatter at 3.0: Hello World: 2", "bag done"]
    assert codes == [0], out


def test_rosbag2_py_reader_seeks_filters_and_says_what_is_wrong(tmp_path):
    import pytest

    from graphsim.compat import rosbag2_py
    from graphsim.msgs.cdr import serialize
    from graphsim.msgs.std_msgs import String

    writer = rosbag2_py.SequentialWriter()
    with pytest.raises(RuntimeError, match="not open"):
        writer.write("a", b"", 0)
    writer.open(rosbag2_py.StorageOptions(uri=str(tmp_path / "b")), rosbag2_py.ConverterOptions())
    for name in ("/a", "/b"):
        writer.create_topic(rosbag2_py.TopicMetadata(name=name, type="std_msgs/msg/String"))
    with pytest.raises(RuntimeError, match=r"Failed to write on topic '/c'\. Call create_topic"):
        writer.write("/c", b"", 0)
    with pytest.raises(TypeError, match="time_stamp is nanoseconds"):
        writer.write("/a", b"", -1)
    for t in range(6):
        writer.write("/a" if t % 2 else "/b", serialize(String(data=str(t))), t * 10)
    writer.close()
    with pytest.raises(RuntimeError, match="already exists"):
        rosbag2_py.SequentialWriter().open(rosbag2_py.StorageOptions(uri=str(tmp_path / "b")))
    reader = rosbag2_py.SequentialReader()
    reader.open(rosbag2_py.StorageOptions(uri=str(tmp_path / "b"), storage_id="mcap"), rosbag2_py.ConverterOptions())
    assert reader.get_metadata().message_count == 6 and reader.get_metadata().duration_ns == 50
    reader.set_filter(rosbag2_py.StorageFilter(topics=["/a"]))
    assert [reader.read_next()[2] for _ in range(3)] == [10, 30, 50] and not reader.has_next()
    reader.reset_filter()
    reader.seek(20)
    topic, data, stamp = reader.read_next()
    assert (topic, stamp) == ("/b", 20) and data == serialize(String(data="2"))
    with pytest.raises(RuntimeError, match="not found"):
        rosbag2_py.SequentialReader().open(rosbag2_py.StorageOptions(uri=str(tmp_path / "nothing")))


def test_a_message_that_is_not_its_type_is_skipped_and_said(tmp_path):
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    with Writer(tmp_path / "bad", version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        chatter = writer.add_connection("/chatter", "std_msgs/msg/String", typestore=store)
        writer.write(chatter, 10**9, b"\x00\x01\x00\x00\xff\xff\xff\x7fjunk")  # a string 2**31 - 1 bytes long
        writer.write(chatter, 2 * 10**9, store.serialize_cdr(store.types["std_msgs/msg/String"](data="fine"),
                                                             "std_msgs/msg/String"))
    out, codes, _ = run(tmp_path, "ros2 bag play bad", "ros2 topic echo /chatter --once", until=3)
    assert "[rosbag2_player]: skipped the message on '/chatter' recorded at 1.000000000: Failed to deserialize" in out
    assert "data: fine\n---\n" in out and codes == [0, 0]
