"""A synchronous service call inside a callback (ROS2-BEHAVIOUR E4), and the two fixes."""

from __future__ import annotations

from typing import Any

from graphsim import MultiThreadedExecutor, MutuallyExclusiveCallbackGroup, ServiceDeadlockError, World
from graphsim.msgs.example_interfaces import AddTwoInts
from graphsim.tools.scenario import Param, ScenarioResult

description = ("Sync-call deadlock: client.call() inside a callback never returns on a single-threaded "
               "executor (graphsim says so instead of hanging); call_async, or threads and groups, fix it.")
params = {"fix": Param("none", "how the caller is written", choices=("none", "call_async", "multi_threaded"))}
until = 3.0


def build(world: World, *, fix: str) -> dict[str, Any]:
    server = world.create_node("adder")
    server.create_service(AddTwoInts, "add_two_ints", lambda req, res: AddTwoInts.Response(sum=req.a + req.b))
    executor = MultiThreadedExecutor(world, 2, name="caller_executor") if fix == "multi_threaded" else None
    caller = world.create_node("caller", executor=executor)
    # With threads, the client needs a group of its own: the timer's group is busy while it waits.
    client = caller.create_client(AddTwoInts, "add_two_ints",
                                  callback_group=MutuallyExclusiveCallbackGroup() if executor else None)
    answers: list[tuple[float, int]] = []
    errors: list[str] = []

    def on_tick() -> None:
        timer.cancel()
        request = AddTwoInts.Request(a=2, b=3)
        if fix == "call_async":
            client.call_async(request).add_done_callback(lambda f: answers.append((world.now, f.result().sum)))
            return
        try:
            answers.append((world.now, client.call(request).sum))
        except ServiceDeadlockError as exc:
            errors.append(str(exc))
            caller.get_logger().error("client.call() in a callback would never return (see the lesson)")

    timer = caller.create_timer(1.0, on_tick)
    return {"answers": answers, "errors": errors}


def check(result: ScenarioResult) -> dict[str, bool]:
    b = result.built
    if result.params["fix"] == "none":
        return {"the synchronous call in a callback is refused as a deadlock (ROS would hang for ever)":
                bool(b["errors"]) and not b["answers"]}
    return {"the answer arrives": b["answers"] == [(1.0, 5)] and not b["errors"]}


def explain(result: ScenarioResult) -> list[str]:
    if result.params["fix"] == "none":
        return ["the timer's callback called client.call() and waited for the response, but the response is "
                "delivered by the same executor, which was busy running that very callback: a deadlock. "
                "Fixes: -p fix=call_async (a done callback), or -p fix=multi_threaded (another thread, and the "
                "client in another callback group)."]
    return []
