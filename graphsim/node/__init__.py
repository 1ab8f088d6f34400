"""Layer 5: Node, with rclpy's create_*/destroy_* factories.

A thin front: names are validated and expanded here, then the work is
delegated to the transport (topics, timers) and the executor layers. rclpy's
parameter API (node/parameters.py) and graph queries (node/graph.py) are
mixins of one call each onto the transport's ParameterStore and GraphView.
"""

from __future__ import annotations

import traceback
from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING, Any

from graphsim import eventkinds as kinds
from graphsim.errors import GraphsimError, InvalidHandleError
from graphsim.executor.costs import CostSpec, compile_cost
from graphsim.executor.executor import Executor, WaitSet
from graphsim.executor.groups import CallbackGroup, MutuallyExclusiveCallbackGroup
from graphsim.kernel import seconds_to_ns
from graphsim.kernel_errors import InvalidArgumentError, InvalidArgumentTypeError
from graphsim.logs import Logger
from graphsim.msgs import ServiceType, check_interface
from graphsim.names import (
    Remapping,
    expand_topic_name,
    fully_qualified_node_name,
    validate_namespace,
    validate_node_name,
)
from graphsim.node.graph import NodeGraphQueries
from graphsim.node.parameters import NodeParameters
from graphsim.qos import QoSProfile, qos_from, qos_profile_services_default
from graphsim.stats import NodeStatistics
from graphsim.timebase import Clock
from graphsim.transport.discovery import GraphView
from graphsim.transport.entity import NO_EXECUTOR, Dispatchable, Waker
from graphsim.transport.events import EventQueue, PublisherEventCallbacks, SubscriptionEventCallbacks
from graphsim.transport.guards import GuardCondition, Rate
from graphsim.transport.parameters import (
    Parameter,
    ParameterStore,
    parameter_services_of,
)
from graphsim.transport.services import Client, Service, ServiceChannels
from graphsim.transport.timers import Timer
from graphsim.transport.topics import Publisher, Subscription, TopicGraph, takes_message_info

if TYPE_CHECKING:
    from graphsim.world import World

ON_EXCEPTION = ("raise", "crash")


def _one_qos(qos_profile: QoSProfile | int, qos: QoSProfile | int | None) -> QoSProfile | int:
    if qos is None:
        return qos_profile
    if qos_profile is not qos_profile_services_default:
        raise InvalidArgumentTypeError("pass either qos_profile= or qos=, not both (they are the same setting)")
    return qos


class _RosoutSink:
    """Every log line goes to the logger's own sink (the World's, or a program's) and, as
    rcl_interfaces/Log, to the node's /rosout (G5)."""

    def __init__(self, inner: Any, node: Node) -> None:
        self._inner = inner
        self._node = node

    @property
    def now_ns(self) -> int:
        now: int = self._inner.now_ns
        return now

    def log(self, severity: Any, name: str, text: str) -> None:
        self._inner.log(severity, name, text)
        pub = self._node._rosout_publisher
        if pub is not None and not pub._blocked and not self._node._kernel.closed:
            from graphsim.msgs.rcl_interfaces import Log

            pub.publish(Log(stamp=self._node.get_clock().now().to_msg(), level=int(severity), name=name, msg=text))


class Node(NodeParameters, NodeGraphQueries):
    """A ROS 2 node in a simulated World. Create it with world.create_node()."""

    # Slots: its entities reach it (fqn, _waker) on every message. Subclasses, rclpy-style, get a dict.
    __slots__ = (
        "__weakref__",
        "_action_waitables",
        "_cached_wait_set",
        "_clients",
        "_clock",
        "_destroyed",
        "_entity_counts",
        "_event_queues",
        "_executor",
        "_fqn",
        "_graph_view",
        "_guards",
        "_kernel",
        "_logger",
        "_node_name",
        "_node_namespace",
        "_on_exception",
        "_parameters",
        "_private_executor",
        "_publishers",
        "_remapping",
        "_rosout_publisher",
        "_service_channels",
        "_services",
        "_sim_world",
        "_subscriptions",
        "_timers",
        "_topic_graph",
        "_waker",
        "crashed",
        "default_callback_group",
        "domain_id",
        "fqn",
        "gone",
        "paused",
    )

    def __init__(
        self,
        world: World,
        name: str,
        namespace: str = "",
        *,
        on_exception: str = "raise",
        remappings: Iterable[tuple[str, str]] | Sequence[str] = (),
        domain_id: int = 0,
    ) -> None:
        if on_exception not in ON_EXCEPTION:
            raise GraphsimError(f"on_exception must be 'raise' or 'crash', got {on_exception!r}")
        # Its ROS domain: endpoints in two domains never match, and the graph it sees is its domain's (rclpy's
        # ROS_DOMAIN_ID; a World's own nodes are all in domain 0).
        self.domain_id = domain_id
        self._sim_world = world
        self._graph_view: GraphView = world.graph
        self._topic_graph: TopicGraph = world.topics  # where its endpoints live (its actions' too)
        self._service_channels: ServiceChannels = world.services
        self._kernel = world.kernel
        self._node_name = validate_node_name(name)
        self._node_namespace = validate_namespace(namespace)
        self._fqn = fully_qualified_node_name(self._node_name, self._node_namespace)
        self.fqn = self._fqn  # "/ns/name"; an attribute, as the trace reads it on every event
        self._remapping = Remapping(remappings)
        self._on_exception = on_exception
        self.crashed = False
        self.paused = False  # stopped by a fault (SIGSTOP): no callback of it starts until resume()
        self.gone = False  # crashed, and its participant lease ran out: its endpoints have left the graph
        self._destroyed = False
        logger_name = ".".join([*self._node_namespace.strip("/").split("/"), self._node_name]).lstrip(".")
        self._logger = Logger(logger_name, world, world.log_levels)
        self._clock = Clock(world.kernel)
        self.default_callback_group: CallbackGroup = MutuallyExclusiveCallbackGroup()
        self._executor: Executor | None = None
        self._private_executor: Executor | None = None
        # Its entities tell its executor through this when one may have work (notify; a timer coming due,
        # notify_last); _attach_executor points it at the executor.
        self._waker = Waker()
        self._publishers: list[Publisher] = []
        self._subscriptions: list[Subscription] = []
        self._timers: list[Timer] = []
        self._guards: list[GuardCondition] = []
        self._clients: list[Client] = []
        self._services: list[Service] = []
        self._event_queues: list[EventQueue] = []
        self._action_waitables: list[Any] = []  # action servers and clients
        self._cached_wait_set: WaitSet | None = None  # see wait_set()
        self._entity_counts: dict[str, int] = {}
        self._parameters = ParameterStore(self._fqn, now=lambda: self._clock.now().to_msg())
        if self._kernel.tracing:
            self._parameters.trace = self._trace_parameter
        self._rosout_publisher: Publisher | None = None

    # -- identity --------------------------------------------------------------------
    def get_name(self) -> str:
        return self._node_name

    def get_namespace(self) -> str:
        return self._node_namespace

    def get_fully_qualified_name(self) -> str:
        return self._fqn

    def get_logger(self) -> Logger:
        return self._logger

    def get_clock(self) -> Clock:
        return self._clock

    @property
    def executor(self) -> Executor | None:
        return self._executor

    def __repr__(self) -> str:
        return f"<Node {self._fqn}>"

    def resolve_topic_name(self, topic: str, *, only_expand: bool = False, what: str = "topic name") -> str:
        fqn = expand_topic_name(topic, self._node_name, self._node_namespace, what=what)
        if only_expand or not self._remapping:
            return fqn
        return self._remapping.apply(fqn, self._node_name, self._node_namespace)

    def _trace_parameter(self, change: str, param: Parameter) -> None:
        """A parameter's declare, set or delete, as a trace event (what `graphsim ros2 ... param` reads)."""
        value = param.value
        if isinstance(value, (bytes, bytearray)):
            value = list(value)
        elif isinstance(value, (list, tuple)):
            value = [v[0] if isinstance(v, bytes) else v for v in value]
        kinds.PARAM.emit(self._kernel, self._fqn, f"param:{param.name}", change, param.type_.name, value)

    def resolve_service_name(self, service: str, *, only_expand: bool = False) -> str:
        return self.resolve_topic_name(service, only_expand=only_expand, what="service name")

    # -- factories ---------------------------------------------------------------------
    def create_publisher(
        self,
        msg_type: type,
        topic: str,
        qos_profile: QoSProfile | int,
        *,
        callback_group: CallbackGroup | None = None,
        event_callbacks: PublisherEventCallbacks | None = None,
        qos_overriding_options: Any = None,
        publisher_class: Any = None,
    ) -> Publisher:
        """rclpy's signature; `publisher_class` (a Publisher subclass, e.g. a lifecycle publisher) is what
        is made. qos_overriding_options is accepted and ignored."""
        self._check_node_alive()
        check_interface(msg_type, "message", f"the publisher on {topic!r}")
        name = self.resolve_topic_name(topic)
        qos = qos_from(qos_profile)
        group = callback_group or self.default_callback_group
        cls = publisher_class or Publisher
        pub = cls(self._topic_graph, self, msg_type, name, qos, self._entity_id("pub", name),
                  event_callbacks=event_callbacks, callback_group=group)
        pub.given_name = topic
        self._publishers.append(pub)
        self._add_events(pub.events)
        self._trace_create(pub.entity_id, "publisher", pub.type_name, pub.qos_profile, pub.gid)
        self._topic_graph.add_publisher(pub)
        return pub

    def create_subscription(
        self,
        msg_type: type,
        topic: str,
        callback: Callable[..., Any],
        qos_profile: QoSProfile | int,
        *,
        callback_group: CallbackGroup | None = None,
        event_callbacks: SubscriptionEventCallbacks | None = None,
        cost: CostSpec = None,
        qos_overriding_options: Any = None,
        raw: bool = False,
    ) -> Subscription:
        """rclpy's signature plus `cost`. The callback takes the message, or the message and its message
        info (a dict: source_timestamp, received_timestamp, publication_sequence_number,
        reception_sequence_number); raw=True hands it each message's CDR bytes instead of the message."""
        self._check_node_alive()
        check_interface(msg_type, "message", f"the subscription on {topic!r}")
        if not callable(callback):
            raise InvalidArgumentTypeError(f"subscription callback on {topic!r} must be callable, got {callback!r}")
        with_info = takes_message_info(callback, f"the subscription on {topic!r}")
        if raw:
            from graphsim.msgs.cdr import serialize

            user_callback = callback
            if with_info:
                callback = lambda msg, info: user_callback(serialize(msg), info)  # noqa: E731
            else:
                callback = lambda msg: user_callback(serialize(msg))  # noqa: E731
        name = self.resolve_topic_name(topic)
        qos = qos_from(qos_profile)
        entity_id = self._entity_id("sub", name)
        compiled = self._cost_model(cost, entity_id)
        sub = Subscription(self._topic_graph, self, msg_type, name, callback, qos, entity_id,
                           callback_group=callback_group or self.default_callback_group, cost=compiled,
                           event_callbacks=event_callbacks, with_message_info=with_info)
        sub.given_name = topic
        self._adopt_entity(self._subscriptions, sub)
        self._add_events(sub.events)
        self._topic_graph.resolve_subscription(sub)
        self._trace_create(sub.entity_id, "subscription", sub.type_name, sub.qos_profile, sub.gid)
        self._topic_graph.add_subscription(sub)
        return sub

    def create_timer(
        self,
        timer_period_sec: float,
        callback: Callable[..., Any] | None,
        callback_group: CallbackGroup | None = None,
        clock: Any = None,
        *,
        autostart: bool = True,
        cost: CostSpec = None,
    ) -> Timer:
        self._check_node_alive()
        if callback is not None and not callable(callback):  # rclpy takes None: its calls then raise TypeError
            raise InvalidArgumentTypeError(f"timer callback must be callable or None, got {callback!r}")
        period = seconds_to_ns(timer_period_sec, what="timer period")
        entity_id = self._entity_id("timer", str(len(self._timers)))
        compiled = self._cost_model(cost, entity_id)
        timer = Timer(self._kernel, self, period, callback, entity_id,
                      callback_group=callback_group or self.default_callback_group,
                      autostart=autostart, cost=compiled, clock=clock if clock is not None else self.get_clock())
        self._adopt_entity(self._timers, timer)
        if self._kernel.tracing:
            kinds.CREATE_TIMER.emit(self._kernel, self._fqn, entity_id, "timer", period)
        return timer

    def create_service(
        self,
        srv_type: type[ServiceType],
        srv_name: str,
        callback: Callable[[Any, Any], Any],
        *,
        qos_profile: QoSProfile | int = qos_profile_services_default,
        callback_group: CallbackGroup | None = None,
        cost: CostSpec = None,
        qos: QoSProfile | int | None = None,
    ) -> Service:
        """A server: callback(request, response) -> response (ROS2-BEHAVIOUR E1). `qos` = rclpy's qos_profile."""
        self._check_node_alive()
        check_interface(srv_type, "service", f"the service {srv_name!r}")
        qos_profile = _one_qos(qos_profile, qos)
        if not callable(callback):
            raise InvalidArgumentTypeError(f"service callback for {srv_name!r} must be callable, got {callback!r}")
        name = self.resolve_topic_name(srv_name, what="service name")
        entity_id = self._entity_id("srv", name)
        compiled = self._cost_model(cost, entity_id)
        srv = Service(self._service_channels, self, srv_type, name, callback, qos_from(qos_profile), entity_id,
                      callback_group=callback_group or self.default_callback_group, cost=compiled)
        self._adopt_entity(self._services, srv)
        if self._kernel.tracing:
            kinds.CREATE_TYPED.emit(self._kernel, self._fqn, entity_id, "service", srv_type._type)
        srv._attach()
        return srv

    def create_client(
        self,
        srv_type: type[ServiceType],
        srv_name: str,
        *,
        qos_profile: QoSProfile | int = qos_profile_services_default,
        callback_group: CallbackGroup | None = None,
        qos: QoSProfile | int | None = None,
    ) -> Client:
        self._check_node_alive()
        check_interface(srv_type, "service", f"the client of {srv_name!r}")
        qos_profile = _one_qos(qos_profile, qos)
        name = self.resolve_topic_name(srv_name, what="service name")
        entity_id = self._entity_id("client", name)
        client = Client(self._service_channels, self, srv_type, name, qos_from(qos_profile), entity_id,
                        callback_group=callback_group or self.default_callback_group)
        self._adopt_entity(self._clients, client)
        if self._kernel.tracing:
            kinds.CREATE_TYPED.emit(self._kernel, self._fqn, entity_id, "client", srv_type._type)
        client._attach()
        return client

    def destroy_service(self, service: Service) -> bool:
        if not self._release_entity(self._services, service):
            return False
        service._destroy()
        self._trace_destroy(service.entity_id)
        return True

    def destroy_client(self, client: Client) -> bool:
        if not self._release_entity(self._clients, client):
            return False
        client._destroy()
        self._trace_destroy(client.entity_id)
        return True

    def create_guard_condition(self, callback: Callable[[], Any] | None,
                               callback_group: CallbackGroup | None = None) -> GuardCondition:
        self._check_node_alive()
        guard = GuardCondition(self, callback, self._entity_id("guard", str(len(self._guards))),
                               callback_group=callback_group or self.default_callback_group)
        self._adopt_entity(self._guards, guard)
        return guard

    def destroy_guard_condition(self, guard: GuardCondition) -> bool:
        if not self._release_entity(self._guards, guard):
            return False
        guard._destroy()
        return True

    def create_rate(self, frequency: float, clock: Any = None) -> Rate:
        """A Rate ticking at `frequency` Hz; its sleep() needs this node to be spun (I8)."""
        if isinstance(frequency, bool) or not isinstance(frequency, (int, float)):
            raise InvalidArgumentTypeError(f"frequency must be a number of Hz, got {frequency!r}")
        if not frequency > 0:
            raise InvalidArgumentError(f"frequency must be > 0 Hz, got {frequency!r}")  # D4
        return Rate(self._kernel, self.create_timer(1.0 / frequency, lambda: None))

    def destroy_rate(self, rate: Rate) -> bool:
        """Stop the rate (a sleep() in progress raises) and destroy its timer, as rclpy does."""
        rate.destroy()
        return self.destroy_timer(rate.timer)

    def destroy_publisher(self, publisher: Publisher) -> bool:
        if publisher not in self._publishers:
            return False
        self._publishers.remove(publisher)
        publisher._destroy()
        self._remove_events(publisher.events)
        self._topic_graph.remove(publisher)
        self._trace_destroy(publisher.entity_id)
        return True

    def destroy_subscription(self, subscription: Subscription) -> bool:
        if not self._release_entity(self._subscriptions, subscription):
            return False
        subscription._kill("destroyed")
        self._remove_events(subscription.events)
        self._topic_graph.remove(subscription)
        self._trace_destroy(subscription.entity_id)
        return True

    def destroy_timer(self, timer: Timer) -> bool:
        if not self._release_entity(self._timers, timer):
            return False
        timer._destroy()
        self._trace_destroy(timer.entity_id)
        return True

    def __enter__(self) -> Node:
        return self

    def __exit__(self, *exc: object) -> None:
        self.destroy_node()

    def destroy_node(self) -> None:
        if self._destroyed:
            return
        self._destroy_entities()
        if self._executor is not None:
            self._executor.remove_node(self)
        self._destroyed = True
        self._sim_world._forget_node(self)
        if self._kernel.tracing:
            kinds.DESTROY.emit(self._kernel, self._fqn, "node")

    def _setup_ros_endpoints(self, *, rosout: bool = True, parameter_services: bool = True) -> None:
        """What every rclpy node has (G5): use_sim_time, /parameter_events, /rosout, parameter services
        (rclpy's enable_rosout=False and start_parameter_services=False leave out the last two)."""
        from graphsim.msgs import rcl_interfaces as rcl
        from graphsim.qos import qos_profile_parameter_events, qos_profile_rosout_default

        events = self.create_publisher(rcl.ParameterEvent, "/parameter_events", qos_profile_parameter_events)
        events.hand_over_fresh_messages()  # built afresh for each change
        self._parameters.publish_event = events.publish
        if rosout:
            self._rosout_publisher = self.create_publisher(rcl.Log, "/rosout", qos_profile_rosout_default)
            self._rosout_publisher.hand_over_fresh_messages()  # built afresh for each log line
            self._logger = self._logger.with_sink(_RosoutSink(self._logger.sink, self))
        store = self._parameters
        if not store.has("use_sim_time"):
            store.declare("use_sim_time", False)
        if not store.has("start_type_description_service"):  # Jazzy's nodes have it, read-only
            store.declare("start_type_description_service", True, rcl.ParameterDescriptor(read_only=True))

        if parameter_services:
            for name, srv_type, callback in parameter_services_of(store):
                self.create_service(srv_type, f"~/{name}", callback)

    # -- its entities, for observers ---------------------------------------------------------
    @property
    def publishers(self) -> list[Publisher]:
        # /rosout's publisher is rcl's own in ROS, not one of the node's (rclpy lists /parameter_events')
        return [pub for pub in self._publishers if pub is not self._rosout_publisher]

    @property
    def subscriptions(self) -> list[Subscription]:
        return list(self._subscriptions)

    @property
    def timers(self) -> list[Timer]:
        return list(self._timers)

    @property
    def services(self) -> list[Service]:
        return list(self._services)

    @property
    def clients(self) -> list[Client]:
        return list(self._clients)

    @property
    def actions(self) -> list[Any]:
        """Its action servers and clients (graphsim.transport.actions), in creation order: the waitables
        that have an action name (a program's own waitables share the list, see compat.rclpy.waitable)."""
        return [w for w in self._action_waitables if hasattr(w, "action_name")]

    @property
    def guards(self) -> list[GuardCondition]:
        return list(self._guards)

    @property
    def waitables(self) -> list[Any]:
        """rclpy's: its action servers and clients, then its QoS event handlers."""
        return [*self._action_waitables, *self._event_queues]

    # -- what the transport and the executor call ------------------------------------------
    def _endpoint_warning(self, text: str) -> None:
        self._logger.warn(text)

    def _entities_changed(self) -> None:
        self._cached_wait_set = None
        if self._executor is not None:
            self._executor._forget_order()

    def wait_set(self) -> WaitSet:
        """Its entities by kind, as its executor's dispatch policy orders them (none while paused)."""
        ws = self._cached_wait_set
        if ws is None:
            if self.paused:
                return WaitSet()
            ws = self._cached_wait_set = WaitSet(tuple(self._timers), tuple(self._subscriptions), tuple(self._guards),
                                          tuple(self._clients), tuple(self._services),
                                          (*self._action_waitables, *self._event_queues))
        return ws

    def _add_waitable(self, waitable: Any) -> None:
        self._check_node_alive()
        self._action_waitables.append(waitable)
        self._entities_changed()
        self._waker.executor.notify()

    def _remove_waitable(self, waitable: Any) -> None:
        if waitable in self._action_waitables:
            self._action_waitables.remove(waitable)
            self._entities_changed()

    def _attach_executor(self, executor: Executor | None) -> None:
        if executor is not None and self._executor is not None and self._executor is not executor:
            if self._executor is not self._private_executor:
                raise GraphsimError(
                    f"node {self._fqn} is already in executor {self._executor.name}; "
                    "call remove_node() on that executor first"
                )
            private, self._private_executor = self._private_executor, None
            self._executor = None
            assert private is not None
            private.remove_node(self)
        self._executor = executor
        self._waker.executor = executor if executor is not None else NO_EXECUTOR

    def _callback_failed(self, entity: Dispatchable, exc: Exception) -> bool:
        """True if the failure is absorbed (the node crashes, the rest runs on)."""
        if self._on_exception != "crash":
            return False
        text = "".join(traceback.format_exception_only(type(exc), exc)).strip()
        self.crash(f"callback of {entity.entity_id} raised {text}", entity=entity.entity_id, error=text)
        return True

    def crash(self, reason: str = "killed", *, entity: str = "node", error: str | None = None) -> None:
        """Fault injection: the node's process dies now.

        Its timers stop, its queued and later samples and requests are dropped
        (node_crashed), and a callback still running finishes with nothing it
        sends leaving the node. Peers are not told, as in ROS.
        """
        if self.crashed:
            return
        self.crashed = True
        self._sim_world._node_died(self)  # its name is free for a restarted process
        if self._kernel.tracing:
            kinds.NODE_CRASHED.emit(self._kernel, self._fqn, entity, error or reason)
        self._logger.error(f"node crashed: {reason}")
        for pub in self._publishers:
            pub._crash()
        for srv in self._services:
            srv._replies._crash()
        for timer in self._timers:
            timer.cancel()
        for sub in self._subscriptions:
            sub._kill("node_crashed")
        for srv in self._services:
            srv._requests._kill("node_crashed")
        for client in self._clients:
            client._replies._kill("node_crashed")
        for q in self._event_queues:
            q.clear()
        for waitable in self._action_waitables:
            waitable._crash()
        # Peers' discovery notices a dead participant only when its lease runs out: until then its endpoints
        # still match and count (nothing reaches them, nothing leaves them); then they leave the graph.
        self._kernel.call_at(self._kernel.now + self._sim_world.participant_lease_ns, self._participant_lost)

    def pause(self) -> None:
        """Fault injection: the node's process is stopped (as by SIGSTOP) until resume().

        No callback of it starts meanwhile: its timers come due (and coalesce,
        D1), its reader histories fill and drop as they would behind a slow
        callback, its peers notice nothing. A callback already running
        finishes; code on threads of its own (a program's loop) is not stopped.
        """
        if self.paused or self.crashed or self._destroyed:
            return
        self.paused = True
        if self._kernel.tracing:
            kinds.NODE_PAUSED.emit(self._kernel, self._fqn, "node")
        self._entities_changed()
        if self._executor is not None:
            self._executor._forget_cycle_of(self)

    def resume(self) -> None:
        """Undo pause(): what came due meanwhile is ready at once."""
        if not self.paused:
            return
        self.paused = False
        if self._kernel.tracing:
            kinds.NODE_RESUMED.emit(self._kernel, self._fqn, "node")
        self._entities_changed()
        self._waker.executor.notify()

    def _participant_lost(self, _: object = None) -> None:
        if self._destroyed or self.gone:
            return
        self.gone = True
        if self._kernel.tracing:
            kinds.PARTICIPANT_LOST.emit(self._kernel, self._fqn, "node", self._sim_world.participant_lease_ns)
        self._destroy_entities()  # the node stays in the World's statistics, marked gone

    def _destroy_entities(self) -> None:
        for pub in list(self._publishers):
            self.destroy_publisher(pub)
        for sub in list(self._subscriptions):
            self.destroy_subscription(sub)
        for timer in list(self._timers):
            self.destroy_timer(timer)
        for waitable in list(self._action_waitables):
            waitable.destroy()
        for srv in list(self._services):
            self.destroy_service(srv)
        for client in list(self._clients):
            self.destroy_client(client)

    # -- helpers ---------------------------------------------------------------------------
    def _cost_model(self, cost: CostSpec, entity_id: str) -> int | Callable[[Any], int]:
        """An entity's callback cost (graphsim.executor.costs), its random ones on a stream of their own."""
        return compile_cost(cost, what=f"{entity_id} on {self._fqn}",
                            rng=lambda: self._sim_world.rng(f"cost {self._fqn}/{entity_id}"))

    def _adopt_entity(self, entities: list[Any], entity: Dispatchable) -> None:
        """An executable entity joins the node: its list, its callback group and the node's wait set."""
        entities.append(entity)
        entity.callback_group.add_entity(entity)
        self._entities_changed()

    def _release_entity(self, entities: list[Any], entity: Dispatchable) -> bool:
        """An executable entity leaves them (False if it was not the node's, or had left already)."""
        if entity not in entities:
            return False
        entities.remove(entity)
        self._entities_changed()
        entity.callback_group.remove_entity(entity)
        return True

    def _check_node_alive(self) -> None:
        if self._destroyed:
            raise InvalidHandleError(f"node {self._fqn} was destroyed; create a new node")

    def _entity_id(self, kind: str, name: str) -> str:
        base = f"{kind}:{name}"
        n = self._entity_counts.get(base, 0) + 1
        self._entity_counts[base] = n
        return base if n == 1 else f"{base}#{n}"

    def _add_events(self, q: EventQueue | None) -> None:
        if q is not None:
            self._event_queues.append(q)
            self._entities_changed()

    def _remove_events(self, q: EventQueue | None) -> None:
        if q is not None and q in self._event_queues:
            self._event_queues.remove(q)
            self._entities_changed()

    def _trace_create(self, entity_id: str, what: str, type_name: str, qos: QoSProfile, gid: int) -> None:
        if self._kernel.tracing:
            kinds.CREATE_ENDPOINT.emit(self._kernel, self._fqn, entity_id, what, type_name, qos.short(), gid)

    def _trace_destroy(self, entity_id: str) -> None:
        if self._kernel.tracing:
            kinds.DESTROY.emit(self._kernel, self._fqn, entity_id)

    def statistics(self) -> NodeStatistics:
        entities: list[Any] = [*self._timers, *self._subscriptions, *self._event_queues, *self._services,
                               *self._clients, *self._action_waitables]
        return NodeStatistics(
            node=self._fqn,
            crashed=self.crashed,
            callbacks=sum(e.runs for e in entities),
            busy_ns=sum(e.busy_ns for e in entities),
            published=sum(p.published for p in self._publishers),
            taken=sum(s.taken for s in self._subscriptions),
        )
