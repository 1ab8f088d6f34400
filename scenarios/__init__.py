"""Named scenarios, one module each (see graphsim/tools/scenario.py for the shape)."""
