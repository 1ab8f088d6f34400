"""Layer 2: real CDR bytes for graphsim's messages, through rosbags' encoder (the `cdr` extra).

rclpy.serialization and raw=True subscriptions use it. graphsim's types are registered with rosbags from
their field specs the first time they are encoded. Message.serialized_size() computes the same length
without encoding (the link model's bandwidth needs it on every send); the tests hold the two equal.
"""

from __future__ import annotations

from typing import Any

from graphsim.errors import GraphsimError, RclError
from graphsim.msgs import _ARRAY, _SEQ, Message, lookup_type

_STORE: Any = None
_REGISTERED: set[str] = set()
_KEYS: dict[str, str] = {}  # graphsim's type name -> rosbags' name for it, where they differ
_NAMES: dict[str, str] = {}  # and back


def _store() -> Any:
    global _STORE
    if _STORE is None:
        try:
            from rosbags.typesys import Stores, get_typestore
        except ImportError:
            raise GraphsimError("serialising messages needs rosbags' CDR encoder: pip install 'graphsim[cdr]'"
                                ) from None
        _STORE = get_typestore(Stores.EMPTY)
    return _STORE


def _msg_field(ros: str) -> str:
    """graphsim's spelling of a field type in .msg syntax (sequence<T, N> -> T[<=N], pkg/msg/T stays)."""
    seq = _SEQ.match(ros)
    if seq:
        bound = ros[len("sequence<"):-1].partition(",")[2].strip()
        return f"{seq.group(1)}[<={bound}]" if bound else f"{seq.group(1)}[]"
    return ros.partition("<=")[0]  # a bounded string's bytes are a string's


def _nested(ros: str) -> str | None:
    seq = _SEQ.match(ros)
    arr = _ARRAY.match(ros)
    inner = seq.group(1) if seq else arr.group(1) if arr else ros
    return inner if "/" in inner else None


def _key(type_name: str) -> str:
    """rosbags' name for a registered type: it files a service's types under a msg folder of their own
    ('pkg/srv/AddTwoInts_Request' is 'pkg/srv/msg/AddTwoInts_Request' there)."""
    return _KEYS.get(type_name, type_name)


def _type_of(key: str) -> str:
    return _NAMES.get(key, key)


def _register(cls: type[Message]) -> None:
    if cls._type in _REGISTERED:
        return
    from rosbags.typesys import get_types_from_msg

    for ros in cls._fields_and_field_types.values():
        inner = _nested(ros)
        if inner is not None:
            _register(lookup_type(inner if inner.count("/") == 2 else inner.replace("/", "/msg/", 1)))
    text = "\n".join(f"{_msg_field(ros)} {name}" for name, ros in cls._fields_and_field_types.items())
    types = get_types_from_msg(text, cls._type)
    (key,) = types
    if key != cls._type:
        _KEYS[cls._type], _NAMES[key] = key, cls._type
    _store().register(types)
    _REGISTERED.add(cls._type)


def _to_rosbags(value: Any, ros: str) -> Any:
    if isinstance(value, Message):
        fields = value._fields_and_field_types
        return _store().types[_key(value._type)](**{f: _to_rosbags(getattr(value, f), t) for f, t in fields.items()})
    if ros == "byte":
        return value[0] - 256 if value[0] > 127 else value[0]  # rosbags holds a byte as int8
    seq = _SEQ.match(ros) or _ARRAY.match(ros)
    if seq:
        inner = seq.group(1)
        if inner in _DTYPES or inner in ("byte", "char", "bool"):  # rosbags holds these as numpy arrays
            import numpy

            if inner == "byte":
                return numpy.frombuffer(b"".join(value), dtype="int8").copy()
            return numpy.array(list(value), dtype=_DTYPES.get(inner, "bool" if inner == "bool" else "uint8"))
        return [_to_rosbags(v, inner) for v in value]
    return value


def _from_rosbags(value: Any, ros: str) -> Any:
    if hasattr(value, "__msgtype__"):
        cls = lookup_type(_type_of(value.__msgtype__))
        return cls(**{f: _from_rosbags(getattr(value, f), t) for f, t in cls._fields_and_field_types.items()})
    if ros == "byte":
        return bytes([value & 0xFF])  # rosbags reads a byte as int8
    seq = _SEQ.match(ros)
    arr = _ARRAY.match(ros)
    if seq or arr:
        inner = (seq or arr).group(1)  # type: ignore[union-attr]
        items = value.tolist() if hasattr(value, "tolist") else list(value)
        if arr and arr.group(2) and inner in _DTYPES:
            return value  # a fixed-size numeric array: numpy already
        if inner == "byte":
            return [bytes([v & 0xFF]) for v in items]
        return [_from_rosbags(v, inner) for v in items] if "/" in inner else items
    return value.item() if hasattr(value, "item") else value


_DTYPES = {"int8": "int8", "uint8": "uint8", "int16": "int16", "uint16": "uint16", "int32": "int32",
           "uint32": "uint32", "int64": "int64", "uint64": "uint64", "float32": "float32", "float64": "float64"}


def serialize(msg: Message) -> bytes:
    """The message as CDR bytes (little-endian, with the 4-byte encapsulation header), as rmw sends it."""
    if not isinstance(msg, Message):
        raise GraphsimError(f"serialize needs a message, got {type(msg).__name__} {msg!r}")
    _register(type(msg))
    return bytes(_store().serialize_cdr(_to_rosbags(msg, ""), _key(msg._type)))


def deserialize(data: bytes | bytearray | memoryview, msg_type: type[Message]) -> Message:
    """A message of `msg_type` from CDR bytes; malformed bytes raise RclError (rclpy's RCLError)."""
    if not isinstance(data, (bytes, bytearray, memoryview)):
        raise GraphsimError(f"deserialize needs bytes, got {type(data).__name__}")
    _register(msg_type)
    try:
        decoded = _store().deserialize_cdr(bytes(data), _key(msg_type._type))
    except Exception as exc:
        raise RclError(f"Failed to deserialize ROS message: these {len(data)} bytes are not a CDR "
                       f"{msg_type._type} ({exc})") from None
    result: Message = _from_rosbags(decoded, "")
    return result
