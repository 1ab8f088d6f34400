"""rclpy.parameter."""

from __future__ import annotations

from typing import Any

from graphsim.transport.parameters import Parameter, value_of


def parameter_value_to_python(parameter_value: object) -> object:
    return value_of(parameter_value)


def get_parameter_value(string_value: str) -> Any:
    """A ParameterValue from text, read with YAML's rules as rcl reads `-p name:=value`: `true` is a bool,
    `2` an int, `2.0` a float, `[1, 2]` an integer array; anything else (text, a mixed list) a string."""
    import yaml

    try:
        parsed = yaml.safe_load(string_value)
    except yaml.YAMLError:
        parsed = string_value
    kinds = (bool, int, float, str)
    if isinstance(parsed, list) and parsed:
        for kind in kinds:
            if all(type(v) is kind for v in parsed):
                return Parameter("value", value=parsed).get_parameter_value()
        return Parameter("value", value=string_value).get_parameter_value()
    if type(parsed) in kinds:
        return Parameter("value", value=parsed).get_parameter_value()
    return Parameter("value", value=string_value).get_parameter_value()


__all__ = ["Parameter", "get_parameter_value", "parameter_value_to_python"]
