"""Self-Assessment Q4: what an action is made of, on the wire."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.tools.scenario import Param, ScenarioResult
from scenarios._fib import Asker, serve

description = ("Action anatomy: one goal, and the three hidden services (send_goal, get_result, cancel_goal) and "
               "two hidden topics (feedback, status) that carry it.")
params = {"order": Param(4, "Fibonacci steps requested", minimum=2, maximum=40)}
until = 6.0
SERVICES = ("send_goal", "get_result", "cancel_goal")
TOPICS = ("feedback", "status")


def build(world: World, *, order: int) -> dict[str, Any]:
    server = serve(world, step_s=1.0)
    asker = Asker(world)
    asker.send_at(0.001, order)
    return {"server": server, "asker": asker}


def _parts(result: ScenarioResult) -> tuple[dict[str, Any], dict[str, Any]]:
    world = result.world
    services = {name.rsplit("/", 1)[-1]: t for name, t in world.services.requests.topics.items()
                if "/fibonacci/_action/" in name}
    topics = {name.rsplit("/", 1)[-1]: t for name, t in world.topics.topics.items() if "/fibonacci/_action/" in name}
    return services, topics


def check(result: ScenarioResult) -> dict[str, bool]:
    services, topics = _parts(result)
    order = int(result.params["order"])
    stats = result.statistics.topics
    return {
        "three hidden services: send_goal, get_result, cancel_goal": sorted(services) == sorted(SERVICES),
        "two hidden topics: feedback and status": sorted(topics) == sorted(TOPICS),
        "one goal request and one result request, no cancel":
            [services[s].publishers[0].published for s in SERVICES] == [1, 1, 0],
        "one feedback message per step (so far)":
            stats["/fibonacci/_action/feedback"].published == min(order - 1, round(result.until)),
        "status told of each state change (accepted, executing, succeeded)":
            stats["/fibonacci/_action/status"].published == len(result.built["server"].recent_goals[0].history),
    }


def explain(result: ScenarioResult) -> list[str]:
    services, topics = _parts(result)
    lines = [f"service /fibonacci/_action/{name}  ({services[name].type_name})" for name in SERVICES]
    lines += [f"topic   /fibonacci/_action/{name}  ({topics[name].type_name})" for name in TOPICS]
    lines.append("send_goal asks, get_result waits for the outcome, cancel_goal stops; feedback streams progress "
                 "and status lists every goal's state. `ros2 action list` shows only /fibonacci.")
    return lines
