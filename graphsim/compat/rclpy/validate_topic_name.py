"""rclpy.validate_topic_name."""

from graphsim.names import validate_topic_name as _validate


def validate_topic_name(name: str, *, is_service: bool = False) -> bool:
    """True, or InvalidTopicNameException / InvalidServiceNameException with rcl's words."""
    _validate(name, what="service name" if is_service else "topic name")
    return True


__all__ = ["validate_topic_name"]
