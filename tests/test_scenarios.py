"""Every scenario: a golden trace digest, its lesson (check) and its parameters' variants."""

import pytest

from graphsim.tools.scenario import ScenarioError, load_scenario, run_scenario, scenario_names

# Default parameters, seed 0. A change here must be explained in the commit (trace format or behaviour).
GOLDEN = {
    "greeting": "d13ad6c36ec1568937fff04e35267a45233ebc7ce32dd841ba3b31168f3aed50",
    "slow-subscriber": "a5c63756771af34eb3fcbf2c52c8372d56245f0cd770fd3d8724e4ec20679325",
    "no-subscriber": "16dc9e7b40084da436d361a7a2ceb72bd236edcc79f0ba540fe2e8cf4dbd2bf4",
    "qos-mismatch": "d0f11ea5c049df5213e7d2222bfd0384f76ce9a7d534e997b9de109daad7e7e5",
    "late-joiner": "9c541b257fbbb2056263cd810f32952b8e8ddbc301cbf1734467c70b948ae6b9",
}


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
    ("qos-mismatch", {"pub_reliability": "reliable"}),  # reliable pub serves a reliable sub
    ("qos-mismatch", {"pub_reliability": "reliable", "sub_reliability": "best_effort"}),
    ("late-joiner", {"pub_durability": "volatile"}),
    ("late-joiner", {"depth": 10, "early": 4}),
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
    with pytest.raises(ScenarioError, match="unknown scenario 'nope'; choose one of: greeting"):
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
