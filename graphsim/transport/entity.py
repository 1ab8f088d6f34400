"""Layer 3: what rclpy's node entities (publishers, subscriptions, timers, services, clients, guard conditions)
share: destroy(), and `with` blocks that end with it."""

from __future__ import annotations

from typing import Any, ClassVar

from mypy_extensions import mypyc_attr


@mypyc_attr(allow_interpreted_subclasses=True)
class NodeEntity:
    """destroy() asks the owning node's destroy_* (so the node forgets it, as rclpy's does)."""

    __slots__ = ()  # the pure build's: its subclasses' slots stay the only storage (see setup.py)
    _destroy_with: ClassVar[str]  # the node's method that destroys one of these
    owner: Any

    def destroy(self) -> None:
        getattr(self.owner, self._destroy_with)(self)

    def __enter__(self) -> Any:
        return self

    def __exit__(self, *exc: object) -> None:
        self.destroy()
