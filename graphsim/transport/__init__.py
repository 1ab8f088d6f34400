"""Layer 3: transport: topics, links, QoS events, timers."""
