"""service_msgs types: the metadata of a service introspection event."""

from graphsim.msgs import builtin_interfaces as _builtin  # noqa: F401
from graphsim.msgs import define_message

ServiceEventInfo = define_message("service_msgs/msg/ServiceEventInfo", {
    "event_type": "uint8", "stamp": "builtin_interfaces/msg/Time", "client_gid": "uint8[16]",
    "sequence_number": "int64"},
    constants={"REQUEST_SENT": 0, "REQUEST_RECEIVED": 1, "RESPONSE_SENT": 2, "RESPONSE_RECEIVED": 3})
