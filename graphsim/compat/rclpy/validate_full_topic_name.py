"""rclpy.validate_full_topic_name."""

from graphsim.names import validate_full_topic_name as _validate


def validate_full_topic_name(name: str, *, is_service: bool = False) -> bool:
    """True, or InvalidTopicNameException / InvalidServiceNameException with rmw's words."""
    _validate(name, what="service name" if is_service else "topic name")
    return True


__all__ = ["validate_full_topic_name"]
