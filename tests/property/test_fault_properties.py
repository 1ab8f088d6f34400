"""Invariants under random fault schedules: whatever crashes, pauses, partitions, bursts and spikes hit a graph,
its trace keeps queue bounds, per-pair order, conservation with reasons, no delivery from a dead node, legal goal
transitions and one response per request. A failure shrinks to the smallest schedule and prints the command
that replays it (`graphsim run NAME --fault ...`)."""

from hypothesis import given, note, settings
from hypothesis import strategies as st

from graphsim.testing.invariants import check_trace
from graphsim.testing.strategies import fault_schedules
from graphsim.tools.scenario import run_scenario

NODES = ["/talker", "/listener"]


@settings(max_examples=25, deadline=None)
@given(fault_schedules(nodes=NODES, topics=["/chatter"], start=0.0, end=3.0, max_faults=4,
                       restartable=["/talker"]), st.integers(0, 3))
def test_topic_invariants_hold_under_any_fault_schedule(schedule, seed):
    result = run_scenario("node-crash", seed=seed, faults=schedule)
    note(f"replay: {result.replay_command()}")
    assert check_trace(result.trace) == []
    for sub in result.statistics.subscriptions:
        assert sub.conserved


@settings(max_examples=15, deadline=None)
@given(fault_schedules(nodes=["/fibonacci_action_server", "/fibonacci_client"], start=0.0, end=6.0,
                       max_faults=3, kinds=("crash", "pause", "partition"), restartable=["/fibonacci_action_server"]))
def test_goal_and_service_invariants_hold_under_any_fault_schedule(schedule):
    result = run_scenario("action-server-restart", until=10.0, faults=schedule)
    note(f"replay: {result.replay_command()}")
    assert check_trace(result.trace) == []
