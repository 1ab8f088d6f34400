"""rclpy.exceptions."""

from graphsim.errors import (
    InvalidHandleError,
    InvalidNamespaceError,
    InvalidNodeNameError,
    InvalidServiceNameError,
    InvalidTopicNameError,
    SleepInterruptedError,
)


class NotInitializedException(Exception):
    pass


InvalidTopicNameException = InvalidTopicNameError
InvalidServiceNameException = InvalidServiceNameError
InvalidNodeNameException = InvalidNodeNameError
InvalidNamespaceException = InvalidNamespaceError


# `with entity.handle:` on a destroyed entity or node.
InvalidHandle = InvalidHandleError

# Raised by Rate.sleep() when the rate is destroyed or its context shuts down.
ROSInterruptException = SleepInterruptedError


from graphsim.transport.parameters import (  # noqa: E402
    InvalidParameterException,
    InvalidParameterTypeException,
    InvalidParameterValueException,
    ParameterAlreadyDeclaredException,
    ParameterException,
    ParameterImmutableException,
    ParameterNotDeclaredException,
    ParameterUninitializedException,
)

__all__ = ["InvalidHandle", "InvalidNamespaceException", "InvalidNodeNameException", "InvalidParameterException",
           "InvalidParameterTypeException", "InvalidParameterValueException", "InvalidServiceNameException",
           "InvalidTopicNameException", "NotInitializedException", "ParameterAlreadyDeclaredException",
           "ParameterException", "ParameterImmutableException", "ParameterNotDeclaredException",
           "ParameterUninitializedException", "ROSInterruptException"]
