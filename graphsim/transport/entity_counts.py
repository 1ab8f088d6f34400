"""rclpy's NumberOfEntities: how many of each rcl entity a waitable adds to a wait set (an action server or
client says its own; rclpy.waitable re-exports it)."""

from __future__ import annotations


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
