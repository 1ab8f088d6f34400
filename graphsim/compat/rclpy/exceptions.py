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


class ParameterException(Exception):
    pass


class ParameterNotDeclaredException(ParameterException):
    pass


class ParameterAlreadyDeclaredException(ParameterException):
    pass


class InvalidParameterException(ParameterException):
    pass


class InvalidParameterValueException(ParameterException):
    pass


class InvalidParameterTypeException(ParameterException):
    pass


class ParameterImmutableException(ParameterException):
    pass


class ParameterUninitializedException(ParameterException):
    pass
