"""Layer 2: the exception hierarchy.

Every error names the entity, the bad value and the fix. GraphsimError is the
root; ValueError/TypeError are mixed in where Python users expect them.
"""

from __future__ import annotations

from graphsim.kernel_errors import (
    GraphsimError,
    GraphsimInternalError,
    InstantLoopError,
    InvalidArgumentError,
    InvalidArgumentTypeError,
    KernelError,
    NotFoundError,
)


class SleepInterruptedError(GraphsimError):
    """A Rate.sleep() ended by its rate's destruction or its context's shutdown (rclpy's ROSInterruptException)."""


class NodeNotFoundError(NotFoundError):
    """A graph query named a node that is not in the graph (rclpy's NodeNameNonExistentError)."""


class InvalidNameError(GraphsimError, ValueError):
    """A node, namespace or topic name breaks the ROS 2 naming rules (H8)."""

    def __init__(self, what: str, name: str, index: int, rule: str) -> None:
        self.name = name
        self.index = index
        caret = " " * (index + 2) + "^"
        super().__init__(f"{what} {name!r} is invalid at index {index}: {rule}\n '{name}'\n{caret}")


class InvalidTopicNameError(InvalidNameError):
    """rclpy.exceptions.InvalidTopicNameException in the rclpy mirror."""


class InvalidServiceNameError(InvalidNameError):
    """rclpy.exceptions.InvalidServiceNameException in the rclpy mirror."""


class InvalidNodeNameError(InvalidNameError):
    """rclpy.exceptions.InvalidNodeNameException in the rclpy mirror."""


class InvalidNamespaceError(InvalidNameError):
    """rclpy.exceptions.InvalidNamespaceException in the rclpy mirror."""


class QoSError(GraphsimError, ValueError):
    """A QoS profile or policy value that cannot be used."""


class MessageFieldError(GraphsimError, TypeError, AssertionError):
    """A message field was given a value of the wrong type (rclpy raises AssertionError)."""


class UnknownFieldError(GraphsimError, TypeError, AssertionError):
    """A message was built with a keyword that is none of its fields (rclpy raises AssertionError)."""


class CallbackError(GraphsimError):
    """A user callback raised; the run stopped at that simulated time."""

    def __init__(self, node: str, entity: str, t_ns: int, exc: BaseException) -> None:
        self.node = node
        self.entity = entity
        self.t_ns = t_ns
        super().__init__(
            f"callback of {entity} on node {node} raised {type(exc).__name__}: {exc} "
            f"at t={t_ns / 1e9:.9f} s (pass on_exception='crash' to create_node to let the rest run on)"
        )


class RclError(GraphsimError, RuntimeError):
    """What rcl would refuse with an error code (rclpy raises RCLError): the rclpy mirror's RCLError."""


class PublishError(RclError):
    """publish() failed: a RELIABLE KEEP_ALL writer history stayed full for max_blocking_time.

    rmw reports it and rclpy raises RCLError("Failed to publish: ...").
    """


class DestroyedEntityError(GraphsimError):
    """An operation on an entity (or node) that was already destroyed."""


class CallbackSignatureError(GraphsimError, TypeError, RuntimeError):
    """A callback that takes what its entity never gives (rclpy raises RuntimeError for a subscription's)."""


class InterfaceTypeError(GraphsimError, TypeError, RuntimeError):
    """An entity given the wrong kind of interface type: a publisher a service type, a service a message
    type, an action server anything but an action type (rclpy raises RuntimeError there)."""


class InvalidHandleError(DestroyedEntityError):
    """rclpy's InvalidHandle: using an entity (or node) that was destroyed: publishing on it, resetting it,
    creating entities on it, or `with entity.handle:`."""


__all__ = [
    "CallbackError", "CallbackSignatureError", "DestroyedEntityError", "GraphsimError", "GraphsimInternalError",
    "InstantLoopError", "InterfaceTypeError", "InvalidArgumentError", "InvalidArgumentTypeError",
    "InvalidHandleError", "InvalidNameError", "InvalidNamespaceError", "InvalidNodeNameError",
    "InvalidServiceNameError", "InvalidTopicNameError", "KernelError", "MessageFieldError", "NodeNotFoundError",
    "NotFoundError", "PublishError", "QoSError", "RclError", "SleepInterruptedError", "UnknownFieldError",
]
