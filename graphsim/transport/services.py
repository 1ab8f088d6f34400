"""Layer 3: services: request/response over the core's channels (ROS2-BEHAVIOUR E1-E5).

As in ROS, a service is a request channel and a reply channel. graphsim keeps
them in two hidden TopicGraphs (so they never show as topics), reusing the
topic machinery: links, bounded reader queues (services_default depth 10),
drops and tracing apply to requests and responses alike. A request carries the
client's reply-reader gid and a sequence number; the server sends its response
on the one connection back to that client.
"""

from __future__ import annotations

from collections.abc import Callable
from types import CoroutineType
from typing import Any

from graphsim import eventkinds as kinds
from graphsim.errors import GraphsimError
from graphsim.kernel import Kernel, current_thread, seconds_to_ns
from graphsim.kernel_errors import InvalidArgumentError, InvalidArgumentTypeError
from graphsim.msgs import Message, ServiceType, type_name_of
from graphsim.qos import QoSProfile
from graphsim.stats import ClientStatistics, LatencySketch, ServiceStatistics, merge_counts
from graphsim.transport.entity import EntityHandle, Job, NodeEntity
from graphsim.transport.futures import Future
from graphsim.transport.topics import EndpointOwner, Publisher, Subscription, TopicGraph

CostFn = Callable[[Any], int]


class _RequestReader(Subscription):
    """A service's request reader: a Subscription that knows its Service."""

    __slots__ = ("service",)
    service: Service


class ServiceTimeoutError(GraphsimError, TimeoutError):
    """A graphsim client-side deadline passed without a response (ROS itself never times out)."""


class ServiceDeadlockError(GraphsimError, RuntimeError):
    """client.call() from a callback whose executor could never deliver the response (E4)."""


WAIT_FOR_SERVICE_POLL_NS = 250_000_000  # rclpy's wait_for_service sleeps 0.25 s between checks


class Envelope:
    """What travels on a service channel: (reply-reader gid, sequence number, body)."""

    __slots__ = ("body", "client", "sent_at", "seq")

    def __init__(self, client: int, seq: int, body: Message, sent_at: int) -> None:
        self.client = client
        self.seq = seq
        self.body = body
        self.sent_at = sent_at

    def serialized_size(self) -> int:
        return 24 + self.body.serialized_size()  # writer guid + sequence number, as rmw's request header

    def _copy(self) -> Envelope:
        """A snapshot of the request or response it carries (see graphsim.transport.topics)."""
        return Envelope(self.client, self.seq, self.body._copy(), self.sent_at)

    _view = _copy  # a taker's own: the body copied whole (a request is small; see graphsim.msgs for views)
    _views_share_source = False


class ServiceChannels:
    """The request and reply graphs of a World; link rules are shared with the topics."""

    def __init__(self, kernel: Kernel, topics: TopicGraph) -> None:
        limits = {"max_samples": topics.max_samples, "max_blocking_ns": topics.max_blocking_ns,
                  "link_rules": topics.link_rules}
        self.requests = TopicGraph(kernel, **limits)  # type: ignore[arg-type]
        self.replies = TopicGraph(kernel, **limits)  # type: ignore[arg-type]

    def servers(self, name: str) -> list[Service]:
        topic = self.requests.topics.get(name)
        return [s.service for s in topic.subscriptions if isinstance(s, _RequestReader)] if topic else []


class rmw_request_id_t:
    """Which request a response answers: the client's writer gid and the request's sequence number."""

    __slots__ = ("sequence_number", "writer_guid")

    def __init__(self, writer_guid: int = 0, sequence_number: int = 0) -> None:
        self.writer_guid = writer_guid
        self.sequence_number = sequence_number


class rmw_service_info_t:
    """The header of a request or response taken: when it was sent and taken, and its request id."""

    __slots__ = ("_envelope", "received_timestamp", "request_id", "source_timestamp")

    def __init__(self, envelope: Envelope, received_ns: int) -> None:
        self._envelope = envelope
        self.source_timestamp = envelope.sent_at
        self.received_timestamp = received_ns
        self.request_id = rmw_request_id_t(envelope.client, envelope.seq)


class _ServiceEndpoint:
    """What a server and a client of one service name both carry."""

    def __init__(self, channels: ServiceChannels, owner: EndpointOwner, srv_type: type[ServiceType], name: str,
                 qos_profile: QoSProfile, entity_id: str, callback_group: Any) -> None:
        self.owner = owner
        self.owner_fqn = owner.fqn
        self.srv_type = srv_type
        self.srv_name = name
        self.service_name = name
        self.callback_group = callback_group
        self.entity_id = entity_id
        self.qos_profile = qos_profile
        self._channels = channels
        self._kernel = channels.requests.kernel
        self._destroyed = False
        self._type_name = type_name_of(srv_type)
        self.runs = 0
        self.busy_ns = 0
        self._introspection: tuple[Any, int, Any] | None = None  # (event publisher, state, clock)

    @property
    def handle(self) -> EntityHandle:
        return EntityHandle(self, lambda: self._destroyed)

    @property
    def alive(self) -> bool:
        """Neither destroyed nor on a crashed node (whose endpoints linger until their lease ends)."""
        return not self._destroyed and not getattr(self.owner, "crashed", False)

    def configure_introspection(self, clock: Any, service_event_pub_qos_profile: QoSProfile,
                                introspection_state: int) -> None:
        """rclpy's service introspection: OFF (0), METADATA (1: events without the messages) or CONTENTS
        (2: with them), published on `<service>/_service_event` stamped by `clock`."""
        state = int(introspection_state)
        if state not in (0, 1, 2):
            raise InvalidArgumentError(f"introspection_state must be OFF, METADATA or CONTENTS, got {state!r}")
        current = self._introspection
        owner: Any = self.owner  # a node: it makes and destroys the event publisher
        if state == 0:
            if current is not None:
                owner.destroy_publisher(current[0])
            self._introspection = None
            return
        events = current[0] if current is not None else owner.create_publisher(
            self.srv_type.Event, f"{self.srv_name}/_service_event", service_event_pub_qos_profile)
        self._introspection = (events, state, clock)

    def _introspect(self, event_type: int, client_gid: int, seq: int, request: Any = None,
                    response: Any = None) -> None:
        events, state, clock = self._introspection  # type: ignore[misc]
        from graphsim.msgs.service_msgs import ServiceEventInfo

        info = ServiceEventInfo(event_type=event_type, stamp=clock.now().to_msg(),
                                client_gid=list(client_gid.to_bytes(16, "big")), sequence_number=seq)
        contents = state == 2
        events.publish(self.srv_type.Event(info=info, request=[request] if contents and request is not None else [],
                                           response=[response] if contents and response is not None else []))


class Service(_ServiceEndpoint, NodeEntity):
    """A service server: callback(request, response) -> response, one request per wait cycle."""

    _destroy_with = "destroy_service"

    def __init__(
        self,
        channels: ServiceChannels,
        owner: EndpointOwner,
        srv_type: type[ServiceType],
        name: str,
        callback: Callable[[Any, Any], Any],
        qos_profile: QoSProfile,
        entity_id: str,
        *,
        callback_group: Any,
        cost: int | CostFn = 0,
        handler: Callable[[Envelope], None] | None = None,
    ) -> None:
        super().__init__(channels, owner, srv_type, name, qos_profile, entity_id, callback_group)
        self.callback = callback
        type_name = self._type_name
        if cost.__class__ is not int:
            user_cost: Any = cost
            cost = lambda env: user_cost(env.body)  # noqa: E731  (costs see the request)
        self._replies = Publisher(channels.replies, owner, Envelope, name, qos_profile, entity_id, type_name=type_name)
        self._requests = _RequestReader(channels.requests, owner, Envelope, name, handler or self._handle,
                                        qos_profile, entity_id, callback_group=callback_group, cost=cost,
                                        type_name=type_name)
        self._requests.service = self
        self._base_cost: Any = cost
        self.received = 0
        self.answered = 0
        self._destroyed = False

    def set_extra_cost(self, seconds: float) -> None:
        """Each request from now on costs `seconds` more than the server's own cost (a slow server, see
        graphsim.faults); 0 restores it."""
        extra = seconds_to_ns(seconds, what="a service's extra cost")
        base = self._base_cost
        if not extra:
            self._requests._cost = base
        elif base.__class__ is int:
            self._requests._cost = base + extra
        else:
            self._requests._cost = lambda env: base(env) + extra

    def _attach(self) -> None:
        self._channels.replies.add_publisher(self._replies)
        self._channels.requests.resolve_subscription(self._requests)
        self._channels.requests.add_subscription(self._requests)

    # -- executor side -------------------------------------------------------------
    def is_ready(self, now: int) -> bool:
        return self._requests.is_ready(now)

    def take(self) -> Job | None:
        return self._requests.take()

    def _handle(self, env: Envelope) -> Any:
        self.received += 1
        if self._introspection is not None:
            self._introspect(1, env.client, env.seq, request=env.body)  # REQUEST_RECEIVED
        response = self.callback(env.body, self.srv_type.Response())
        if isinstance(response, CoroutineType):  # an async server callback: respond when it ends
            return self._respond_after(env, response)
        self._check_and_respond(env, response)
        return None

    async def _respond_after(self, env: Envelope, coro: Any) -> None:
        self._check_and_respond(env, await coro)

    def _check_and_respond(self, env: Envelope, response: Any) -> None:
        if not isinstance(response, self.srv_type.Response):
            raise TypeError(  # rclpy raises TypeError out of spin here (E1)
                f"service {self.srv_name} callback must return a {type_name_of(self.srv_type.Response)}, got "
                f"{type(response).__name__} {response!r}; return the response object it was given"
            )
        self.respond(env, response)

    def respond(self, env: Envelope, response: Message) -> None:
        """Send `response` back to the client that sent request `env`."""
        if self._replies._blocked:  # destroyed or crashed mid-request: the client is never told (E3)
            self._replies.send_to(env.client, response)
            return
        self.answered += 1
        self._replies.send_to(env.client, Envelope(env.client, env.seq, response, self._kernel.now))
        if self._introspection is not None:
            self._introspect(2, env.client, env.seq, response=response)  # RESPONSE_SENT

    # -- rcl's calls on its handle (srv.handle; a program's own Waitable takes requests so) -----------------
    def service_take_request(self, request_type: Any) -> tuple[Any, rmw_service_info_t | None]:
        """(request, header) of the oldest request come, or (None, None): taken so, the callback does not
        run for it; answer it with send_response(response, header)."""
        job = self._requests.take()
        if job is None:
            return None, None
        env: Envelope = job[1][0]
        self.received += 1
        return env.body, rmw_service_info_t(env, self._kernel.now)

    def send_response(self, response: Any, header: rmw_service_info_t) -> None:
        if not isinstance(response, self.srv_type.Response):
            raise TypeError(f"send_response expects a {type_name_of(self.srv_type.Response)}, got "
                            f"{type(response).__name__}")
        self.respond(header._envelope, response)

    def _destroy(self) -> None:
        self._destroyed = True
        self._requests._kill("destroyed")
        self._replies._destroy()
        self._channels.replies.remove(self._replies)
        self._channels.requests.remove(self._requests)

    def statistics(self) -> ServiceStatistics:
        req = self._requests.statistics()
        dropped = dict(req.dropped_by_reason)
        merge_counts(dropped, self._replies.dropped)  # requests lost at the server + responses never sent
        return ServiceStatistics(node=self.owner_fqn, service=self.srv_name, received=self.received,
                                 answered=self.answered, queued=req.queued,
                                 dropped_by_reason=dict(sorted(dropped.items())))


class Client(_ServiceEndpoint, NodeEntity):
    """A service client: call_async() -> Future, matched to its response by sequence number."""

    _destroy_with = "destroy_client"

    def __init__(
        self,
        channels: ServiceChannels,
        owner: EndpointOwner,
        srv_type: type[ServiceType],
        name: str,
        qos_profile: QoSProfile,
        entity_id: str,
        *,
        callback_group: Any,
    ) -> None:
        super().__init__(channels, owner, srv_type, name, qos_profile, entity_id, callback_group)
        type_name = self._type_name
        self._requests = Publisher(channels.requests, owner, Envelope, name, qos_profile, entity_id,
                                   type_name=type_name)
        self._replies = Subscription(channels.replies, owner, Envelope, name, self._on_reply, qos_profile, entity_id,
                                     callback_group=callback_group, type_name=type_name)
        self._seq = 0
        self._pending: dict[int, tuple[Future, int]] = {}  # seq -> (future, sent at)
        self.latencies = LatencySketch()  # request -> response round trips, streamed
        self.timed_out = 0
        self._warned_blocked_call = False

    @property
    def servers(self) -> list[Service]:
        """The servers of its service name now, live or not (a crashed one lingers, see alive)."""
        return self._channels.servers(self.srv_name)

    @property
    def pending_futures(self) -> list[Future]:
        """The futures of its calls not answered yet, oldest first."""
        return [future for future, _ in self._pending.values()]

    @property
    def responses_waiting(self) -> int:
        """Responses that came and wait in its queue, not taken yet (its node has not run it since)."""
        return self._replies.queued

    @property
    def responses_dropped(self) -> dict[str, int]:
        """Responses that came to it and were dropped, by reason (unmatched_response: given up on)."""
        return dict(self._replies.dropped)

    def _attach(self) -> None:
        self._channels.replies.resolve_subscription(self._replies)
        self._channels.replies.add_subscription(self._replies)
        self._channels.requests.add_publisher(self._requests)

    # -- rclpy surface -------------------------------------------------------------
    def service_is_ready(self) -> bool:
        return self._requests.get_subscription_count() > 0 and self._replies.get_publisher_count() > 0

    def wait_for_service(self, timeout_sec: float | None = None) -> bool:
        """True once a server is there; False after timeout_sec of simulated time (None: forever) (E2).

        As rclpy does it: check, then sleep 0.25 s, until the service is ready or the timeout is used up,
        so a server that appears at 2.2 s is found at 2.25 s.
        """
        if self.service_is_ready():
            return True
        if timeout_sec is not None and timeout_sec <= 0:
            return False
        if current_thread() is None:
            raise GraphsimError(
                f"wait_for_service on {self.srv_name} would block outside a simulated callback or program; "
                "call it from a callback, or check service_is_ready() and use world.run()"
            )
        kernel = self._kernel
        left = None if timeout_sec is None else seconds_to_ns(timeout_sec, what="timeout_sec")
        while not self.service_is_ready() and (left is None or left > 0):
            kernel.sleep_ns(WAIT_FOR_SERVICE_POLL_NS)
            if left is not None:
                left -= WAIT_FOR_SERVICE_POLL_NS
        return self.service_is_ready()

    def call_async(self, request: Any, *, timeout_sec: float | None = None) -> Future:
        """Send now, server or not (E3). `timeout_sec` is a graphsim extension: the future then
        fails with ServiceTimeoutError if no response came in time (ROS would wait forever)."""
        if not isinstance(request, self.srv_type.Request):
            raise InvalidArgumentTypeError(
                f"client of {self.srv_name} expects a {type_name_of(self.srv_type.Request)}, "
                            f"got {type(request).__name__} {request!r}")
        self._seq += 1
        seq = self._seq
        future = Future()
        kernel = self._kernel
        self._pending[seq] = (future, kernel.now)
        self._requests.publish(Envelope(self._replies.gid, seq, request, kernel.now))
        if self._introspection is not None:
            self._introspect(0, self._replies.gid, seq, request=request)  # REQUEST_SENT
        if timeout_sec is not None:
            if timeout_sec <= 0:
                raise InvalidArgumentError(f"timeout_sec must be > 0 seconds, got {timeout_sec!r}")

            def expire(_: object) -> None:
                if seq in self._pending and self._pending[seq][0] is future:
                    del self._pending[seq]
                    self.timed_out += 1
                    if kernel.tracing:
                        kinds.REQUEST_TIMEOUT.emit(kernel, self.owner_fqn, self.entity_id, seq)
                    future.set_exception(ServiceTimeoutError(
                        f"no response from {self.srv_name} within {timeout_sec:g} s (request #{seq}); ROS never "
                        "tells a client that its server died, so graphsim's deadline gave up"))

            kernel.call_at(kernel.now + round(timeout_sec * 1e9), expire)
        return future

    def call(self, request: Any, timeout_sec: float | None = None) -> Any:
        """Block until the response arrives (in simulated time) and return it (E4); as rclpy's call(), after
        `timeout_sec` without one the request is given up (remove_pending_request) and None is returned."""
        thread = current_thread()
        if thread is None:
            raise GraphsimError(
                f"client.call() on {self.srv_name} blocks until the response arrives, so it must run inside a "
                "callback or program; use call_async() and world.run() instead"
            )
        executor: Any = getattr(self.owner, "executor", None)
        running = thread.entity
        if executor is not None and thread.executor is executor and (
            executor.num_threads == 1
            or (running is not None and running.callback_group is self.callback_group
                and not self.callback_group.can_execute(self))
        ):
            fix = ("Use call_async() with a done callback, or a MultiThreadedExecutor with the client in another "
                   "callback group")
            if timeout_sec is None:
                raise ServiceDeadlockError(
                    f"client.call() on {self.srv_name} inside a callback of {self.owner_fqn}'s executor would never "
                    "return: that executor must run the client to deliver the response (ROS2-BEHAVIOUR E4). "
                    + fix)
            if not self._warned_blocked_call:  # as in ROS, it stalls for its timeout, then returns None
                self._warned_blocked_call = True
                self.owner._endpoint_warning(
                    f"client.call() on {self.srv_name} inside a callback of {self.owner_fqn}'s executor cannot get "
                    "its response, since that executor must run the client to deliver it (ROS2-BEHAVIOUR E4): it "
                    f"stalls the executor for its timeout_sec={timeout_sec:g} and returns None. " + fix)
        future = self.call_async(request)
        timeout_ns = None if timeout_sec is None else seconds_to_ns(max(0.0, timeout_sec), what="timeout_sec")
        if not future.wait(self._kernel, timeout_ns):
            self.remove_pending_request(future)
        return future.result()

    # -- rcl's calls on its handle (a program's own Waitable takes responses so) -------------------------------
    def send_request(self, request: Any) -> int:
        """Send `request` with no future of its own to wait on: its sequence number (take_response's
        request_id.sequence_number)."""
        self.call_async(request)
        return self._seq

    def take_response(self, response_type: Any) -> tuple[rmw_service_info_t | None, Any]:
        """(header, response) of the oldest response come, or (None, None): taken so, it completes no
        future."""
        job = self._replies.take()
        if job is None:
            return None, None
        env: Envelope = job[1][0]
        self._pending.pop(env.seq, None)
        return rmw_service_info_t(env, self._kernel.now), env.body

    def remove_pending_request(self, future: Future) -> None:
        for seq, (f, _) in list(self._pending.items()):
            if f is future:
                del self._pending[seq]

    # -- executor side -------------------------------------------------------------
    def is_ready(self, now: int) -> bool:
        return self._replies.is_ready(now)

    def take(self) -> Job | None:
        return self._replies.take()

    def _on_reply(self, env: Envelope) -> None:
        pending = self._pending.pop(env.seq, None)
        kernel = self._kernel
        if pending is None:
            self._replies.dropped["unmatched_response"] = self._replies.dropped.get("unmatched_response", 0) + 1
            if kernel.tracing:
                kinds.DROP_RESPONSE.emit(kernel, self.owner_fqn, self.entity_id, "unmatched_response", env.seq)
            return
        future, sent_at = pending
        if self._introspection is not None:
            self._introspect(3, self._replies.gid, env.seq, response=env.body)  # RESPONSE_RECEIVED
        self.latencies.add(kernel.now - sent_at)
        future.set_result(env.body)

    def _destroy(self) -> None:
        self._destroyed = True
        self._replies._kill("destroyed")
        self._requests._destroy()
        self._channels.requests.remove(self._requests)
        self._channels.replies.remove(self._replies)

    def statistics(self) -> ClientStatistics:
        lat = self.latencies
        return ClientStatistics(node=self.owner_fqn, service=self.srv_name, sent=self._seq,
                                answered=len(lat), pending=len(self._pending), timed_out=self.timed_out,
                                round_trip_p50_ns=lat.quantile(50), round_trip_p99_ns=lat.quantile(99))
