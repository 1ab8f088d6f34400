"""rclpy._rclpy_pybind11: the errors rclpy's C extension raises that a program may catch, and the entities
a program's own Waitable makes (graphsim.compat.rclpy.rcl_entities)."""

from graphsim.compat.rclpy.rcl_entities import (
    Client,
    EventHandle,
    GuardCondition,
    Service,
    Subscription,
    Timer,
    WaitSet,
)
from graphsim.compat.rosargs import InvalidRosArgsError, UnknownRosArgsError
from graphsim.errors import NodeNotFoundError, RclError
from graphsim.transport.services import rmw_request_id_t, rmw_service_info_t

# rclpy raises RCLError("Failed to publish: ...") when rmw fails a publish; in graphsim that happens when a
# RELIABLE KEEP_ALL writer history stays full for max_blocking_time (ROS2-BEHAVIOUR A4; see the README).
RCLError = RclError
RCLInvalidROSArgsError = InvalidRosArgsError
UnknownROSArgsError = UnknownRosArgsError
NodeNameNonExistentError = NodeNotFoundError

__all__ = ["Client", "EventHandle", "GuardCondition", "NodeNameNonExistentError", "RCLError", "RCLInvalidROSArgsError",
           "Service", "Subscription", "Timer", "UnknownROSArgsError", "WaitSet", "rmw_request_id_t",
           "rmw_service_info_t"]
