"""rclpy.lifecycle.node: LifecycleNode, rcl_lifecycle's default state machine.

A transition (configure, cleanup, activate, deactivate, shutdown) goes from a primary state through its
transition state, where the node's callback runs: SUCCESS reaches the goal state, FAILURE goes back,
ERROR goes to errorprocessing, where on_error decides (SUCCESS: unconfigured; else finalized). Each step
is published on ~/transition_event, and the node serves ~/change_state, ~/get_state,
~/get_available_states, ~/get_available_transitions and ~/get_transition_graph.
"""

from __future__ import annotations

import traceback
from enum import IntEnum
from typing import Any, NamedTuple

from graphsim.compat.rclpy.lifecycle.managed_entity import ManagedEntity
from graphsim.compat.rclpy.node import Node
from graphsim.errors import RclError


class TransitionCallbackReturn(IntEnum):
    """What a transition callback returns (lifecycle_msgs/Transition's TRANSITION_CALLBACK_*)."""

    SUCCESS = 97
    FAILURE = 98
    ERROR = 99


class LifecycleState(NamedTuple):
    state_id: int
    label: str


_LABELS = {0: "unknown", 1: "unconfigured", 2: "inactive", 3: "active", 4: "finalized", 10: "configuring",
           11: "cleaningup", 12: "shuttingdown", 13: "activating", 14: "deactivating", 15: "errorprocessing"}
UNCONFIGURED, INACTIVE, ACTIVE, FINALIZED, ERRORPROCESSING = 1, 2, 3, 4, 15
# The primary transitions: (id, label, from, through the transition state, its callback, on success, on failure).
_PRIMARY = (
    (1, "configure", UNCONFIGURED, 10, "on_configure", INACTIVE, UNCONFIGURED),
    (2, "cleanup", INACTIVE, 11, "on_cleanup", UNCONFIGURED, INACTIVE),
    (3, "activate", INACTIVE, 13, "on_activate", ACTIVE, INACTIVE),
    (4, "deactivate", ACTIVE, 14, "on_deactivate", INACTIVE, ACTIVE),
    (5, "shutdown", UNCONFIGURED, 12, "on_shutdown", FINALIZED, FINALIZED),
    (6, "shutdown", INACTIVE, 12, "on_shutdown", FINALIZED, FINALIZED),
    (7, "shutdown", ACTIVE, 12, "on_shutdown", FINALIZED, FINALIZED),
)
# Out of a transition state: the ids of its success, failure and error transitions.
_RESULT_IDS = {10: 10, 11: 20, 12: 50, 13: 30, 14: 40, 15: 60}
_RESULT_LABELS = ("transition_success", "transition_failure", "transition_error")


def _graph() -> list[tuple[int, str, int, int]]:
    """Every transition of the default machine as (id, label, start, goal)."""
    edges = [(t, label, start, via) for t, label, start, via, _, _, _ in _PRIMARY]
    seen = set()
    for _, _, _, via, _, ok, back in _PRIMARY:
        if via in seen:
            continue
        seen.add(via)
        base = _RESULT_IDS[via]
        edges += [(base, _RESULT_LABELS[0], via, ok), (base + 1, _RESULT_LABELS[1], via, back),
                  (base + 2, _RESULT_LABELS[2], via, ERRORPROCESSING)]
    base = _RESULT_IDS[ERRORPROCESSING]
    edges += [(base, _RESULT_LABELS[0], ERRORPROCESSING, UNCONFIGURED),
              (base + 1, _RESULT_LABELS[1], ERRORPROCESSING, FINALIZED),
              (base + 2, _RESULT_LABELS[2], ERRORPROCESSING, FINALIZED)]
    return edges


class _StateMachine:
    """The node's current state, and whether its services exist (rclpy's pybind11 state machine)."""

    def __init__(self, with_services: bool) -> None:
        self.state = UNCONFIGURED
        self.service_change_state = self.service_get_state = with_services
        self.service_get_available_states = self.service_get_available_transitions = with_services
        self.service_get_transition_graph = with_services

    @property
    def current_state(self) -> tuple[int, str]:
        return self.state, _LABELS[self.state]


class LifecycleNodeMixin(ManagedEntity):
    """The lifecycle part of LifecycleNode: the state machine, its triggers, callbacks and managed entities.

    The default callbacks succeed; on_activate and on_deactivate also switch the managed entities (a
    lifecycle publisher publishes only while active), so an override should call super().
    """

    # Given by the Node it is mixed into.
    get_name: Any
    get_logger: Any
    get_clock: Any

    def _init_lifecycle(self, enable_communication_interface: bool) -> None:
        if not isinstance(enable_communication_interface, bool):
            raise TypeError(f"enable_communication_interface must be a bool, got {enable_communication_interface!r}")
        self._state_machine = _StateMachine(enable_communication_interface)
        self._managed_entities: list[Any] = []
        self._transition_events: Any = None
        if enable_communication_interface:
            self._make_interface()

    # -- triggers ----------------------------------------------------------------------------
    def trigger_configure(self) -> TransitionCallbackReturn:
        return self._trigger_by_label("configure")

    def trigger_cleanup(self) -> TransitionCallbackReturn:
        return self._trigger_by_label("cleanup")

    def trigger_activate(self) -> TransitionCallbackReturn:
        return self._trigger_by_label("activate")

    def trigger_deactivate(self) -> TransitionCallbackReturn:
        return self._trigger_by_label("deactivate")

    def trigger_shutdown(self) -> TransitionCallbackReturn:
        return self._trigger_by_label("shutdown")

    def _trigger_by_label(self, label: str) -> TransitionCallbackReturn:
        for row in _PRIMARY:
            if row[1] == label and row[2] == self._state_machine.state:
                return self.__run_transition(row)
        raise RclError(f"lifecycle node {self.get_name()}: no transition {label!r} from state "
                       f"{_LABELS[self._state_machine.state]!r}; available: {self._available_labels()}")

    def _trigger_by_id(self, transition_id: int) -> TransitionCallbackReturn | None:
        for row in _PRIMARY:
            if row[0] == transition_id and row[2] == self._state_machine.state:
                return self.__run_transition(row)
        return None

    def _available_labels(self) -> list[str]:
        return [row[1] for row in _PRIMARY if row[2] == self._state_machine.state]

    def __run_transition(self, row: tuple[Any, ...]) -> TransitionCallbackReturn:
        transition_id, label, start, via, callback, ok, back = row
        self.__move_to(transition_id, label, via)
        verdict = self.__call_back(callback, LifecycleState(start, _LABELS[start]))
        base = _RESULT_IDS[via]
        if verdict == TransitionCallbackReturn.SUCCESS:
            self.__move_to(base, _RESULT_LABELS[0], ok)
        elif verdict == TransitionCallbackReturn.FAILURE:
            self.__move_to(base + 1, _RESULT_LABELS[1], back)
        else:
            self.__move_to(base + 2, _RESULT_LABELS[2], ERRORPROCESSING)
            handled = self.__call_back("on_error", LifecycleState(via, _LABELS[via]))
            base = _RESULT_IDS[ERRORPROCESSING]
            if handled == TransitionCallbackReturn.SUCCESS:
                self.__move_to(base, _RESULT_LABELS[0], UNCONFIGURED)
            else:
                self.__move_to(base + 1 if handled == TransitionCallbackReturn.FAILURE else base + 2,
                           _RESULT_LABELS[1 if handled == TransitionCallbackReturn.FAILURE else 2], FINALIZED)
        return verdict

    def __call_back(self, name: str, state: LifecycleState) -> TransitionCallbackReturn:
        """A transition callback's verdict; one that raises, or returns something else, is an ERROR."""
        try:
            verdict = getattr(self, name)(state)
        except Exception:
            self.get_logger().error(f"{name} raised:\n{traceback.format_exc().rstrip()}")
            return TransitionCallbackReturn.ERROR
        if verdict not in (TransitionCallbackReturn.SUCCESS, TransitionCallbackReturn.FAILURE,
                           TransitionCallbackReturn.ERROR):
            self.get_logger().error(f"{name} returned {verdict!r}, not a TransitionCallbackReturn: taken as ERROR")
            return TransitionCallbackReturn.ERROR
        return TransitionCallbackReturn(verdict)

    def __move_to(self, transition_id: int, label: str, goal: int) -> None:
        start = self._state_machine.state
        self._state_machine.state = goal
        if self._transition_events is not None:
            from graphsim.msgs.lifecycle_msgs import State, Transition, TransitionEvent

            self._transition_events.publish(TransitionEvent(
                timestamp=self.get_clock().now().nanoseconds, transition=Transition(id=transition_id, label=label),
                start_state=State(id=start, label=_LABELS[start]), goal_state=State(id=goal, label=_LABELS[goal])))

    # -- default callbacks: succeed; activation switches the managed entities ---------------------
    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        for entity in self._managed_entities:
            entity.on_activate(state)
        return TransitionCallbackReturn.SUCCESS

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        for entity in self._managed_entities:
            entity.on_deactivate(state)
        return TransitionCallbackReturn.SUCCESS

    def add_managed_entity(self, entity: ManagedEntity) -> None:
        if not isinstance(entity, ManagedEntity):
            raise TypeError(f"a managed entity must be a ManagedEntity, got {type(entity).__name__}")
        self._managed_entities.append(entity)

    def create_lifecycle_publisher(self, *args: Any, **kwargs: Any) -> Any:
        from graphsim.compat.rclpy.lifecycle.publisher import LifecyclePublisher

        if "publisher_class" in kwargs:
            raise TypeError("create_lifecycle_publisher() makes a LifecyclePublisher: do not pass publisher_class")
        publisher = self.create_publisher(*args, publisher_class=LifecyclePublisher, **kwargs)  # type: ignore[attr-defined]
        self._managed_entities.append(publisher)
        return publisher

    def destroy_lifecycle_publisher(self, publisher: Any) -> bool:
        if publisher in self._managed_entities:
            self._managed_entities.remove(publisher)
        return bool(self.destroy_publisher(publisher))  # type: ignore[attr-defined]

    # -- the communication interface ------------------------------------------------------------
    def _make_interface(self) -> None:
        from graphsim.msgs.lifecycle_msgs import (
            ChangeState,
            GetAvailableStates,
            GetAvailableTransitions,
            GetState,
            State,
            TransitionDescription,
            TransitionEvent,
        )

        def state_msg(state_id: int) -> Any:
            return State(id=state_id, label=_LABELS[state_id])

        def description(edge: tuple[int, str, int, int]) -> Any:
            from graphsim.msgs.lifecycle_msgs import Transition

            return TransitionDescription(transition=Transition(id=edge[0], label=edge[1]),
                                         start_state=state_msg(edge[2]), goal_state=state_msg(edge[3]))

        def change_state(req: Any, res: Any) -> Any:
            if req.transition.id == 0 and req.transition.label:
                try:
                    verdict: Any = self._trigger_by_label(req.transition.label)
                except RclError:
                    verdict = None
            else:
                verdict = self._trigger_by_id(req.transition.id)
            res.success = verdict == TransitionCallbackReturn.SUCCESS
            return res

        def get_state(req: Any, res: Any) -> Any:
            res.current_state = state_msg(self._state_machine.state)
            return res

        def available_states(req: Any, res: Any) -> Any:
            res.available_states = [state_msg(s) for s in _LABELS]
            return res

        def available_transitions(req: Any, res: Any) -> Any:
            state = self._state_machine.state
            res.available_transitions = [description(e) for e in _graph() if e[2] == state and e[0] < 10]
            return res

        def transition_graph(req: Any, res: Any) -> Any:
            res.available_transitions = [description(e) for e in _graph()]
            return res

        make = self.create_service  # type: ignore[attr-defined]
        self._service_change_state = make(ChangeState, "~/change_state", change_state)
        self._service_get_state = make(GetState, "~/get_state", get_state)
        self._service_get_available_states = make(GetAvailableStates, "~/get_available_states", available_states)
        self._service_get_available_transitions = make(GetAvailableTransitions, "~/get_available_transitions",
                                                       available_transitions)
        self._service_get_transition_graph = make(GetAvailableTransitions, "~/get_transition_graph",
                                                  transition_graph)
        self._transition_events = self.create_publisher(  # type: ignore[attr-defined]
            TransitionEvent, "~/transition_event", 10)


class LifecycleNode(LifecycleNodeMixin, Node):
    """rclpy's LifecycleNode(node_name, *, enable_communication_interface=True, **Node's options)."""

    def __init__(self, node_name: str, *, enable_communication_interface: bool = True, **kwargs: Any) -> None:
        Node.__init__(self, node_name, **kwargs)
        self._init_lifecycle(enable_communication_interface)


__all__ = ["LifecycleNode", "LifecycleNodeMixin", "LifecycleState", "TransitionCallbackReturn"]
