"""graphsim.faults and graphsim.liveness: each fault's effect on the trace, its syntax, and the liveness phase."""

import itertools
import json

import pytest

from graphsim import QoSProfile, World, qos_profile_sensor_data
from graphsim.faults import Fault, FaultError, Faults, RandomFaults, load_fault_file, parse_faults
from graphsim.liveness import LivenessError, eventually, expect, progress
from graphsim.msgs.example_interfaces import AddTwoInts
from graphsim.msgs.std_msgs import Int64
from graphsim.observe.trace import Recorder
from graphsim.tools.cli import main
from graphsim.transport.link import GilbertElliott, Link, LinkError


def talker_listener(world, *, qos=10, rate=10.0):
    talker = world.create_node("talker")
    pub = talker.create_publisher(Int64, "chatter", qos)
    count = [0]

    def tick():
        count[0] += 1
        pub.publish(Int64(data=count[0]))

    talker.create_timer(1.0 / rate, tick)
    heard = []
    sub = world.create_node("listener").create_subscription(Int64, "chatter", lambda m: heard.append(
        (world.now, m.data)), qos)
    return pub, sub, heard


def faults_in(rec):
    return [(e["t"] / 1e9, e["what"]) for e in rec.events() if e["kind"] == "fault"]


def test_crash_without_restart_stops_the_node_and_is_traced():
    rec = Recorder()
    world = World(instruments=[rec])
    _, _, heard = talker_listener(world)
    Faults.of(world).add("crash node=/talker at=0.55")
    world.run(until=2.0)
    assert [n for _, n in heard] == [1, 2, 3, 4, 5]
    assert faults_in(rec) == [(0.55, "crash")]
    assert any(e["kind"] == "node_crashed" and e["node"] == "/talker" for e in rec.events())


def test_crash_and_restart_runs_the_factory_again_under_the_same_name():
    world = World()
    heard = []

    def make(world):
        node = world.create_node("talker")
        pub = node.create_publisher(Int64, "chatter", 10)
        node.create_timer(0.1, lambda: pub.publish(Int64(data=pub.gid)))

    make(world)
    world.create_node("listener").create_subscription(Int64, "chatter", lambda m: heard.append(m.data), 10)
    faults = Faults.of(world)
    faults.restartable("talker", make)
    faults.add("crash node=/talker at=0.35 restart=0.5")
    world.run(until=1.5)
    assert [what for _, what, _ in faults.applied] == ["crash", "restart"]
    gids = sorted(set(heard))
    assert len(gids) == 2 and heard.count(gids[0]) == 3
    assert not world.node("/talker").crashed  # the live one


def test_a_restart_needs_a_factory():
    world = World()
    world.create_node("plain")
    with pytest.raises(FaultError, match=r"cannot be restarted.*restartable"):
        Faults.of(world).add("crash node=/plain at=1 restart=1")


def test_pause_holds_callbacks_and_they_run_after_resume():
    """A paused node's timer comes due meanwhile and runs once on resume (D1 coalescing)."""
    world = World()
    ticks = []
    node = world.create_node("worker")
    node.create_timer(0.1, lambda: ticks.append(round(world.now, 3)))
    faults = Faults.of(world)
    faults.add(Fault("pause", 0.25, 0.5, {"node": "/worker"}))
    world.run(until=1.0)
    assert ticks == [0.1, 0.2, 0.75, 0.8, 0.9]
    assert [(t, w) for t, w, _ in faults.applied] == [(0.25, "pause"), (0.75, "resume")]


def test_pause_lets_the_reader_history_fill_and_drop():
    world = World()
    _, sub, heard = talker_listener(world, qos=QoSProfile(depth=2), rate=100.0)
    Faults.of(world).add("pause node=/listener at=0.5 for=0.2")
    world.run(until=1.0)
    st = sub.statistics()
    assert st.dropped_by_reason.get("queue_full", 0) >= 15
    assert not any(0.5 < t < 0.7 for t, _ in heard)
    assert st.conserved


def test_partition_reliable_resends_what_the_history_holds_after_heal():
    rec = Recorder()
    world = World(instruments=[rec])
    _, sub, heard = talker_listener(world, qos=QoSProfile(depth=3))
    world.set_link(topic="/chatter", latency=0.001)
    Faults.of(world).add("partition a=/talker b=/listener at=1.0 for=1.0")
    world.run(until=3.0)
    numbers = [n for _, n in heard]
    assert numbers == sorted(numbers)
    assert not any(1.002 < t < 2.0 for t, _ in heard)
    assert sub.statistics().dropped_by_reason["overwritten"] == 10 - 3
    assert [w for _, w in faults_in(rec)] == ["partition", "heal"]


def test_partition_best_effort_drops_as_partitioned():
    world = World()
    _, sub, _ = talker_listener(world, qos=qos_profile_sensor_data)
    Faults.of(world).add("partition a=/talker b=/listener at=1.0 for=1.0")
    world.run(until=3.0)
    assert sub.statistics().dropped_by_reason == {"partitioned": 10}


def test_partition_blocks_services_too():
    world = World()
    server = world.create_node("server")
    server.create_service(AddTwoInts, "add", lambda q, r: (setattr(r, "sum", q.a + q.b), r)[1])
    client = world.create_node("client").create_client(AddTwoInts, "add")
    Faults.of(world).add("partition a=/server b=/client at=0 for=1")
    futures = []
    world.call_at(0.5, lambda: futures.append(client.call_async(AddTwoInts.Request(a=1, b=2))))
    world.run(until=0.9)
    assert not futures[0].done()
    world.run(until=1.1)  # healed: the RELIABLE request is resent and answered
    assert futures[0].result().sum == 3


def test_gilbert_elliott_loss_is_bursty_and_near_its_stationary_rate():
    world = World(seed=3)
    _, sub, heard = talker_listener(world, qos=qos_profile_sensor_data, rate=1000.0)
    Faults.of(world).add("loss topic=/chatter at=0 for=20 p=0.05 r=0.2")
    world.run(until=20.0)
    st = sub.statistics()
    rate = st.dropped_by_reason["link_loss"] / st.sent
    assert abs(rate - GilbertElliott(p=0.05, r=0.2).mean_loss) < 0.03
    numbers = [n for _, n in heard]
    runs = [b - a - 1 for a, b in itertools.pairwise(numbers) if b - a > 1]
    assert sum(runs) / len(runs) > 3  # bursts of about 1/r


def test_delay_spike_and_its_end():
    world = World()
    _, sub, heard = talker_listener(world)
    Faults.of(world).add("delay topic=/chatter at=1 for=1 latency=0.3")
    world.run(until=3.0)
    arrivals = dict((n, t) for t, n in heard)
    assert round(arrivals[10] - 1.0, 6) == 0.3  # published at 1.0 inside the spike
    assert round(arrivals[25] - 2.5, 6) == 0.0  # after it
    assert sub.statistics().conserved


def test_slow_server_answers_later_then_at_its_own_pace():
    world = World()
    server = world.create_node("server")
    server.create_service(AddTwoInts, "add", lambda q, r: (setattr(r, "sum", q.a + q.b), r)[1], cost=0.01)
    client = world.create_node("client").create_client(AddTwoInts, "add")
    done = []
    for at in (0.5, 2.5):
        world.call_at(at, lambda: client.call_async(AddTwoInts.Request(a=1, b=1)).add_done_callback(
            lambda f: done.append(round(world.now, 6))))
    Faults.of(world).add("slow service=/add at=0 for=2 extra=0.5")
    world.run(until=3.0)
    assert done == [1.01, 2.51]


@pytest.mark.parametrize("text, message", [
    ("", "empty --fault"),
    ("explode node=/x at=1", "unknown fault kind 'explode'"),
    ("crash at=1", "needs node=..."),
    ("crash node=/x", "needs at=SECONDS"),
    ("crash node=/x at=nan", "finite number"),
    ("crash node=/x at=-1", "finite number"),
    ("crash node=/x at=1e400", "finite number"),
    ("pause node=/x at=1", "needs for=..."),
    ("pause node=/x at=1 for=0", "for must be seconds > 0"),
    ("crash node=/x at=1 colour=red", "has no option 'colour'"),
    ("crash node=/x at=1 at=2", "at given twice"),
    ("loss topic=/t at=1 for=1 p=2", "Gilbert-Elliott p must be a probability"),
    ("crash node /x", "is not key=value"),
    ("random count=0 from=0 to=1", "count must be a whole number"),
    ("random count=2 from=3 to=1", "from must be before to"),
])
def test_bad_fault_words_name_the_problem(text, message):
    with pytest.raises(FaultError, match=message):
        parse_faults([text])


def test_fault_words_round_trip():
    for text in ("crash at=2 node=/server restart=0.5", "partition at=1 for=2 a=/a,/b b=/c",
                 "loss at=1 for=3 topic=/t p=0.1 r=0.3"):
        fault = Fault.parse(text)
        assert Fault.parse(fault.words()) == fault
        assert Fault.from_mapping(fault.to_mapping()) == fault


def test_fault_file(tmp_path):
    path = tmp_path / "faults.toml"
    path.write_text('[[fault]]\nkind = "crash"\nnode = "/talker"\nat = 2.0\n\n'
                    '[[random]]\ncount = 2\nfrom = 0\nto = 5\n')
    found = load_fault_file(str(path))
    assert found[0] == Fault("crash", 2.0, None, {"node": "/talker"})
    assert isinstance(found[1], RandomFaults) and found[1].count == 2
    path.write_text("[[fault]\n")
    with pytest.raises(FaultError, match="is not TOML"):
        load_fault_file(str(path))
    path.write_text('[[fault]]\nkind = "pause"\nat = 1\n')
    with pytest.raises(FaultError, match=r"fault #1: a pause fault needs node=..., for=..."):
        load_fault_file(str(path))


def test_random_faults_are_drawn_from_the_seed():
    def drawn(seed):
        world = World(seed=seed)
        talker_listener(world)
        return RandomFaults(5, 0.0, 5.0).draw(world)

    assert drawn(1) == drawn(1)
    assert drawn(1) != drawn(2)
    assert all(0 <= f.at < 5 for f in drawn(1))


def test_a_fault_on_a_missing_node_stops_the_run_with_its_name():
    world = World()
    world.create_node("a")
    Faults.of(world).add("pause node=/ghost at=0.5 for=1")
    with pytest.raises(FaultError, match=r"no running node /ghost.*running nodes: /a"):
        world.run(until=1.0)


def test_link_down_and_burst_validate():
    with pytest.raises(LinkError, match="down must be True or False"):
        Link(down=1)  # type: ignore[arg-type]
    with pytest.raises(LinkError, match="r=0 with loss_bad=1"):
        GilbertElliott(p=0.1, r=0.0)
    assert not Link(down=True).ideal


# -- liveness ---------------------------------------------------------------------------------------

def test_eventually_returns_how_long_it_took_and_stops_there():
    world = World()
    _, sub, _ = talker_listener(world)
    assert eventually(world, lambda: sub.taken >= 3, within=1.0) == pytest.approx(0.3, abs=0.0011)
    assert world.now == pytest.approx(0.3, abs=0.0011)


def test_eventually_raises_naming_what_did_not_hold():
    world = World()
    talker_listener(world)
    Faults.of(world).add("crash node=/talker at=0")
    with pytest.raises(LivenessError, match=r"messages flow: did not hold within 0.5 s"):
        eventually(world, lambda: False, within=0.5, what="messages flow")


def test_expect_progress_inside_a_run_is_traced():
    rec = Recorder()
    world = World(instruments=[rec])
    _, sub, _ = talker_listener(world)
    Faults.of(world).add("partition a=/talker b=/listener at=1 for=1")
    during = expect(world, progress(lambda: sub.taken), after=1.05, within=0.5, what="during")
    after = expect(world, progress(lambda: sub.taken), after=2.0, within=0.5, what="after")
    world.run(until=3.0)
    assert during.failed and not during.ok
    assert after.ok and after.held_at == pytest.approx(2.0, abs=0.0011)
    assert [(e["what"], e["held"]) for e in rec.events() if e["kind"] == "liveness"] == [
        ("during", False), ("after", True)]


def test_liveness_arguments_are_validated():
    world = World()
    with pytest.raises(TypeError, match="must be callable"):
        eventually(world, True, within=1.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="within must be a finite number of seconds > 0"):
        eventually(world, lambda: True, within=0)


# -- the CLI: --fault, explore, diff, determinism --------------------------------------------------

def test_run_with_faults_records_them_and_replays(tmp_path, capsys):
    trace = tmp_path / "t.jsonl"
    assert main(["run", "greeting", "--fault", "pause node=/greeting_subscriber at=1 for=0.5", "--trace", str(trace),
                 "--json"]) in (0, 1)
    out = json.loads(capsys.readouterr().out)
    assert [f["what"] for f in out["faults"]] == ["pause", "resume"]
    assert "--fault 'pause at=1 for=0.5 node=/greeting_subscriber'" in out["replay"]
    header = json.loads(trace.read_text().splitlines()[0])
    assert header["faults"] == [{"kind": "pause", "at": 1.0, "for": 0.5, "node": "/greeting_subscriber"}]
    assert main(["replay", str(trace)]) == 0


def test_bad_fault_on_the_cli_is_one_line(capsys):
    assert main(["run", "greeting", "--fault", "crash node=/x"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "needs at=SECONDS" in err


def test_explore_finds_the_order_bug_and_prints_replays(capsys):
    assert main(["explore", "shared-state-race", "--seeds", "4"]) == 1
    out = capsys.readouterr().out
    assert "replay: graphsim run shared-state-race --schedule-seed 0" in out
    assert main(["explore", "shared-state-race", "--seeds", "4", "-p", "design=topic"]) == 0
    assert main(["run", "shared-state-race"]) == 0  # graphsim's usual order hides it


def test_schedule_seeds_keep_per_pair_order_and_conservation():
    """Exploration permutes only what ROS leaves open: per-pair order (B3) and conservation hold."""
    digests = set()
    for k in range(10):
        rec = Recorder()
        world = World(seed=1, schedule_seed=k, instruments=[rec])
        for i in range(3):
            node = world.create_node(f"p{i}")
            pub = node.create_publisher(Int64, "t", QoSProfile(depth=5))
            node.create_timer(0.01, lambda pub=pub: pub.publish(Int64(data=pub.gid * 10_000 + pub.published + 1)))
        got: list[tuple[int, int]] = []
        sub = world.create_node("s").create_subscription(Int64, "t", lambda m, got=got: got.append(
            divmod(m.data, 10_000)), 5, cost=0.004)
        world.set_link(topic="/t", latency=0.002, jitter=0.004)
        world.run(until=1.0)
        assert sub.statistics().conserved
        for gid in {g for g, _ in got}:
            numbers = [n for g, n in got if g == gid]
            assert numbers == sorted(numbers), (k, gid)
        digests.add(rec.digest())
    assert len(digests) > 1  # the schedules really differ


def test_diff_names_the_first_divergence_in_ros_words(tmp_path, capsys):
    a, b = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    assert main(["run", "shared-state-race", "--trace", str(a)]) == 0
    assert main(["run", "shared-state-race", "--trace", str(b), "--schedule-seed", "0"]) == 1
    capsys.readouterr()
    assert main(["diff", str(a), str(a)]) == 0
    assert "identical" in capsys.readouterr().out
    assert main(["diff", str(a), str(b)]) == 1
    out = capsys.readouterr().out
    assert "first divergence at line" in out
    assert "started the callback of timer:0" in out
    assert "schedule_seed null vs 0" in out


def test_diff_of_a_corrupt_trace_names_the_line(tmp_path, capsys):
    a = tmp_path / "a.jsonl"
    assert main(["run", "greeting", "--trace", str(a)]) == 0
    lines = a.read_text().splitlines(keepends=True)
    lines[5] = "{not json\n"
    bad = tmp_path / "bad.jsonl"
    bad.write_text("".join(lines))
    capsys.readouterr()
    assert main(["diff", str(a), str(bad)]) == 2
    assert "line 6" in capsys.readouterr().err


def test_check_determinism(capsys):
    assert main(["run", "node-crash", "--check-determinism"]) == 0
    assert "deterministic: two fresh runs" in capsys.readouterr().out


def test_overlapping_crashes_of_one_node_restart_it_once():
    world = World()

    def make(world):
        world.create_node("talker").create_timer(0.1, lambda: None)

    make(world)
    faults = Faults.of(world)
    faults.restartable("/talker", make)
    faults.add("crash node=/talker at=0.5 restart=1.0")
    faults.add("crash node=/talker at=0.8 restart=0.5")  # it is down already: skipped
    faults.add("pause node=/talker at=0.9 for=0.1")  # likewise
    world.run(until=3.0)
    assert [what for _, what, _ in faults.applied] == ["crash", "crash_skipped", "pause_skipped", "restart"]
    assert sum(1 for n in world.nodes if n.fqn == "/talker" and not n.crashed) == 1


def test_gids_are_unique_across_topics_and_services():
    """One count for every endpoint of a World (topics, requests, replies), as DDS GUIDs: a trace's pub is one
    writer."""
    rec = Recorder()
    world = World(instruments=[rec])
    node = world.create_node("n")
    node.create_publisher(Int64, "t", 10)
    node.create_service(AddTwoInts, "s", lambda q, r: r)
    node.create_client(AddTwoInts, "s")
    world.run(until=0.1)
    gids = [e["gid"] for e in rec.events() if e["kind"] == "create" and "gid" in e]
    pubs = [e["pub"] for e in rec.events() if e["kind"] == "match"]
    assert len(set(gids)) == len(gids)
    assert len(set(pubs)) == len(pubs)
