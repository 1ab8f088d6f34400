"""rclpy.parameter."""

from graphsim.transport.parameters import Parameter, value_of


def parameter_value_to_python(parameter_value: object) -> object:
    return value_of(parameter_value)


__all__ = ["Parameter", "parameter_value_to_python"]
