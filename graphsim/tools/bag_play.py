"""Layer 7: `graphsim bag-play BAG "prog.py args" ...`: a recorded bag into a simulated graph of your programs.

The bag (an MCAP file, or a rosbag2 folder or .db3 through rosbags; the `mcap` extra) is read as a stream:
each message is published, at its recorded time (relative to the bag's first message, divided by `rate`),
by a node `/rosbag2_player` as `ros2 bag play` would, into a launch of the given programs. So real data
meets simulated nodes: ask what if this subscriber were twice as slow, or its queue half as deep, and sweep
it. Types must be known to graphsim (its interface packages, or ones your programs define); a topic of an
unknown type is skipped with one line saying so. Memory stays flat: one message is read ahead.
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

from graphsim.errors import GraphsimError


class BagError(GraphsimError, ValueError):
    pass


def _type_name(name: str) -> str:
    return name if name.count("/") == 2 else name.replace("/", "/msg/", 1)


def read_bag(path: str | Path) -> Iterator[tuple[int, str, str, bytes]]:
    """(log time ns, topic, type name, CDR bytes) of every message, in log-time order."""
    text = str(path)
    if not os.path.exists(text):
        raise BagError(f"bag {text} not found")
    if text.endswith(".mcap") and os.path.isfile(text):
        try:
            from mcap.reader import make_reader
        except ImportError:
            raise BagError("reading MCAP needs mcap: pip install 'graphsim[mcap]'") from None
        with open(text, "rb") as f:
            try:
                reader = make_reader(f)
                for schema, channel, message in reader.iter_messages(log_time_order=True):
                    if channel.message_encoding != "cdr" or schema is None or schema.encoding != "ros2msg":
                        continue  # graphsim's own JSON channels, or another encoding
                    yield message.log_time, channel.topic, _type_name(schema.name), message.data
            except Exception as exc:
                if isinstance(exc, GraphsimError):
                    raise
                raise BagError(f"bag {text} is not a readable MCAP file: {exc}") from None
        return
    try:
        from rosbags.rosbag2 import Reader
    except ImportError:
        raise BagError("reading rosbag2 needs rosbags: pip install 'graphsim[mcap]'") from None
    folder = Path(text).parent if text.endswith(".db3") else Path(text)
    try:
        with Reader(folder) as bag_reader:
            for connection, t, raw in bag_reader.messages():
                yield t, connection.topic, _type_name(connection.msgtype), bytes(raw)
    except Exception as exc:
        if isinstance(exc, GraphsimError):
            raise
        raise BagError(f"bag {text} is not a readable rosbag2: {exc}") from None


def bag_play(bag: str | Path, commands: Sequence[str], *, rate: float = 1.0, start: float = 0.0,
             **options: Any) -> Any:
    """Launch `commands` (graphsim.compat.launcher.launch's options) with the bag played into them from
    simulated time `start`; the LaunchResult, with `played` (messages per topic) and `skipped` topics."""
    from graphsim.compat.launcher import ProcessSpec, compile_program, launch_processes, parse_command
    from graphsim.msgs import lookup_type
    from graphsim.msgs.cdr import deserialize

    if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not 0 < rate < 1e9:
        raise BagError(f"rate must be a number > 0 (1 plays in real proportion), got {rate!r}")
    if not commands:
        raise BagError("bag-play needs programs to play into: \"prog.py args\" ...")
    messages = read_bag(bag)
    first = next(messages, None)
    if first is None:
        raise BagError(f"bag {bag} has no ROS 2 messages")
    played: dict[str, int] = {}
    skipped: dict[str, str] = {}
    t0 = first[0]

    def on_world(world: Any) -> None:
        from graphsim.logs import LoggingSeverity

        node = world.create_node("rosbag2_player")
        publishers: dict[str, Any] = {}
        state: dict[str, Any] = {"next": first}

        def publish(_: object) -> None:
            item = state["next"]
            assert item is not None
            _, topic, type_name, raw = item
            if topic not in skipped:
                pub = publishers.get(topic)
                if pub is None:
                    try:
                        msg_type = lookup_type(type_name)
                    except GraphsimError:
                        skipped[topic] = type_name
                        world.log(LoggingSeverity.WARN, "rosbag2_player",
                                  f"skipping {topic}: graphsim does not know the type {type_name}")
                        msg_type = None
                    if msg_type is not None:
                        pub = publishers[topic] = node.create_publisher(msg_type, topic, 10)
                if pub is not None:
                    pub.publish(deserialize(raw, pub.msg_type))
                    played[topic] = played.get(topic, 0) + 1
            state["next"] = next(messages, None)
            schedule()

        def schedule() -> None:
            item = state["next"]
            if item is not None:
                at = round(start * 1e9) + round((item[0] - t0) / rate)
                world.kernel.call_at(max(at, world.now_ns), publish)

        schedule()

    cwd = os.getcwd()
    specs = []
    for command in commands:
        path, words = parse_command(command, cwd)
        specs.append(ProcessSpec(command, path, [path, *words[1:]], compile_program(path)[0], os.path.basename(path),
                                 folder=os.path.dirname(path)))
    result = launch_processes(specs, on_world=on_world, **options)
    result.played = played  # type: ignore[attr-defined]
    result.skipped = skipped  # type: ignore[attr-defined]
    return result
