"""unique_identifier_msgs types."""

from graphsim.msgs import define_message

UUID = define_message("unique_identifier_msgs/msg/UUID", {"uuid": "uint8[16]"})
