"""A talker's process dies and is restarted: nothing leaves the dead one, delivery resumes from the new one."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.faults import Faults
from graphsim.liveness import expect, progress
from graphsim.msgs.std_msgs import Int64
from graphsim.tools.scenario import Param, ScenarioResult

description = ("A publisher's process crashes and is restarted: the listener hears nothing from the dead one, "
               "then the new process's messages, which count from 1 again (its state died with it).")
params = {
    "rate_hz": Param(10.0, "how often the talker publishes", minimum=0.1, maximum=1000.0),
    "crash_at": Param(1.0, "when the talker's process is killed (s)", minimum=0.0),
    "restart_after": Param(0.5, "how long until it is started again (s)", minimum=0.001),
    "resume_within": Param(0.5, "how soon after the restart delivery must resume (s)", minimum=0.001),
}
until = 3.0


def build(world: World, *, rate_hz: float, crash_at: float, restart_after: float,
          resume_within: float) -> dict[str, Any]:
    heard: list[tuple[float, int, int]] = []  # (time, publisher gid, count)

    def start_talker(world: World) -> None:
        talker = world.create_node("talker")
        pub = talker.create_publisher(Int64, "chatter", 10)
        count = [0]

        def tick() -> None:
            count[0] += 1
            pub.publish(Int64(data=pub.gid * 1_000_000 + count[0]))

        talker.create_timer(1.0 / rate_hz, tick)

    start_talker(world)
    listener = world.create_node("listener")
    sub = listener.create_subscription(Int64, "chatter", lambda m: heard.append((world.now, *divmod(m.data,
                                                                                                     1_000_000))), 10)
    faults = Faults.of(world)
    faults.restartable("/talker", start_talker)
    faults.add(f"crash node=/talker at={crash_at} restart={restart_after}")
    resumed = expect(world, progress(lambda: sub.taken), after=crash_at + restart_after, within=resume_within,
                     what="delivery resumes after the restart")
    return {"heard": heard, "resumed": resumed}


def check(result: ScenarioResult) -> dict[str, bool]:
    p = result.params
    crash_at, back = float(p["crash_at"]), float(p["crash_at"]) + float(p["restart_after"])
    heard = result.built["heard"]
    gids = sorted({gid for _, gid, _ in heard})
    old = [(t, n) for t, gid, n in heard if gids and gid == gids[0]]
    new = [(t, n) for t, gid, n in heard if len(gids) > 1 and gid == gids[-1]]
    resumed = result.built["resumed"]
    return {
        "nothing from the crashed process arrives after its crash": all(t <= crash_at for t, _ in old),
        "nothing arrives while no talker runs": not any(crash_at < t < back for t, _, _ in heard),
        "delivery resumes from the restarted process (liveness)": resumed.ok or not resumed.decided,
        "the restarted process counts from 1 again (its state died)": (not new) or new[0][1] == 1,
    }


def explain(result: ScenarioResult) -> list[str]:
    return ["a crash kills the process, not the topic: the listener's subscription stays matched, hears nothing "
            "from the dead writer (node_crashed), and receives the new process's messages as soon as it "
            "publishes; what the old process counted is gone",
            result.built["resumed"].line()]
