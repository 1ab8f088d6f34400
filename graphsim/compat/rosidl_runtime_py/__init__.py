"""rosidl_runtime_py: messages to and from plain data, as `ros2 topic echo` and `ros2 topic pub` use them."""

from graphsim.compat.rosidl_runtime_py.convert import message_to_csv, message_to_ordereddict, message_to_yaml
from graphsim.compat.rosidl_runtime_py.set_message import set_message_fields

__all__ = ["message_to_csv", "message_to_ordereddict", "message_to_yaml", "set_message_fields"]
