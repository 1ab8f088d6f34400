"""rclpy.topic_or_service_is_hidden."""


def topic_or_service_is_hidden(name: str) -> bool:
    """A name is hidden when any of its tokens starts with '_' (H2)."""
    return any(token.startswith("_") for token in name.split("/"))


__all__ = ["topic_or_service_is_hidden"]
