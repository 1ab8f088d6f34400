"""Self-Assessment Q3: a long task as a service and as an action, side by side."""

from __future__ import annotations

from itertools import pairwise
from typing import Any

from graphsim import MultiThreadedExecutor, ReentrantCallbackGroup, World
from graphsim.msgs.std_srvs import Trigger
from graphsim.tools.scenario import Param, ScenarioResult
from scenarios._fib import Asker, serve

description = ("Service vs action: a 30 s task as a service blocks with no word until it is done; as an action "
               "it reports progress every step and can be cancelled.")
params = {
    "task_s": Param(30.0, "how long the task takes", minimum=1.0),
    "cancel_at_s": Param(10.0, "when the action client cancels (0: never)", minimum=0.0),
}
until = 35.0


def build(world: World, *, task_s: float, cancel_at_s: float) -> dict[str, Any]:
    # As a service: one callback that works for task_s seconds.
    worker = world.create_node("service_worker")
    worker.create_service(Trigger, "do_task", lambda req, res: Trigger.Response(success=True, message="done"),
                          cost=task_s)
    asker = world.create_node("service_client")
    client = asker.create_client(Trigger, "do_task")
    answers: list[float] = []
    client.call_async(Trigger.Request()).add_done_callback(lambda f: answers.append(world.now))
    # As an action: the same work in 1 s steps, with feedback, cancellable.
    # (accepting a cancel while the execute callback runs needs a second thread and a reentrant group)
    server = serve(world, step_s=1.0, accept_cancel=True, executor=MultiThreadedExecutor(world, 2),
                   callback_group=ReentrantCallbackGroup())
    goals = Asker(world)
    goals.send_at(0.001, int(task_s) + 1, cancel_at=cancel_at_s or None)
    return {"answers": answers, "asker": goals, "server": server, "task_s": task_s, "cancel_at": cancel_at_s}


def check(result: ScenarioResult) -> dict[str, bool]:
    b = result.built
    feedback = [t for t, _ in b["asker"].feedback]
    cancel_at = b["cancel_at"]
    ended = b["asker"].results[0][0] if b["asker"].results else None
    return {
        "the service answers only when the whole task is done, with nothing before":
            b["answers"] == [b["task_s"]],
        "the action reports progress about every second":
            len(feedback) >= 3 and all(later - earlier <= 1.0 + 1e-9 for earlier, later in pairwise(feedback)),
        "the action is cancelled soon after it is asked (a service cannot be)":
            not cancel_at or (ended is not None and cancel_at <= ended <= cancel_at + 1.0 + 1e-9),
    }


def explain(result: ScenarioResult) -> list[str]:
    b = result.built
    return [f"the service client heard nothing for {b['task_s']:g} s, then got its one response; the action "
            f"client had {len(b['asker'].feedback)} feedback messages"
            + (f" and cancelled at {b['cancel_at']:g} s" if b["cancel_at"] else "")
            + ". Use a service for quick questions, an action for long tasks that need progress or a stop."]
