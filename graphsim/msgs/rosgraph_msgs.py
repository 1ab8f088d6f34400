"""rosgraph_msgs messages: the /clock topic's type (what a TimeSource follows under use_sim_time)."""

from graphsim.msgs import builtin_interfaces as _builtin  # noqa: F401 (defines the Time it refers to)
from graphsim.msgs import define_message

Clock = define_message("rosgraph_msgs/msg/Clock", {"clock": "builtin_interfaces/msg/Time"})
