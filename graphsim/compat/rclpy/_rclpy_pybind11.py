"""rclpy._rclpy_pybind11: the errors rclpy's C extension raises that a program may catch."""

from graphsim.compat.rosargs import InvalidRosArgsError, UnknownRosArgsError
from graphsim.errors import NodeNotFoundError, RclError

# rclpy raises RCLError("Failed to publish: ...") when rmw fails a publish; in graphsim that happens when a
# RELIABLE KEEP_ALL writer history stays full for max_blocking_time (ROS2-BEHAVIOUR A4; see the README).
RCLError = RclError
RCLInvalidROSArgsError = InvalidRosArgsError
UnknownROSArgsError = UnknownRosArgsError
NodeNameNonExistentError = NodeNotFoundError

__all__ = ["NodeNameNonExistentError", "RCLError", "RCLInvalidROSArgsError", "UnknownROSArgsError"]
