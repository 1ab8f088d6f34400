"""Every number and name is validated at the boundary, with one clear error naming it (issue: bad numbers)."""

import math

import pytest

from graphsim import GraphsimError, QoSProfile, Uniform, World
from graphsim.executor.costs import Exponential, Normal
from graphsim.msgs.std_msgs import Int32


def test_a_rejected_until_does_not_poison_the_world():
    world = World()
    ticks = []
    world.create_node("n").create_timer(0.1, lambda: ticks.append(world.now))
    world.run(until=1.0)
    with pytest.raises(GraphsimError, match=r"until=0.5 s is not after the current time 1.0 s"):
        world.run(until=0.5)
    with pytest.raises(GraphsimError, match="until must be at most"):
        world.run(until=1e308)
    world.run(until=2.0)  # still usable
    assert len(ticks) == 19


@pytest.mark.parametrize("make, fragment", [
    (lambda w: w.create_node("n").create_timer(1e300, lambda: None), "must be at most"),
    (lambda w: w.create_node("n").create_timer(math.nan, lambda: None), "finite"),
    (lambda w: w.create_node("n").create_timer(-1, lambda: None), ">= 0"),
    (lambda w: QoSProfile(depth=1, deadline=math.inf), "finite"),
    (lambda w: QoSProfile(depth=1, lifespan=math.nan), "finite"),
    (lambda w: QoSProfile(depth=1, liveliness_lease_duration=1e300), "outside int64"),
    (lambda w: QoSProfile(depth=2**63), r"depth must be in \[0, 2147483647\]"),
    (lambda w: Uniform(0, math.inf), "Uniform cost's high must be finite"),
    (lambda w: Normal(math.nan, 1), "Normal cost's mean must be finite"),
    (lambda w: Exponential(-1), "Exponential cost's mean must be finite seconds > 0"),
    (lambda w: w.create_node("n").create_subscription(Int32, "t", lambda m: None, 1, cost=1e300), "at most"),
    (lambda w: w.create_node("a" * 256), "rmw allows at most 255"),
    (lambda w: w.create_node("n").create_publisher(Int32, "t" * 250, 1), "rmw allows at most 247"),
    (lambda w: w.create_node("n", namespace="/" + "s" * 250), "rmw allows at most 245"),
    (lambda w: w.set_link(latency=math.inf), "finite"),
    (lambda w: World(max_samples=2**40), "max_samples must be an int in"),
    (lambda w: World(max_blocking_time=-1), "max_blocking_time"),
    (lambda w: World(max_events_per_instant=0), "max_events_per_instant"),
    (lambda w: World(participant_lease=math.nan), "participant_lease"),
])
def test_hostile_numbers_get_graphsim_errors(make, fragment):
    world = World()
    with pytest.raises(GraphsimError, match=fragment):
        make(world)


def test_a_cost_function_returning_a_huge_value_is_refused():
    world = World()
    pub = world.create_node("p").create_publisher(Int32, "t", 1)
    world.create_node("s").create_subscription(Int32, "t", lambda m: None, 1, cost=lambda m: 1e300)
    world.call_at(0.0, lambda: pub.publish(Int32()))
    with pytest.raises(GraphsimError, match="returned 1e\\+300"):
        world.run(until=1.0)
