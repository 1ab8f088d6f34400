"""example_interfaces types used by the tutorials."""

from graphsim.msgs import define_action, define_message, define_service

AddTwoInts = define_service("example_interfaces/srv/AddTwoInts", {"a": "int64", "b": "int64"}, {"sum": "int64"})
Fibonacci = define_action("example_interfaces/action/Fibonacci", {"order": "int32"}, {"sequence": "sequence<int32>"},
                          {"sequence": "sequence<int32>"})

# example_interfaces/msg mirrors std_msgs' primitives; srv SetBool and Trigger as in std_srvs.
Bool = define_message("example_interfaces/msg/Bool", {"data": "bool"})
Byte = define_message("example_interfaces/msg/Byte", {"data": "byte"})
Char = define_message("example_interfaces/msg/Char", {"data": "char"})
Float32 = define_message("example_interfaces/msg/Float32", {"data": "float32"})
Float64 = define_message("example_interfaces/msg/Float64", {"data": "float64"})
Int8 = define_message("example_interfaces/msg/Int8", {"data": "int8"})
Int16 = define_message("example_interfaces/msg/Int16", {"data": "int16"})
Int32 = define_message("example_interfaces/msg/Int32", {"data": "int32"})
Int64 = define_message("example_interfaces/msg/Int64", {"data": "int64"})
UInt8 = define_message("example_interfaces/msg/UInt8", {"data": "uint8"})
UInt16 = define_message("example_interfaces/msg/UInt16", {"data": "uint16"})
UInt32 = define_message("example_interfaces/msg/UInt32", {"data": "uint32"})
UInt64 = define_message("example_interfaces/msg/UInt64", {"data": "uint64"})
String = define_message("example_interfaces/msg/String", {"data": "string"})
WString = define_message("example_interfaces/msg/WString", {"data": "wstring"})
Empty = define_message("example_interfaces/msg/Empty", {})
SetBool = define_service("example_interfaces/srv/SetBool", {"data": "bool"}, {"success": "bool", "message": "string"})
Trigger = define_service("example_interfaces/srv/Trigger", {}, {"success": "bool", "message": "string"})
