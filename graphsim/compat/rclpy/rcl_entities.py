"""The entities of rclpy's C extension (`_rclpy.Subscription`, `Client`, `Service`, `Timer`, `GuardCondition`,
`EventHandle`, `WaitSet`) that a program's own Waitable makes and puts in its wait set, as rclpy's entity
classes do inside.

Each is a graphsim entity of its node (or, for a timer or guard condition, of its context) that no executor
dispatches by itself: it joins the graph (so its node's peers see and reach it) and tells its node's
executor when it may have work, and the program takes that work through the C API's calls (take_message,
take_response, service_take_request, call_timer), from a Waitable's take_data. A timer's or guard
condition's executor is whichever builds a wait cycle with it in its wait set (see rclpy.waitable).
An EventHandle takes one QoS status of a publisher or subscription itself; a WaitSet of a program's own
waits on any of these in simulated time.
"""

from __future__ import annotations

from typing import Any

from graphsim.compat.rclpy.waitable import WaitSet as _WaitSet
from graphsim.errors import GraphsimError, InvalidHandleError
from graphsim.kernel_errors import InvalidArgumentTypeError
from graphsim.msgs import check_interface
from graphsim.qos import QoSProfile
from graphsim.transport.entity import Notifiable, Waker
from graphsim.transport.guards import GuardCondition as _GuardCondition
from graphsim.transport.services import Client as _Client
from graphsim.transport.services import Service as _Service
from graphsim.transport.services import rmw_service_info_t
from graphsim.transport.timers import Timer as _Timer
from graphsim.transport.topics import Subscription as _Subscription


def _node_of(handle: Any) -> Any:
    node = getattr(handle, "_entity", handle)  # node.handle stands for the node
    if not hasattr(node, "_service_channels"):
        raise InvalidArgumentTypeError(f"expected a node's handle (node.handle), got {handle!r}")
    node._check_node_alive()
    return node


def _qos(profile: Any) -> QoSProfile:
    """A QoSProfile from what rclpy passes its C extension (qos.get_c_qos_profile())."""
    if isinstance(profile, QoSProfile):
        return profile
    to_dict = getattr(profile, "to_dict", None)
    if to_dict is None:
        raise InvalidArgumentTypeError(f"expected a QoS profile (qos.get_c_qos_profile()), got {profile!r}")
    return QoSProfile(**to_dict())


class _Entity:
    """What every C-level entity has: `with entity:` holds it (InvalidHandle once destroyed)."""

    _entity: Any
    _destroyed = False

    def __enter__(self) -> Any:
        if self._destroyed:
            raise InvalidHandleError(f"{type(self).__name__} was destroyed: its handle is no longer valid")
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def destroy_when_not_in_use(self) -> None:
        if not self._destroyed:
            self._destroyed = True
            self._destroy()

    def _destroy(self) -> None:
        raise NotImplementedError

    def _check(self) -> None:
        if self._destroyed:
            raise InvalidHandleError(f"{type(self).__name__} was destroyed; create a new one")


def _ignore(*_: Any) -> None:
    """The callback of an entity nobody dispatches (its work is taken through the C API)."""


class Subscription(_Entity):
    """_rclpy.Subscription(node_handle, msg_type, topic, qos)."""

    def __init__(self, node_handle: Any, msg_type: type, topic: str, qos_profile: Any) -> None:
        node = self._node = _node_of(node_handle)
        check_interface(msg_type, "message", f"the subscription on {topic!r}")
        name = node.resolve_topic_name(topic)
        graph = node._topic_graph
        self._entity = _Subscription(graph, node, msg_type, name, _ignore, _qos(qos_profile),
                                     node._entity_id("rcl_subscription", name),
                                     callback_group=node.default_callback_group, with_message_info=True)
        graph.resolve_subscription(self._entity)
        graph.add_subscription(self._entity)

    def get_topic_name(self) -> str:
        return str(self._entity.topic_name)

    def take_message(self, msg_type: type, raw: bool) -> tuple[Any, dict[str, int]] | None:
        """The oldest sample and its message info, or None when there is none (rcl's take)."""
        self._check()
        job = self._entity.take()
        if job is None:
            return None
        msg, info = job[1]
        if raw:
            from graphsim.msgs.cdr import serialize

            return serialize(msg), info
        return msg, info

    def _destroy(self) -> None:
        self._entity._kill("destroyed")
        self._node._topic_graph.remove(self._entity)


class Client(_Entity):
    """_rclpy.Client(node_handle, srv_type, srv_name, qos)."""

    def __init__(self, node_handle: Any, srv_type: type, srv_name: str, qos_profile: Any) -> None:
        node = _node_of(node_handle)
        check_interface(srv_type, "service", f"the client of {srv_name!r}")
        name = node.resolve_topic_name(srv_name, what="service name")
        self._entity = _Client(node._service_channels, node, srv_type, name, _qos(qos_profile),
                               node._entity_id("rcl_client", name), callback_group=node.default_callback_group)
        self._entity._attach()

    def service_server_is_available(self) -> bool:
        return bool(self._entity.service_is_ready())

    def send_request(self, request: Any) -> int:
        """Send `request`: its sequence number (the response's request_id.sequence_number)."""
        self._check()
        return int(self._entity.send_request(request))

    def take_response(self, response_type: type) -> tuple[rmw_service_info_t | None, Any]:
        """(header, response) of the oldest response come, or (None, None)."""
        self._check()
        return self._entity.take_response(response_type)  # type: ignore[no-any-return]

    def _destroy(self) -> None:
        self._entity._destroy()


class Service(_Entity):
    """_rclpy.Service(node_handle, srv_type, srv_name, qos)."""

    def __init__(self, node_handle: Any, srv_type: type, srv_name: str, qos_profile: Any) -> None:
        node = _node_of(node_handle)
        check_interface(srv_type, "service", f"the service {srv_name!r}")
        name = node.resolve_topic_name(srv_name, what="service name")
        self._entity = _Service(node._service_channels, node, srv_type, name, _ignore, _qos(qos_profile),
                                node._entity_id("rcl_service", name), callback_group=node.default_callback_group)
        self._entity._attach()

    def service_take_request(self, request_type: type) -> tuple[Any, rmw_service_info_t | None]:
        """(request, header) of the oldest request come, or (None, None)."""
        self._check()
        return self._entity.service_take_request(request_type)  # type: ignore[no-any-return]

    def send_response(self, response: Any, header: rmw_service_info_t) -> None:
        self._check()
        self._entity.send_response(response, header)

    def _destroy(self) -> None:
        self._entity._destroy()


class _ContextOwner:
    """The owner of a timer or guard condition made on a context, not a node: its executor is the one
    whose wait set it was last put in (rclpy.waitable's WaitSet sets `_waker.executor`)."""

    follows_wait_sets = True

    def __init__(self, name: str) -> None:
        self.fqn = name
        self._waker = Waker()


class Timer(_Entity):
    """_rclpy.Timer(clock_handle, context_handle, period_nsec, autostart)."""

    def __init__(self, clock_handle: Any, context_handle: Any, period_nsec: int, autostart: bool = True) -> None:
        clock = getattr(clock_handle, "_entity", clock_handle)
        context = getattr(context_handle, "_entity", context_handle)
        period = int(period_nsec)
        if period < 0:
            raise ValueError(f"timer period must be >= 0 ns, got {period}")
        kernel = context.world.kernel
        self._entity = _Timer(kernel, _ContextOwner("_rcl_timer"), period, _ignore, f"rcl_timer:{period}ns",
                              callback_group=None, autostart=autostart, clock=clock)

    def call_timer(self) -> None:
        """Take the call that is due (the next is one period on), as rcl_timer_call does."""
        self._check()
        self._entity.take()

    def is_timer_ready(self) -> bool:
        return bool(self._entity.is_ready())

    def is_timer_canceled(self) -> bool:
        return bool(self._entity.is_canceled())

    def cancel_timer(self) -> None:
        self._entity.cancel()

    def reset_timer(self) -> None:
        self._entity.reset()

    def get_timer_period(self) -> int:
        return int(self._entity.timer_period_ns)

    def change_timer_period(self, period_nsec: int) -> None:
        self._entity.timer_period_ns = period_nsec

    def time_until_next_call(self) -> int | None:
        return self._entity.time_until_next_call()  # type: ignore[no-any-return]

    def time_since_last_call(self) -> int:
        return int(self._entity.time_since_last_call())

    def _destroy(self) -> None:
        self._entity._destroy()


class GuardCondition(_Entity):
    """_rclpy.GuardCondition(context_handle): triggered by trigger_guard_condition(); a wait that sees it
    triggered consumes the trigger, as rcl_wait does."""

    consumed_by_wait = True

    def __init__(self, context_handle: Any) -> None:
        self._entity = _GuardCondition(_ContextOwner("_rcl_guard_condition"), None, "rcl_guard_condition",
                                       callback_group=None)

    def trigger_guard_condition(self) -> None:
        self._check()
        self._entity.trigger()

    def _destroy(self) -> None:
        self._entity._destroy()


_PUBLISHER_EVENTS = ("deadline", "liveliness", "incompatible_qos", "incompatible_type", "matched")
_SUBSCRIPTION_EVENTS = ("deadline", "liveliness", "incompatible_qos", "message_lost", "incompatible_type",
                        "matched")


def _empty_status(endpoint: Any, kind: str) -> Any:
    """The status of `kind` before anything happened: every count 0 (and last_policy_kind INVALID)."""
    from graphsim.qos import QoSPolicyKind
    from graphsim.transport import events as ev
    from graphsim.transport.topics import Publisher

    offered = isinstance(endpoint, Publisher)
    if kind == "deadline":
        return (ev.QoSOfferedDeadlineMissedInfo if offered else ev.QoSRequestedDeadlineMissedInfo)(0, 0)
    if kind == "liveliness":
        return ev.QoSLivelinessLostInfo(0, 0) if offered else ev.QoSLivelinessChangedInfo(0, 0, 0, 0)
    if kind == "incompatible_qos":
        cls = ev.QoSOfferedIncompatibleQoSInfo if offered else ev.QoSRequestedIncompatibleQoSInfo
        return cls(0, 0, QoSPolicyKind.INVALID)
    if kind == "message_lost":
        return ev.QoSMessageLostInfo(0, 0)
    if kind == "matched":
        return (ev.QoSPublisherMatchedInfo if offered else ev.QoSSubscriptionMatchedInfo)(0, 0, 0, 0)
    raise NotImplementedError(f"graphsim keeps no status for the {kind} event")  # as rclpy's take_event may


class EventHandle(_Entity):
    """_rclpy.EventHandle(endpoint_handle, event_type): one QoS status of a publisher or subscription, taken
    with take_event() (ready in a wait set while a status came since the last take)."""

    def __init__(self, endpoint_handle: Any, event_type: int) -> None:
        from graphsim.transport.events import EventQueue, PublisherEventCallbacks, SubscriptionEventCallbacks
        from graphsim.transport.topics import Publisher

        endpoint = self._endpoint = getattr(endpoint_handle, "_entity", endpoint_handle)
        offered = isinstance(endpoint, Publisher)
        kinds = _PUBLISHER_EVENTS if offered else _SUBSCRIPTION_EVENTS
        if not 0 <= int(event_type) < len(kinds):
            raise ValueError(f"event_type {event_type!r} is not an rcl {'publisher' if offered else 'subscription'} "
                             "event type; use a QoSPublisherEventType or QoSSubscriptionEventType")
        self.kind = kinds[int(event_type)]
        events = endpoint.events
        if events is None:  # an endpoint made without event callbacks: a queue that only this handle reads
            callbacks = PublisherEventCallbacks() if offered else SubscriptionEventCallbacks()
            events = endpoint.events = EventQueue(endpoint.owner, endpoint.entity_id, callbacks,
                                                  endpoint.callback_group)
            endpoint.owner._add_events(events)
        self._entity = events.tap(self.kind)

    def take_event(self) -> Any:
        self._check()
        status = self._entity.take()
        return status if status is not None else _empty_status(self._endpoint, self.kind)

    def _destroy(self) -> None:
        self._entity.queue.untap(self._entity)


class _WaitRelay(Notifiable):
    """An executor line that also wakes a wait set's wait (set on a waker for the wait's length)."""

    def __init__(self, executor: Any, wake: Any) -> None:
        self.executor = executor
        self.wake = wake

    def notify(self) -> None:
        self.executor.notify()
        self.wake()

    def notify_last(self) -> None:
        self.executor.notify_last()
        self.wake()


class WaitSet(_WaitSet):
    """_rclpy.WaitSet(n_subscriptions, n_guard_conditions, n_timers, n_clients, n_services, n_events, context):
    a wait set of a program's own; wait(timeout_ns) blocks, in simulated time, until one of its entities
    is ready or the timeout passes (negative: no timeout; 0: only look)."""

    def __init__(self, number_of_subscriptions: int = 0, number_of_guard_conditions: int = 0,
                 number_of_timers: int = 0, number_of_clients: int = 0, number_of_services: int = 0,
                 number_of_events: int = 0, context: Any = None) -> None:
        context = getattr(context, "_entity", context)
        world = getattr(context, "world", None)
        if world is None:
            raise InvalidArgumentTypeError(f"expected a context's handle (context.handle), got {context!r}")
        self._kernel = world.kernel
        super().__init__(self._kernel.now)

    def wait(self, timeout: int = -1) -> None:
        from graphsim.kernel import current_thread

        if isinstance(timeout, bool) or not isinstance(timeout, int) or not -2**63 <= timeout < 2**63:
            raise TypeError(f"WaitSet.wait() takes a timeout in int64 nanoseconds (negative: none, 0: only look), "
                            f"got {timeout!r}")
        kernel = self._kernel
        deadline = None if timeout < 0 else kernel.now + timeout
        while True:
            self._now = kernel.now
            self._wait()
            assert self._ready is not None
            if any(any(flags) for flags in self._ready.values()) or (deadline is not None and kernel.now >= deadline):
                return
            if current_thread() is None:
                raise GraphsimError("WaitSet.wait() blocks in simulated time, so it must run in a program or callback")
            self._block(None if deadline is None else deadline - kernel.now)

    def _block(self, timeout_ns: int | None) -> None:
        """Until an entity of the set tells its executor something (or the timeout): each entity's waker
        carries a relay for as long as this wait lasts."""
        kernel = self._kernel
        signal = kernel.signal()

        def wake() -> None:
            if not signal.triggered:
                signal.succeed()

        wakers: list[tuple[Any, _WaitRelay]] = []
        for entities in self._entities.values():
            for entity in entities:
                owner = getattr(entity, "owner", None) or getattr(getattr(entity, "queue", None), "owner", None)
                waker = getattr(owner, "_waker", None)
                if waker is not None and all(w is not waker for w, _ in wakers):
                    relay = _WaitRelay(waker.executor, wake)
                    wakers.append((waker, relay))
                    waker.executor = relay
        try:
            kernel.block(signal, timeout_ns)
        finally:
            for waker, relay in wakers:
                if waker.executor is relay:  # unless the node moved meanwhile
                    waker.executor = relay.executor
