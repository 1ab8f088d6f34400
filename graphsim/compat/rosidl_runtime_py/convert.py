"""rosidl_runtime_py.convert: a message as an OrderedDict, YAML or one CSV line (rosidl's rules for
truncation and abbreviation; numbers come out as plain Python numbers)."""

from __future__ import annotations

import sys
from collections import OrderedDict
from typing import Any

from graphsim.msgs import Message, field_types, idl_spelling

_ELLIPSIS = "..."


def _is_sequence(value: Any) -> bool:
    return isinstance(value, (list, tuple)) or (hasattr(value, "tolist") and hasattr(value, "__len__"))


def _abbreviated(value: Any, ros_type: str) -> str:
    """What no_arr shows instead of the items: the element type and how many (fixed arrays as T[N])."""
    spelled = idl_spelling(ros_type)
    if spelled.startswith("sequence<"):
        element = spelled[len("sequence<"):-1].split(",")[0]
        return f"<sequence type: {element}, length: {len(value)}>"
    element = spelled.rsplit("[", 1)[0]
    return f"<array type: {element}[{len(value)}]>"


def _convert(value: Any, ros_type: str, truncate_length: int | None, no_arr: bool, no_str: bool) -> Any:
    if isinstance(value, Message):
        return message_to_ordereddict(value, truncate_length=truncate_length, no_arr=no_arr, no_str=no_str)
    if isinstance(value, bytes):  # a byte (or bytes) shows as characters, as rosidl shows it
        text = "".join(chr(c) for c in value)
        if truncate_length is not None and len(value) > truncate_length:
            return text[:truncate_length] + _ELLIPSIS
        return text
    if isinstance(value, str):
        if no_str:
            return f"<string length: <{len(value)}>>"
        if truncate_length is not None and len(value) > truncate_length:
            return value[:truncate_length] + _ELLIPSIS
        return value
    if _is_sequence(value):
        items = value.tolist() if hasattr(value, "tolist") else list(value)
        if no_arr and items:
            return _abbreviated(items, ros_type)
        cut = truncate_length is not None and len(items) > truncate_length
        converted = [_convert(v, ros_type, truncate_length, no_arr, no_str) for v in
                     (items[:truncate_length] if cut else items)]
        if cut:
            converted.append(_ELLIPSIS)
        return tuple(converted) if isinstance(value, tuple) else converted
    if hasattr(value, "item"):  # a numpy scalar
        return value.item()
    return value


def message_to_ordereddict(msg: Any, *, truncate_length: int | None = None, no_arr: bool = False,
                           no_str: bool = False) -> OrderedDict[str, Any]:
    """Field name -> value, nested messages as OrderedDicts and arrays as lists, in the message's order."""
    if not isinstance(msg, Message):
        raise TypeError(f"message_to_ordereddict() needs a message, got {type(msg).__name__}")
    out: OrderedDict[str, Any] = OrderedDict()
    for name, ros_type in field_types(type(msg)).items():
        out[name] = _convert(getattr(msg, name), ros_type, truncate_length, no_arr, no_str)
    return out


def message_to_yaml(msg: Any, *, truncate_length: int | None = None, no_arr: bool = False, no_str: bool = False,
                    flow_style: bool = False) -> str:
    """The message as YAML, fields in their order (what `ros2 topic echo` prints)."""
    import yaml

    dumper: Any = type("_OrderedDumper", (yaml.SafeDumper,), {})  # the safe dumper, keeping the fields' order
    dumper.add_representer(OrderedDict, lambda dumper, data: dumper.represent_mapping(
        "tag:yaml.org,2002:map", data.items()))
    data = message_to_ordereddict(msg, truncate_length=truncate_length, no_arr=no_arr, no_str=no_str)
    text: str = yaml.dump(data, Dumper=dumper, allow_unicode=True, width=sys.maxsize,
                          default_flow_style=flow_style)
    return text


def message_to_csv(msg: Any, *, truncate_length: int | None = None, no_arr: bool = False,
                   no_str: bool = False) -> str:
    """Every leaf value of the message, depth first, joined by commas (`ros2 topic echo --csv`)."""
    if not isinstance(msg, Message):
        raise TypeError(f"message_to_csv() needs a message, got {type(msg).__name__}")

    def text(value: Any) -> str:
        if isinstance(value, Message):
            return message_to_csv(value, truncate_length=truncate_length, no_arr=no_arr, no_str=no_str)
        if isinstance(value, bytes):
            cut = truncate_length is not None and len(value) > truncate_length
            return str(value[:truncate_length] + b"..." if cut else value)
        if isinstance(value, str):
            cut = truncate_length is not None and len(value) > truncate_length
            return value[:truncate_length] + _ELLIPSIS if cut else value
        if _is_sequence(value):
            items = value.tolist() if hasattr(value, "tolist") else list(value)
            parts = []
            for i, item in enumerate(items):
                if truncate_length is not None and i >= truncate_length:
                    parts.append(_ELLIPSIS)
                    break
                parts.append(text(item))
            return ",".join(parts)
        return str(value.item() if hasattr(value, "item") else value)

    return ",".join(text(getattr(msg, name)) for name in field_types(type(msg)))


__all__ = ["message_to_csv", "message_to_ordereddict", "message_to_yaml"]
