"""diagnostic_msgs: status reports on /diagnostics (a level is a byte, as in rclpy: b'\\x00' is OK)."""

from graphsim.msgs import std_msgs as _std  # noqa: F401  (Header)
from graphsim.msgs.idl import define_from_text as _d
from graphsim.msgs.idl import define_service_from_text as _s

KeyValue = _d("diagnostic_msgs/msg/KeyValue", "string key\nstring value")
DiagnosticStatus = _d("diagnostic_msgs/msg/DiagnosticStatus", "byte OK=0\nbyte WARN=1\nbyte ERROR=2\nbyte STALE=3\n"
                      "byte level\nstring name\nstring message\nstring hardware_id\nKeyValue[] values")
DiagnosticArray = _d("diagnostic_msgs/msg/DiagnosticArray", "std_msgs/Header header\nDiagnosticStatus[] status")
SelfTest = _s("diagnostic_msgs/srv/SelfTest", "---\nstring id\nbyte passed\nDiagnosticStatus[] status")
AddDiagnostics = _s("diagnostic_msgs/srv/AddDiagnostics", "string load_namespace\n---\nbool success\nstring message")
