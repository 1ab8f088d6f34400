"""A cancel-accepting server: the client cancels mid-goal and gets the partial sequence."""

from __future__ import annotations

import math
from typing import Any

from graphsim import MultiThreadedExecutor, ReentrantCallbackGroup, World
from graphsim.msgs.action_msgs import STATUS_CANCELED
from graphsim.tools.scenario import Param, ScenarioResult
from scenarios._fib import Asker, fibonacci, serve, timeline

description = "Cancelling mid-goal: the server accepts, the execute loop notices, the goal ends CANCELED."
params = {
    "order": Param(10, "Fibonacci steps requested", minimum=2, maximum=60),
    "cancel_at": Param(3.5, "when the client asks to cancel (s)", minimum=0.0),
    "step_s": Param(1.0, "seconds of work per step", minimum=0.001),
}
until = 15.0


def build(world: World, *, order: int, cancel_at: float, step_s: float) -> dict[str, Any]:
    # Accepting a cancel while executing needs a second thread and a reentrant group.
    executor = MultiThreadedExecutor(world, 2)
    server = serve(world, step_s=step_s, accept_cancel=True, executor=executor,
                   callback_group=ReentrantCallbackGroup())
    asker = Asker(world)
    asker.send_at(0.0, order, cancel_at=cancel_at)
    return {"server": server, "asker": asker}


def check(result: ScenarioResult) -> dict[str, bool]:
    p = result.params
    order, cancel_at, step = int(p["order"]), float(p["cancel_at"]), float(p["step_s"])
    asker = result.built["asker"]
    steps_done = min(order - 1, math.ceil(cancel_at / step - 1e-9))  # the loop polls before each step
    if steps_done >= order - 1:
        return {"the goal finished before the cancel could land": bool(asker.results) and asker.results[0][1] == 4}
    ends_at = steps_done * step
    return {
        "the cancel is accepted": [bool(r.goals_canceling) for _, r in asker.cancels] == [True],
        "the goal ends CANCELED with the partial sequence": [(s, q) for _, s, q in asker.results]
        == [(STATUS_CANCELED, fibonacci(steps_done + 1))],
        "it ends at the first poll after the cancel": bool(asker.results) and abs(asker.results[0][0] - ends_at) < 1e-9,
        "ACCEPTED -> EXECUTING -> CANCELING -> CANCELED": timeline(result.built["server"])
        == [["ACCEPTED", "EXECUTING", "CANCELING", "CANCELED"]],
    }


def explain(result: ScenarioResult) -> list[str]:
    return ["a cancel never stops the callback: the execute loop polls is_cancel_requested and calls canceled() "
            "itself (ROS2-BEHAVIOUR F5)"]
