"""Layer 4: executors, callback groups, cost models and cooperative sleep."""
