"""A parameter changed at run time changes the node's behaviour, and /parameter_events says so (G1-G4)."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.msgs.rcl_interfaces import ParameterEvent
from graphsim.msgs.std_msgs import Float64
from graphsim.tools.scenario import Param, ScenarioResult
from graphsim.transport.parameters import Parameter

description = "Parameter tuning: setting 'gain' at run time changes what the controller sends; the change is an event."
params = {
    "new_gain": Param(2.5, "the gain set at change_at_s", minimum=-1e6, maximum=1e6),
    "change_at_s": Param(2.05, "when the operator sets it", minimum=0.0),
}
until = 4.0


def build(world: World, *, new_gain: float, change_at_s: float) -> dict[str, Any]:
    controller = world.create_node("controller", ros_endpoints=True)  # /parameter_events, as rclpy nodes have
    controller.declare_parameter("gain", 1.0)
    pub = controller.create_publisher(Float64, "command", 10)
    controller.create_timer(0.5, lambda: pub.publish(Float64(data=controller.get_parameter("gain").value * 2.0)))
    sent: list[tuple[float, float]] = []
    events: list[tuple[float, str, str, float]] = []
    operator = world.create_node("operator")
    operator.create_subscription(Float64, "command", lambda m: sent.append((world.now, m.data)), 10)

    def changed(event: ParameterEvent) -> None:
        for p in event.changed_parameters:
            events.append((world.now, event.node, p.name, p.value.double_value))

    operator.create_subscription(ParameterEvent, "/parameter_events", changed, 10)
    results: list[bool] = []
    world.call_at(change_at_s, lambda: results.extend(
        r.successful for r in controller.set_parameters([Parameter("gain", value=float(new_gain))])))
    return {"sent": sent, "events": events, "results": results}


def check(result: ScenarioResult) -> dict[str, bool]:
    b = result.built
    at, gain = float(result.params["change_at_s"]), float(result.params["new_gain"])
    return {
        "the set succeeds": b["results"] == [True],
        "before the change the command is 2 x 1.0, after it 2 x the new gain":
            all(v == (2.0 if t < at else 2.0 * gain) for t, v in b["sent"]) and any(t > at for t, _ in b["sent"]),
        "/parameter_events carries the change, with the node's name":
            b["events"] == [(at, "/controller", "gain", gain)],
    }
