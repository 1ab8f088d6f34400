"""One executor engine, two carriers: a World-API executor (its workers resumed by events, bodies on the event
loop's thread) and a program spinning the same executor (bodies on its threads) give the same trace, event for
event, whatever the graph's rates, costs, depths, groups and thread count. A failure prints the drawn graph."""

from hypothesis import given, note, settings
from hypothesis import strategies as st

from graphsim import Exponential, MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup, World, sleep
from graphsim.executor.executor import Executor
from graphsim.msgs.std_msgs import Int32
from graphsim.observe.trace import Recorder

_graphs = st.fixed_dictionaries({
    "threads": st.integers(1, 4),
    "periods_ms": st.lists(st.integers(1, 40), min_size=1, max_size=3),
    "readers": st.lists(st.tuples(st.integers(0, 2), st.integers(0, 20), st.integers(1, 5),
                                  st.sampled_from(["default", "shared", "reentrant"]), st.booleans()),
                        min_size=1, max_size=4),
    "seed": st.integers(0, 2**16),
})


def _trace(graph: dict, autostart: bool) -> list[str]:
    recorder = Recorder()
    world = World(seed=graph["seed"], instruments=[recorder])
    executor = Executor(world, num_threads=graph["threads"], autostart=autostart)
    talker = world.create_node("talker", executor=executor)
    pubs = []
    for i, period in enumerate(graph["periods_ms"]):
        pub = talker.create_publisher(Int32, f"t{i}", 5)
        talker.create_timer(period / 1000, lambda pub=pub, i=i: pub.publish(Int32(data=i)))
        pubs.append(pub)
    listener = world.create_node("listener", executor=executor)
    shared = MutuallyExclusiveCallbackGroup()
    for topic, cost_ms, depth, group, sleeps in graph["readers"]:
        name = f"t{topic % len(pubs)}"
        callback_group = {"default": None, "shared": shared, "reentrant": ReentrantCallbackGroup()}[group]
        body = (lambda m: sleep(0.002)) if sleeps else (lambda m: None)
        cost = Exponential(cost_ms / 1000) if cost_ms % 3 == 0 and cost_ms else cost_ms / 1000
        listener.create_subscription(Int32, name, body, depth, cost=cost, callback_group=callback_group)
    if not autostart:
        world.kernel.spawn("spinner", executor.spin)
    world.run(until=0.5)
    lines = list(recorder.lines())
    world.close()
    return lines


@settings(max_examples=30, deadline=None)
@given(_graphs)
def test_both_carriers_give_the_same_trace(graph):
    note(f"graph: {graph}")
    on_the_loop = _trace(graph, autostart=True)
    assert on_the_loop and on_the_loop == _trace(graph, autostart=False)
