"""Every scenario: a golden trace digest, its lesson (check) and its parameters' variants."""

import re

import pytest

from graphsim.tools.scenario import ScenarioError, load_scenario, run_scenario, scenario_names

# Default parameters, seed 0. A change here must be explained in the commit (trace format or behaviour).
GOLDEN = {
    "add-two-ints": "33899fb7f656243d574ffc0aacc7e028455e86ef41a8dcc1461320a4a1bf7ec8",
    "cancel-rejected": "b9d1d9cc57714de90658d61943ad3dcb2ea58cab94e95e46bb1bac675b1d28b8",
    "fibonacci": "43d15cd3fb4a6010dbc26cdcae5d83182f4e5b2d5980a72449e27128bf5fd6c5",
    "goal-preempt": "18c2a245edb4aa75ba8012bc716ee5527ee541de2aec492c2493e7c69ac732cd",
    "mid-goal-cancel": "0feedd33e31dd365b037b05a0939d3572189a286db94cf9db45d004319adacbb",
    "server-gone": "5a7a03c97573da1c902d2dcc95d4931f19a2d79b7afe8c12c81013a504c0452d",
    "greeting": "d13ad6c36ec1568937fff04e35267a45233ebc7ce32dd841ba3b31168f3aed50",
    "slow-subscriber": "a2abdce48dbd9a997a596ef3ccd71e1fb6137d2e06970bbf135d184ac04b1436",
    "no-subscriber": "16dc9e7b40084da436d361a7a2ceb72bd236edcc79f0ba540fe2e8cf4dbd2bf4",
    "qos-mismatch": "27bac64e9d27b1305f109577e371ea60fc7c5d5ebe335ccbe4ec8639d1f1fa1a",
    "wrong-domain": "13b392e69f1c71dc40598bec26704c2d1ee2830ba04e977d4458fb977fed61f6",
    "late-joiner": "25155125d48ec85e14d411352529e5855d761403a32d84193a64349a5eea7252",
    "node-isolation": "fc11cb25ba5fa21f8ae7a8926ada6d13e1b8a646b463b847e208ff1fcc16b226",
    "queue-size": "3d4be6a72e270aec6fd8818151948d53f74596d079f91718cfdabcf9a95d6835",
    "timer-overrun": "b158c8296f81dfb917bbe55a9469949c8aa5e1d5d0567ccd251ab8f99ed987ba",
    "executor-starvation": "062e60f6967b1bbe2a2e93e263a3ee823c008385a262f0a01b1e4d5f106aa3ad",
    "one-to-many": "066b6c56883d8db41b7106e0e8a436faaa403ab7d275dd97ae6e6a92d5e7d06b",
    "many-to-one": "9a2d8e2b855cfbac979e4f2492cb0081fc9d503e92821ca75f91cfe972acb441",
    "sync-call-deadlock": "fa603664aa5b16c868c34a4986e0d191969a8d5ec871d2320417955098ac016a",
    "parameter-tuning": "d8f90248f35f8aabf10e14609d7da06de1f3c3bf3507ff26742baabe309e7b46",
    "service-vs-action": "a57f27064a031e0a62c6b77aff98731c49c84966c9b1810a43fae8c795a8bca7",
    "action-anatomy": "25ea05f86927e55bd9de9b1bc85e9b8f198473fe8a2e043d68685aa7d899eec5",
    "sensor-data-loss": "3f8bcdce29ac24b8f86325675443f64e23ea5999a7e56895fe09d63a73555863",
    "emergency-stop": "f860a47934ed0daeca1910f823a6e6c5586315d30baaf2edb9d3d49316f61545",
    "humanoid": "4d37affe73be12d91ff3fdf5f64f0e84523ce172e52b9d5df472f5231ffeefa5",
    "navigate": "3faf1ef8c78e47e303594ef47f5ba195336111f86e58f2e834d52e7b93587c69",
    "node-crash": "89dc2c9e44b127ac1703608b89beff905448934c505b6c1610079d5e0ba7fcc2",
    "server-restart": "5a62799216e2290b6fda5e943cea3b9d8212a66179c3b636fcb33d8a60b4306b",
    "partition-heal": "78759362c8cb825722b468d162df6e91cae1c04d2742c754033985ee5940ccf2",
    "lossy-reliable": "3ef9b4908d64bbe35bda1c72b7311c42e255603b12ab5790ca28fed91e37bb54",
    "lossy-best-effort": "2445ddeba9c5df847eb33b4b1d8cc2aa755b9779b5f46dcbe24c973514994764",
    "network-degradation": "869d52bc66c7ee3e5344012909a09326ac1b833d4ac3ff6cf695ef0915e4e75e",
    "shared-state-race": "074b10d2fc28991a0a401093cac6d5a9ce20a667f398a60e1844a5e82d06d15b",
    "action-server-restart": "6ccf780c35d5ff4f0bc3ee730bd3108c36ec52373582706344c615a846e011c0",
}


def test_every_scenario_is_deterministic_across_fresh_processes():
    """DESIGN's contract: the same digest whatever PYTHONHASHSEED, in a fresh interpreter each time."""
    import json
    import os
    import subprocess
    import sys

    code = ("import json; from graphsim.tools.scenario import run_scenario, scenario_names; "
            "print(json.dumps({n: run_scenario(n).digest() for n in scenario_names()}))")
    runs = [json.loads(subprocess.run([sys.executable, "-c", code], env=dict(os.environ, PYTHONHASHSEED=h),
                                      capture_output=True, text=True, check=True).stdout) for h in ("1", "4242")]
    assert runs[0] == runs[1] == GOLDEN


def test_every_scenario_has_a_golden_digest():
    assert sorted(GOLDEN) == scenario_names()


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_golden_digest_and_lesson(name):
    result = run_scenario(name)
    assert result.digest() == GOLDEN[name]
    assert result.checks and result.ok, result.checks


VARIANTS = [
    ("greeting", {"rate_hz": 10.0, "depth": 1}),
    ("slow-subscriber", {"cost_s": 0.05}),  # fast enough: no drops
    ("slow-subscriber", {"history": "keep_all"}),  # backs up instead
    ("slow-subscriber", {"depth": 1, "rate_hz": 50.0, "cost_s": 0.1}),
    ("no-subscriber", {"durability": "transient_local"}),
    ("wrong-domain", {"listener_domain": 0}),  # one domain: they talk
    ("wrong-domain", {"talker_domain": 232, "listener_domain": 7}),
    ("qos-mismatch", {"pub_reliability": "reliable"}),  # reliable pub serves a reliable sub
    ("executor-starvation", {"executor": "multi"}),  # threads and groups keep the control timer on time
    ("timer-overrun", {"first_cost_s": 0.0}),  # no overrun: every tick on the grid
    ("timer-overrun", {"period_s": 0.3, "first_cost_s": 1.0}),
    ("node-isolation", {"crash_at_s": 0.0}),
    ("one-to-many", {"subscribers": 7}),
    ("queue-size", {"rate_hz": 5.0}),
    ("sync-call-deadlock", {"fix": "call_async"}),
    ("sync-call-deadlock", {"fix": "multi_threaded"}),
    ("parameter-tuning", {"new_gain": -1.0, "change_at_s": 0.75}),
    ("service-vs-action", {"cancel_at_s": 0.0}),  # never cancelled: the action runs to the end
    ("action-anatomy", {"order": 7}),
    ("sensor-data-loss", {"loss": 0.0}),
    ("emergency-stop", {"reliability": "best_effort"}),
    ("emergency-stop", {"loss": 0.0}),
    ("humanoid", {"detector_cost_s": 0.05}),  # too slow for the camera: frames are dropped
    ("humanoid", {"visualizer": "yes", "image_width": 640, "image_height": 480}),  # the bench's size
    ("navigate", {"new_goal_at_s": 4.0, "speed": 2.0}),
    ("qos-mismatch", {"pub_reliability": "reliable", "sub_reliability": "best_effort"}),
    ("late-joiner", {"pub_durability": "volatile"}),
    ("late-joiner", {"depth": 10, "early": 4}),
    ("add-two-ints", {"a": -7, "b": 100, "latency_s": 0.02, "cost_s": 0.1}),
    ("fibonacci", {"order": 8, "step_s": 0.25}),
    ("mid-goal-cancel", {"cancel_at": 0.2}),
    ("mid-goal-cancel", {"cancel_at": 30.0, "order": 3}),  # too late: the goal already succeeded
    ("cancel-rejected", {"threads": 1}),  # answered only after the goal: GOAL_TERMINATED
    ("server-gone", {"crash_at": 3.0}),  # the server answers first
    ("server-gone", {"deadline_s": 10.0}),
    ("goal-preempt", {"second_at": 3.5, "order": 6}),
    ("goal-preempt", {"second_at": 9.0, "order": 3}),  # no overlap
]


@pytest.mark.parametrize("name, params", VARIANTS)
def test_variants_keep_their_lesson(name, params):
    result = run_scenario(name, params, seed=7)
    assert result.ok, result.checks


def test_slow_subscriber_numbers():  # ROS2-BEHAVIOUR A4
    r = run_scenario("slow-subscriber")
    sub = r.statistics.subscription("/listener", "/chatter")
    assert (sub.sent, sub.taken, sub.dropped_by_reason, sub.queued) == (99, 40, {"queue_full": 49}, 10)
    r = run_scenario("slow-subscriber", {"history": "keep_all"})
    sub = r.statistics.subscription("/listener", "/chatter")
    assert sub.dropped == 0 and sub.taken == 40 and sub.queued == 59


def test_same_seed_same_trace_other_seed_may_differ():
    a = run_scenario("slow-subscriber", seed=3)
    b = run_scenario("slow-subscriber", seed=3)
    assert a.digest() == b.digest() and a.trace.events() == b.trace.events()


def test_stats_trace_level_keeps_counters_only():
    r = run_scenario("slow-subscriber", trace="stats")
    assert r.trace is None and r.digest() is None
    assert r.statistics.topics["/chatter"].dropped == 49


def test_bad_scenario_input():
    with pytest.raises(ScenarioError, match="unknown scenario 'nope'; choose one of: action-anatomy, "
                                            "action-server-restart, add-two-ints, cancel-rejected"):
        load_scenario("nope")
    with pytest.raises(ScenarioError, match="has no parameter 'dpth'; its parameters: depth"):
        run_scenario("slow-subscriber", {"dpth": 3})
    with pytest.raises(ScenarioError, match="must be int, got 'three'"):
        run_scenario("slow-subscriber", {"depth": "three"})
    with pytest.raises(ScenarioError, match="must be >= 1, got 0"):
        run_scenario("slow-subscriber", {"depth": 0})
    with pytest.raises(ScenarioError, match="must be one of keep_last, keep_all"):
        run_scenario("slow-subscriber", {"history": "fifo"})
    with pytest.raises(ScenarioError, match="until must be seconds > 0"):
        run_scenario("greeting", until=-1)


@pytest.mark.parametrize("params", [
    {"early": 30}, {"join_at": 0.0}, {"join_at": 7.0}, {"early": 0}, {"depth": 50, "early": 3},
    {"pub_durability": "volatile", "join_at": 0.0}, {"early": 100, "join_at": 0.5, "depth": 1},
])
def test_late_joiner_holds_for_valid_parameters(params):  # its checks used to fail for early=30, join_at=0
    result = run_scenario("late-joiner", params)
    assert result.ok, result.checks


@pytest.mark.parametrize("name", ["fibonacci", "mid-goal-cancel", "cancel-rejected", "goal-preempt"])
def test_action_runs_open_with_the_goal_not_the_status_topic(name, capsys):
    from graphsim.tools.cli import main

    assert main(["run", name]) == 0
    happened = capsys.readouterr().out.split("What happened:\n")[1].split("\n\n")[0].splitlines()
    assert happened[0].startswith("  - goal "), happened
    assert not any(re.search(r"lost \d+ of \d+ messages on \S*/_action/status", line) for line in happened)


def test_no_subscriber_says_the_same_thing_for_both_durabilities(capsys):
    from graphsim.tools.cli import main

    assert main(["run", "no-subscriber", "-p", "durability=transient_local"]) == 0
    out = capsys.readouterr().out
    assert "simply gone" not in out.split("What happened:")[1] and "nothing is lost" in out
    assert main(["run", "no-subscriber"]) == 0
    assert "each VOLATILE sample was gone" in capsys.readouterr().out


def test_every_scenario_teaches_one_of_the_chapters_concepts():
    from graphsim.tools.scenario import CONCEPT_OF, CONCEPTS

    names = scenario_names()
    assert len(names) >= 22
    assert sorted(CONCEPT_OF) == names and len(CONCEPT_OF) == sum(len(v) for v in CONCEPTS.values())
    assert all(load_scenario(n).concept != "Other" for n in names)
