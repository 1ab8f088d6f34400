"""graphsim.theory beside measurement: long runs agree with D/D/1/K and M/M/1/K within sampling error."""

import pytest

from graphsim import Exponential, QoSProfile, World
from graphsim.msgs.std_msgs import Int64
from graphsim.observe.series import latencies, occupancy, time_average
from graphsim.observe.trace import Recorder
from graphsim.theory import TheoryError, dd1k, mm1k
from graphsim.tools.scenario import run_scenario


def test_mm1k_matches_the_closed_forms():
    p = mm1k(arrival_hz=5, service_hz=10, capacity=3)  # rho 1/2: p_n proportional to 1, 1/2, 1/4, 1/8
    assert p.drop == pytest.approx((1 / 8) / (15 / 8))
    assert p.mean_in_system == pytest.approx((0 + 0.5 + 0.5 + 3 / 8) / (15 / 8))
    assert mm1k(arrival_hz=10, service_hz=10, capacity=4).drop == pytest.approx(0.2)  # rho = 1: uniform
    with pytest.raises(TheoryError, match="arrival_hz must be a finite rate > 0"):
        mm1k(arrival_hz=float("nan"), service_hz=1, capacity=1)
    with pytest.raises(TheoryError, match="capacity must be an int >= 1"):
        dd1k(arrival_hz=1, service_hz=1, capacity=0)


def test_dd1k_against_the_slow_subscriber():
    """rate 10 Hz, cost 0.25 s, depth 5, 200 s: 60% dropped, latency depth / lambda = 0.5 s."""
    result = run_scenario("slow-subscriber", {"rate_hz": 10.0, "cost_s": 0.25, "depth": 5}, until=200.0)
    sub = result.statistics.subscriptions[0]
    predicted = dd1k(arrival_hz=10, service_hz=4, capacity=6)
    assert sub.dropped / sub.sent == pytest.approx(predicted.drop, abs=0.01)
    assert sub.latency_p50_ns / 1e9 == pytest.approx(predicted.latency_s, abs=0.1)
    steps = occupancy(result.trace)[("/listener", "sub:/chatter")]
    assert time_average(steps, round(200e9)) == pytest.approx(predicted.mean_queued, abs=0.6)


@pytest.mark.parametrize("lam, mu, depth", [(8.0, 10.0, 3), (12.0, 10.0, 2), (10.0, 10.0, 4)])
def test_mm1k_against_a_poisson_stream_and_exponential_costs(lam, mu, depth):
    rec = Recorder()
    world = World(seed=7, instruments=[rec])
    pub = world.create_node("source").create_publisher(Int64, "t", QoSProfile(depth=10))
    world.create_node("sink").create_subscription(Int64, "t", lambda m: None, QoSProfile(depth=depth),
                                                  cost=Exponential(1 / mu))
    rng = world.rng("arrivals")
    until = 4000.0

    def arrive() -> None:
        pub.publish(Int64(data=1))
        nxt = world.now + rng.expovariate(lam)
        if nxt < until:
            world.call_at(nxt, arrive)

    world.call_at(rng.expovariate(lam), arrive)
    world.run(until=until)
    sub = world.subscriptions()[0].statistics()
    predicted = mm1k(arrival_hz=lam, service_hz=mu, capacity=depth + 1)
    n = sub.sent  # about 40,000 arrivals: the drop fraction's standard error is under 0.01
    assert sub.dropped / n == pytest.approx(predicted.drop, abs=0.02)
    queued = time_average(occupancy(rec)[("/sink", "sub:/t")], round(until * 1e9))
    assert queued == pytest.approx(predicted.mean_queued, rel=0.08, abs=0.03)
    waits = latencies(rec)[("/sink", "sub:/t")]
    assert len(waits) == sub.taken
