"""A long callback starves a fast timer in a single-threaded executor; threads and groups fix it."""

from __future__ import annotations

from itertools import pairwise
from typing import Any

from graphsim import MultiThreadedExecutor, MutuallyExclusiveCallbackGroup, World
from graphsim.tools.scenario import Param, ScenarioResult

description = ("Executor starvation: a 1 s callback delays a 10 Hz control timer on one thread; a "
               "MultiThreadedExecutor with separate callback groups keeps it on time.")
params = {
    "executor": Param("single", "the node's executor", choices=("single", "multi")),
    "slow_cost_s": Param(1.0, "seconds the slow (planning) callback takes", minimum=0.0),
}
until = 6.0
CONTROL_PERIOD = 0.1


def build(world: World, *, executor: str, slow_cost_s: float) -> dict[str, Any]:
    if executor == "multi":
        node = world.create_node("robot", executor=MultiThreadedExecutor(world, 2, name="robot_executor"))
        # Each timer in a group of its own: the groups, not the threads alone, let them overlap.
        control_group, planning_group = MutuallyExclusiveCallbackGroup(), MutuallyExclusiveCallbackGroup()
    else:
        node = world.create_node("robot")
        control_group = planning_group = None
    ticks: list[float] = []
    node.create_timer(CONTROL_PERIOD, lambda: ticks.append(world.now), control_group)
    node.create_timer(2.0, lambda: None, planning_group, cost=slow_cost_s)
    return {"ticks": ticks, "cost": slow_cost_s}


def _worst_gap(ticks: list[float]) -> float:
    return max((b - a for a, b in pairwise(ticks)), default=0.0)


def check(result: ScenarioResult) -> dict[str, bool]:
    b = result.built
    gap = _worst_gap(b["ticks"])
    if result.params["executor"] == "single":
        return {"on one thread the control timer waits out the slow callback": gap >= b["cost"] - 1e-9}
    return {"with two threads and two groups the control timer stays on its period": gap <= CONTROL_PERIOD + 1e-9}


def explain(result: ScenarioResult) -> list[str]:
    b = result.built
    return [f"the control timer's worst gap was {_worst_gap(b['ticks']):.2f} s for a {CONTROL_PERIOD:g} s period "
            f"({result.params['executor']}-threaded executor). One thread runs one callback at a time; a "
            "MultiThreadedExecutor runs callbacks in parallel only when their callback groups allow it."]
