"""A single-goal action server: a new goal aborts the one executing."""

from __future__ import annotations

from typing import Any

from graphsim import MultiThreadedExecutor, ReentrantCallbackGroup, World
from graphsim.msgs.action_msgs import STATUS_ABORTED, STATUS_SUCCEEDED
from graphsim.tools.scenario import Param, ScenarioResult
from scenarios._fib import Asker, fibonacci, serve, timeline

description = "Goal preemption: the server keeps one goal; a newer goal aborts the older one."
params = {
    "order": Param(5, "Fibonacci steps per goal", minimum=2, maximum=60),
    "second_at": Param(1.5, "when the second goal is sent (s)", minimum=0.0),
}
until = 12.0


def build(world: World, *, order: int, second_at: float) -> dict[str, Any]:
    current: list[Any] = []

    def single_goal(goal_handle: Any) -> None:
        if current and current[-1].is_active:
            current[-1].abort()  # preempt the goal that is executing
        current.append(goal_handle)
        goal_handle.execute()

    server = serve(world, step_s=1.0, executor=MultiThreadedExecutor(world, 2),
                   callback_group=ReentrantCallbackGroup(), handle_accepted_callback=single_goal)
    asker = Asker(world)
    asker.send_at(0.0, order)
    asker.send_at(second_at, order)
    return {"server": server, "asker": asker}


def check(result: ScenarioResult) -> dict[str, bool]:
    order, second_at = int(result.params["order"]), float(result.params["second_at"])
    asker = result.built["asker"]
    finished = sorted((t, s) for t, s, _ in asker.results)
    if second_at >= order - 1:
        return {"both goals succeed when they do not overlap": [s for _, s in finished] == [STATUS_SUCCEEDED] * 2}
    first = timeline(result.built["server"])[0] if result.built["server"].recent_goals else []
    return {
        "the first goal is ABORTED when the second arrives": first == ["ACCEPTED", "EXECUTING", "ABORTED"],
        "the second goal SUCCEEDS with the full sequence": (STATUS_SUCCEEDED, fibonacci(order))
        in [(s, q) for _, s, q in asker.results],
        "the first goal's result is its partial sequence": any(s == STATUS_ABORTED and len(q) < order + 1
                                                               for _, s, q in asker.results),
    }
