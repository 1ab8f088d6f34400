"""rcl_interfaces types: parameters, parameter events, /rosout log messages."""

from graphsim.msgs import builtin_interfaces as _builtin  # noqa: F401
from graphsim.msgs import define_message, define_service

ParameterType = define_message("rcl_interfaces/msg/ParameterType", {}, constants={
    "PARAMETER_NOT_SET": 0, "PARAMETER_BOOL": 1, "PARAMETER_INTEGER": 2, "PARAMETER_DOUBLE": 3,
    "PARAMETER_STRING": 4, "PARAMETER_BYTE_ARRAY": 5, "PARAMETER_BOOL_ARRAY": 6, "PARAMETER_INTEGER_ARRAY": 7,
    "PARAMETER_DOUBLE_ARRAY": 8, "PARAMETER_STRING_ARRAY": 9})
ParameterValue = define_message("rcl_interfaces/msg/ParameterValue", {
    "type": "uint8", "bool_value": "bool", "integer_value": "int64", "double_value": "float64",
    "string_value": "string", "byte_array_value": "sequence<byte>", "bool_array_value": "sequence<bool>",
    "integer_array_value": "sequence<int64>", "double_array_value": "sequence<float64>",
    "string_array_value": "sequence<string>"})
Parameter = define_message("rcl_interfaces/msg/Parameter",
                           {"name": "string", "value": "rcl_interfaces/msg/ParameterValue"})
IntegerRange = define_message("rcl_interfaces/msg/IntegerRange",
                              {"from_value": "int64", "to_value": "int64", "step": "uint64"})
FloatingPointRange = define_message("rcl_interfaces/msg/FloatingPointRange",
                                    {"from_value": "float64", "to_value": "float64", "step": "float64"})
ParameterDescriptor = define_message("rcl_interfaces/msg/ParameterDescriptor", {
    "name": "string", "type": "uint8", "description": "string", "additional_constraints": "string",
    "read_only": "bool", "dynamic_typing": "bool",
    "floating_point_range": "sequence<rcl_interfaces/msg/FloatingPointRange, 1>",
    "integer_range": "sequence<rcl_interfaces/msg/IntegerRange, 1>"})
SetParametersResult = define_message("rcl_interfaces/msg/SetParametersResult",
                                     {"successful": "bool", "reason": "string"})
ParameterEvent = define_message("rcl_interfaces/msg/ParameterEvent", {
    "stamp": "builtin_interfaces/msg/Time", "node": "string",
    "new_parameters": "sequence<rcl_interfaces/msg/Parameter>",
    "changed_parameters": "sequence<rcl_interfaces/msg/Parameter>",
    "deleted_parameters": "sequence<rcl_interfaces/msg/Parameter>"})
ListParametersResult = define_message("rcl_interfaces/msg/ListParametersResult",
                                      {"names": "sequence<string>", "prefixes": "sequence<string>"})
Log = define_message("rcl_interfaces/msg/Log", {
    "stamp": "builtin_interfaces/msg/Time", "level": "uint8", "name": "string", "msg": "string", "file": "string",
    "function": "string", "line": "uint32"},
    constants={"DEBUG": 10, "INFO": 20, "WARN": 30, "ERROR": 40, "FATAL": 50})

DescribeParameters = define_service("rcl_interfaces/srv/DescribeParameters", {"names": "sequence<string>"},
                                    {"descriptors": "sequence<rcl_interfaces/msg/ParameterDescriptor>"})
GetParameters = define_service("rcl_interfaces/srv/GetParameters", {"names": "sequence<string>"},
                               {"values": "sequence<rcl_interfaces/msg/ParameterValue>"})
GetParameterTypes = define_service("rcl_interfaces/srv/GetParameterTypes", {"names": "sequence<string>"},
                                   {"types": "sequence<uint8>"})
ListParameters = define_service("rcl_interfaces/srv/ListParameters", {"prefixes": "sequence<string>",
                                                                      "depth": "uint64"},
                                {"result": "rcl_interfaces/msg/ListParametersResult"},
                                request_constants={"DEPTH_RECURSIVE": 0})
SetParameters = define_service("rcl_interfaces/srv/SetParameters",
                               {"parameters": "sequence<rcl_interfaces/msg/Parameter>"},
                               {"results": "sequence<rcl_interfaces/msg/SetParametersResult>"})
SetParametersAtomically = define_service("rcl_interfaces/srv/SetParametersAtomically",
                                         {"parameters": "sequence<rcl_interfaces/msg/Parameter>"},
                                         {"result": "rcl_interfaces/msg/SetParametersResult"})

LoggerLevel = define_message("rcl_interfaces/msg/LoggerLevel", {"name": "string", "level": "uint32"},
                             constants={"LOG_LEVEL_UNKNOWN": 0, "LOG_LEVEL_DEBUG": 10, "LOG_LEVEL_INFO": 20,
                                        "LOG_LEVEL_WARN": 30, "LOG_LEVEL_ERROR": 40, "LOG_LEVEL_FATAL": 50})
SetLoggerLevelsResult = define_message("rcl_interfaces/msg/SetLoggerLevelsResult",
                                       {"successful": "bool", "reason": "string"})
GetLoggerLevels = define_service("rcl_interfaces/srv/GetLoggerLevels", {"names": "sequence<string>"},
                                 {"levels": "sequence<rcl_interfaces/msg/LoggerLevel>"})
SetLoggerLevels = define_service("rcl_interfaces/srv/SetLoggerLevels",
                                 {"levels": "sequence<rcl_interfaces/msg/LoggerLevel>"},
                                 {"results": "sequence<rcl_interfaces/msg/SetLoggerLevelsResult>"})
