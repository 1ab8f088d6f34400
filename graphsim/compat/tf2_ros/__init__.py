"""tf2_ros: graphsim's mirror of ROS 2's Python tf2 (broadcasters, listener, buffer) in simulated time.

Transforms travel as tf2_msgs/TFMessage on /tf and /tf_static like any topic, so QoS, drops, latency and
faults apply; the buffer is tf2's (see graphsim.compat.tf2_py). Not simulated: the BufferClient action and
the message_filters-based MessageFilter.
"""

from graphsim.compat.tf2_py import (
    ConnectivityException,
    ExtrapolationException,
    InvalidArgumentException,
    LookupException,
    TimeoutException,
    TransformException,
)
from graphsim.compat.tf2_ros.buffer import Buffer
from graphsim.compat.tf2_ros.buffer_interface import BufferInterface, TransformRegistration, TypeException
from graphsim.compat.tf2_ros.static_transform_broadcaster import StaticTransformBroadcaster
from graphsim.compat.tf2_ros.static_transform_listener import StaticTransformListener
from graphsim.compat.tf2_ros.transform_broadcaster import TransformBroadcaster
from graphsim.compat.tf2_ros.transform_listener import TransformListener
from graphsim.msgs.geometry_msgs import TransformStamped
from graphsim.msgs.tf2_msgs import TFMessage

# tf2_ros's __init__ star-imports its modules, so the message types they import are names of tf2_ros too;
# the tf2 tutorials' `from tf2_ros import TransformBroadcaster, TransformStamped` relies on that.
__all__ = [
    "Buffer",
    "BufferInterface",
    "ConnectivityException",
    "ExtrapolationException",
    "InvalidArgumentException",
    "LookupException",
    "StaticTransformBroadcaster",
    "StaticTransformListener",
    "TFMessage",
    "TimeoutException",
    "TransformBroadcaster",
    "TransformException",
    "TransformListener",
    "TransformRegistration",
    "TransformStamped",
    "TypeException",
]
