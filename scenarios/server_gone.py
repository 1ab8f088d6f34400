"""The server dies mid-request: a plain client waits forever, a client with a deadline gives up."""

from __future__ import annotations

from typing import Any

from graphsim import ServiceTimeoutError, World, sleep
from graphsim.msgs.example_interfaces import AddTwoInts
from graphsim.tools.scenario import Param, ScenarioResult

description = "ROS never tells a client that its server died: without a deadline the future stays pending."
params = {
    "crash_at": Param(0.5, "when the server process dies (s)", minimum=0.0),
    "work_s": Param(1.0, "how long the server takes per request", minimum=0.0),
    "deadline_s": Param(2.0, "the careful client's timeout_sec (graphsim extension)", minimum=0.001),
    "call_at": Param(0.1, "when both clients call (s)", minimum=0.0),
}
until = 5.0


def build(world: World, *, crash_at: float, work_s: float, deadline_s: float, call_at: float) -> dict[str, Any]:
    server = world.create_node("flaky_server")

    def add(request: Any, response: Any) -> Any:
        sleep(work_s)
        response.sum = request.a + request.b
        return response

    server.create_service(AddTwoInts, "add_two_ints", add)
    world.call_at(crash_at, lambda: server.crash("the server process was killed"))
    futures: dict[str, Any] = {}
    for name, timeout in (("patient_client", None), ("careful_client", deadline_s)):
        node = world.create_node(name)
        client = node.create_client(AddTwoInts, "add_two_ints")

        def call(client: Any = client, name: str = name, timeout: float | None = timeout) -> None:
            futures[name] = client.call_async(AddTwoInts.Request(a=1, b=2), timeout_sec=timeout)
            futures[name + "_at"] = world.now

        world.call_at(call_at, call)
    return {"futures": futures}


def check(result: ScenarioResult) -> dict[str, bool]:
    p = result.params
    f = result.built["futures"]
    crash_at, work, call_at = float(p["crash_at"]), float(p["work_s"]), float(p["call_at"])
    if not (call_at <= crash_at < call_at + work):
        return {"the server answered before it died (nothing to learn here)": f["patient_client"].done()}
    deadline_passed = call_at + float(p["deadline_s"]) < result.until
    dropped = result.statistics.services[0].dropped_by_reason if result.statistics.services else {}
    return {
        "the plain client's future is still pending (never told)": not f["patient_client"].done(),
        "the deadline client fails with ServiceTimeoutError": (not deadline_passed)
        or isinstance(f["careful_client"].exception(), ServiceTimeoutError),
        "the server's late responses were dropped, traced as node_crashed": dropped.get("node_crashed", 0) >= 1,
    }


def explain(result: ScenarioResult) -> list[str]:
    return ["the server crashed with requests in hand; ROS gives clients no notice (ROS2-BEHAVIOUR E3, I1), so only "
            "a deadline (call_async(..., timeout_sec=...)) lets a client give up"]
