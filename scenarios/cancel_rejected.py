"""The default cancel policy REJECTS: a client's cancel surprises it."""

from __future__ import annotations

from typing import Any

from graphsim import MultiThreadedExecutor, ReentrantCallbackGroup, World
from graphsim.msgs.action_msgs import ERROR_GOAL_TERMINATED, ERROR_REJECTED, STATUS_SUCCEEDED
from graphsim.tools.scenario import Param, ScenarioResult
from scenarios._fib import Asker, fibonacci, serve

description = "An action server with the default cancel_callback rejects every cancel; the goal runs to the end."
params = {
    "order": Param(5, "Fibonacci steps requested", minimum=2, maximum=60),
    "cancel_at": Param(2.5, "when the client asks to cancel (s)", minimum=0.0),
    "threads": Param(2, "server executor threads (1: it can only answer once the goal is done)", minimum=1,
                     maximum=8),
}
until = 10.0


def build(world: World, *, order: int, cancel_at: float, threads: int) -> dict[str, Any]:
    executor = MultiThreadedExecutor(world, threads) if threads > 1 else None
    group = ReentrantCallbackGroup() if threads > 1 else None
    server = serve(world, step_s=1.0, executor=executor, callback_group=group)
    asker = Asker(world)
    asker.send_at(0.0, order, cancel_at=cancel_at)
    return {"server": server, "asker": asker}


def check(result: ScenarioResult) -> dict[str, bool]:
    p = result.params
    order, cancel_at, threads = int(p["order"]), float(p["cancel_at"]), int(p["threads"])
    asker = result.built["asker"]
    end = float(order - 1)
    if cancel_at >= end:
        return {"the goal succeeded before the cancel": bool(asker.results) and asker.results[0][1] == STATUS_SUCCEEDED}
    code = ERROR_REJECTED if threads > 1 else ERROR_GOAL_TERMINATED
    answered_at = cancel_at if threads > 1 else end
    return {
        "the cancel lists no goals": [len(r.goals_canceling) for _, r in asker.cancels] == [0],
        "REJECTED while executing, GOAL_TERMINATED if only answered after": [r.return_code for _, r in asker.cancels]
        == [code],
        "the answer comes when the server gets to it": bool(asker.cancels)
        and abs(asker.cancels[0][0] - answered_at) < 1e-9,
        "the goal still SUCCEEDS with the full sequence": [(s, q) for _, s, q in asker.results]
        == [(STATUS_SUCCEEDED, fibonacci(order))],
    }


def explain(result: ScenarioResult) -> list[str]:
    return ["rclpy's default cancel_callback returns CancelResponse.REJECT: pass cancel_callback= to accept "
            "(ROS2-BEHAVIOUR F3, I5)"]
