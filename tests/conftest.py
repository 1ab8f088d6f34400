from __future__ import annotations

import importlib
import os

from hypothesis import HealthCheck, settings

from graphsim.compat import INTERFACES

# A failing property prints its falsifying spec and a one-line replay command
# (graphsim.testing.specs.replay_command); print_blob adds hypothesis' own.
settings.register_profile(
    "default", max_examples=60, deadline=None, print_blob=True, database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("thorough", parent=settings.get_profile("default"), max_examples=1000)
settings.load_profile(os.environ.get("GRAPHSIM_HYPOTHESIS_PROFILE", "default"))

# pytester's in-process runs put sys.modules back as it was: a message package first imported inside one
# would be imported anew afterwards and register a second class of each of its types, which the first
# package's nested fields refuse. Importing every interface package up front keeps one class per type.
for _module in sorted(set(INTERFACES.values())):
    importlib.import_module(_module)
