"""The std_msgs types the core and its scenarios use (the compat layer completes the set)."""

from graphsim.msgs import builtin_interfaces as _builtin  # noqa: F401  (registers Time for Header)
from graphsim.msgs import define_message

String = define_message("std_msgs/msg/String", {"data": "string"})
Bool = define_message("std_msgs/msg/Bool", {"data": "bool"})
Int32 = define_message("std_msgs/msg/Int32", {"data": "int32"})
Int64 = define_message("std_msgs/msg/Int64", {"data": "int64"})
Float32 = define_message("std_msgs/msg/Float32", {"data": "float32"})
Float64 = define_message("std_msgs/msg/Float64", {"data": "float64"})
Empty = define_message("std_msgs/msg/Empty", {})
Header = define_message("std_msgs/msg/Header", {"stamp": "builtin_interfaces/msg/Time", "frame_id": "string"})
