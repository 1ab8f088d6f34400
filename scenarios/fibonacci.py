"""The seed's action: Fibonacci with feedback each step and 1 s of work per step."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.msgs.action_msgs import STATUS_SUCCEEDED
from graphsim.tools.scenario import Param, ScenarioResult
from scenarios._fib import Asker, fibonacci, serve, timeline

description = "An action goal: accepted, feedback each step, then the result (SUCCEEDED)."
params = {
    "order": Param(5, "how many Fibonacci steps to compute", minimum=1, maximum=60),
    "step_s": Param(1.0, "seconds of work per step", minimum=0.0),
}
until = 10.0


def build(world: World, *, order: int, step_s: float) -> dict[str, Any]:
    server = serve(world, step_s=step_s)
    asker = Asker(world)
    asker.send_at(0.0, order)
    return {"server": server, "asker": asker}


def check(result: ScenarioResult) -> dict[str, bool]:
    order, step = int(result.params["order"]), float(result.params["step_s"])
    asker = result.built["asker"]
    done_at = (order - 1) * step
    return {
        "the goal succeeds with the full sequence": [(s, q) for _, s, q in asker.results]
        == [(STATUS_SUCCEEDED, fibonacci(order))],
        "one feedback per step, growing": [q for _, q in asker.feedback]
        == [fibonacci(k + 1) for k in range(1, order)],  # after k steps
        "the result arrives after order-1 steps of work": bool(asker.results)
        and abs(asker.results[0][0] - done_at) < 1e-9,
        "the goal went ACCEPTED -> EXECUTING -> SUCCEEDED": timeline(result.built["server"])
        == [["ACCEPTED", "EXECUTING", "SUCCEEDED"]],
    }


def explain(result: ScenarioResult) -> list[str]:
    return [f"feedback came every {result.params['step_s']} s while the goal executed; the result followed the "
            f"last step"]
