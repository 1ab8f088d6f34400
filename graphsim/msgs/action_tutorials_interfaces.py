"""action_tutorials_interfaces types (the textbook's Fibonacci action)."""

from graphsim.msgs import define_action

Fibonacci = define_action("action_tutorials_interfaces/action/Fibonacci", {"order": "int32"},
                          {"sequence": "sequence<int32>"}, {"partial_sequence": "sequence<int32>"})
