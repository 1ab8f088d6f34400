"""A navigation action: distance feedback while the robot drives, preempted by a new goal."""

from __future__ import annotations

from typing import Any

from graphsim import ActionClient, ActionServer, MultiThreadedExecutor, ReentrantCallbackGroup, World, sleep
from graphsim.msgs import define_action
from graphsim.tools.scenario import Param, ScenarioResult
from graphsim.transport.actions import STATE_NAMES

description = ("Navigate: the robot reports its remaining distance each step; a new goal preempts the old one, "
               "which ends ABORTED while the new one drives on to SUCCEEDED.")
params = {
    "speed": Param(1.0, "metres per second", minimum=0.1, maximum=100),
    "new_goal_at_s": Param(3.0, "when the second goal is sent", minimum=0.0),
}
until = 15.0
NavigateTo = define_action("nav_demo/action/NavigateTo", {"x": "float64"}, {"reached": "bool"},
                           {"distance_remaining": "float64"})
STEP_S = 0.5


def build(world: World, *, speed: float, new_goal_at_s: float) -> dict[str, Any]:
    robot = world.create_node("navigator", executor=MultiThreadedExecutor(world, 2))
    position = [0.0]
    current: list[Any] = []

    def drive(goal_handle: Any) -> Any:
        while True:
            if not goal_handle.is_active:  # preempted: a newer goal aborted this one
                return NavigateTo.Result(reached=False)
            left = goal_handle.request.x - position[0]
            goal_handle.publish_feedback(NavigateTo.Feedback(distance_remaining=abs(left)))
            if abs(left) < 1e-9:
                goal_handle.succeed()
                return NavigateTo.Result(reached=True)
            sleep(STEP_S)
            move = min(abs(left), speed * STEP_S)
            position[0] += move if left > 0 else -move

    def single_goal(goal_handle: Any) -> None:
        if current and current[-1].is_active:
            current[-1].abort()
        current.append(goal_handle)
        goal_handle.execute()

    server = ActionServer(robot, NavigateTo, "navigate_to", drive, callback_group=ReentrantCallbackGroup(),
                          handle_accepted_callback=single_goal)
    operator = world.create_node("operator")
    client = ActionClient(operator, NavigateTo, "navigate_to")
    feedback: list[tuple[float, float]] = []
    results: list[tuple[float, int, bool]] = []

    def send(x: float) -> None:
        future = client.send_goal_async(NavigateTo.Goal(x=x), feedback_callback=lambda m: feedback.append(
            (world.now, m.feedback.distance_remaining)))
        future.add_done_callback(lambda f: f.result().get_result_async().add_done_callback(
            lambda r: results.append((world.now, r.result().status, r.result().result.reached))))

    world.call_at(0.0, lambda: send(10.0))
    world.call_at(new_goal_at_s, lambda: send(-2.0))
    return {"server": server, "feedback": feedback, "results": results, "position": position}


def check(result: ScenarioResult) -> dict[str, bool]:
    b = result.built
    history = [[STATE_NAMES[s] for _, s in h.history] for h in b["server"].recent_goals]
    return {
        "the first goal is preempted: ABORTED": history[0][-1] == "ABORTED",
        "the second drives to its target: SUCCEEDED": len(history) == 2 and history[1][-1] == "SUCCEEDED",
        "the robot ends at the second target": abs(b["position"][0] - (-2.0)) < 1e-9,
        "distance feedback shrinks to 0 on the way to the second target":
            [d for t, d in b["feedback"] if t >= float(result.params["new_goal_at_s"])][-1] == 0.0,
        "both results reach the client, the aborted one not reached": sorted(
            (s, reached) for _, s, reached in b["results"]) == [(4, True), (6, False)],
    }
