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
Int8 = define_message("std_msgs/msg/Int8", {"data": "int8"})
Int16 = define_message("std_msgs/msg/Int16", {"data": "int16"})
UInt8 = define_message("std_msgs/msg/UInt8", {"data": "uint8"})
UInt16 = define_message("std_msgs/msg/UInt16", {"data": "uint16"})
UInt32 = define_message("std_msgs/msg/UInt32", {"data": "uint32"})
UInt64 = define_message("std_msgs/msg/UInt64", {"data": "uint64"})
Char = define_message("std_msgs/msg/Char", {"data": "char"})
Byte = define_message("std_msgs/msg/Byte", {"data": "byte"})
ColorRGBA = define_message("std_msgs/msg/ColorRGBA", {"r": "float32", "g": "float32", "b": "float32", "a": "float32"})
MultiArrayDimension = define_message("std_msgs/msg/MultiArrayDimension",
                                     {"label": "string", "size": "uint32", "stride": "uint32"})
MultiArrayLayout = define_message("std_msgs/msg/MultiArrayLayout",
                                  {"dim": "sequence<std_msgs/msg/MultiArrayDimension>", "data_offset": "uint32"})
_layout = {"layout": "std_msgs/msg/MultiArrayLayout"}
Float32MultiArray = define_message("std_msgs/msg/Float32MultiArray", {**_layout, "data": "sequence<float32>"})
Float64MultiArray = define_message("std_msgs/msg/Float64MultiArray", {**_layout, "data": "sequence<float64>"})
Int32MultiArray = define_message("std_msgs/msg/Int32MultiArray", {**_layout, "data": "sequence<int32>"})
Int64MultiArray = define_message("std_msgs/msg/Int64MultiArray", {**_layout, "data": "sequence<int64>"})
UInt8MultiArray = define_message("std_msgs/msg/UInt8MultiArray", {**_layout, "data": "sequence<uint8>"})
ByteMultiArray = define_message("std_msgs/msg/ByteMultiArray", {**_layout, "data": "sequence<byte>"})
Int8MultiArray = define_message("std_msgs/msg/Int8MultiArray", {**_layout, "data": "sequence<int8>"})
Int16MultiArray = define_message("std_msgs/msg/Int16MultiArray", {**_layout, "data": "sequence<int16>"})
UInt16MultiArray = define_message("std_msgs/msg/UInt16MultiArray", {**_layout, "data": "sequence<uint16>"})
UInt32MultiArray = define_message("std_msgs/msg/UInt32MultiArray", {**_layout, "data": "sequence<uint32>"})
UInt64MultiArray = define_message("std_msgs/msg/UInt64MultiArray", {**_layout, "data": "sequence<uint64>"})
