"""tf2_msgs: the /tf and /tf_static message (graphsim does not simulate tf2_ros's buffer)."""

from graphsim.msgs import geometry_msgs as _geo  # noqa: F401  (TransformStamped)
from graphsim.msgs.idl import define_from_text as _d

TFMessage = _d("tf2_msgs/msg/TFMessage", "geometry_msgs/TransformStamped[] transforms")
