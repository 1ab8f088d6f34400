"""rclpy.validate_node_name."""

from graphsim.names import validate_node_name as _validate


def validate_node_name(node_name: str) -> bool:
    """True, or InvalidNodeNameException with rmw's words."""
    _validate(node_name)
    return True


__all__ = ["validate_node_name"]
