"""`ros2 bag record`, `play` and `info`, as a program: rosbag2's verbs, with its arguments, defaults and
output, built on rosbag2_py as ros2bag is (graphsim's, over rosbags: the `mcap` extra).

`record` is a node /rosbag2_recorder that looks for the topics asked for every --polling-interval ms
(100) until it has them all (with -a, --all-topics or -e, for as long as it runs), subscribes to each with
the QoS its publishers offer (RELIABLE and TRANSIENT_LOCAL only when every one of them is), and writes
every sample's CDR bytes, stamped with the time it arrived, to a bag folder (-o, default
rosbag2_YYYY_MM_DD-HH_MM_SS from the wall clock, as rosbag2 names it): metadata.yaml and one .mcap file
(-s sqlite3: a .db3). Times in it are simulated ROS time from 0. The launch's end (its Ctrl-C) closes the
bag. `play` publishes a bag's messages from a node /rosbag2_player at their recorded times, relative to the
first (divided by --rate; --start-offset, --delay, --loop, --topics, --remap, --clock), then exits.
`info` prints rosbag2's summary of a bag folder or an .mcap file. Topics only: service and action
recording, splitting and compression are not simulated (they are refused with one line saying so).
"""

import argparse
import datetime
import os
import re
import sys
import threading
import time

import rclpy
import yaml
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosidl_runtime_py.utilities import get_message

RECORDER_DEPTH = 10  # rosbag2's QoS depth for the recorder's subscriptions and the player's publishers


def print_error(text):
    return f"[ERROR] [ros2bag]: {text}"


def needs_rosbags():
    try:
        import rosbags.rosbag2  # noqa: F401
    except ImportError:
        return print_error("ros2 bag needs rosbags in graphsim: pip install 'graphsim[mcap]'")
    return None


def bag_path(value):
    if os.path.exists(value):
        return value
    raise argparse.ArgumentTypeError(f"Bag file '{value}' does not exist!")


# -- record -----------------------------------------------------------------------------------------
def hidden(name):
    return any(token.startswith("_") for token in name.split("/"))


def absolute(name):
    return name if name.startswith("/") else "/" + name


def adapted_qos(offers):
    """rosbag2's request adapted to what the publishers offer: RELIABLE and TRANSIENT_LOCAL only if all do."""
    reliable = bool(offers) and all(q.reliability == ReliabilityPolicy.RELIABLE for q in offers)
    latched = bool(offers) and all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offers)
    return QoSProfile(depth=RECORDER_DEPTH,
                      reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def check_record_arguments(args):
    if args.topics_positional:
        args.topics = args.topics_positional
    if args.services or args.all_services:
        return print_error("graphsim's recorder records topics only: service recording is not simulated")
    if args.max_bag_size or args.max_bag_duration or args.compression_mode != "none" or args.snapshot_mode:
        return print_error("graphsim's recorder writes one uncompressed file: splitting (--max-bag-size, "
                           "--max-bag-duration), compression and snapshot mode are not simulated")
    if not (args.all or args.all_topics or args.topics or args.topic_types or args.regex):
        return print_error("Need to specify at least one option out of --all, --all-topics, "
                           "--all-services, --services, --topics, --topic-types or --regex")
    if (args.exclude_regex or args.exclude_topics or args.exclude_topic_types) and not (
            args.all or args.all_topics or args.topic_types or args.regex):
        return print_error("--exclude-regex, --exclude-topics and --exclude-topic-types require either --all, "
                           "--all-topics, --topic-types or --regex")
    if args.polling_interval <= 0:
        return print_error(f"--polling-interval is milliseconds > 0, got {args.polling_interval}")
    for pattern in (args.regex, args.exclude_regex):
        try:
            re.compile(pattern)
        except re.error as exc:
            return print_error(f"invalid regular expression {pattern!r}: {exc}")
    if (args.all or args.all_topics) and args.topics:
        print("[WARN] [ros2bag]: --all or --all-topics will override --topics")
    if (args.all or args.all_topics) and args.regex:
        print("[WARN] [ros2bag]: --all, --all-topics or --all-services will override --regex")
    return None


def wanted(args, name, type_name, node):
    """Would rosbag2's topic filter record this topic now?"""
    if hidden(name) and not args.include_hidden_topics:
        return False
    if not args.include_unpublished_topics and node.count_publishers(name) == 0:
        return False
    if args.ignore_leaf_topics and node.count_subscribers(name) == 0:
        return False
    if args.exclude_topics and name in {absolute(t) for t in args.exclude_topics}:
        return False
    if type_name in args.exclude_topic_types or (args.exclude_regex and re.search(args.exclude_regex, name)):
        return False
    if args.all or args.all_topics:
        return True
    return (name in {absolute(t) for t in args.topics} or type_name in args.topic_types
            or bool(args.regex and re.search(args.regex, name)))


def record(args):
    problem = needs_rosbags() or check_record_arguments(args)
    if problem:
        return problem
    uri = args.output or datetime.datetime.now().strftime("rosbag2_%Y_%m_%d-%H_%M_%S")
    if os.path.isdir(uri):
        return print_error(f"Output folder '{uri}' already exists.")
    import rosbag2_py

    node = rclpy.create_node(args.node_name)
    log = node.get_logger()
    writer = rosbag2_py.SequentialWriter()
    writer.open(rosbag2_py.StorageOptions(uri=uri, storage_id=args.storage), rosbag2_py.ConverterOptions("", ""))
    subscribed = {}
    requested = {absolute(t) for t in args.topics} if not (args.all or args.all_topics or args.regex
                                                           or args.topic_types) else None

    def subscribe(name, type_name):
        offers = [info.qos_profile for info in node.get_publishers_info_by_topic(name)]
        writer.create_topic(rosbag2_py.TopicMetadata(name=name, type=type_name, serialization_format="cdr",
                                                     offered_qos_profiles=offers))

        def write(raw, name=name):
            writer.write(name, raw, node.get_clock().now().nanoseconds)

        subscribed[name] = node.create_subscription(get_message(type_name), name, write, adapted_qos(offers), raw=True)
        log.info(f"Subscribed to topic '{name}'")

    def discover():
        for name, types in node.get_topic_names_and_types():
            if name not in subscribed and types and wanted(args, name, types[0], node):
                subscribe(name, types[0])
        if requested is not None and requested <= set(subscribed):
            log.info("All requested topics are subscribed. Stopping discovery...")
            return True
        return False

    if not args.disable_keyboard_controls:
        log.info("Press SPACE for pausing/resuming")
    log.info("Listening for topics...")
    done = discover()
    log.info("Recording...")
    if not done and not args.no_discovery:
        poll = None

        def again():
            if discover():
                poll.cancel()

        poll = node.create_timer(args.polling_interval / 1000.0, again)
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:  # the launch's end (Ctrl-C) stops the recording
        pass
    finally:
        writer.close()  # writes metadata.yaml
    return 0



# -- play ------------------------------------------------------------------------------------------
def offered_profiles(path):
    """topic -> the QoS profiles recorded as offered (metadata.yaml of a bag folder), else nothing."""
    meta = os.path.join(path, "metadata.yaml")
    if not os.path.isfile(meta):
        return {}
    with open(meta) as f:
        info = (yaml.safe_load(f) or {}).get("rosbag2_bagfile_information", {})
    offered = {}
    for entry in info.get("topics_with_message_count", []):
        topic = entry.get("topic_metadata", {})
        profiles = topic.get("offered_qos_profiles") or []
        if isinstance(profiles, str):  # version 8 and earlier: a YAML text
            profiles = yaml.safe_load(profiles) or []
        offered[topic.get("name")] = profiles if isinstance(profiles, list) else []
    return offered


def player_qos(profiles):
    """rosbag2's player offers what was recorded: RELIABLE and TRANSIENT_LOCAL only if every offer was."""
    reliable = all(p.get("reliability") in ("reliable", 1) for p in profiles)
    latched = bool(profiles) and all(p.get("durability") in ("transient_local", 1) for p in profiles)
    return QoSProfile(depth=RECORDER_DEPTH, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def play(args):
    problem = needs_rosbags()
    if problem:
        return problem
    if not args.rate > 0:
        return print_error(f"rate must be > 0, got {args.rate}")
    if not (0 <= args.start_offset < 1e9 and 0 <= args.delay < 1e9):
        return print_error(f"--start-offset and --delay are seconds >= 0, got {args.start_offset} and {args.delay}")
    remaps = {}
    for rule in args.remap or []:
        source, sep, target = rule.partition(":=")
        if not sep or not source or not target:
            return print_error(f"remap rule {rule!r} is not from:=to")
        remaps[absolute(source)] = absolute(target)
    from rosgraph_msgs.msg import Clock

    from graphsim.tools.bag_play import read_bag

    node = rclpy.create_node(args.node_name)
    log = node.get_logger()
    topics = {absolute(t) for t in args.topics} if args.topics else None
    publishers = {}
    skipped = set()
    clock = node.get_clock()

    def make_publisher(topic, type_name):
        try:
            msg_type = get_message(type_name)
        except (ValueError, ModuleNotFoundError, AttributeError):
            skipped.add(topic)
            log.warning(f"Ignoring a topic '{topic}', reason: graphsim does not know its type '{type_name}'")
            return None
        pub = publishers[topic] = node.create_publisher(msg_type, remaps.get(topic, topic),
                                                        player_qos(offered.get(topic, [])))
        return pub

    state = {"first": None, "start": 0}  # the bag's time where playing began, and when (for --clock)
    if args.clock is not None:
        clock_pub = node.create_publisher(Clock, "/clock", 1)

        def tick():  # the player's time: the bag's, from where playing began, at --rate
            if state["first"] is not None:
                elapsed = max(0, clock.now().nanoseconds - state["start"])
                sec, nsec = divmod(state["first"] + round(elapsed * args.rate), 1_000_000_000)
                msg = Clock()
                msg.clock.sec, msg.clock.nanosec = sec, nsec
                clock_pub.publish(msg)

        node.create_timer(1.0 / args.clock, tick)
        threading.Thread(target=rclpy.spin, args=(node,), daemon=True).start()
    import rosbag2_py

    try:  # rosbag2 makes its publishers before it plays: subscribers can match (and learn the type) at once
        listed = rosbag2_py.Info().read_metadata(args.bag_path, args.storage).topics_with_message_count
    except ValueError as exc:
        if not args.bag_path.endswith(".db3"):
            return print_error(str(exc))
        listed = []  # a .db3 without its metadata.yaml: each publisher is made at its topic's first message
    offered = offered_profiles(args.bag_path)
    for entry in sorted(listed, key=lambda e: e.topic_metadata.name):
        if topics is None or entry.topic_metadata.name in topics:
            make_publisher(entry.topic_metadata.name, entry.topic_metadata.type)
    time.sleep(args.delay)
    try:
        while True:
            start_ns = clock.now().nanoseconds
            first = None
            for stamp, topic, type_name, raw in read_bag(args.bag_path):
                if first is None:
                    first = stamp + round(args.start_offset * 1e9)
                    state["first"], state["start"] = first, start_ns
                if stamp < first or (topics is not None and topic not in topics) or topic in skipped:
                    continue
                due = start_ns + round((stamp - first) / args.rate)
                wait = due - clock.now().nanoseconds
                if wait > 0:
                    time.sleep(wait / 1e9)
                pub = publishers.get(topic) or make_publisher(topic, type_name)
                if pub is not None:
                    try:
                        pub.publish(raw)  # the recorded CDR bytes, as rosbag2 publishes them
                    except (RuntimeError, ValueError) as exc:  # bytes that are no such message: said, skipped
                        sec, nsec = divmod(stamp, 1_000_000_000)
                        log.error(f"skipped the message on '{topic}' recorded at {sec}.{nsec:09d}: {exc}")
            if not args.loop or first is None:
                return 0
    except KeyboardInterrupt:  # the launch's end
        return 0


# -- info ------------------------------------------------------------------------------------------
def file_size(size):
    """rosbag2's size: B as a whole number, then KiB, MiB, GiB, TiB with one decimal."""
    units = ["B", "KiB", "MiB", "GiB", "TiB"]
    index = 0
    value = float(size)
    while value >= 1024 and index < 4:
        value /= 1024
        index += 1
    return f"{value:.0f} {units[index]}" if index == 0 else f"{value:.1f} {units[index]}"


def seconds_text(ns):
    """rosbag2's seconds: whole seconds, '.', then the milliseconds as a number (not zero-padded)."""
    ms = ns // 1_000_000
    return f"{ms // 1000}.{ms % 1000}"


def time_point(ns):
    ms = ns // 1_000_000
    local = time.localtime(ms // 1000)
    return f"{time.strftime('%b %e %Y', local)} {time.strftime('%H:%M:%S', local)}.{ms % 1000} ({seconds_text(ns)})"


def info(args):
    import rosbag2_py

    try:
        m = rosbag2_py.Info().read_metadata(args.bag_path, args.storage)
    except ValueError as exc:
        return print_error(str(exc))
    pad = " " * 19
    lines = ["", f"Files:             {f'{chr(10)}{pad}'.join(m.relative_file_paths)}",
             f"Bag size:          {file_size(m.bag_size)}", f"Storage id:        {m.storage_identifier}",
             f"ROS Distro:        {m.ros_distro or 'unknown'}", f"Duration:          {seconds_text(m.duration_ns)}s",
             f"Start:             {time_point(m.starting_time_ns)}",
             f"End:               {time_point(m.starting_time_ns + m.duration_ns)}",
             f"Messages:          {m.message_count}"]
    described = sorted(f"Topic: {t.topic_metadata.name} | Type: {t.topic_metadata.type} | Count: {t.message_count} | "
                       f"Serialization Format: {t.topic_metadata.serialization_format}"
                       for t in m.topics_with_message_count)
    lines.append("Topic information: " + f"\n{pad}".join(described))
    lines += ["Service:           0", "Service information: "]
    print("\n".join(lines))
    return 0


# -- the command line -------------------------------------------------------------------------------
def parser():
    p = argparse.ArgumentParser(prog="ros2 bag")
    verbs = p.add_subparsers(dest="verb", required=True)
    rec = verbs.add_parser("record")
    rec.add_argument("-o", "--output")
    rec.add_argument("-s", "--storage", default="mcap", choices=["mcap", "sqlite3"])
    topics = rec.add_mutually_exclusive_group()
    topics.add_argument("topics_positional", default=[], metavar="[Topic ...]", nargs="*")
    topics.add_argument("--topics", default=[], metavar="Topic", nargs="+")
    rec.add_argument("--services", nargs="+")
    rec.add_argument("--topic-types", nargs="+", default=[])
    rec.add_argument("-a", "--all", action="store_true")
    rec.add_argument("--all-topics", action="store_true")
    rec.add_argument("--all-services", action="store_true")
    rec.add_argument("-e", "--regex", default="")
    rec.add_argument("--exclude-regex", default="")
    rec.add_argument("--exclude-topic-types", nargs="+", default=[])
    rec.add_argument("--exclude-topics", nargs="+", default=[])
    rec.add_argument("--exclude-services", nargs="+")
    rec.add_argument("--include-unpublished-topics", action="store_true")
    rec.add_argument("--include-hidden-topics", action="store_true")
    rec.add_argument("--no-discovery", action="store_true")
    rec.add_argument("-p", "--polling-interval", type=int, default=100)
    rec.add_argument("--ignore-leaf-topics", action="store_true")
    rec.add_argument("-f", "--serialization-format", default="cdr", choices=["cdr"])
    rec.add_argument("-b", "--max-bag-size", type=int, default=0)
    rec.add_argument("-d", "--max-bag-duration", type=int, default=0)
    rec.add_argument("--max-cache-size", type=int, default=100 * 1024 * 1024)
    rec.add_argument("--disable-keyboard-controls", action="store_true")
    rec.add_argument("--use-sim-time", action="store_true")  # graphsim's clock is simulated already
    rec.add_argument("--node-name", default="rosbag2_recorder")
    rec.add_argument("--snapshot-mode", action="store_true")
    rec.add_argument("--log-level", default="info", choices=["debug", "info", "warn", "error", "fatal"])
    rec.add_argument("--compression-mode", default="none", choices=["none", "file", "message"])
    rec.add_argument("--compression-format", default="")
    pl = verbs.add_parser("play")
    pl.add_argument("bag_path", type=bag_path)
    pl.add_argument("-s", "--storage", default="")
    pl.add_argument("-r", "--rate", type=float, default=1.0)
    pl.add_argument("-l", "--loop", action="store_true")
    pl.add_argument("--topics", nargs="+", default=[])
    pl.add_argument("-m", "--remap", nargs="+", default=[])
    pl.add_argument("--start-offset", type=float, default=0.0)
    pl.add_argument("-d", "--delay", type=float, default=0.0)
    pl.add_argument("--clock", type=float, nargs="?", const=40.0, default=None)
    pl.add_argument("--read-ahead-queue-size", type=int, default=1000)
    pl.add_argument("--disable-keyboard-controls", action="store_true")
    pl.add_argument("--node-name", default="rosbag2_player")
    pl.add_argument("--log-level", default="info", choices=["debug", "info", "warn", "error", "fatal"])
    inf = verbs.add_parser("info")
    inf.add_argument("bag_path", type=bag_path)
    inf.add_argument("-s", "--storage", default="")
    inf.add_argument("-v", "--verbose", action="store_true")
    return p


def main():
    from rclpy.utilities import remove_ros_args

    args = parser().parse_args(remove_ros_args(sys.argv)[1:][1:])  # past "bag"
    if args.verb == "play" and args.clock is not None and not 0 < args.clock < 1e9:
        return print_error(f"--clock frequency must be > 0, got {args.clock}")
    if args.verb == "info":
        return info(args)
    from graphsim.tools.bag_play import BagError

    rclpy.init()
    try:
        return record(args) if args.verb == "record" else play(args)
    except BagError as exc:  # a bag that cannot be read: one line, as ros2bag reports it
        return print_error(str(exc))
    finally:
        rclpy.try_shutdown()


sys.exit(main())
