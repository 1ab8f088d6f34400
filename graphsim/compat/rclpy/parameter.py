"""rclpy.parameter."""

from __future__ import annotations

from typing import Any

from graphsim.transport.parameters import Parameter, value_of


def parameter_value_to_python(parameter_value: Any) -> Any:
    if parameter_value.type not in Parameter.Type._value2member_map_:
        raise RuntimeError(f"unknown parameter type {parameter_value.type} in {parameter_value!r}; "
                           "use one of rcl_interfaces/msg/ParameterType's constants")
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


def parameter_dict_from_yaml_file(parameter_file: str, use_wildcard: bool = False,
                                  target_nodes: list[str] | None = None, namespace: str = "") -> dict[str, Any]:
    """{name: rcl_interfaces/Parameter} from an rcl parameter file: the sections of `target_nodes` (all
    sections when None), `/**` first with use_wildcard; nested keys joined with '.'; `namespace` prefixed."""
    import yaml

    from graphsim.compat.rosargs import _flatten

    with open(parameter_file, encoding="utf-8") as f:
        doc = yaml.safe_load(f)
    if not isinstance(doc, dict):
        raise RuntimeError(f"YAML file {parameter_file} is not a valid ROS parameter file")
    keys: list[str] = []
    if use_wildcard and "/**" in doc:
        keys.append("/**")
    if target_nodes:
        for node in target_nodes:
            if node not in doc:
                raise RuntimeError(f"Param file does not contain parameters for {node}, only for nodes: "
                                   f"{list(doc)}")
            keys.append(node)
    else:
        keys += [k for k in doc if k not in keys]
    params: dict[str, Any] = {}
    for key in keys:
        body = doc[key]
        if not isinstance(body, dict) or "ros__parameters" not in body:
            raise RuntimeError(f"YAML file is not a valid ROS parameter file for node {key}")
        for name, value in _flatten(body["ros__parameters"], namespace + "." if namespace else ""):
            params[name] = Parameter(name, value=value).to_parameter_msg()
    return params


__all__ = ["Parameter", "get_parameter_value", "parameter_dict_from_yaml_file", "parameter_value_to_python"]
