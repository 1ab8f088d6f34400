"""Random goal lifecycles across several goals (ROS2-BEHAVIOUR F2-F5, F7).

Rules send goals (accepted or rejected), execute them, ask to cancel (accepted or
rejected by the server), try every terminal call, publish feedback, and let time
pass (past result_timeout too). Invariants: only legal transitions ever happen,
a goal ends in at most one terminal state, the result a client gets has the
status last published for that goal, and no feedback reaches a client after its
result.
"""

from __future__ import annotations

from collections import deque
from itertools import pairwise

from hypothesis import settings
from hypothesis import strategies as st
from hypothesis.stateful import RuleBasedStateMachine, invariant, precondition, rule

from graphsim import (
    ActionClient,
    ActionServer,
    CancelResponse,
    GoalResponse,
    GoalTransitionError,
    MultiThreadedExecutor,
    ReentrantCallbackGroup,
    World,
    sleep,
)
from graphsim.msgs import action_msgs as am
from graphsim.msgs.example_interfaces import Fibonacci
from graphsim.transport.actions import ACTIVE, TRANSITIONS, GoalEvent

LEGAL = {(s, t) for (s, _), t in TRANSITIONS.items()}
TERMINAL = (am.STATUS_SUCCEEDED, am.STATUS_CANCELED, am.STATUS_ABORTED)


class GoalLifecycle(RuleBasedStateMachine):
    def __init__(self) -> None:
        super().__init__()
        self.world = World(seed=1)
        self.verdicts: deque[bool] = deque()
        self.cancel_verdicts: deque[bool] = deque()
        # Two threads and a reentrant group, so requests are served while goals execute.
        node = self.world.create_node("server", executor=MultiThreadedExecutor(self.world, 2))

        def execute(gh):
            while gh.is_active:  # the rules decide when it ends
                sleep(0.01)
            return Fibonacci.Result(sequence=[gh.status])

        self.server = ActionServer(
            node, Fibonacci, "fib", execute,
            goal_callback=lambda g: GoalResponse.ACCEPT if self.verdicts.popleft() else GoalResponse.REJECT,
            handle_accepted_callback=lambda gh: None,  # deferred: a rule calls execute()
            cancel_callback=lambda gh: CancelResponse.ACCEPT if self.cancel_verdicts.popleft() else
            CancelResponse.REJECT,
            result_timeout=3.0,
            callback_group=ReentrantCallbackGroup(),
        )
        client_node = self.world.create_node("client")
        self.client = ActionClient(client_node, Fibonacci, "fib")
        self.last_status: dict[bytes, int] = {}
        client_node.create_subscription(am.GoalStatusArray, "/fib/_action/status", self._on_status, 100)
        self.handles: list = []
        self.results: dict[bytes, tuple[float, int]] = {}
        self.feedback_times: dict[bytes, list[float]] = {}
        self.expired: set[bytes] = set()

    def _on_status(self, msg) -> None:
        for s in msg.status_list:
            self.last_status[bytes(s.goal_info.goal_id.uuid)] = s.status

    def _advance(self, dt: float = 0.05) -> None:
        self.world.run(until=self.world.now + dt)

    def _pick(self, i: int, active_only: bool = True):
        """A goal for a rule: an active one if any (that is where the interesting transitions are)."""
        goals = self.server.recent_goals
        active = [g for g in goals if g.is_active]
        pool = active if (active and active_only) else goals
        return pool[i % len(pool)]

    @rule(accept=st.booleans())
    def send(self, accept: bool) -> None:
        self.verdicts.append(accept)
        future = self.client.send_goal_async(Fibonacci.Goal(order=1), feedback_callback=self._on_feedback)
        future.add_done_callback(self._on_goal)
        self._advance()

    def _on_goal(self, future) -> None:
        handle = future.result()
        if handle.accepted:
            self.handles.append(handle)
            key = bytes(handle.goal_id.uuid)
            handle.get_result_async().add_done_callback(
                lambda f, key=key: self.results.setdefault(key, (self.world.now, f.result().status)))

    def _on_feedback(self, msg) -> None:
        self.feedback_times.setdefault(bytes(msg.goal_id.uuid), []).append(self.world.now)

    @precondition(lambda self: self.server.recent_goals)
    @rule(i=st.integers(0, 20))
    def execute(self, i: int) -> None:
        waiting = [g for g in self.server.recent_goals if g.is_active and not getattr(g, "_started", False)]
        if waiting:
            gh = waiting[i % len(waiting)]
            gh._started = True
            gh.execute()
        self._advance()

    @precondition(lambda self: self.handles)
    @rule(i=st.integers(0, 20), accept=st.booleans())
    def cancel(self, i: int, accept: bool) -> None:
        active = {bytes(g.goal_id.uuid) for g in self.server.recent_goals if g.is_active}
        pool = [h for h in self.handles if bytes(h.goal_id.uuid) in active] or self.handles
        handle = pool[i % len(pool)]
        server_goal = next((g for g in self.server.recent_goals if g.goal_id == handle.goal_id), None)
        if server_goal is not None and server_goal.status in (am.STATUS_ACCEPTED, am.STATUS_EXECUTING) and \
                bytes(handle.goal_id.uuid) not in self.expired:
            self.cancel_verdicts.append(accept)  # the server asks its callback only for cancelable goals
        handle.cancel_goal_async()
        self._advance()

    @precondition(lambda self: self.server.recent_goals)
    @rule(i=st.integers(0, 20), event=st.sampled_from([GoalEvent.SUCCEED, GoalEvent.ABORT, GoalEvent.CANCELED]),
          any_goal=st.booleans())
    def finish(self, i: int, event: GoalEvent, any_goal: bool) -> None:
        gh = self._pick(i, active_only=not any_goal)
        before = gh.status
        call = {GoalEvent.SUCCEED: gh.succeed, GoalEvent.ABORT: gh.abort, GoalEvent.CANCELED: gh.canceled}[event]
        if (before, event) in TRANSITIONS:
            call()
            assert gh.status == TRANSITIONS[(before, event)]
        else:
            try:
                call()
            except GoalTransitionError:
                assert gh.status == before
            else:
                raise AssertionError(f"illegal {event.name} from {before} was allowed")
        self._advance()

    @precondition(lambda self: self.server.recent_goals)
    @rule(i=st.integers(0, 20))
    def feedback(self, i: int) -> None:
        gh = self._pick(i)
        if gh.is_active:
            gh.publish_feedback(Fibonacci.Feedback(sequence=[1]))
        self._advance()

    @rule(dt=st.sampled_from([0.1, 1.0, 4.0]))
    def wait(self, dt: float) -> None:
        before = {bytes(g.goal_id.uuid) for g in self.server.goal_handles}
        self._advance(dt)
        after = {bytes(g.goal_id.uuid) for g in self.server.goal_handles}
        self.expired |= before - after

    @invariant()
    def only_legal_transitions_and_one_terminal_state(self) -> None:
        for gh in self.server.recent_goals:
            states = [s for _, s in gh.history]
            assert states[0] == am.STATUS_ACCEPTED
            for a, b in pairwise(states):
                assert (a, b) in LEGAL, states
            terminal = [s for s in states if s in TERMINAL]
            assert len(terminal) <= 1 and (not terminal or states[-1] == terminal[0]), states
            assert (gh.status in ACTIVE) == (not terminal)

    @invariant()
    def result_status_is_the_last_published(self) -> None:
        for key, (_, status) in self.results.items():
            if status == am.STATUS_UNKNOWN:
                continue  # asked after expiry (F7)
            assert status in TERMINAL and self.last_status.get(key) == status

    @invariant()
    def no_feedback_after_the_result(self) -> None:
        for key, (t_result, _) in self.results.items():
            assert all(t <= t_result for t in self.feedback_times.get(key, []))


GoalLifecycle.TestCase.settings = settings(stateful_step_count=30)  # on top of the conftest profile
test_goal_lifecycle = GoalLifecycle.TestCase
