"""rclpy.validate_namespace."""

from graphsim.names import check_namespace


def validate_namespace(namespace: str) -> bool:
    """True, or InvalidNamespaceException with rmw's words (a namespace here must be absolute)."""
    check_namespace(namespace)
    return True


__all__ = ["validate_namespace"]
