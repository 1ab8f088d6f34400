"""rclpy.waitable: NumberOfEntities, and the Waitable base class.

graphsim's own waitables (action servers and clients, QoS event handlers) are dispatched by its executors.
A Waitable of your own puts rcl handles into rcl's wait set (add_to_wait_set), which graphsim does not
model, so Node.add_waitable refuses one with the fix: a guard condition or a timer wakes an executor the
same way.
"""

from __future__ import annotations

from typing import Any


class NumberOfEntities:
    """How many of each rcl entity a waitable adds to a wait set."""

    __slots__ = ("num_clients", "num_events", "num_guard_conditions", "num_services", "num_subscriptions",
                 "num_timers")
    _ORDER = ("num_subscriptions", "num_guard_conditions", "num_timers", "num_clients", "num_services",
              "num_events")  # rclpy's, the constructor's

    def __init__(self, num_subs: int = 0, num_gcs: int = 0, num_timers: int = 0, num_clients: int = 0,
                 num_services: int = 0, num_events: int = 0) -> None:
        self.num_subscriptions = num_subs
        self.num_guard_conditions = num_gcs
        self.num_timers = num_timers
        self.num_clients = num_clients
        self.num_services = num_services
        self.num_events = num_events

    def __add__(self, other: NumberOfEntities) -> NumberOfEntities:
        return NumberOfEntities(*(getattr(self, s) + getattr(other, s) for s in self._ORDER))

    def __iadd__(self, other: NumberOfEntities) -> NumberOfEntities:
        for s in self.__slots__:
            setattr(self, s, getattr(self, s) + getattr(other, s))
        return self

    def __eq__(self, other: object) -> bool:
        return isinstance(other, NumberOfEntities) and all(getattr(self, s) == getattr(other, s)
                                                            for s in self.__slots__)

    def __repr__(self) -> str:
        return f"<NumberOfEntities({', '.join(f'{s}={getattr(self, s)}' for s in self._ORDER)})>"


class Waitable:
    """Base class of rclpy's waitables: subclasses implement is_ready, take_data, execute,
    get_num_entities and add_to_wait_set (see the module's docstring for what graphsim runs)."""

    def __init__(self, callback_group: Any) -> None:
        self._futures: list[Any] = []
        self.callback_group = callback_group
        self.callback_group.add_entity(self)
        self._executor_event = False

    def add_future(self, future: Any) -> None:
        self._futures.append(future)

    def remove_future(self, future: Any) -> None:
        self._futures.remove(future)

    def is_ready(self, wait_set: Any) -> bool:
        raise NotImplementedError("Must be implemented by subclass")

    def take_data(self) -> Any:
        raise NotImplementedError("Must be implemented by subclass")

    async def execute(self, taken_data: Any) -> None:
        raise NotImplementedError("Must be implemented by subclass")

    def get_num_entities(self) -> NumberOfEntities:
        raise NotImplementedError("Must be implemented by subclass")

    def add_to_wait_set(self, wait_set: Any) -> None:
        raise NotImplementedError("Must be implemented by subclass")

    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> None:
        return None
