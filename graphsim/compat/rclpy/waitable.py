"""rclpy.waitable: NumberOfEntities, the Waitable base class, and how an executor runs a program's own.

graphsim's own waitables (action servers and clients, QoS event handlers) are dispatched by its executors.
A Waitable of a program's own (node.add_waitable) is run as rclpy's executor runs one: whenever its
executor builds a wait cycle (something of its nodes may have work), the waitable fills a wait set
(add_to_wait_set) and says whether it is ready (is_ready(wait_set)); if it is, when its turn comes its
data is taken (take_data) and execute(data) runs, a coroutine as a task, in the waitable's callback group.
The wait set holds graphsim's entities (a guard condition, subscription, timer, client or service of a
node, or its `.handle`) and answers is_ready(kind, index) from them. Like rcl's, it wakes the executor
only through those entities: a waitable whose readiness is its own state is looked at when something
else wakes the executor.
"""

from __future__ import annotations

from typing import Any

from graphsim.transport.entity import Dispatchable, Job
from graphsim.transport.entity_counts import NumberOfEntities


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


class WaitSet:
    """The wait set a Waitable fills (add_subscription, add_guard_condition, add_timer, add_client,
    add_service, add_event: each returns the entity's index) and reads (is_ready(kind, index)): whether that
    entity had work when the executor waited, at the start of this wait cycle. A guard condition of the C
    API's that a wait sees triggered is reset by it, as rcl_wait resets it."""

    _KINDS = ("subscription", "guard_condition", "timer", "client", "service", "event")

    def __init__(self, now: int, node_waker: Any = None) -> None:
        self._now = now
        self._node_waker = node_waker  # the waker of the node whose executor waits on this set
        self._entities: dict[str, list[Any]] = {kind: [] for kind in self._KINDS}
        self._consumed: list[Any] = []  # guard conditions a wait resets
        self._ready: dict[str, list[bool]] | None = None

    def _add(self, kind: str, entity: Any) -> int:
        entities = self._entities[kind]
        inner = getattr(entity, "_entity", entity)  # an entity's .handle, or a C-level entity, stands for it
        entities.append(inner)
        if getattr(entity, "consumed_by_wait", False):
            self._consumed.append(inner)
        owner: Any = getattr(inner, "owner", None)
        if self._node_waker is not None and getattr(owner, "follows_wait_sets", False):
            owner._waker.executor = self._node_waker.executor  # a context's entity tells this executor
        self._ready = None
        return len(entities) - 1

    def add_subscription(self, subscription: Any) -> int:
        return self._add("subscription", subscription)

    def add_guard_condition(self, guard_condition: Any) -> int:
        return self._add("guard_condition", guard_condition)

    def add_timer(self, timer: Any) -> int:
        return self._add("timer", timer)

    def add_client(self, client: Any) -> int:
        return self._add("client", client)

    def add_service(self, service: Any) -> int:
        return self._add("service", service)

    def add_event(self, event: Any) -> int:
        return self._add("event", event)

    def _wait(self) -> None:
        """What rcl_wait does once the set is filled: note what is ready now; reset the guard conditions
        it saw triggered."""
        now = self._now
        ready: dict[str, list[bool]] = {}
        for kind, entities in self._entities.items():
            flags = []
            for entity in entities:
                is_ready = getattr(entity, "is_ready", None)
                flags.append(bool(is_ready(now)) if callable(is_ready) else False)
            ready[kind] = flags
        for guard in self._consumed:
            guard.take()  # its trigger, taken: nothing runs for it
        self._ready = ready

    def is_ready(self, entity_type: str, index: int) -> bool:
        if entity_type not in self._entities:
            raise ValueError(f"unknown entity type {entity_type!r}; one of {', '.join(self._KINDS)}")
        entities = self._entities[entity_type]
        if not 0 <= index < len(entities):
            raise IndexError(f"no {entity_type} {index} in this wait set (it has {len(entities)})")
        if self._ready is None:
            self._wait()
        assert self._ready is not None
        return self._ready[entity_type][index]

    def get_ready_entities(self, entity_type: str) -> list[int]:
        return [i for i in range(len(self._entities.get(entity_type, ()))) if self.is_ready(entity_type, i)]

    def clear_entities(self) -> None:
        for entities in self._entities.values():
            entities.clear()
        self._consumed.clear()
        self._ready = None


class ProgramWaitable(Dispatchable):
    """A program's Waitable as its node's executor runs it (see the module's docstring). Ready once its
    is_ready(wait_set) said so, until its data is taken: a wait cycle looks at an entity again when its turn
    comes, and by then the guard condition it waited on may have been taken by its own node."""

    def __init__(self, node: Any, waitable: Any) -> None:
        self.owner = node
        self.owner_fqn = node.fqn
        self.program_waitable = waitable
        self.entity_id = node._entity_id("waitable", type(waitable).__name__)
        self.callback_group = waitable.callback_group
        self.runs = 0
        self.busy_ns = 0
        self._ready = False

    def is_ready(self, now: int) -> bool:
        if not self._ready:
            wait_set = WaitSet(now, self.owner._waker)
            self.program_waitable.add_to_wait_set(wait_set)
            wait_set._wait()
            self._ready = bool(self.program_waitable.is_ready(wait_set))
        return self._ready

    def take(self) -> Job | None:
        if not self._ready:
            return None
        self._ready = False
        return self.program_waitable.execute, (self.program_waitable.take_data(),), 0

    def _crash(self) -> None:
        self._ready = False

    def destroy(self) -> None:
        self.owner._remove_waitable(self)
