"""rclpy.exceptions."""

from graphsim.errors import InvalidNameError


class NotInitializedException(Exception):
    pass


class InvalidTopicNameException(InvalidNameError):
    pass


class InvalidServiceNameException(InvalidNameError):
    pass


class InvalidNodeNameException(InvalidNameError):
    pass


class InvalidNamespaceException(InvalidNameError):
    pass


class ROSInterruptException(Exception):
    pass


from graphsim.transport.parameters import (  # noqa: E402
    InvalidParameterTypeException,
    InvalidParameterValueException,
    ParameterAlreadyDeclaredException,
    ParameterException,
    ParameterImmutableException,
    ParameterNotDeclaredException,
    ParameterUninitializedException,
)

InvalidParameterException = ParameterException

__all__ = ["InvalidNamespaceException", "InvalidNodeNameException", "InvalidParameterException",
           "InvalidParameterTypeException", "InvalidParameterValueException", "InvalidServiceNameException",
           "InvalidTopicNameException", "NotInitializedException", "ParameterAlreadyDeclaredException",
           "ParameterException", "ParameterImmutableException", "ParameterNotDeclaredException",
           "ParameterUninitializedException", "ROSInterruptException"]
