"""std_srvs services."""

from graphsim.msgs.idl import define_service_from_text as _s

Empty = _s("std_srvs/srv/Empty", "---")
SetBool = _s("std_srvs/srv/SetBool", "bool data\n---\nbool success\nstring message")
Trigger = _s("std_srvs/srv/Trigger", "---\nbool success\nstring message")
