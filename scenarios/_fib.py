"""The Fibonacci action server and client shared by the action scenarios."""

from __future__ import annotations

from typing import Any

from graphsim import ActionClient, ActionServer, CancelResponse, World, sleep
from graphsim.msgs.action_tutorials_interfaces import Fibonacci


def fibonacci(order: int) -> list[int]:
    seq = [0, 1]
    for i in range(1, order):
        seq.append(seq[i] + seq[i - 1])
    return seq


def serve(world: World, *, step_s: float, accept_cancel: bool = False, executor: Any = None,
          callback_group: Any = None, handle_accepted_callback: Any = None) -> Any:
    """The textbook's server: feedback each step, `step_s` of work per step, polls for cancel."""
    node = world.create_node("fibonacci_action_server", executor=executor)
    log = node.get_logger()

    def execute(goal_handle: Any) -> Any:
        log.info("Executing goal...")
        seq = [0, 1]
        for i in range(1, goal_handle.request.order):
            if not goal_handle.is_active:  # aborted by a newer goal (preemption)
                return Fibonacci.Result(sequence=seq)
            if goal_handle.is_cancel_requested:
                goal_handle.canceled()
                log.info("Goal canceled")
                return Fibonacci.Result(sequence=seq)
            seq.append(seq[i] + seq[i - 1])
            goal_handle.publish_feedback(Fibonacci.Feedback(partial_sequence=seq))
            log.info(f"Feedback: {seq}")
            sleep(step_s)
        if not goal_handle.is_active:
            return Fibonacci.Result(sequence=seq)
        goal_handle.succeed()
        log.info(f"Result: {seq}")
        return Fibonacci.Result(sequence=seq)

    server = ActionServer(
        node, Fibonacci, "fibonacci", execute, callback_group=callback_group,
        cancel_callback=(lambda gh: CancelResponse.ACCEPT) if accept_cancel else None,
        handle_accepted_callback=handle_accepted_callback,
    )
    log.info("Fibonacci action server ready!")
    return server


class Asker:
    """A client that sends goals at given times and records everything it hears."""

    def __init__(self, world: World, name: str = "fibonacci_client") -> None:
        self.world = world
        self.node = world.create_node(name)
        self.client = ActionClient(self.node, Fibonacci, "fibonacci")
        self.log = self.node.get_logger()
        self.feedback: list[tuple[float, list[int]]] = []
        self.results: list[tuple[float, int, list[int]]] = []
        self.handles: list[Any] = []
        self.cancels: list[tuple[float, Any]] = []

    def send_at(self, t: float, order: int, *, cancel_at: float | None = None) -> None:
        def send() -> None:
            timer.cancel()
            self.client.wait_for_server()
            future = self.client.send_goal_async(Fibonacci.Goal(order=order), feedback_callback=self._on_feedback)
            future.add_done_callback(lambda f: self._on_goal(f, cancel_at))

        timer = self.node.create_timer(t, send)

    def _on_feedback(self, msg: Any) -> None:
        self.feedback.append((self.world.now, list(msg.feedback.partial_sequence)))
        self.log.info(f"Feedback: {list(msg.feedback.partial_sequence)}")

    def _on_goal(self, future: Any, cancel_at: float | None) -> None:
        handle = future.result()
        self.handles.append(handle)
        self.log.info("Goal accepted" if handle.accepted else "Goal rejected")
        handle.get_result_async().add_done_callback(self._on_result)
        if cancel_at is not None:
            def cancel() -> None:
                timer.cancel()
                handle.cancel_goal_async().add_done_callback(self._on_cancel)

            timer = self.node.create_timer(max(0.0, cancel_at - self.world.now), cancel)

    def _on_cancel(self, future: Any) -> None:
        response = future.result()
        self.cancels.append((self.world.now, response))
        self.log.info("Cancel accepted" if response.goals_canceling else "Cancel rejected")

    def _on_result(self, future: Any) -> None:
        r = future.result()
        self.results.append((self.world.now, r.status, list(r.result.sequence)))
        self.log.info(f"Result: {list(r.result.sequence)} status {r.status}")


def timeline(server: Any) -> list[list[str]]:
    """Each goal's state names, in order of acceptance."""
    from graphsim.transport.actions import STATE_NAMES

    return [[STATE_NAMES[s] for _, s in h.history] for h in server.recent_goals]
