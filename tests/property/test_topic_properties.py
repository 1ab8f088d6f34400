"""Invariants over random graphs, QoS, links and costs.

A failure prints the falsifying spec and `python -m graphsim.testing.specs '<spec>'`,
which rebuilds and re-checks exactly that graph.
"""

from hypothesis import given

from graphsim.testing.specs import build, graph_specs, replay_command, run


@given(graph_specs())
def test_queue_bound_order_and_conservation(spec):  # ROS2-BEHAVIOUR A4, B3
    _, _, bad = run(spec)
    assert not bad, "\n".join(bad) + "\nreplay: " + replay_command(spec)


@given(graph_specs(max_nodes=3, max_topics=2))
def test_same_spec_same_digest(spec):
    _, a, _ = run(spec)
    _, b, _ = run(spec)
    assert a.digest() == b.digest(), "replay: " + replay_command(spec)


@given(graph_specs())
def test_statistics_agree_with_the_trace(spec):
    world, rec, _ = build(spec)
    world.run(until=spec["until"])
    events = rec.events()
    for sub in world.subscriptions():
        mine = [e for e in events if e["node"] == sub.owner.fqn and e["entity"] == sub.entity_id]
        st = sub.statistics()
        assert sum(e["kind"] == "take" for e in mine) == st.taken, replay_command(spec)
        assert sum(e["kind"] == "drop" for e in mine) == st.dropped, replay_command(spec)
