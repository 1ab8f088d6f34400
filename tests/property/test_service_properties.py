"""Services over random clients, costs and links (ROS2-BEHAVIOUR E3, E5, B3)."""

from hypothesis import given
from hypothesis import strategies as st

from graphsim import World
from graphsim.msgs.example_interfaces import AddTwoInts

setups = st.fixed_dictionaries({
    "seed": st.integers(0, 1000),
    "clients": st.integers(1, 4),
    "calls": st.lists(st.tuples(st.integers(0, 3), st.sampled_from([0.0, 0.01, 0.2])), min_size=1, max_size=25),
    "cost": st.sampled_from([0.0, 0.005, 0.05]),
    "latency": st.sampled_from([0.0, 0.002]),
    "jitter": st.sampled_from([0.0, 0.01]),
})


@given(setups)
def test_one_matching_response_per_request_fifo_per_client(setup):
    world = World(seed=setup["seed"])
    world.set_link(latency=setup["latency"], jitter=setup["jitter"])
    world.create_node("server").create_service(AddTwoInts, "add", lambda q, r: (setattr(r, "sum", q.a + q.b), r)[1],
                                               cost=setup["cost"])
    clients = [world.create_node(f"c{i}").create_client(AddTwoInts, "add") for i in range(setup["clients"])]
    sent: list[tuple[int, int, object]] = []
    completed: dict[int, list[int]] = {}
    t = 0.0
    for k, (which, gap) in enumerate(setup["calls"]):
        t += gap
        ci = which % len(clients)

        def call(ci=ci, k=k):
            fut = clients[ci].call_async(AddTwoInts.Request(a=k, b=1000 * ci))
            fut.add_done_callback(lambda f, ci=ci, k=k: completed.setdefault(ci, []).append(k))
            sent.append((ci, k, fut))

        world.call_at(t, call)
    world.run(until=t + 10.0)
    for ci, k, fut in sent:
        if fut.done():
            assert fut.result().sum == k + 1000 * ci  # the response belongs to its request
    for ks in completed.values():
        assert len(ks) == len(set(ks))  # at most one response per request
        assert ks == sorted(ks)  # FIFO per client at a single-threaded server
    for client in clients:
        st_ = client.statistics()
        assert st_.answered + st_.pending == st_.sent
