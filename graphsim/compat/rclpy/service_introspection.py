"""rclpy.service_introspection."""

from enum import IntEnum


class ServiceIntrospectionState(IntEnum):
    OFF = 0
    METADATA = 1
    CONTENTS = 2


__all__ = ["ServiceIntrospectionState"]
