"""graphsim: simulate a ROS 2 computational graph in one process, in simulated time.

The public API; see README.md for a tour.
"""

from typing import TYPE_CHECKING

from graphsim._version import __version__
from graphsim.errors import CallbackError, GraphsimError, GraphsimInternalError, InvalidNameError, QoSError
from graphsim.executor.costs import Exponential, Normal, Uniform
from graphsim.executor.executor import Executor, MultiThreadedExecutor, SingleThreadedExecutor
from graphsim.executor.groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from graphsim.executor.sleep import sleep
from graphsim.node import Node
from graphsim.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
    check_compatibility,
    qos_profile_sensor_data,
    qos_profile_services_default,
    qos_profile_system_default,
)
from graphsim.timebase import Duration, Time
from graphsim.transport.events import PublisherEventCallbacks, SubscriptionEventCallbacks
from graphsim.transport.futures import Future
from graphsim.transport.link import Link
from graphsim.transport.services import ServiceDeadlockError, ServiceTimeoutError
from graphsim.world import World

if TYPE_CHECKING:  # what __getattr__ gives, for type checkers
    from graphsim.transport.actions import (
        ActionClient,
        ActionServer,
        CancelResponse,
        ClientGoalHandle,
        GoalResponse,
        GoalTransitionError,
        ServerGoalHandle,
    )

# Actions are loaded on first use (most graphs have none): `import graphsim` stays light.
_ACTIONS = ("ActionClient", "ActionServer", "CancelResponse", "ClientGoalHandle", "GoalResponse",
            "GoalTransitionError", "ServerGoalHandle")


def __getattr__(name: str) -> object:
    if name in _ACTIONS:
        from graphsim.transport import actions

        return getattr(actions, name)
    # The launcher pulls in the rclpy mirror: loaded on first use, keeping `import graphsim` light.
    if name == "launch":
        from graphsim.compat.launcher import launch

        return launch
    if name == "sweep":  # pandas comes with it
        from graphsim.tools.sweep import sweep

        return sweep
    raise AttributeError(f"module 'graphsim' has no attribute {name!r}")


__all__ = [
    "ActionClient",
    "ActionServer",
    "CallbackError",
    "CancelResponse",
    "ClientGoalHandle",
    "DurabilityPolicy",
    "Duration",
    "Executor",
    "Exponential",
    "Future",
    "GoalResponse",
    "GoalTransitionError",
    "GraphsimError",
    "GraphsimInternalError",
    "HistoryPolicy",
    "InvalidNameError",
    "Link",
    "LivelinessPolicy",
    "MultiThreadedExecutor",
    "MutuallyExclusiveCallbackGroup",
    "Node",
    "Normal",
    "PublisherEventCallbacks",
    "QoSError",
    "QoSProfile",
    "ReentrantCallbackGroup",
    "ReliabilityPolicy",
    "ServerGoalHandle",
    "ServiceDeadlockError",
    "ServiceTimeoutError",
    "SingleThreadedExecutor",
    "SubscriptionEventCallbacks",
    "Time",
    "Uniform",
    "World",
    "__version__",
    "check_compatibility",
    "qos_profile_sensor_data",
    "qos_profile_services_default",
    "qos_profile_system_default",
    "sleep",
]
