"""rosbag2_py: rosbag2's Python API over rosbags (the `mcap` extra), for the tutorials "Recording a bag from a
node" and "Reading from a bag file" and for graphsim's `ros2 bag` verbs, which are built on it as ros2bag is.

SequentialWriter writes a real rosbag2 bag folder (metadata.yaml, and NAME_0.mcap or NAME_0.db3) at the
times given (a node's clock: simulated ROS time from 0); it is closed by close(), or, as rosbag2's writer is
when its process ends, at the end of the program that opened it. SequentialReader streams a bag folder or an
.mcap file in time order (one message read ahead): has_next(), read_next() -> (topic, CDR bytes, time ns),
set_filter(StorageFilter(topics=[...])), seek(time ns), get_all_topics_and_types(), get_metadata().
Info().read_metadata(uri, storage_id) is what `ros2 bag info` prints. Types are defined for the bag (their
definitions and RIHS01 hashes) from rosbags' ROS 2 Jazzy store, or from graphsim's definition of the type.
"""

from __future__ import annotations

import datetime
import os
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

STORAGE_IDS = ("mcap", "sqlite3")
_EPOCH = datetime.datetime.fromtimestamp(0, datetime.UTC)


def get_default_storage_id() -> str:
    return "mcap"  # Jazzy's default


def get_registered_writers() -> set[str]:
    return set(STORAGE_IDS)


def get_registered_readers() -> set[str]:
    return set(STORAGE_IDS)


def _rosbags() -> Any:
    try:
        import rosbags.rosbag2
    except ImportError:
        raise RuntimeError("rosbag2_py in graphsim needs rosbags: pip install 'graphsim[mcap]'") from None
    return rosbags.rosbag2


@dataclass
class StorageOptions:
    uri: str = ""
    storage_id: str = ""
    max_bagfile_size: int = 0
    max_bagfile_duration: int = 0
    max_cache_size: int = 0
    storage_preset_profile: str = ""
    storage_config_uri: str = ""
    snapshot_mode: bool = False
    custom_data: dict[str, str] = field(default_factory=dict)


@dataclass
class ConverterOptions:
    input_serialization_format: str = ""
    output_serialization_format: str = ""


@dataclass
class TopicMetadata:
    id: int = 0
    name: str = ""
    type: str = ""
    serialization_format: str = "cdr"
    offered_qos_profiles: Any = field(default_factory=list)  # rclpy QoSProfiles
    type_description_hash: str = ""


@dataclass
class TopicInformation:
    topic_metadata: TopicMetadata
    message_count: int = 0


@dataclass
class StorageFilter:
    topics: list[str] = field(default_factory=list)
    topics_regex: str = ""
    topics_regex_to_exclude: str = ""
    services_events: list[str] = field(default_factory=list)


@dataclass
class BagMetadata:
    version: int = 9
    bag_size: int = 0
    storage_identifier: str = ""
    relative_file_paths: list[str] = field(default_factory=list)
    starting_time: datetime.datetime = field(default_factory=lambda: _EPOCH)
    duration: datetime.timedelta = datetime.timedelta(0)
    message_count: int = 0
    topics_with_message_count: list[TopicInformation] = field(default_factory=list)
    ros_distro: str = ""
    starting_time_ns: int = 0  # graphsim's: the same instants in integer nanoseconds
    duration_ns: int = 0


# -- types --------------------------------------------------------------------------------------------
class _Definitions:
    """Each type's definition and RIHS01 hash: ROS 2 Jazzy's standard types from rosbags' type store, others
    registered from graphsim's definition of them."""

    def __init__(self) -> None:
        from rosbags.typesys import Stores, get_typestore

        self.store = get_typestore(Stores.ROS2_JAZZY)

    def known(self, type_name: str) -> Any:
        if type_name not in self.store.fielddefs:
            from rosbags.typesys import get_types_from_msg

            from graphsim.msgs import lookup_type
            from graphsim.tools.mcap_export import definition

            self.store.register(get_types_from_msg(definition(lookup_type(type_name)), type_name))
        return self.store


def _bag_qos(profile: Any) -> Any:
    """An rclpy QoS profile as rosbags writes it in metadata.yaml."""
    from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

    def span(duration: Any) -> Any:
        sec, nsec = divmod(duration.nanoseconds, 1_000_000_000)
        return QosTime(sec=sec, nsec=nsec)

    return Qos(history=QosHistory(int(profile.history)), depth=profile.depth,
               reliability=QosReliability(int(profile.reliability)), durability=QosDurability(int(profile.durability)),
               deadline=span(profile.deadline), lifespan=span(profile.lifespan),
               liveliness=QosLiveliness(int(profile.liveliness)),
               liveliness_lease_duration=span(profile.liveliness_lease_duration),
               avoid_ros_namespace_conventions=profile.avoid_ros_namespace_conventions)


# -- writing ------------------------------------------------------------------------------------------
class SequentialWriter:
    def __init__(self) -> None:
        self._writer: Any = None
        self._uri = ""
        self._connections: dict[str, Any] = {}
        self._definitions: _Definitions | None = None

    def open(self, storage_options: StorageOptions, converter_options: ConverterOptions | None = None) -> None:
        bag = _rosbags()
        if self._writer is not None:
            raise RuntimeError("the writer is open already; close() it first")
        storage = storage_options.storage_id or get_default_storage_id()
        if storage not in STORAGE_IDS:
            raise RuntimeError(f"No storage id '{storage}' found; graphsim writes {' or '.join(STORAGE_IDS)}")
        if storage_options.max_bagfile_size or storage_options.max_bagfile_duration:
            raise RuntimeError("graphsim's rosbag2 writes one file: splitting (max_bagfile_size, "
                               "max_bagfile_duration) is not simulated")
        uri = storage_options.uri
        if not uri:
            raise RuntimeError("StorageOptions.uri is empty: name the bag's folder")
        if os.path.exists(uri):
            raise RuntimeError(f"Bag directory already exists ({uri}), can't overwrite existing bag")
        plugin = bag.StoragePlugin.MCAP if storage == "mcap" else bag.StoragePlugin.SQLITE3
        writer = bag.Writer(uri, version=9, storage_plugin=plugin)
        for key, value in storage_options.custom_data.items():
            writer.set_custom_data(str(key), str(value))
        writer.open()
        self._writer, self._uri, self._connections = writer, uri, {}
        self._definitions = _Definitions()
        _close_at_program_end(self)

    def create_topic(self, topic_metadata: TopicMetadata) -> None:
        writer = self._open()
        name = topic_metadata.name
        if name in self._connections:
            return  # rosbag2 keeps the first
        if topic_metadata.serialization_format not in ("cdr", ""):
            raise RuntimeError(f"topic {name}: serialization format {topic_metadata.serialization_format!r}; "
                               "graphsim writes cdr")
        profiles = topic_metadata.offered_qos_profiles
        offered = [_bag_qos(p) for p in profiles] if isinstance(profiles, (list, tuple)) else []
        assert self._definitions is not None
        self._connections[name] = writer.add_connection(
            name, topic_metadata.type, typestore=self._definitions.known(topic_metadata.type),
            offered_qos_profiles=offered)

    def remove_topic(self, topic_metadata: TopicMetadata) -> None:
        self._connections.pop(topic_metadata.name, None)

    def write(self, topic_name: str, message: bytes, time_stamp: int) -> None:
        writer = self._open()
        connection = self._connections.get(topic_name)
        if connection is None:
            raise RuntimeError(f"Failed to write on topic '{topic_name}'. Call create_topic() before first write.")
        if isinstance(time_stamp, bool) or not isinstance(time_stamp, int) or time_stamp < 0:
            raise TypeError(f"time_stamp is nanoseconds, an int >= 0; got {time_stamp!r}")
        writer.write(connection, time_stamp, bytes(message))

    def close(self) -> None:
        """Write metadata.yaml; the bag's first file is NAME_0.mcap (or .db3), as rosbag2 names it."""
        writer, self._writer = self._writer, None
        if writer is None:
            return
        writer.close()
        _first_file_named_as_rosbag2(self._uri)

    def _open(self) -> Any:
        if self._writer is None:
            raise RuntimeError("the writer is not open: call open(storage_options, converter_options) first")
        return self._writer


def _close_at_program_end(writer: SequentialWriter) -> None:
    try:
        from graphsim.compat.program import current_program

        current_program().at_exit.append(writer.close)
    except Exception:  # outside a program (a script using graphsim directly): its own close() it is
        pass


def _first_file_named_as_rosbag2(uri: str) -> None:
    import yaml

    meta = os.path.join(uri, "metadata.yaml")
    with open(meta, encoding="utf-8") as f:
        data = yaml.safe_load(f)
    info = data["rosbag2_bagfile_information"]
    renamed = {}
    for old in info["relative_file_paths"]:
        stem, _, ext = old.rpartition(".")
        renamed[old] = f"{stem}_0.{ext}"
        os.replace(os.path.join(uri, old), os.path.join(uri, renamed[old]))
    info["relative_file_paths"] = [renamed.get(p, p) for p in info["relative_file_paths"]]
    for entry in info.get("files", []):
        entry["path"] = renamed.get(entry.get("path"), entry.get("path"))
    with open(meta, "w", encoding="utf-8") as f:
        yaml.safe_dump(data, f, sort_keys=False)


# -- reading ------------------------------------------------------------------------------------------
class SequentialReader:
    def __init__(self) -> None:
        self._uri: str | None = None
        self._messages: Iterator[tuple[int, str, str, bytes]] = iter(())
        self._next: tuple[int, str, str, bytes] | None = None
        self._topics: set[str] | None = None

    def open(self, storage_options: StorageOptions, converter_options: ConverterOptions | None = None) -> None:
        _rosbags()
        uri = storage_options.uri
        if not os.path.exists(uri):
            raise RuntimeError(f"No storage could be initialized from the inputs: bag {uri!r} not found")
        self._metadata = Info().read_metadata(uri, storage_options.storage_id)
        self._uri = uri
        self._restart()

    def _restart(self, start: int | None = None) -> None:
        from graphsim.tools.bag_play import read_bag

        assert self._uri is not None
        self._messages = read_bag(self._uri)
        self._next = None
        self._advance(start)

    def _advance(self, start: int | None = None) -> None:
        for item in self._messages:
            if (self._topics is None or item[1] in self._topics) and (start is None or item[0] >= start):
                self._next = item
                return
        self._next = None

    def has_next(self) -> bool:
        self._is_open()
        return self._next is not None

    def read_next(self) -> tuple[str, bytes, int]:
        self._is_open()
        item = self._next
        if item is None:
            raise RuntimeError("Bag reader has no more messages: check has_next() first")
        self._advance()
        return item[1], item[3], item[0]

    def set_filter(self, storage_filter: StorageFilter) -> None:
        self._is_open()
        self._topics = set(storage_filter.topics) if storage_filter.topics else None
        self._restart(self._next[0] if self._next is not None else None)

    def reset_filter(self) -> None:
        self.set_filter(StorageFilter())

    def seek(self, timestamp: int) -> None:
        self._is_open()
        self._restart(timestamp)

    def get_all_topics_and_types(self) -> list[TopicMetadata]:
        self._is_open()
        return [info.topic_metadata for info in self._metadata.topics_with_message_count]

    def get_metadata(self) -> BagMetadata:
        self._is_open()
        return self._metadata

    def close(self) -> None:
        self._uri, self._next, self._messages = None, None, iter(())

    def _is_open(self) -> None:
        if self._uri is None:
            raise RuntimeError("the reader is not open: call open(storage_options, converter_options) first")


class Info:
    def read_metadata(self, uri: str, storage_id: str = "") -> BagMetadata:
        """A bag folder's metadata.yaml, or an .mcap file's summary; ValueError if it cannot be read."""
        try:
            if os.path.isfile(uri) and uri.endswith(".mcap"):
                return _mcap_metadata(uri)
            return _folder_metadata(uri)
        except (OSError, KeyError, TypeError, AttributeError, IndexError) as exc:
            raise ValueError(f"could not read the bag {uri}: {exc}") from None


def _metadata(files: Sequence[str], size: int, storage: str, distro: str, start: int, duration: int, count: int,
              topics: list[TopicInformation]) -> BagMetadata:
    return BagMetadata(bag_size=size, storage_identifier=storage, relative_file_paths=list(files),
                       starting_time=_EPOCH + datetime.timedelta(microseconds=start // 1000),
                       duration=datetime.timedelta(microseconds=duration // 1000), message_count=count,
                       topics_with_message_count=topics, ros_distro=distro, starting_time_ns=start,
                       duration_ns=duration)


def _mcap_metadata(path: str) -> BagMetadata:
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        try:
            summary = make_reader(f).get_summary()
        except Exception as exc:  # the mcap library's own errors, for a file that is not MCAP
            raise ValueError(f"not a readable MCAP file ({exc})") from None
    stats = summary.statistics if summary is not None else None
    if summary is None or stats is None:
        raise ValueError("the MCAP file has no summary section")
    topics = [TopicInformation(TopicMetadata(name=c.topic, type=_type_name(summary.schemas[c.schema_id].name)
                                             if c.schema_id in summary.schemas else "",
                                             serialization_format=c.message_encoding),
                               stats.channel_message_counts.get(c.id, 0)) for c in summary.channels.values()]
    start = stats.message_start_time if stats.message_count else 0
    return _metadata([os.path.basename(path)], os.path.getsize(path), "mcap", "", start,
                     stats.message_end_time - start if stats.message_count else 0, stats.message_count, topics)


def _type_name(name: str) -> str:
    return name if name.count("/") == 2 else name.replace("/", "/msg/", 1)


def _folder_metadata(uri: str) -> BagMetadata:
    import yaml

    folder = os.path.dirname(uri) if os.path.isfile(uri) else uri
    try:
        with open(os.path.join(folder, "metadata.yaml"), encoding="utf-8") as f:
            info = yaml.safe_load(f)["rosbag2_bagfile_information"]
    except yaml.YAMLError as exc:
        raise TypeError(f"metadata.yaml is not YAML ({exc})") from None
    topics = [TopicInformation(TopicMetadata(name=e["topic_metadata"]["name"], type=e["topic_metadata"]["type"],
                                             serialization_format=e["topic_metadata"]["serialization_format"],
                                             type_description_hash=e["topic_metadata"].get("type_description_hash",
                                                                                            "")),
                               e["message_count"]) for e in info.get("topics_with_message_count") or []]
    count = info.get("message_count", 0)
    size = sum(os.path.getsize(os.path.join(folder, n)) for n in os.listdir(folder)
               if os.path.isfile(os.path.join(folder, n)))
    return _metadata(info.get("relative_file_paths") or [], size, info.get("storage_identifier", ""),
                     info.get("ros_distro") or "", info["starting_time"]["nanoseconds_since_epoch"] if count else 0,
                     info["duration"]["nanoseconds"] if count else 0, count, topics)


from graphsim.compat.rosbag2_py import _storage  # noqa: E402, F401  (rosbag2_py._storage, as rosbag2_py has it)

__all__ = ["BagMetadata", "ConverterOptions", "Info", "SequentialReader", "SequentialWriter", "StorageFilter",
           "StorageOptions", "TopicInformation", "TopicMetadata", "get_default_storage_id", "get_registered_readers",
           "get_registered_writers"]
