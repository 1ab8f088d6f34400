"""Layer 7: tools: scenarios runner, explanations, CLI."""
