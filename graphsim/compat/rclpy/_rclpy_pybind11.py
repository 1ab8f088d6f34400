"""rclpy._rclpy_pybind11: the errors rclpy's C extension raises that a program may catch, and the entities
a program's own Waitable makes (graphsim.compat.rclpy.rcl_entities)."""

from typing import Any

from graphsim import qos as _qos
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


class rmw_qos_profile_t:
    """rmw's QoS profile as the C extension hands it out: `predefined(name)` gives rmw's named profiles
    (`to_dict()` of one gives QoSProfile(**...) back)."""

    _NAMES = ("qos_profile_default", "qos_profile_system_default", "qos_profile_sensor_data",
              "qos_profile_services_default", "qos_profile_parameters", "qos_profile_parameter_events",
              "qos_profile_rosout_default", "qos_profile_action_status_default", "qos_profile_unknown")

    @staticmethod
    def predefined(name: str) -> Any:
        if name not in rmw_qos_profile_t._NAMES:
            raise ValueError(f"unknown predefined QoS profile {name!r}; one of {', '.join(rmw_qos_profile_t._NAMES)}")
        return getattr(_qos, name).get_c_qos_profile()


__all__ = ["Client", "EventHandle", "GuardCondition", "NodeNameNonExistentError", "RCLError", "RCLInvalidROSArgsError",
           "Service", "Subscription", "Timer", "UnknownROSArgsError", "WaitSet", "rmw_qos_profile_t",
           "rmw_request_id_t", "rmw_service_info_t"]
