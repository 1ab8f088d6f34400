"""A service server crashes and comes back: calls with a deadline fail meanwhile, then succeed again."""

from __future__ import annotations

from typing import Any

from graphsim import ServiceTimeoutError, World
from graphsim.faults import Faults
from graphsim.liveness import expect, progress
from graphsim.msgs.example_interfaces import AddTwoInts
from graphsim.tools.scenario import Param, ScenarioResult

description = ("A server's process dies and is restarted: a client that calls with a deadline sees timeouts "
               "during the outage, and answers again once the new server is up (it reconnects by itself).")
params = {
    "crash_at": Param(1.0, "when the server's process is killed (s)", minimum=0.0),
    "restart_after": Param(1.0, "how long until it is started again (s)", minimum=0.001),
    "period_s": Param(0.2, "how often the client calls", minimum=0.001),
    "deadline_s": Param(0.3, "each call's timeout_sec", minimum=0.001),
    "work_s": Param(0.05, "how long the server works per request", minimum=0.0),
}
until = 4.0


def build(world: World, *, crash_at: float, restart_after: float, period_s: float, deadline_s: float,
          work_s: float) -> dict[str, Any]:
    def start_server(world: World) -> None:
        server = world.create_node("adder")

        def add(request: Any, response: Any) -> Any:
            response.sum = request.a + request.b
            return response

        server.create_service(AddTwoInts, "add_two_ints", add, cost=work_s)

    start_server(world)
    node = world.create_node("caller")
    client = node.create_client(AddTwoInts, "add_two_ints")
    calls: list[dict[str, Any]] = []
    answered = [0]

    def call() -> None:
        future = client.call_async(AddTwoInts.Request(a=len(calls), b=1), timeout_sec=deadline_s)
        record = {"at": world.now, "future": future, "done_at": None}
        calls.append(record)

        def done(f: Any, record: dict[str, Any] = record) -> None:
            record["done_at"] = world.now
            if f.exception() is None:
                answered[0] += 1

        future.add_done_callback(done)

    node.create_timer(period_s, call)
    faults = Faults.of(world)
    faults.restartable("/adder", start_server)
    faults.add(f"crash node=/adder at={crash_at} restart={restart_after}")
    back = expect(world, progress(lambda: answered[0]), after=crash_at + restart_after,
                  within=period_s + deadline_s + work_s, what="the client gets answers again after the restart")
    return {"calls": calls, "back": back}


def check(result: ScenarioResult) -> dict[str, bool]:
    p = result.params
    crash_at, back_at = float(p["crash_at"]), float(p["crash_at"]) + float(p["restart_after"])
    calls = [c for c in result.built["calls"] if c["done_at"] is not None]
    outage = [c for c in calls if crash_at < c["at"] and c["done_at"] < back_at]
    before = [c for c in calls if c["done_at"] <= crash_at]
    return {
        "calls answered before the crash have the right sum": all(
            c["future"].result().sum == i + 1 for i, c in enumerate(result.built["calls"]) if c in before),
        "calls during the outage fail with ServiceTimeoutError": bool(outage) and all(
            isinstance(c["future"].exception(), ServiceTimeoutError) for c in outage),
        "answers resume after the restart, with no new client (liveness)": result.built["back"].ok
        or not result.built["back"].decided,
    }


def explain(result: ScenarioResult) -> list[str]:
    return ["a client is matched to whichever server offers the service: when the restarted server appears, the "
            "same client's next requests reach it (no reconnect code); during the outage only the deadline "
            "(timeout_sec) ends each call, as ROS never tells a client its server died (E3)",
            result.built["back"].line()]
