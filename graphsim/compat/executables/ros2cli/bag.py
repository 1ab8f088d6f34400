"""`ros2 bag record`, `play` and `info`, as a program: rosbag2's verbs, with its arguments, defaults and
output, writing and reading real rosbag2 bags through rosbags (the `mcap` extra).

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


def bag_qos(profile):
    """A QoS profile as rosbags writes it in metadata.yaml (offered_qos_profiles)."""
    from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

    def span(duration):
        sec, nsec = divmod(duration.nanoseconds, 1_000_000_000)
        return QosTime(sec=sec, nsec=nsec)

    return Qos(history=QosHistory(int(profile.history)), depth=profile.depth,
               reliability=QosReliability(int(profile.reliability)), durability=QosDurability(int(profile.durability)),
               deadline=span(profile.deadline), lifespan=span(profile.lifespan),
               liveliness=QosLiveliness(int(profile.liveliness)),
               liveliness_lease_duration=span(profile.liveliness_lease_duration),
               avoid_ros_namespace_conventions=profile.avoid_ros_namespace_conventions)


class TypeDefinitions:
    """Each type's definition and RIHS01 hash, for the bag: ROS 2 Jazzy's standard types from rosbags' type
    store, others registered from graphsim's definition of them."""

    def __init__(self):
        from rosbags.typesys import Stores, get_typestore

        self.store = get_typestore(Stores.ROS2_JAZZY)

    def known(self, type_name):
        if type_name not in self.store.fielddefs:
            from rosbags.typesys import get_types_from_msg

            from graphsim.tools.mcap_export import definition

            self.store.register(get_types_from_msg(definition(get_message(type_name)), type_name))
        return self.store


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
    from rosbags.rosbag2 import StoragePlugin, Writer

    node = rclpy.create_node(args.node_name)
    log = node.get_logger()
    storage = StoragePlugin.MCAP if args.storage == "mcap" else StoragePlugin.SQLITE3
    writer = Writer(uri, version=9, storage_plugin=storage)
    writer.open()
    definitions = TypeDefinitions()
    subscribed = {}
    requested = {absolute(t) for t in args.topics} if not (args.all or args.all_topics or args.regex
                                                           or args.topic_types) else None

    def subscribe(name, type_name):
        offers = [info.qos_profile for info in node.get_publishers_info_by_topic(name)]
        connection = writer.add_connection(name, type_name, typestore=definitions.known(type_name),
                                           offered_qos_profiles=[bag_qos(q) for q in offers])

        def write(raw, connection=connection):
            writer.write(connection, node.get_clock().now().nanoseconds, raw)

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
        first_file(uri)
    return 0


def first_file(uri):
    """rosbag2 names a bag's first file NAME_0.mcap (or .db3); rosbags NAME.mcap: renamed, as rosbag2 has it."""
    meta = os.path.join(uri, "metadata.yaml")
    with open(meta) as f:
        data = yaml.safe_load(f)
    info = data["rosbag2_bagfile_information"]
    for old in list(info["relative_file_paths"]):
        stem, _, ext = old.rpartition(".")
        new = f"{stem}_0.{ext}"
        os.replace(os.path.join(uri, old), os.path.join(uri, new))
        info["relative_file_paths"] = [new if p == old else p for p in info["relative_file_paths"]]
        for entry in info.get("files", []):
            if entry.get("path") == old:
                entry["path"] = new
    with open(meta, "w") as f:
        yaml.safe_dump(data, f, sort_keys=False)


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
    try:  # rosbag2 makes its publishers before it plays: subscribers can match (and learn the type) at once
        listed = summary_of(args.bag_path)[6]
    except (OSError, KeyError, TypeError, ValueError, yaml.YAMLError) as exc:
        if not args.bag_path.endswith(".db3"):
            return print_error(f"could not read the bag {args.bag_path}: {exc}")
        listed = []  # a .db3 without its metadata.yaml: each publisher is made at its topic's first message
    offered = offered_profiles(args.bag_path)
    for topic, type_name, _, _ in sorted(listed):
        if topics is None or topic in topics:
            make_publisher(topic, type_name)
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
                    pub.publish(raw)  # the recorded CDR bytes, as rosbag2 publishes them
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


def summary_of(path):
    """(files, storage id, ros distro, start ns, duration ns, messages, [(topic, type, count, format)])."""
    if os.path.isfile(path) and path.endswith(".mcap"):
        from mcap.reader import make_reader

        with open(path, "rb") as f:
            summary = make_reader(f).get_summary()
        stats = summary.statistics if summary is not None else None
        if stats is None:
            raise ValueError(f"{path} has no summary section")
        topics = [(c.topic, summary.schemas[c.schema_id].name if c.schema_id in summary.schemas else "",
                   stats.channel_message_counts.get(c.id, 0), c.message_encoding) for c in summary.channels.values()]
        return ([os.path.basename(path)], "mcap", "", stats.message_start_time,
                stats.message_end_time - stats.message_start_time, stats.message_count, topics)
    folder = os.path.dirname(path) if os.path.isfile(path) else path
    with open(os.path.join(folder, "metadata.yaml")) as f:
        info = yaml.safe_load(f)["rosbag2_bagfile_information"]
    topics = [(e["topic_metadata"]["name"], e["topic_metadata"]["type"], e["message_count"],
               e["topic_metadata"]["serialization_format"]) for e in info.get("topics_with_message_count", [])]
    count = info.get("message_count", 0)
    start = info["starting_time"]["nanoseconds_since_epoch"] if count else 0
    return (info.get("relative_file_paths", []), info.get("storage_identifier", ""), info.get("ros_distro", ""),
            start, info["duration"]["nanoseconds"] if count else 0, count, topics)


def info(args):
    try:
        files, storage, distro, start, duration, count, topics = summary_of(args.bag_path)
    except (OSError, KeyError, TypeError, ValueError, yaml.YAMLError) as exc:
        return print_error(f"could not read the bag {args.bag_path}: {exc}")
    folder = args.bag_path if os.path.isdir(args.bag_path) else None
    size = (sum(os.path.getsize(os.path.join(folder, n)) for n in os.listdir(folder)
                if os.path.isfile(os.path.join(folder, n))) if folder else os.path.getsize(args.bag_path))
    pad = " " * 19
    lines = ["", f"Files:             {f'{chr(10)}{pad}'.join(files)}", f"Bag size:          {file_size(size)}",
             f"Storage id:        {storage}", f"ROS Distro:        {distro or 'unknown'}",
             f"Duration:          {seconds_text(duration)}s", f"Start:             {time_point(start)}",
             f"End:               {time_point(start + duration)}", f"Messages:          {count}"]
    described = [f"Topic: {name} | Type: {type_name} | Count: {n} | Serialization Format: {fmt}"
                 for name, type_name, n, fmt in sorted(topics)]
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
