"""The seed's service: a client asks a server to add two integers."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.msgs.example_interfaces import AddTwoInts
from graphsim.tools.scenario import Param, ScenarioResult

description = "A service round trip: request, callback, response matched by sequence number."
params = {
    "a": Param(2, "first addend"),
    "b": Param(3, "second addend"),
    "latency_s": Param(0.0, "one-way link latency of the service channels", minimum=0.0),
    "cost_s": Param(0.0, "how long the server callback takes", minimum=0.0),
}
until = 5.0


def build(world: World, *, a: int, b: int, latency_s: float, cost_s: float) -> dict[str, Any]:
    if latency_s:
        world.set_link(topic="/add_two_ints", latency=latency_s)
    server = world.create_node("addition_server")

    def add(request: Any, response: Any) -> Any:
        response.sum = request.a + request.b
        server.get_logger().info(f"Request: {request.a} + {request.b} = {response.sum}")
        return response

    server.create_service(AddTwoInts, "add_two_ints", add, cost=cost_s)
    server.get_logger().info("Addition service ready!")
    node = world.create_node("addition_client")
    client = node.create_client(AddTwoInts, "add_two_ints")
    answers: list[tuple[float, int]] = []

    def ask() -> None:
        timer.cancel()
        while not client.wait_for_service(timeout_sec=1.0):
            node.get_logger().info("Waiting for service to be available...")
        node.get_logger().info(f"Sending request: {a} + {b}")
        future = client.call_async(AddTwoInts.Request(a=a, b=b))

        def done(f: Any) -> None:
            answers.append((world.now, f.result().sum))
            node.get_logger().info(f"Result: {f.result().sum}")

        future.add_done_callback(done)

    timer = node.create_timer(0.0, ask)
    return {"answers": answers, "client": client}


def check(result: ScenarioResult) -> dict[str, bool]:
    p = result.params
    answers = result.built["answers"]
    stats = result.built["client"].statistics()
    expected_rtt = round((2 * float(p["latency_s"]) + float(p["cost_s"])) * 1e9)
    return {
        "the response is the sum": [s for _, s in answers] == [int(p["a"]) + int(p["b"])],
        "one request, one response": stats.sent == stats.answered == 1 and stats.pending == 0,
        "the round trip is two link latencies plus the server's cost": stats.round_trip_p50_ns == expected_rtt,
    }
