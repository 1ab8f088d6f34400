"""example_interfaces types used by the tutorials."""

from graphsim.msgs import define_action, define_service

AddTwoInts = define_service("example_interfaces/srv/AddTwoInts", {"a": "int64", "b": "int64"}, {"sum": "int64"})
Fibonacci = define_action("example_interfaces/action/Fibonacci", {"order": "int32"}, {"sequence": "sequence<int32>"},
                          {"sequence": "sequence<int32>"})
