"""Layer 4: callback groups (ROS2-BEHAVIOUR C4)."""

from __future__ import annotations

from typing import Any, ClassVar

from mypy_extensions import mypyc_attr


@mypyc_attr(allow_interpreted_subclasses=True)
class CallbackGroup:
    """Base of the two group kinds; counts callbacks of the group now running, knows its entities."""

    __slots__ = ("_entities", "counts_only", "running")
    # True when beginning/ending_execution only count (these hooks, not overridden): the World's
    # executor then counts itself instead of calling them, twice per callback on the hot path.
    _hooks_only_count: ClassVar[bool] = True

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls._hooks_only_count = (cls.beginning_execution is CallbackGroup.beginning_execution
                                 and cls.ending_execution is CallbackGroup.ending_execution)

    def __init__(self) -> None:
        self.running = 0
        # The class's _hooks_only_count, per group: read per callback, and compiled an instance attribute is
        # read directly where a class attribute is looked up by name.
        self.counts_only: bool = type(self)._hooks_only_count
        # Its entities, until each is destroyed (rclpy's groups hold them weakly; graphsim's node forgets a
        # destroyed one here, so a program that makes and destroys entities in a loop stays bounded). Only
        # ever asked for membership, never iterated.
        self._entities: set[Any] = set()

    def add_entity(self, entity: Any) -> None:
        self._entities.add(entity)

    def remove_entity(self, entity: Any) -> None:
        """graphsim's: a destroyed entity leaves its group (its node's destroy_* calls this)."""
        self._entities.discard(entity)

    def has_entity(self, entity: Any) -> bool:
        return entity in self._entities

    def can_execute(self, entity: Any = None) -> bool:
        raise NotImplementedError

    def beginning_execution(self, entity: Any = None) -> bool:
        """Claim the group for a callback: False (and nothing claimed) if it cannot run now."""
        if not self.can_execute(entity):
            return False
        self.running += 1
        return True

    def ending_execution(self, entity: Any = None) -> None:
        self.running -= 1


@mypyc_attr(allow_interpreted_subclasses=True)
class MutuallyExclusiveCallbackGroup(CallbackGroup):
    """At most one callback of the group runs at a time (every node's default group)."""

    __slots__ = ()

    def can_execute(self, entity: Any = None) -> bool:
        return self.running == 0


@mypyc_attr(allow_interpreted_subclasses=True)
class ReentrantCallbackGroup(CallbackGroup):
    """No limit: callbacks, even of the same entity, may overlap."""

    __slots__ = ()

    def can_execute(self, entity: Any = None) -> bool:
        return True
