"""tf2_msgs: the /tf and /tf_static message, and the tf2_frames service of a tf2_ros Buffer."""

from graphsim.msgs import geometry_msgs as _geo  # noqa: F401  (TransformStamped)
from graphsim.msgs.idl import define_from_text as _d
from graphsim.msgs.idl import define_service_from_text as _s

TFMessage = _d("tf2_msgs/msg/TFMessage", "geometry_msgs/TransformStamped[] transforms")
FrameGraph = _s("tf2_msgs/srv/FrameGraph", "---\nstring frame_yaml")
