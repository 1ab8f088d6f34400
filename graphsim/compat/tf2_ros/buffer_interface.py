"""tf2_ros.buffer_interface: Buffer.transform() and the conversions it looks up by type.

tf2_geometry_msgs registers its do_transform_* functions here when imported, as in tf2_ros.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, ClassVar

from graphsim.compat.tf2_py import TransformException
from graphsim.timebase import Duration

NO_WAIT = Duration()  # a lookup that does not wait (tf2_ros's default timeout)


class TypeException(TransformException):
    """No conversion is registered for the type given to Buffer.transform()."""


class TransformRegistration:
    """Type -> function(object, transform) -> transformed object (a registry shared by every buffer)."""

    __type_map: ClassVar[dict[type, Callable[[Any, Any], Any]]] = {}

    def add(self, key: type, callback: Callable[[Any, Any], Any]) -> None:
        TransformRegistration.__type_map[key] = callback

    def get(self, key: type) -> Callable[[Any, Any], Any]:
        if key not in TransformRegistration.__type_map:
            raise TypeException(f"Type {key} is not loaded or supported")
        return TransformRegistration.__type_map[key]


class BufferInterface:
    """The transform() half of a buffer; Buffer supplies lookup_transform()."""

    def __init__(self) -> None:
        self.registration = TransformRegistration()

    def lookup_transform(self, target_frame: str, source_frame: str, time: Any,
                         timeout: Duration = NO_WAIT) -> Any:
        raise NotImplementedError

    def transform(self, object_stamped: Any, target_frame: str, timeout: Duration = NO_WAIT,
                  new_type: Any = None) -> Any:
        """object_stamped (a PointStamped, PoseStamped, Vector3Stamped, ...) in target_frame, at its stamp."""
        do_transform = self.registration.get(type(object_stamped))
        transform = self.lookup_transform(target_frame, object_stamped.header.frame_id,
                                          object_stamped.header.stamp, timeout)
        result = do_transform(object_stamped, transform)
        if new_type is not None and not isinstance(result, new_type):
            raise TypeException(f"cannot convert {type(result).__name__} to {new_type}")
        return result
