"""Layer 6: observation: the trace recorder and graph introspection."""
