from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

# A failing property prints its falsifying spec and a one-line replay command
# (graphsim.testing.specs.replay_command); print_blob adds hypothesis' own.
settings.register_profile(
    "default", max_examples=60, deadline=None, print_blob=True, database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("thorough", parent=settings.get_profile("default"), max_examples=1000)
settings.load_profile(os.environ.get("GRAPHSIM_HYPOTHESIS_PROFILE", "default"))
