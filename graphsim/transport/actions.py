"""Layer 3: actions: the goal state machine, ActionServer and ActionClient (ROS2-BEHAVIOUR F1-F8).

An action is three services (<name>/_action/send_goal, cancel_goal, get_result)
and two topics (<name>/_action/feedback, depth 10; <name>/_action/status,
KEEP_LAST 1 RELIABLE TRANSIENT_LOCAL), as in ROS, so links, queues, tracing and
introspection apply to it. Server and client are each one waitable: a wait
cycle handles at most one goal, one cancel and one result request (server), or
one of each kind of reply (client). An accepted goal's execute callback runs as
an executor task: it holds no callback group, so a single-threaded server is
busy while it executes and a multi-threaded one runs several goals at once.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from enum import IntEnum
from types import CoroutineType
from typing import Any, Protocol

from graphsim import eventkinds as kinds
from graphsim.errors import GraphsimError
from graphsim.kernel import Kernel, current_thread
from graphsim.kernel_errors import InvalidArgumentError, InvalidArgumentTypeError
from graphsim.msgs import ActionType, Message, check_interface
from graphsim.msgs import action_msgs as am
from graphsim.msgs.action_msgs import CancelGoal, GoalInfo, GoalStatus, GoalStatusArray
from graphsim.msgs.builtin_interfaces import Time as TimeMsg
from graphsim.msgs.unique_identifier_msgs import UUID
from graphsim.qos import QoSProfile, qos_profile_action_status_default, qos_profile_services_default
from graphsim.transport.entity import Dispatchable, Job
from graphsim.transport.entity_counts import NumberOfEntities
from graphsim.transport.futures import Future
from graphsim.transport.services import Client, Envelope, Service, ServiceChannels
from graphsim.transport.topics import EndpointOwner, Publisher, TopicGraph

S = am  # the STATUS_* constants (F1)
STATE_NAMES = {0: "UNKNOWN", 1: "ACCEPTED", 2: "EXECUTING", 3: "CANCELING", 4: "SUCCEEDED", 5: "CANCELED",
               6: "ABORTED"}
ACTIVE = (S.STATUS_ACCEPTED, S.STATUS_EXECUTING, S.STATUS_CANCELING)


class GoalResponse(IntEnum):
    REJECT = 1
    ACCEPT = 2


class CancelResponse(IntEnum):
    REJECT = 1
    ACCEPT = 2


class GoalEvent(IntEnum):
    EXECUTE = 0
    CANCEL_GOAL = 1
    SUCCEED = 2
    ABORT = 3
    CANCELED = 4


# The only legal transitions (F2): (state, event) -> next state.
RECENT_GOALS = 1000  # how many accepted goals an ActionServer remembers after they expire (F7)

TRANSITIONS: dict[tuple[int, GoalEvent], int] = {
    (S.STATUS_ACCEPTED, GoalEvent.EXECUTE): S.STATUS_EXECUTING,
    (S.STATUS_ACCEPTED, GoalEvent.CANCEL_GOAL): S.STATUS_CANCELING,
    (S.STATUS_EXECUTING, GoalEvent.CANCEL_GOAL): S.STATUS_CANCELING,
    (S.STATUS_EXECUTING, GoalEvent.SUCCEED): S.STATUS_SUCCEEDED,
    (S.STATUS_EXECUTING, GoalEvent.ABORT): S.STATUS_ABORTED,
    (S.STATUS_CANCELING, GoalEvent.SUCCEED): S.STATUS_SUCCEEDED,
    (S.STATUS_CANCELING, GoalEvent.ABORT): S.STATUS_ABORTED,
    (S.STATUS_CANCELING, GoalEvent.CANCELED): S.STATUS_CANCELED,
}


class GoalTransitionError(GraphsimError, RuntimeError):
    """An illegal goal transition (rclpy raises with the same text)."""


def next_state(state: int, event: GoalEvent) -> int:
    try:
        return TRANSITIONS[(state, event)]
    except KeyError:
        raise GoalTransitionError(
            f"goal_handle attempted invalid transition from state {STATE_NAMES.get(state, state)} "
            f"with event {event.name}"
        ) from None


def default_goal_callback(goal_request: Any) -> GoalResponse:
    return GoalResponse.ACCEPT


def default_handle_accepted_callback(goal_handle: ServerGoalHandle) -> None:
    goal_handle.execute()


def default_cancel_callback(goal_handle: ServerGoalHandle) -> CancelResponse:
    return CancelResponse.REJECT


def _uuid_hex(uuid: Message) -> str:
    return bytes(uuid.uuid).hex()


def _stamp(ns: int) -> Message:
    sec, nsec = divmod(ns, 1_000_000_000)
    return TimeMsg(sec=sec, nanosec=nsec)


class ServerGoalHandle:
    """One accepted goal on the server: request, status, feedback, terminal calls."""

    def __init__(self, server: ActionServer, goal_id: Message, request: Message, accepted_at: int) -> None:
        self._server = server
        self.goal_id = goal_id
        self.request = request
        self.accepted_at = accepted_at
        self._status: int = S.STATUS_ACCEPTED
        self.history: list[tuple[int, int]] = [(accepted_at, S.STATUS_ACCEPTED)]
        self._result_future = Future()
        self._destroyed = False
        self._info: Message | None = None  # its GoalInfo, made once: every status array lists it
        self._entry: Message | None = None

    @property
    def status(self) -> int:
        return self._status

    @property
    def is_active(self) -> bool:
        return self._status in ACTIVE

    @property
    def is_cancel_requested(self) -> bool:
        return self._status == am.STATUS_CANCELING

    @property
    def stamp(self) -> Message:
        return _stamp(self.accepted_at)

    @property
    def info(self) -> Message:
        """GoalInfo(goal_id, stamp): fixed once accepted (treat it as read-only)."""
        if self._info is None:
            self._info = GoalInfo(goal_id=self.goal_id, stamp=self.stamp)
        return self._info

    def _status_entry(self) -> Message:
        """Its GoalStatus for the status array; made again only when its status changes, as every
        array lists every goal kept (F7), and arrays go out at each transition."""
        entry = self._entry
        if entry is None or entry.status != self._status:
            entry = self._entry = GoalStatus._trusted(goal_info=self.info, status=self._status)
        return entry

    def execute(self, execute_callback: Callable[[ServerGoalHandle], Any] | None = None) -> None:
        """Start executing (F4): EXECUTING unless a cancel is already requested."""
        if not self.is_cancel_requested:
            self._update(GoalEvent.EXECUTE)
        self._server._notify_execute(self, execute_callback)

    def publish_feedback(self, feedback: Message) -> None:
        if not isinstance(feedback, self._server.action_type.Feedback):
            raise InvalidArgumentTypeError(f"feedback for {self._server.action_name} must be a "
                            f"{self._server.action_type.Feedback._type}, got {type(feedback).__name__}")
        if self._destroyed:
            return
        self._server._publish_feedback(self, feedback)

    def succeed(self) -> None:
        self._update(GoalEvent.SUCCEED)

    def abort(self) -> None:
        self._update(GoalEvent.ABORT)

    def canceled(self) -> None:
        self._update(GoalEvent.CANCELED)

    def destroy(self) -> None:
        self._destroyed = True

    def _update(self, event: GoalEvent) -> None:
        before = self._status
        self._status = next_state(before, event)
        self._server._on_transition(self, event, before)


class ActionOwner(EndpointOwner, Protocol):
    """What an action server or client needs from its node (graphsim.node.Node provides it): the graphs it
    makes its endpoints in, its publishers, ids, its executor and logger, a place among its waitables."""

    default_callback_group: Any
    crashed: bool
    _kernel: Kernel
    _topic_graph: TopicGraph
    _service_channels: ServiceChannels

    @property
    def executor(self) -> Any: ...

    def get_logger(self) -> Any: ...

    def resolve_topic_name(self, topic: str, *, only_expand: bool = False, what: str = "topic name") -> str: ...

    def create_publisher(self, msg_type: type, topic: str, qos_profile: QoSProfile | int) -> Publisher: ...

    def destroy_publisher(self, publisher: Publisher) -> bool: ...

    def _entity_id(self, kind: str, name: str) -> str: ...

    def _add_waitable(self, waitable: Any) -> None: ...

    def _remove_waitable(self, waitable: Any) -> None: ...


class ActionServer(Dispatchable):
    """rclpy's ActionServer(node, action_type, action_name, execute_callback, *, ...)."""

    def __init__(
        self,
        node: ActionOwner,
        action_type: type[ActionType],
        action_name: str,
        execute_callback: Callable[[ServerGoalHandle], Any] | None = None,
        *,
        callback_group: Any = None,
        goal_callback: Callable[[Any], GoalResponse] | None = None,
        handle_accepted_callback: Callable[[ServerGoalHandle], None] | None = None,
        cancel_callback: Callable[[ServerGoalHandle], CancelResponse] | None = None,
        goal_service_qos_profile: QoSProfile = qos_profile_services_default,
        result_service_qos_profile: QoSProfile = qos_profile_services_default,
        cancel_service_qos_profile: QoSProfile = qos_profile_services_default,
        feedback_pub_qos_profile: QoSProfile | None = None,
        status_pub_qos_profile: QoSProfile = qos_profile_action_status_default,
        result_timeout: float = 900,
    ) -> None:
        check_interface(action_type, "action", f"the action server {action_name!r}")
        if execute_callback is not None and not callable(execute_callback):
            raise InvalidArgumentTypeError("Failed to register goal execution callback: not callable")
        self._node = node
        self._kernel = node._kernel
        self.owner = node
        self.owner_fqn = node.fqn
        self.action_type = action_type
        self.action_name = node.resolve_topic_name(action_name)
        self.entity_id = node._entity_id("action_server", self.action_name)
        self.callback_group = callback_group or node.default_callback_group
        self._execute_callback = execute_callback
        self._goal_callback = goal_callback or default_goal_callback
        self._handle_accepted_callback = handle_accepted_callback or default_handle_accepted_callback
        self._cancel_callback = cancel_callback or default_cancel_callback
        if result_timeout < 0:
            raise InvalidArgumentError(f"result_timeout must be >= 0 seconds, got {result_timeout!r}")
        self._result_timeout = round(result_timeout * 1e9)
        self._goals: dict[bytes, ServerGoalHandle] = {}  # insertion order = acceptance order
        self._goal_handles = self._goals  # rclpy's name for it: programs and tests count the live goals
        # The most recent goals accepted, expired ones too (for explanations and checks): bounded, so a
        # server taking goals for days keeps O(1) memory; a Recorder, if attached, has every goal's history.
        self.recent_goals: deque[ServerGoalHandle] = deque(maxlen=RECENT_GOALS)
        self._expired: list[bytes] = []
        self.runs = 0
        self.busy_ns = 0
        impl = action_type.Impl
        base = f"{self.action_name}/_action"
        channels = node._service_channels

        def service(kind: str, srv_type: Any, qos: QoSProfile, handler: Callable[[Envelope], None]) -> Service:
            return Service(channels, node, srv_type, f"{base}/{kind}", lambda req, res: res, qos,
                           f"{self.entity_id}/{kind}", callback_group=self.callback_group, handler=handler)

        self._goal_srv = service("send_goal", impl.SendGoalService, goal_service_qos_profile, self._on_goal_request)
        self._cancel_srv = service("cancel_goal", CancelGoal, cancel_service_qos_profile, self._on_cancel_request)
        self._result_srv = service("get_result", impl.GetResultService, result_service_qos_profile,
                                   self._on_result_request)
        self._feedback_pub = node.create_publisher(impl.FeedbackMessage, f"{base}/feedback",
                                                   feedback_pub_qos_profile or QoSProfile(depth=10))
        self._status_pub = node.create_publisher(GoalStatusArray, f"{base}/status", status_pub_qos_profile)
        self._status_pub.hand_over_fresh_messages()  # each array is built afresh from never-changed entries
        for srv in (self._goal_srv, self._cancel_srv, self._result_srv):
            srv._attach()
        if self._kernel.tracing:
            kinds.CREATE_TYPED.emit(self._kernel, node.fqn, self.entity_id, "action_server", action_type._type)
        node._add_waitable(self)

    # -- the waitable ------------------------------------------------------------------
    def get_num_entities(self) -> NumberOfEntities:
        """rcl's count: its three services and the timer that expires results."""
        return NumberOfEntities(num_timers=1, num_services=3)

    def is_ready(self, now: int) -> bool:
        return bool(self._expired) or any(s.is_ready(now) for s in (self._goal_srv, self._cancel_srv, self._result_srv))

    def take(self) -> Job | None:
        jobs = [j for j in (self._goal_srv.take(), self._cancel_srv.take(), self._result_srv.take()) if j is not None]
        expired, self._expired = self._expired, []
        if not jobs and not expired:
            return None
        return self._execute, (jobs, expired), 0

    def _execute(self, jobs: list[Job], expired: list[bytes]) -> None:
        for handler, args, _ in jobs:
            handler(*args)
        if expired:
            for key in expired:
                self._goals.pop(key, None)
            self._publish_status()

    # -- requests ------------------------------------------------------------------------
    def _on_goal_request(self, env: Envelope) -> None:
        req = env.body
        key = bytes(req.goal_id.uuid)
        accepted = False
        if key not in self._goals:  # a duplicate goal id is rejected (F3)
            verdict = self._goal_callback(req.goal)
            if not isinstance(verdict, GoalResponse):
                self._node.get_logger().warn(
                    "Goal request callback did not return a GoalResponse type. Rejecting goal.")
            else:
                accepted = verdict == GoalResponse.ACCEPT
        response = self.action_type.Impl.SendGoalService.Response(accepted=accepted)
        handle = None
        if accepted:
            handle = ServerGoalHandle(self, req.goal_id, req.goal, self._kernel.now)
            response.stamp = handle.stamp
            self._goals[key] = handle
            self.recent_goals.append(handle)
        self._trace_goal(req.goal_id, "ACCEPT" if accepted else "REJECT", "",
                         "ACCEPTED" if accepted else "REJECTED")
        self._goal_srv.respond(env, response)
        if handle is not None:
            self._publish_status()
            self._handle_accepted_callback(handle)

    def _on_cancel_request(self, env: Envelope) -> None:
        info = env.body.goal_info
        key = bytes(info.goal_id.uuid)
        stamp_ns = info.stamp.sec * 1_000_000_000 + info.stamp.nanosec
        response = CancelGoal.Response()
        cancelable = (S.STATUS_ACCEPTED, S.STATUS_EXECUTING)
        candidates: list[ServerGoalHandle] = []
        if key != bytes(16):
            handle = self._goals.get(key)
            if handle is None:
                response.return_code = am.ERROR_UNKNOWN_GOAL_ID
            elif not handle.is_active:
                response.return_code = am.ERROR_GOAL_TERMINATED
            elif handle.status in cancelable:
                candidates.append(handle)
        if key == bytes(16) or stamp_ns:  # F5: zero id + zero stamp = all; a stamp adds goals accepted by then
            for handle in self._goals.values():
                if handle.status in cancelable and handle not in candidates and (
                    (key == bytes(16) and not stamp_ns) or handle.accepted_at <= stamp_ns
                ):
                    candidates.append(handle)
        for handle in candidates:
            if handle.status in cancelable and self._cancel_callback(handle) == CancelResponse.ACCEPT:
                if handle.status in cancelable:
                    handle._update(GoalEvent.CANCEL_GOAL)
                    response.goals_canceling.append(GoalInfo(goal_id=handle.goal_id, stamp=handle.stamp))
        if not response.goals_canceling and response.return_code == am.ERROR_NONE:
            response.return_code = am.ERROR_REJECTED
        self._cancel_srv.respond(env, response)

    def _on_result_request(self, env: Envelope) -> None:
        handle = self._goals.get(bytes(env.body.goal_id.uuid))
        if handle is None:  # unknown or expired (F7)
            self._result_srv.respond(env, self.action_type.Impl.GetResultService.Response(status=S.STATUS_UNKNOWN))
            return
        handle._result_future.add_done_callback(lambda f: self._result_srv.respond(env, f.result()))

    # -- execution -------------------------------------------------------------------------
    def _notify_execute(self, handle: ServerGoalHandle, execute_callback: Callable[..., Any] | None) -> None:
        callback = execute_callback or self._execute_callback
        if callback is None:
            return
        executor = self._node.executor
        if executor is None:
            raise GraphsimError(f"action server {self.action_name}: node {self._node.fqn} is in no executor, so "
                                "no goal can execute; add the node to an executor")
        executor.task_for(self._node, f"goal:{_uuid_hex(handle.goal_id)[:8]}", self._execute_goal, callback, handle)

    def _execute_goal(self, callback: Callable[[ServerGoalHandle], Any], handle: ServerGoalHandle) -> Any:
        try:
            result = callback(handle)
        except Exception as exc:  # F4: a raising execute callback aborts with an empty result
            self._node.get_logger().error(f"Error raised in execute callback: {exc}")
            result = self.action_type.Result()
        if isinstance(result, CoroutineType):  # an async execute callback: finish when it ends
            return self._finish_after(handle, result)
        self._finish(handle, result)
        return None

    async def _finish_after(self, handle: ServerGoalHandle, coro: Any) -> None:
        try:
            result = await coro
        except Exception as exc:
            self._node.get_logger().error(f"Error raised in execute callback: {exc}")
            result = self.action_type.Result()
        self._finish(handle, result)

    def _finish(self, handle: ServerGoalHandle, result: Any) -> None:
        logger = self._node.get_logger()
        result_type = self.action_type.Result
        if handle.is_active:
            logger.warn(f"Goal state not set, assuming aborted. Goal ID: {list(handle.goal_id.uuid)}")
            handle.abort()
        if not isinstance(result, result_type):
            logger.warn(f"execute callback of {self.action_name} returned {type(result).__name__}, not a "
                        f"{result_type._type}; sending an empty result")
            result = result_type()
        response = self.action_type.Impl.GetResultService.Response(status=handle.status, result=result)
        handle._result_future.set_result(response)

    def _on_transition(self, handle: ServerGoalHandle, event: GoalEvent, before: int) -> None:
        now = self._kernel.now
        handle.history.append((now, handle.status))
        self._trace_goal(handle.goal_id, event.name, STATE_NAMES[before], STATE_NAMES[handle.status])
        self._publish_status()
        if not handle.is_active:  # F7: kept result_timeout after acceptance, then forgotten
            key = bytes(handle.goal_id.uuid)
            self._kernel.call_at(max(now, handle.accepted_at + self._result_timeout), lambda _: self._expire(key))

    def _expire(self, key: bytes) -> None:
        if key in self._goals:
            self._expired.append(key)
            self._node._waker.executor.notify()

    def _publish_feedback(self, handle: ServerGoalHandle, feedback: Message) -> None:
        self._feedback_pub.publish(self.action_type.Impl.FeedbackMessage(goal_id=handle.goal_id, feedback=feedback))

    def _publish_status(self) -> None:
        entries = [h._status_entry() for h in self._goals.values()]
        self._status_pub.publish(GoalStatusArray._trusted(status_list=entries))

    def _trace_goal(self, goal_id: Message, event: str, before: str, after: str) -> None:
        if self._kernel.tracing and not self._node.crashed:  # a dead process's goals are not seen to move
            kinds.GOAL.emit(self._kernel, self._node.fqn, self.entity_id, _uuid_hex(goal_id), event, before, after)

    # -- lifecycle ----------------------------------------------------------------------------
    @property
    def goal_handles(self) -> list[ServerGoalHandle]:
        return list(self._goals.values())

    def _crash(self) -> None:
        for srv in (self._goal_srv, self._cancel_srv, self._result_srv):
            srv._requests._kill("node_crashed")
            srv._replies._crash()

    def destroy(self) -> None:
        for handle in self._goals.values():
            handle.destroy()
        for srv in (self._goal_srv, self._cancel_srv, self._result_srv):
            srv._destroy()
        self._node.destroy_publisher(self._feedback_pub)
        self._node.destroy_publisher(self._status_pub)
        self._node._remove_waitable(self)


class ClientGoalHandle:
    """The client's view of one goal: accepted, status, cancel and result requests."""

    def __init__(self, client: ActionClient, goal_id: Message, response: Any) -> None:
        self._client = client
        self.goal_id = goal_id
        self.accepted: bool = response.accepted
        self.stamp = response.stamp
        self._status: int = S.STATUS_ACCEPTED if self.accepted else S.STATUS_UNKNOWN

    @property
    def status(self) -> int:
        return self._status

    def cancel_goal_async(self) -> Future:
        return self._client._cancel_goal_async(self)

    def get_result_async(self) -> Future:
        return self._client._get_result_async(self)

    def cancel_goal(self) -> Any:
        return self._client._wait(self.cancel_goal_async())

    def get_result(self) -> Any:
        return self._client._wait(self.get_result_async())

    def __repr__(self) -> str:
        return f"<ClientGoalHandle {_uuid_hex(self.goal_id)[:8]} {STATE_NAMES[self._status]}>"


class ActionClient(Dispatchable):
    """rclpy's ActionClient(node, action_type, action_name, *, callback_group=None, ...)."""

    def __init__(
        self,
        node: ActionOwner,
        action_type: type[ActionType],
        action_name: str,
        *,
        callback_group: Any = None,
        goal_service_qos_profile: QoSProfile = qos_profile_services_default,
        result_service_qos_profile: QoSProfile = qos_profile_services_default,
        cancel_service_qos_profile: QoSProfile = qos_profile_services_default,
        feedback_sub_qos_profile: QoSProfile | None = None,
        status_sub_qos_profile: QoSProfile = qos_profile_action_status_default,
    ) -> None:
        check_interface(action_type, "action", f"the action client of {action_name!r}")
        self._node = node
        self._kernel = node._kernel
        self.owner = node
        self.owner_fqn = node.fqn
        self.action_type = action_type
        self.action_name = node.resolve_topic_name(action_name)
        self.entity_id = node._entity_id("action_client", self.action_name)
        self.callback_group = callback_group or node.default_callback_group
        self.runs = 0
        self.busy_ns = 0
        self._rng = self._kernel.rng(f"goal ids {node.fqn} {self.action_name}")
        self._feedback_callbacks: dict[bytes, Callable[[Any], Any]] = {}
        self._handles: dict[bytes, ClientGoalHandle] = {}
        impl = action_type.Impl
        base = f"{self.action_name}/_action"
        channels = node._service_channels

        def client(kind: str, srv_type: Any, qos: QoSProfile) -> Client:
            return Client(channels, node, srv_type, f"{base}/{kind}", qos, f"{self.entity_id}/{kind}",
                          callback_group=self.callback_group)

        self._goal_client = client("send_goal", impl.SendGoalService, goal_service_qos_profile)
        self._cancel_client = client("cancel_goal", CancelGoal, cancel_service_qos_profile)
        self._result_client = client("get_result", impl.GetResultService, result_service_qos_profile)
        from graphsim.transport.topics import Subscription

        graph = node._topic_graph

        def subscribe(topic: str, msg_type: Any, qos: QoSProfile, callback: Callable[[Any], None]) -> Subscription:
            sub = Subscription(graph, node, msg_type, f"{base}/{topic}", callback, qos,
                               f"{self.entity_id}/{topic}", callback_group=self.callback_group)
            graph.resolve_subscription(sub)
            graph.add_subscription(sub)
            return sub

        self._feedback_sub = subscribe("feedback", impl.FeedbackMessage,
                                       feedback_sub_qos_profile or QoSProfile(depth=10), self._on_feedback)
        self._status_sub = subscribe("status", GoalStatusArray, status_sub_qos_profile, self._on_status)
        self._status_sub._copies = False  # _on_status only reads it
        for c in (self._goal_client, self._cancel_client, self._result_client):
            c._attach()
        if self._kernel.tracing:
            kinds.CREATE_TYPED.emit(self._kernel, node.fqn, self.entity_id, "action_client", action_type._type)
        node._add_waitable(self)

    # -- the waitable ------------------------------------------------------------------------------------
    def get_num_entities(self) -> NumberOfEntities:
        """rcl's count: its feedback and status subscriptions and its three clients."""
        return NumberOfEntities(num_subs=2, num_clients=3)

    # Everything ready is taken at once and run in the order a server sends it: the goal and cancel
    # responses, feedback, status, then the result. rclpy runs the result before feedback; with no latency
    # a goal's last feedback and its result arrive at one instant, and that order would lose the feedback
    # (the result forgets the goal's feedback callback), which on a network happens only to a busy client.
    def _parts(self) -> tuple[Any, ...]:
        return (self._goal_client, self._cancel_client, self._feedback_sub, self._status_sub, self._result_client)

    def is_ready(self, now: int) -> bool:
        return any(p.is_ready(now) for p in self._parts())

    def take(self) -> Job | None:
        jobs = [j for j in (p.take() for p in self._parts()) if j is not None]
        if not jobs:
            return None
        return self._execute, (jobs,), 0

    @staticmethod
    def _execute(jobs: list[Job]) -> None:
        for handler, args, _ in jobs:
            handler(*args)

    def _on_feedback(self, msg: Any) -> None:
        callback = self._feedback_callbacks.get(bytes(msg.goal_id.uuid))
        if callback is not None:
            callback(msg)

    def _on_status(self, msg: Any) -> None:
        handles = self._handles
        left = len(handles)
        # The array lists every goal the server keeps (F7), oldest first; this client's active goals are
        # among the newest, so look from the end and stop once each has been seen.
        for status in reversed(msg.status_list):
            if not left:
                break
            key = bytes(status.goal_info.goal_id.uuid)
            handle = handles.get(key)
            if handle is not None:
                left -= 1
                handle._status = status.status
                if status.status >= S.STATUS_SUCCEEDED:  # terminal: no more updates to track (O(1) memory)
                    del handles[key]

    # -- rclpy surface ---------------------------------------------------------------------------
    def server_is_ready(self) -> bool:
        return all(c.service_is_ready() for c in (self._goal_client, self._cancel_client, self._result_client))

    def wait_for_server(self, timeout_sec: float | None = None) -> bool:
        """True once the action server is there; False after timeout_sec of simulated time."""
        if self.server_is_ready():
            return True
        waited = self._goal_client.wait_for_service(timeout_sec)
        return waited and self.server_is_ready()

    def send_goal_async(self, goal: Any, feedback_callback: Callable[[Any], Any] | None = None,
                        goal_uuid: Message | None = None) -> Future:
        """Send a goal; the Future completes with a ClientGoalHandle once the server answers."""
        if not isinstance(goal, self.action_type.Goal):
            raise InvalidArgumentTypeError(
                f"action client of {self.action_name} expects a {self.action_type.Goal._type}, got "
                            f"{type(goal).__name__} {goal!r}")
        goal_id = goal_uuid or UUID(uuid=[self._rng.randrange(256) for _ in range(16)])  # F8: seeded
        key = bytes(goal_id.uuid)
        if feedback_callback is not None:
            self._feedback_callbacks[key] = feedback_callback
        request = self.action_type.Impl.SendGoalService.Request(goal_id=goal_id, goal=goal)
        outer = Future()

        def answered(inner: Future) -> None:
            handle = ClientGoalHandle(self, goal_id, inner.result())
            if handle.accepted:
                self._handles[key] = handle
            else:
                self._feedback_callbacks.pop(key, None)
            outer.set_result(handle)

        self._goal_client.call_async(request).add_done_callback(answered)
        return outer

    def send_goal(self, goal: Any, feedback_callback: Callable[[Any], Any] | None = None) -> Any:
        """Blocking: the result response (.status, .result), or None if the goal was rejected."""
        handle = self._wait(self.send_goal_async(goal, feedback_callback))
        if not handle.accepted:
            return None
        return handle.get_result()

    def _cancel_goal_async(self, handle: ClientGoalHandle) -> Future:
        request = CancelGoal.Request(goal_info=GoalInfo(goal_id=handle.goal_id))
        return self._cancel_client.call_async(request)

    def _get_result_async(self, handle: ClientGoalHandle) -> Future:
        outer = Future()
        key = bytes(handle.goal_id.uuid)

        def answered(inner: Future) -> None:
            response = inner.result()
            handle._status = response.status
            self._feedback_callbacks.pop(key, None)  # no feedback after the result
            outer.set_result(response)

        request = self.action_type.Impl.GetResultService.Request(goal_id=handle.goal_id)
        self._result_client.call_async(request).add_done_callback(answered)
        return outer

    def _wait(self, future: Future) -> Any:
        if current_thread() is None:
            raise GraphsimError(f"a blocking call on action {self.action_name} must run inside a callback or "
                                "program; use the *_async form and world.run()")
        future.wait(self._kernel)
        return future.result()

    def _crash(self) -> None:
        for c in (self._goal_client, self._cancel_client, self._result_client):
            c._replies._kill("node_crashed")
        self._feedback_sub._kill("node_crashed")
        self._status_sub._kill("node_crashed")

    def destroy(self) -> None:
        for c in (self._goal_client, self._cancel_client, self._result_client):
            c._destroy()
        graph = self._node._topic_graph
        for sub in (self._feedback_sub, self._status_sub):
            sub._kill("destroyed")
            graph.remove(sub)
        self._node._remove_waitable(self)
