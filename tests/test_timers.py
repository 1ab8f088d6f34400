import pytest

from graphsim import World, sleep


def _calls(period, until, setup=None, cost=None):
    world = World()
    node = world.create_node("n")
    calls = []

    def cb():
        calls.append(world.now)
        if cost:
            cost(len(calls))

    timer = node.create_timer(period, cb)
    if setup:
        setup(world, timer)
    world.run(until=until)
    return calls


def test_first_call_is_one_period_after_creation():  # ROS2-BEHAVIOUR D1
    assert _calls(1.0, 3.5) == [1.0, 2.0, 3.0]


def test_overrun_collapses_missed_ticks_and_keeps_the_grid():  # ROS2-BEHAVIOUR D1
    calls = _calls(1.0, 5.5, cost=lambda n: sleep(2.5) if n == 1 else None)
    assert calls == [1.0, 3.5, 4.0, 5.0]


def test_cancel_and_reset():  # ROS2-BEHAVIOUR D2
    def setup(world, timer):
        world.call_at(2.2, timer.cancel)
        world.call_at(5.0, timer.reset)

    assert _calls(1.0, 7.5, setup) == [1.0, 2.0, 6.0, 7.0]


def test_a_new_period_keeps_the_call_already_due():  # ROS2-BEHAVIOUR D1, as rcl_timer_exchange_period
    def setup(world, timer):
        def shorten():
            timer.timer_period_ns = 200_000_000

        world.call_at(0.9, shorten)

    assert _calls(0.4, 1.7, setup) == [0.4, 0.8, 1.2, 1.4, 1.6]

    def cancel_then_change(world, timer):
        world.call_at(0.5, timer.cancel)
        world.call_at(0.6, lambda: setattr(timer, "timer_period_ns", 100_000_000))  # stays cancelled

    assert _calls(0.4, 2.0, cancel_then_change) == [0.4]


def test_autostart_false_creates_a_cancelled_timer():  # ROS2-BEHAVIOUR D2
    world = World()
    calls = []
    timer = world.create_node("n").create_timer(1.0, lambda: calls.append(world.now), autostart=False)
    assert timer.is_canceled() and timer.time_until_next_call() is None
    world.call_at(2.5, timer.reset)
    world.run(until=4.0)
    assert calls == [3.5]


def test_timer_created_later_counts_from_its_creation():  # ROS2-BEHAVIOUR D1
    world = World()
    node = world.create_node("n")
    calls = []
    world.call_at(0.3, lambda: node.create_timer(1.0, lambda: calls.append(world.now)))
    world.run(until=2.5)
    assert calls == [1.3, 2.3]


def test_destroy_timer_and_bad_period():
    world = World()
    node = world.create_node("n")
    calls = []
    t = node.create_timer(0.5, lambda: calls.append(1))
    world.call_at(1.2, lambda: node.destroy_timer(t))
    world.run(until=3.0)
    assert calls == [1, 1]
    st = t.statistics()
    assert (st.node, st.period_ns, st.calls) == ("/n", 500_000_000, 2)
    with pytest.raises(ValueError, match="timer period must be a finite number of seconds"):
        node.create_timer(-1, lambda: None)


def test_time_since_last_call_counts_from_creation_then_from_each_call():  # ROS2-BEHAVIOUR D1, D2 (as rcl)
    world = World()
    node = world.create_node("n")
    seen = []
    timer = node.create_timer(1.0, lambda: seen.append(("call", world.now, timer.time_since_last_call())))
    for at in (0.4, 1.5, 2.25):
        world.call_at(at, lambda: seen.append(("probe", world.now, timer.time_since_last_call())))
    world.call_at(2.5, timer.reset)  # reset moves the next call, not the last one
    world.call_at(2.75, lambda: seen.append(("after reset", world.now, timer.time_since_last_call())))
    world.run(until=3.6)
    assert seen == [("probe", 0.4, 400_000_000), ("call", 1.0, 0), ("probe", 1.5, 500_000_000),
                    ("call", 2.0, 0), ("probe", 2.25, 250_000_000), ("after reset", 2.75, 750_000_000),
                    ("call", 3.5, 0)]


def test_destroy_rate_destroys_its_timer_and_timers_keep_their_clock():  # ROS2-BEHAVIOUR D4
    world = World()
    node = world.create_node("n")
    rate = node.create_rate(10)
    assert rate.timer in node.timers and node.timers[0].clock is node.get_clock()
    assert node.destroy_rate(rate) and node.timers == []
