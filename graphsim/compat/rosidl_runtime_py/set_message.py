"""rosidl_runtime_py.set_message: fill a message from plain data (a dict per message, lists for arrays),
as `ros2 topic pub` and `ros2 service call` read their YAML argument."""

from __future__ import annotations

from typing import Any

from graphsim.msgs import Message, element_type, field_types, lookup_type


def _element_type(ros_type: str) -> type[Message] | None:
    """The message type of an array field's items, None for arrays of primitives and for single values."""
    element = element_type(ros_type)
    return lookup_type(element) if element is not None and "/" in element else None


def set_message_fields(msg: Any, values: Any, expand_header_auto: bool = False,
                       expand_time_now: bool = False) -> list[Any]:
    """Set msg's fields from `values` (field name -> value; a nested message from a dict). With
    expand_header_auto a Header given as 'auto', and with expand_time_now a Time given as 'now', are
    returned in a list for the caller to stamp (rosidl leaves the clock to its caller too)."""
    to_stamp: list[Any] = []

    def fill(target: Message, given: Any) -> None:
        try:
            items = given.items()
        except AttributeError:
            raise TypeError(f'Value "{given}" is of type "{type(given)}", expected a dictionary') from None
        types = field_types(type(target))
        for name, value in items:
            current = getattr(target, name)  # an unknown field raises AttributeError, as rosidl's does
            ros_type = types[name]
            element = _element_type(ros_type)
            if isinstance(current, Message):
                kind = type(current)._type
                if expand_header_auto and kind == "std_msgs/msg/Header" and value == "auto":
                    to_stamp.append(current)
                    continue
                if expand_time_now and kind == "builtin_interfaces/msg/Time" and value == "now":
                    to_stamp.append(current)
                    continue
                if isinstance(value, type(current)):
                    setattr(target, name, value)
                    continue
                sub = type(current)()
                fill(sub, value)
                value = sub
            elif element is not None:
                items_given = list(value)
                built = []
                for item in items_given:
                    if isinstance(item, element):
                        built.append(item)
                    else:
                        sub = element()
                        fill(sub, item)
                        built.append(sub)
                value = built
            elif isinstance(current, bytes) and isinstance(value, int):
                value = bytes([value])
            elif isinstance(current, (bool, int, float, str)) and type(value) is not type(current):
                value = type(current)(value)  # 1 for a float field, "2" for an int one: converted as rosidl does
            setattr(target, name, value)  # the field's own check still refuses what does not fit

    fill(msg, values)
    return to_stamp


__all__ = ["set_message_fields"]
