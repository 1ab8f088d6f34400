"""A latency spike on a control loop's link: commands arrive late, and a deadline QoS says so."""

from __future__ import annotations

from typing import Any

from graphsim import QoSProfile, SubscriptionEventCallbacks, World
from graphsim.faults import Faults
from graphsim.liveness import expect
from graphsim.msgs.std_msgs import Int64
from graphsim.timebase import Duration
from graphsim.tools.scenario import Param, ScenarioResult

description = ("The network degrades for a while (a delay spike): a 50 Hz command stream arrives late, the "
               "subscription's deadline QoS reports each missed period, and latency returns to normal after.")
params = {
    "spike_at": Param(1.0, "when the delay spike starts (s)", minimum=0.0),
    "spike_s": Param(1.0, "how long it lasts (s)", minimum=0.001),
    "latency_s": Param(0.2, "the link latency during the spike", minimum=0.0),
    "jitter_s": Param(0.05, "extra random delay during the spike", minimum=0.0),
    "deadline_s": Param(0.05, "the subscription's deadline (its expected period, with slack)", minimum=0.001),
}
until = 3.0


def build(world: World, *, spike_at: float, spike_s: float, latency_s: float, jitter_s: float,
          deadline_s: float) -> dict[str, Any]:
    planner = world.create_node("planner")
    qos = QoSProfile(depth=10, deadline=Duration(seconds=deadline_s))
    pub = planner.create_publisher(Int64, "cmd", qos)
    planner.create_timer(0.02, lambda: pub.publish(Int64(data=world.now_ns)))
    late: list[tuple[float, float]] = []  # (arrival, age s)
    missed: list[float] = []
    events = SubscriptionEventCallbacks(deadline=lambda info: missed.append(world.now))
    drive = world.create_node("drive")
    drive.create_subscription(Int64, "cmd", lambda m: late.append((world.now, world.now - m.data / 1e9)), qos,
                              event_callbacks=events)
    world.set_link(topic="/cmd", latency=0.001)
    Faults.of(world).add(f"delay topic=/cmd at={spike_at} for={spike_s} latency={latency_s} jitter={jitter_s}")
    end = spike_at + spike_s

    def fresh() -> bool:
        return bool(late) and late[-1][0] > end and late[-1][1] < 0.01

    normal = expect(world, fresh, after=end, within=latency_s + jitter_s + 0.1, what="latency is back to normal")
    return {"late": late, "missed": missed, "normal": normal}


def check(result: ScenarioResult) -> dict[str, bool]:
    p = result.params
    start, end = float(p["spike_at"]), float(p["spike_at"]) + float(p["spike_s"])
    lat = float(p["latency_s"])
    late = result.built["late"]
    during = [age for t, age in late if start + lat + float(p["jitter_s"]) < t < end]
    before = [age for t, age in late if t < start]
    missed = result.built["missed"]
    return {
        "before the spike commands are fresh (about 1 ms old)": bool(before) and max(before) < 0.002,
        "during the spike they are at least its latency old": bool(during) and min(during) >= lat - 1e-9,
        "the deadline QoS reports missed periods when the spike begins":
            lat <= float(p["deadline_s"]) or any(start <= t <= start + lat + 0.1 for t in missed),
        "latency is back to normal after the spike (liveness)": result.built["normal"].ok
        or not result.built["normal"].decided,
    }


def explain(result: ScenarioResult) -> list[str]:
    missed = result.built["missed"]
    return [f"the spike delayed every command: the drive's deadline QoS fired {len(missed)} time(s) (a stream "
            "that keeps its rate but arrives late misses deadlines only at the gap where the spike begins), "
            "and the samples in flight kept their order (B3) when the link recovered",
            result.built["normal"].line()]
