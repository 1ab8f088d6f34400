"""builtin_interfaces message types."""

from graphsim.msgs import define_message

Time = define_message("builtin_interfaces/msg/Time", {"sec": "int32", "nanosec": "uint32"})
Duration = define_message("builtin_interfaces/msg/Duration", {"sec": "int32", "nanosec": "uint32"})
