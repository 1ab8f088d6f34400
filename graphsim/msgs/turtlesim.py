"""turtlesim's interfaces (graphsim.compat.executables has a turtlesim_node that launch files start by name)."""

from graphsim.msgs.idl import define_action_from_text as _a
from graphsim.msgs.idl import define_from_text as _d
from graphsim.msgs.idl import define_service_from_text as _s

Color = _d("turtlesim/msg/Color", "uint8 r\nuint8 g\nuint8 b")
Pose = _d("turtlesim/msg/Pose", "float32 x\nfloat32 y\nfloat32 theta\nfloat32 linear_velocity\n"
          "float32 angular_velocity")
Spawn = _s("turtlesim/srv/Spawn", "float32 x\nfloat32 y\nfloat32 theta\nstring name\n---\nstring name")
Kill = _s("turtlesim/srv/Kill", "string name\n---")
SetPen = _s("turtlesim/srv/SetPen", "uint8 r\nuint8 g\nuint8 b\nuint8 width\nuint8 off\n---")
TeleportAbsolute = _s("turtlesim/srv/TeleportAbsolute", "float32 x\nfloat32 y\nfloat32 theta\n---")
TeleportRelative = _s("turtlesim/srv/TeleportRelative", "float32 linear\nfloat32 angular\n---")
RotateAbsolute = _a("turtlesim/action/RotateAbsolute", "float32 theta\n---\nfloat32 delta\n---\nfloat32 remaining")
