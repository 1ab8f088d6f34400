"""rclpy.expand_topic_name."""

from graphsim.names import check_namespace, validate_node_name
from graphsim.names import expand_topic_name as _expand


def expand_topic_name(topic_name: str, node_name: str, node_namespace: str) -> str:
    """rcl_expand_topic_name: the node name and (absolute) namespace are checked first."""
    validate_node_name(node_name)
    check_namespace(node_namespace)
    return _expand(topic_name, node_name, node_namespace)


__all__ = ["expand_topic_name"]
