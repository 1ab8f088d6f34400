"""An action server dies mid-goal and is restarted: the goal is lost, a client that resends gets it done."""

from __future__ import annotations

from typing import Any

from graphsim import ActionClient, World
from graphsim.faults import Faults
from graphsim.liveness import expect, progress
from graphsim.msgs.action_msgs import STATUS_SUCCEEDED
from graphsim.msgs.action_tutorials_interfaces import Fibonacci
from graphsim.tools.scenario import Param, ScenarioResult
from scenarios._fib import fibonacci, serve

description = ("The Fibonacci server's process dies mid-goal and is restarted: the goal in progress is gone and "
               "its client is never told (the result never comes); a client that gives up after a deadline and "
               "resends the goal gets it done by the new server.")
params = {
    "order": Param(5, "Fibonacci steps per goal", minimum=2, maximum=60),
    "step_s": Param(0.5, "seconds of work per step", minimum=0.001),
    "crash_at": Param(1.2, "when the server's process is killed (s)", minimum=0.0),
    "restart_after": Param(1.0, "how long until it is started again (s)", minimum=0.001),
    "goal_deadline_s": Param(4.0, "how long the client waits for a result before resending", minimum=0.01),
}
until = 12.0


def build(world: World, *, order: int, step_s: float, crash_at: float, restart_after: float,
          goal_deadline_s: float) -> dict[str, Any]:
    serve(world, step_s=step_s)
    node = world.create_node("fibonacci_client")
    client = ActionClient(node, Fibonacci, "fibonacci")
    sent: list[float] = []
    answered: list[int] = []  # the goals (by index into sent) that got a result
    results: list[tuple[float, int, list[int]]] = []
    feedback: list[float] = []

    def send() -> None:
        index = len(sent)
        sent.append(world.now)
        future = client.send_goal_async(Fibonacci.Goal(order=order),
                                        feedback_callback=lambda _: feedback.append(world.now))

        def accepted(f: Any) -> None:
            handle = f.result()
            if handle.accepted:
                def finished(r: Any) -> None:
                    answered.append(index)
                    results.append((world.now, r.result().status, list(r.result().result.sequence)))

                handle.get_result_async().add_done_callback(finished)

        future.add_done_callback(accepted)

    def watch() -> None:
        # Resend once the last goal is older than the deadline with no result (ROS sends no failure).
        last = len(sent) - 1
        if not sent or (last not in answered and world.now - sent[-1] >= goal_deadline_s):
            if client.server_is_ready():
                send()

    node.create_timer(0.1, watch)  # one goal at a time: sent once, resent only when the last is overdue
    faults = Faults.of(world)
    faults.restartable("/fibonacci_action_server", lambda w: serve(w, step_s=step_s))
    faults.add(f"crash node=/fibonacci_action_server at={crash_at} restart={restart_after}")
    done = expect(world, progress(lambda: sum(1 for _, s, _ in results if s == STATUS_SUCCEEDED)),
                  after=crash_at + restart_after, within=goal_deadline_s + order * step_s + 1.0,
                  what="a goal completes after the restart")
    return {"sent": sent, "results": results, "feedback": feedback, "done": done}


def check(result: ScenarioResult) -> dict[str, bool]:
    p = result.params
    order, crash_at = int(p["order"]), float(p["crash_at"])
    back = crash_at + float(p["restart_after"])
    b = result.built
    if not b["sent"] or b["sent"][0] + order * float(p["step_s"]) <= crash_at:
        return {"the first goal finished before the crash (nothing to learn here)": bool(b["results"])}
    return {
        "the goal in progress never gets a result (its server died)": all(t > back for t, _, _ in b["results"]),
        "no feedback while no server runs": not any(crash_at < t < back for t in b["feedback"]),
        "the client resends, and the new server completes it (liveness)": b["done"].ok or not b["done"].decided,
        "the completed goal has the whole sequence": all(seq == fibonacci(order) for _, _, seq in b["results"]),
    }


def explain(result: ScenarioResult) -> list[str]:
    b = result.built
    return [f"the client sent {len(b['sent'])} goal(s): the one in progress at the crash died with the server's "
            "process, and no action ever tells its client that (the result future stays pending); only a "
            "deadline of the client's own makes it resend, and the restarted server serves it as any new goal",
            b["done"].line()]
