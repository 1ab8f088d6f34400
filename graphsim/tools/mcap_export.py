"""Layer 7: a run as an MCAP file (the `mcap` extra), to open in Foxglove.

Every topic a run published on becomes a `ros2msg` channel of CDR messages (encoded by rosbags, as
rclpy.serialization does) at their simulated publish times; graphsim's own JSON channels carry what ROS
does not record: `/graphsim/drops` (every drop with its reason), `/graphsim/queue_depths` (each reader
history's occupancy as it changes), `/graphsim/callbacks` (each callback's span) and `/graphsim/goals`
(goal transitions); a metadata record `graphsim` holds the scenario or programs, parameters, seed and
trace digest. The trace must have been recorded with messages (`trace_messages`, which `--mcap` turns on).

Open it in Foxglove: File > Open local file (or drag the .mcap in); the topics are under their ROS names,
time is simulated time from 0 (the log time of each message).
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from graphsim.errors import GraphsimError
from graphsim.msgs import _ARRAY, _SEQ, Message, lookup_type
from graphsim.observe.series import Holdings
from graphsim.observe.trace import events_of

GRAPHSIM_CHANNELS = ("/graphsim/drops", "/graphsim/queue_depths", "/graphsim/callbacks", "/graphsim/goals")


class McapError(GraphsimError, ValueError):
    pass


def _nested_type(ros: str) -> str | None:
    seq, arr = _SEQ.match(ros), _ARRAY.match(ros)
    inner = seq.group(1) if seq else arr.group(1) if arr else ros
    if "/" not in inner:
        return None
    return inner if inner.count("/") == 2 else inner.replace("/", "/msg/", 1)


def _ros2msg_field(ros: str) -> str:
    """A field's type as a .msg file writes it (pkg/Type, T[], T[<=N], T[N])."""
    seq = _SEQ.match(ros)
    if seq:
        inner = seq.group(1)
        bound = ros[len("sequence<"):-1].partition(",")[2].strip()
        text = f"{inner}[<={bound}]" if bound else f"{inner}[]"
    else:
        text = ros
    return text.replace("/msg/", "/")


def definition(cls: type[Message]) -> str:
    """The ros2msg schema text of a type: its fields, then each type it uses after a `MSG:` separator."""
    def body(c: type[Message]) -> str:
        return "\n".join(f"{_ros2msg_field(ros)} {name}" for name, ros in c._fields_and_field_types.items())

    parts = [body(cls)]
    seen: list[str] = []
    todo = [cls]
    while todo:
        current = todo.pop(0)
        for ros in current._fields_and_field_types.values():
            nested = _nested_type(ros)
            if nested is not None and nested not in seen:
                seen.append(nested)
                sub = lookup_type(nested)
                todo.append(sub)
                parts.append("=" * 80 + f"\nMSG: {nested.replace('/msg/', '/')}\n" + body(sub))
    return "\n".join(parts) + "\n"


def from_plain(cls: type[Message], plain: Any) -> Message:
    """A message rebuilt from the JSON form a trace holds (graphsim.msgs.to_plain)."""
    values: dict[str, Any] = {}
    for name, ros in cls._fields_and_field_types.items():
        if name not in plain:
            continue
        value = plain[name]
        nested = _nested_type(ros)
        if nested is not None:
            sub = lookup_type(nested)
            value = [from_plain(sub, v) for v in value] if isinstance(value, list) else from_plain(sub, value)
        elif ros == "byte" and isinstance(value, int):
            value = bytes([value])
        elif ros in ("float32", "float64") and isinstance(value, str):
            value = float(value)  # NaN and infinity are strings in JSON
        values[name] = value
    return cls(**values)


def write_mcap(path: str | Path, source: Any, header: dict[str, Any]) -> dict[str, int]:
    """The trace `source` (with messages) as MCAP at `path`; the number of messages per channel."""
    try:
        from mcap.writer import Writer
    except ImportError:
        raise McapError("MCAP export needs mcap: pip install 'graphsim[mcap]'") from None
    from graphsim.msgs.cdr import serialize

    text = str(path)
    if not text.endswith(".mcap"):
        raise McapError(f"--mcap {text}: name a .mcap file")
    counts: dict[str, int] = {}
    with open(text, "wb") as f:
        writer = Writer(f)
        writer.start(profile="ros2", library="graphsim")
        json_schema = writer.register_schema(name="graphsim/event", encoding="jsonschema",
                                             data=json.dumps({"type": "object"}).encode())
        own = {name: writer.register_channel(topic=name, message_encoding="json", schema_id=json_schema)
               for name in GRAPHSIM_CHANNELS}
        types: dict[str, str] = {}  # topic -> type, from the publishers' create events
        channels: dict[str, int] = {}
        seq = 0
        holdings = Holdings()
        started: dict[tuple[str, str], list[int]] = {}

        def emit(channel: int, name: str, t: int, data: bytes) -> None:
            nonlocal seq
            writer.add_message(channel_id=channel, log_time=t, publish_time=t, data=data, sequence=seq)
            seq += 1
            counts[name] = counts.get(name, 0) + 1

        def own_event(name: str, t: int, payload: dict[str, Any]) -> None:
            emit(own[name], name, t, json.dumps(payload, sort_keys=True).encode())

        for e in events_of(source):
            kind, t = e.get("kind"), e["t"]
            entity = str(e.get("entity", ""))
            if kind == "create" and e.get("what") == "publisher" and entity.startswith("pub:"):
                types.setdefault(entity[4:], str(e.get("type")))
            elif kind == "publish" and entity.startswith("pub:") and "msg" in e:
                topic = entity[4:]
                type_name = types.get(topic)
                if type_name is None:
                    continue
                if topic not in channels:
                    cls = lookup_type(type_name)
                    schema = writer.register_schema(name=type_name.replace("/msg/", "/"), encoding="ros2msg",
                                                    data=definition(cls).encode())
                    channels[topic] = writer.register_channel(topic=topic, message_encoding="cdr",
                                                              schema_id=schema)
                emit(channels[topic], topic, t, serialize(from_plain(lookup_type(type_name), e["msg"])))
            elif kind == "drop":
                own_event("/graphsim/drops", t, {k: e[k] for k in ("node", "entity", "reason", "pub", "n") if k in e})
            elif kind == "callback_start":
                started.setdefault((e["node"], entity), []).append(t)
            elif kind == "callback_end":
                begun = started.get((e["node"], entity))
                if begun:
                    start = begun.pop(0)
                    own_event("/graphsim/callbacks", t, {"node": e["node"], "entity": entity, "start_ns": start,
                                                         "duration_s": (t - start) / 1e9})
            elif kind == "goal":
                own_event("/graphsim/goals", t, {"node": e["node"], "action": entity, "goal": e.get("goal"),
                                                 "from": e.get("from"), "to": e.get("to"), "event": e.get("event")})
            changed = holdings.feed(e)
            if changed is not None:
                own_event("/graphsim/queue_depths", t, {"node": e["node"], "entity": entity, "held": changed[1]})
        writer.add_metadata("graphsim", {k: json.dumps(v, sort_keys=True) if not isinstance(v, str) else v
                                         for k, v in header.items()})
        writer.finish()
    return counts


def topics_of(path: str | Path) -> Iterable[str]:
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    return sorted(c.topic for c in summary.channels.values()) if summary else []
