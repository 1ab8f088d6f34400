"""rclpy.lifecycle.managed_entity: what a lifecycle node switches on and off with its state."""

from __future__ import annotations

from collections.abc import Callable
from functools import wraps
from typing import Any


class ManagedEntity:
    """An entity told of its node's transitions; each hook returns a TransitionCallbackReturn."""

    def on_configure(self, state: Any) -> Any:
        return _success()

    def on_cleanup(self, state: Any) -> Any:
        return _success()

    def on_shutdown(self, state: Any) -> Any:
        return _success()

    def on_activate(self, state: Any) -> Any:
        return _success()

    def on_deactivate(self, state: Any) -> Any:
        return _success()

    def on_error(self, state: Any) -> Any:
        return _success()


class SimpleManagedEntity(ManagedEntity):
    """Enabled while its node is active."""

    def __init__(self) -> None:
        self._enabled = False

    @property
    def is_activated(self) -> bool:
        return self._enabled

    def on_activate(self, state: Any) -> Any:
        self._enabled = True
        return _success()

    def on_deactivate(self, state: Any) -> Any:
        self._enabled = False
        return _success()

    @staticmethod
    def when_enabled(wrapped: Callable[..., Any] | None = None, *,
                     when_not_enabled: Callable[[], Any] | None = None) -> Any:
        """Decorate a method so it runs only while the entity is activated (else when_not_enabled())."""
        def decorator(method: Callable[..., Any]) -> Callable[..., Any]:
            @wraps(method)
            def only_when_enabled(self: SimpleManagedEntity, *args: Any, **kwargs: Any) -> Any:
                if not self._enabled:
                    return when_not_enabled() if when_not_enabled is not None else None
                return method(self, *args, **kwargs)
            return only_when_enabled
        return decorator(wrapped) if wrapped is not None else decorator


def _success() -> Any:
    from graphsim.compat.rclpy.lifecycle.node import TransitionCallbackReturn

    return TransitionCallbackReturn.SUCCESS


__all__ = ["ManagedEntity", "SimpleManagedEntity"]
