"""graphsim bench: the baseline model agrees with graphsim, and every section reports.

Speed itself is never asserted here (a timed unit test measures the machine);
`graphsim bench` reports it as ratios against the SimPy baseline.
"""

from __future__ import annotations

import json
import os

import pytest
from hypothesis import given
from hypothesis import strategies as st

from graphsim.msgs.std_msgs import Int32
from graphsim.observe.trace import Recorder
from graphsim.tools import bench
from graphsim.tools.bench import Counts, PipelineSpec, baseline_pipeline, graphsim_pipeline
from graphsim.tools.cli import main
from graphsim.tools.scenario import load_scenario
from graphsim.world import World
from tests.helpers import count_copies, count_reads


def test_the_pipeline_drops_the_oldest_as_keep_last_says():  # ROS2-BEHAVIOUR A4, C6
    spec = PipelineSpec(until_s=2.0)
    # 1 kHz for 2 s: 1999 messages (the one due at 2.0 s waits). Each reader takes one at 1 ms and then
    # one every 1.5 ms (its cost): 1333 takes; 10 stay queued; the rest were dropped as the oldest.
    expected = Counts(published=1999, taken=3 * 1333, dropped=3 * (1999 - 1333 - 10))
    assert baseline_pipeline(spec) == expected
    assert graphsim_pipeline(spec)[1] == expected
    assert graphsim_pipeline(spec, trace=True)[1] == expected


@given(
    rate_hz=st.sampled_from([100.0, 250.0, 333.0, 1000.0]),
    subscribers=st.integers(1, 4),
    depth=st.integers(1, 12),
    cost_s=st.sampled_from([0.0001, 0.001, 0.0015, 0.002, 0.00337, 0.004]),
    until_s=st.sampled_from([0.5, 1.0]),
)
def test_graphsim_matches_the_hand_written_simpy_model(rate_hz, subscribers, depth, cost_s, until_s):
    # A differential check of the core (A4, C6, D1) against an independent model, and what
    # `graphsim bench` relies on when it compares their speed.
    spec = PipelineSpec(until_s=until_s, rate_hz=rate_hz, subscribers=subscribers, depth=depth, cost_s=cost_s)
    replay = (f"python -c 'from graphsim.tools.bench import *; s = {spec!r}; "
              "print(baseline_pipeline(s), graphsim_pipeline(s)[1])'")
    assert graphsim_pipeline(spec)[1] == baseline_pipeline(spec), f"{spec}\nreplay: {replay}"


def test_bench_pipeline_reports_medians_and_ratios():
    report = bench.bench_pipeline(3, PipelineSpec(until_s=0.5))
    assert set(report["wall_s"]) == {"baseline", "stats", "full_trace"}
    for name in ("ratio_stats", "ratio_full_trace"):
        r = report[name]
        assert 0 < r["min"] <= r["median"] <= r["max"] and r["spread"] == pytest.approx(r["max"] / r["min"] - 1)
    assert report["trace_events"] > 0 and report["counts"]["published"] == 499


def test_bench_pipeline_refuses_disagreeing_models(monkeypatch):
    monkeypatch.setattr(bench, "timed_baseline", lambda spec: (1.0, Counts(1, 2, 3)))
    with pytest.raises(bench.BenchError, match="disagree"):
        bench.bench_pipeline(1, PipelineSpec(until_s=0.2))


def test_scale_graphs_give_every_node_the_same_work():
    for kind, readers in (("chain", 9), ("fanout", 9)):
        world = bench._scale_world(kind, 10)
        world.run(until=1.0)
        topics = world.statistics().topics
        taken = sum(t.taken for t in topics.values())
        # 100 Hz from staggered starts in the first 10 ms: 99 or 100 messages per reader in 1 s.
        assert 99 * readers <= taken <= 100 * readers, (kind, taken)
        publishers = 10 if kind == "chain" else 1
        assert sum(t.published for t in topics.values()) in range(99 * publishers, 100 * publishers + 1)


def test_scale_section_reports_flatness_per_kind():
    report = bench.bench_scale((10, 30), deliveries=3000, segments=1)
    assert set(report["s_per_taken"]) == set(report["simpy_s_per_taken"]) == {"chain", "fanout"}
    assert report["scale_growth_vs_baseline"] == max(report["growth_vs_baseline"].values()) > 0
    per_segment = report["scale_growth_vs_baseline_spread"]
    assert 0 < per_segment["min"] <= per_segment["median"] <= per_segment["max"]
    for kind in ("chain", "fanout"):
        relative = report["growth"][kind] / report["simpy_growth"][kind]
        assert report["growth_vs_baseline"][kind] == pytest.approx(relative)
    assert min(report["simpy_flatness"].values()) >= 1.0


def test_the_simpy_scale_model_delivers_what_graphsim_delivers():
    for kind in ("chain", "fanout"):
        world = bench._scale_world(kind, 20)
        world.run(until=0.02)  # both measure from two periods in
        before = bench._taken(world)
        world.run(until=0.52)
        samples, simpy_taken = bench.baseline_scale(kind, 20, 0.5, 1)
        assert len(samples) == 1
        assert bench._taken(world) - before == simpy_taken > 0, kind


@pytest.mark.parametrize("kind", ["chain", "fanout"])
def test_scale_messages_runs_either_side_for_the_messages_asked(kind):  # what a cache simulator counts
    taken = {side: bench.scale_messages(kind, side, 30, 600) for side in ("graphsim", "simpy")}
    assert taken["graphsim"] == taken["simpy"] and abs(taken["graphsim"] - 600) <= 30
    with pytest.raises(bench.BenchError, match=f"side 'graphsim' or 'simpy', got '{kind}', 'rclcpp'"):
        bench.scale_messages(kind, "rclcpp", 30, 600)


def test_services_and_actions_make_progress():
    report = bench.bench_services(sim_s=0.2)
    assert report["round_trips"] == 199  # a 1 ms server callback, back to back, for 0.2 s
    assert report["goals"] >= 60  # a goal: accept, two 1 ms steps, result


def test_a_streamed_trace_has_the_digest_of_a_kept_one(tmp_path):
    streamed = bench.stream_events(30_000, str(tmp_path / "t.jsonl"))
    assert streamed["events"] >= 30_000 and streamed["peak_rss_mb"] > 0
    kept = Recorder()
    world = World(instruments=[kept])
    talker = world.create_node("talker")
    pub = talker.create_publisher(Int32, "chatter", 10)
    msg = Int32(data=1)
    talker.create_timer(0.001, lambda: pub.publish(msg))
    for i in range(3):
        world.create_node(f"listener{i}").create_subscription(Int32, "chatter", lambda m: None, 10, cost=0.0015)
    world.run(until=streamed["sim_s"])
    assert kept.digest() == streamed["digest"] and len(kept) == streamed["events"]
    assert (tmp_path / "t.jsonl").read_text().count("\n") == streamed["events"]


def test_humanoid_graph_has_seven_nodes_and_runs():
    world = bench.humanoid_world()
    world.run(until=1.0)
    assert len(world.nodes) == 7
    topics = world.statistics().topics
    # 200 Hz: the call due at 1.0 s waits; 30 Hz: a period of 33333333 ns, so the 30th is due at 0.99999999 s.
    assert topics["/imu"].published == 199 and topics["/camera/image_raw"].published == 30
    assert topics["/plan"].published == 9 and topics["/cmd_vel"].published == 199


def humanoid_counts(detector_cost_s: float, balance_cost_s: float, until_s: float) -> tuple[dict, dict, dict]:
    """(graphsim's, the hand-written model's, graphsim's engine world's) counts per topic for the humanoid with
    its visualizer."""
    scenario = load_scenario("humanoid")
    world = World()
    scenario.build(world, **scenario.resolve_params(
        {"visualizer": "yes", "detector_cost_s": detector_cost_s, "balance_cost_s": balance_cost_s}))
    world.run(until=until_s)
    model = bench.baseline_humanoid(detector_cost_s, balance_cost_s)
    model.env.run(until=round(until_s * bench.NS))
    engine = bench.humanoid_engine_world(detector_cost_s, balance_cost_s)
    engine.run(until=until_s)
    return bench.topic_counts(world), model.counts(), bench.topic_counts(engine)


@given(
    detector_cost_s=st.sampled_from([0.0, 0.01, 0.025, 0.0334, 0.05, 0.1, 0.3]),
    balance_cost_s=st.sampled_from([0.0, 0.0005, 0.002, 0.0049, 0.006, 0.02]),
    until_s=st.sampled_from([1.0, 2.5]),
)
def test_graphsim_matches_the_hand_written_humanoid(detector_cost_s, balance_cost_s, until_s):
    # A differential check of executors running several callbacks per node (rclpy's wait-set order: timers,
    # then subscriptions; one take per ready entity per cycle), and what `graphsim bench` relies on when it
    # compares the humanoid's speed with the model's.
    # The engine world (the same graph with Empty messages) is held to the model too: the bench times it.
    ours, model, engine = humanoid_counts(detector_cost_s, balance_cost_s, until_s)
    replay = (f"python -c 'from tests.test_bench import humanoid_counts as h; "
              f"print(*h({detector_cost_s}, {balance_cost_s}, {until_s}), sep=chr(10))'")
    assert ours == model == engine, f"replay: {replay}"


def test_the_hand_written_humanoid_drops_when_a_callback_outlasts_its_period():  # ROS2-BEHAVIOUR A4
    # A 100 ms detector against a 30 Hz camera (sensor data QoS: KEEP_LAST 5): it takes one frame in three or
    # so and the oldest are dropped; a 6 ms balance loop falls behind the 200 Hz IMU, and the joint states
    # sharing its executor wait behind it. Both sides count the same.
    ours, model, engine = humanoid_counts(0.1, 0.006, 2.0)
    assert ours == model == engine
    assert model["/camera/image_raw"].dropped > 0 and model["/imu"].dropped > 0


def test_bench_humanoid_reports_both_sides_and_refuses_disagreeing_models(monkeypatch):
    report = bench.bench_humanoid(0.5, repetitions=2)
    assert report["rtf"] > 0 and report["rtf_baseline"] > 0 and report["ratio"]["min"] > 0
    assert report["rtf_engine"] > 0 and report["ratio_engine"]["min"] > 0
    assert set(report["wall_s"]) == {"baseline", "graphsim", "engine"}
    assert report["counts"]["/imu"] == {"published": 99, "taken": 198, "dropped": 0}

    original = bench.baseline_humanoid

    def disagreeing(detector_cost_s: float, balance_cost_s: float) -> bench.HandWrittenNodes:
        model = original(detector_cost_s, balance_cost_s)
        model.published["/imu"] += 1  # one IMU sample more than graphsim publishes
        return model

    monkeypatch.setattr(bench, "baseline_humanoid", disagreeing)
    with pytest.raises(bench.BenchError, match="disagree on the humanoid"):
        bench.bench_humanoid(0.6, repetitions=1)


def test_the_humanoid_copy_bound_counts_the_copies_the_snapshots_make(monkeypatch):  # ROS2-BEHAVIOUR A5
    from graphsim.msgs.sensor_msgs import Image

    copies = count_copies(monkeypatch, Image)
    reads = count_reads(monkeypatch, Image, "data")
    world = bench.humanoid_world()
    world.run(until=1.0)
    made, copies[0] = copies[0], 0
    world.close()
    bound = bench.humanoid_copy_bound(1.0, repetitions=1)
    # Two readers (the detector, the visualizer) take each frame and neither reads its pixels: the snapshot
    # made at publish is the only copy.
    assert bound["image_copies"] == made == 30 and reads[0] == 0
    assert bound["image_bytes"] == 640 * 480 * 3 and bound["rtf_bound"] > 0


def test_the_humanoid_copy_bound_counts_a_reader_that_reads_the_pixels(monkeypatch):  # ROS2-BEHAVIOUR A5
    from graphsim.msgs.sensor_msgs import Image
    from graphsim.qos import qos_profile_sensor_data

    original = bench.humanoid_world

    def with_a_pixel_reader():
        world = original()
        world.create_node("recorder").create_subscription(Image, bench.HUMANOID_IMAGE_TOPIC,
                                                          lambda m: len(m.data), qos_profile_sensor_data)
        return world

    monkeypatch.setattr(bench, "humanoid_world", with_a_pixel_reader)
    assert bench.humanoid_copy_bound(1.0, repetitions=1)["image_copies"] == 30 + 30


def test_cli_bench_quick_json(capsys):
    assert main(["bench", "--quick", "--json"]) == 0
    out, err = capsys.readouterr()
    report = json.loads(out)
    for key in ("ratio_stats", "ratio_full_trace", "ratio_stats_spread", "scale_growth_vs_baseline", "rtf",
                "rtf_humanoid", "rtf_humanoid_copy_bound", "rtf_humanoid_baseline", "ratio_humanoid",
                "ratio_humanoid_spread", "rtf_humanoid_engine", "ratio_humanoid_engine", "trace_stream_us_per_event",
                "peak_rss_mb", "import_s", "memory_growth_mb"):
        assert key in report, key
    assert set(report["rtf"]) == {"greeting", "fibonacci", "humanoid"} and report["quick"] is True
    assert set(report["meets_targets"]) == set(bench.TARGETS)
    # Streaming is repeated like every other measure, and judged by its worst run.
    assert len(report["memory"]["us_per_event"]) == 2
    assert report["trace_stream_us_per_event_spread"]["max"] == max(report["memory"]["us_per_event"])
    assert "bench: pipeline" in err  # progress goes to stderr, the report alone to stdout
    table = bench.format_report(report)
    for heading in ("pipeline", "scale", "services and actions", "memory", "real-time factor", "start-up"):
        assert heading in table


def test_cli_bench_bad_flag_is_one_line(capsys):
    assert main(["bench", "--fast"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--fast" in err


def test_a_target_is_met_only_when_the_whole_spread_is_under_it():
    assert bench.target_met("ratio_stats", {"min": 1.2, "median": 1.4, "max": 1.49})
    assert not bench.target_met("ratio_stats", {"min": 1.2, "median": 1.4, "max": 1.6})  # the median alone is not
    assert bench.target_met("rtf_humanoid", 1200.0) and not bench.target_met("rtf_humanoid", 900.0)
    assert bench.spread([2.0, 1.0, 4.0]) == {"min": 1.0, "median": 2.0, "max": 4.0, "spread": 3.0}


def test_timed_runs_with_the_collector_off_and_restores_it():
    import gc

    seen = []
    wall = bench.timed(lambda: seen.append(gc.isenabled()))
    assert seen == [False] and gc.isenabled() and wall >= 0


def test_the_bench_names_the_build_it_measures():
    import graphsim.kernel
    from graphsim.tools.bench import build

    compiled = not graphsim.kernel.__file__.endswith(".py")
    name = build()
    assert name.startswith("compiled with mypyc (") if compiled else name == "pure Python"
    assert ("kernel" in name) == compiled


def test_start_up_is_measured_with_and_without_graphsims_bytecode_cached(monkeypatch):
    calls = []
    real_child = bench._child

    def child(args, env=None):
        prefix = env["PYTHONPYCACHEPREFIX"]
        calls.append((args, prefix, os.path.isdir(os.path.join(prefix, bench.PACKAGE_DIR.lstrip(os.sep)))))
        assert "PYTHONDONTWRITEBYTECODE" not in env
        return real_child(args, env)

    monkeypatch.setattr(bench, "_child", child)
    report = bench.bench_startup(repetitions=1)
    assert report["import_s"] == report["import_s_spread"]["median"] > 0
    assert report["import_uncached_s"]["min"] > 0 and report["list_s"] > 0
    assert calls[0][0] == ["-c", "import graphsim.tools.cli"]  # fills the private cache first
    warm = [call for call in calls[1:] if "-B" not in call[0]]
    cold = [call for call in calls if "-B" in call[0]]
    assert warm and all(has_graphsim for _, _, has_graphsim in warm)  # graphsim's bytecode is cached
    assert cold and not any(has_graphsim for _, _, has_graphsim in cold)  # ... and here it is not
    assert len({prefix for _, prefix, _ in warm}) == len({prefix for _, prefix, _ in cold}) == 1
