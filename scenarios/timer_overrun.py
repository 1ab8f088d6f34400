"""A timer whose callback takes longer than its period (ROS2-BEHAVIOUR D1)."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.tools.scenario import Param, ScenarioResult

description = "Timer overrun: a callback longer than its period; missed ticks collapse into one late call."
params = {
    "period_s": Param(1.0, "timer period", minimum=0.001),
    "first_cost_s": Param(2.5, "seconds the first call takes (later calls are instant)", minimum=0.0),
}
until = 6.0


def build(world: World, *, period_s: float, first_cost_s: float) -> dict[str, Any]:
    node = world.create_node("controller")
    calls: list[float] = []

    def control() -> None:
        calls.append(world.now)
        if len(calls) == 1 and first_cost_s:
            import graphsim

            graphsim.sleep(first_cost_s)  # the callback's work

    node.create_timer(period_s, control)
    return {"calls": calls, "period": period_s, "cost": first_cost_s}


def expected_calls(period: float, cost: float, until: float) -> list[float]:
    """D1, worked by hand: a call takes its tick (next += period; if that is not after now, the first grid
    point after now), and the executor starts the next call once the last one has ended."""
    p, c, end = round(period * 1e9), round(cost * 1e9), round(until * 1e9)
    calls: list[int] = []
    nxt, free = p, 0
    while max(nxt, free) < end:
        t = max(nxt, free)
        calls.append(t)
        nxt += p
        if nxt <= t:
            nxt += ((t - nxt) // p + 1) * p
        free = t + (c if len(calls) == 1 else 0)
    return [t / 1e9 for t in calls]


def check(result: ScenarioResult) -> dict[str, bool]:
    b = result.built
    got = [round(t, 9) for t in b["calls"]]
    return {
        "calls follow D1: the late one comes at once, the missed ticks collapse, the grid is kept":
            got == expected_calls(b["period"], b["cost"], result.until),
        "no call was run twice to catch up": len(got) == len(set(got)),
    }


def explain(result: ScenarioResult) -> list[str]:
    b = result.built
    return [f"calls at {', '.join(f'{t:g}' for t in b['calls'])} s: the first call took {b['cost']:g} s, so the "
            "ticks it covered were not queued; one call ran as soon as it ended, then the timer went back to "
            "its grid."]
