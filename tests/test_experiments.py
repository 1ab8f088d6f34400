"""Experiments: DataFrames, sweeps (local processes and Dask, row for row), plots with their data, MCAP export read
back with mcap-ros2-support's decoder, and a bag recorded by graphsim played back into programs."""

import json
from pathlib import Path

import pandas as pd
import pytest

import graphsim
from graphsim import plots
from graphsim.observe.frames import FrameError, events_frame, read_trace, write_frame
from graphsim.tools.cli import main
from graphsim.tools.scenario import run_scenario
from graphsim.tools.sweep import SweepError, parse_seeds, parse_values

SEED_PROGRAMS = Path(__file__).parent / "programs" / "seed"


# -- DataFrames ------------------------------------------------------------------------------------

def test_a_trace_as_a_typed_dataframe(tmp_path):
    result = run_scenario("slow-subscriber")
    df = result.trace.to_dataframe()
    assert len(df) == len(result.trace)
    assert list(df.columns[:6]) == ["seq", "t", "time_s", "kind", "node", "entity"]
    assert str(df["t"].dtype) == "int64" and str(df["n"].dtype) == "Int64" and df["kind"].dtype == "category"
    drops = df[df["kind"] == "drop"]
    assert len(drops) == result.statistics.subscriptions[0].dropped
    assert set(drops["reason"]) == {"queue_full"}
    path = tmp_path / "t.jsonl"
    result.write_trace(path)
    header, again = read_trace(path)
    assert header["scenario"] == "slow-subscriber"
    pd.testing.assert_frame_equal(again, df)


def test_statistics_as_a_dataframe_and_parquet(tmp_path):
    stats = run_scenario("slow-subscriber").statistics
    df = stats.to_dataframe()
    sub = df[df["what"] == "subscription"].iloc[0]
    assert sub["dropped_queue_full"] == stats.subscriptions[0].dropped and bool(sub["conserved"])
    write_frame(df, tmp_path / "s.parquet")
    assert len(pd.read_parquet(tmp_path / "s.parquet")) == len(df)
    with pytest.raises(FrameError, match=r"name a \.parquet or \.csv file"):
        write_frame(df, tmp_path / "s.xlsx")


def test_an_empty_trace_is_an_empty_frame():
    assert len(events_frame([])) == 0


# -- sweeps ----------------------------------------------------------------------------------------

def test_sweep_values_and_seeds_parse_and_validate():
    assert parse_values("slow-subscriber", "cost_s", "0.05:0.3:6") == pytest.approx([0.05, 0.1, 0.15, 0.2, 0.25, 0.3])
    assert parse_values("slow-subscriber", "depth", "1,5,10") == [1, 5, 10]
    assert parse_values("slow-subscriber", "depth", "1:10:4") == [1, 4, 7, 10]
    assert parse_seeds("0..3") == [0, 1, 2, 3] and parse_seeds("4,2") == [4, 2]
    with pytest.raises(SweepError, match="has no parameter 'dpth'"):
        parse_values("slow-subscriber", "dpth", "1")
    with pytest.raises(ValueError, match="must be >= 1"):
        parse_values("slow-subscriber", "depth", "0,1")
    with pytest.raises(SweepError, match=r"write a range 0\.\.19"):
        parse_seeds("a..b")
    with pytest.raises(SweepError, match="1 <= n <= 1000000"):
        parse_values("slow-subscriber", "depth", "1:1e9:1000000000")  # refused before a billion values exist
    with pytest.raises(SweepError, match="more than 1000000 seeds"):
        parse_seeds("0..99999999999")
    with pytest.raises(SweepError, match="backend must be local or dask"):
        graphsim.sweep("slow-subscriber", backend="spark")


def test_a_sweep_is_one_row_per_run_in_grid_order():
    df = graphsim.sweep("slow-subscriber", {"depth": [1, 10], "cost_s": "0.05:0.25:2"}, seeds=[0, 1])
    assert list(df["run"]) == list(range(8))
    assert list(zip(df["depth"], df["cost_s"], df["seed"], strict=True))[:3] == [(1, 0.05, 0), (1, 0.05, 1),
                                                                                 (1, 0.25, 0)]
    slow = df[df["cost_s"] == 0.25]
    assert (slow["dropped"] > 0).all() and (df[df["cost_s"] == 0.05]["dropped"] == 0).all()
    assert "wall_s" not in df.columns and df["ok"].all()
    one = run_scenario("slow-subscriber", {"depth": 10, "cost_s": 0.25}, seed=1)
    assert df.iloc[7]["digest"] == one.digest()  # the row's digest is the run's


def test_sweep_rows_are_identical_on_processes_and_on_a_two_process_dask_cluster():
    grid = {"depth": [1, 5], "cost_s": [0.05, 0.2]}
    here = graphsim.sweep("slow-subscriber", grid, seeds=range(2))
    processes = graphsim.sweep("slow-subscriber", grid, seeds=range(2), workers=2)
    dask = graphsim.sweep("slow-subscriber", grid, seeds=range(2), workers=2, backend="dask")
    pd.testing.assert_frame_equal(processes, here)
    pd.testing.assert_frame_equal(dask, here)


def test_sweep_from_the_cli(tmp_path, capsys):
    out = tmp_path / "r.csv"
    assert main(["sweep", "slow-subscriber", "-p", "depth=1,10", "--seeds", "0..1", "-o", str(out),
                 "--timings"]) == 0
    text = capsys.readouterr().out
    assert "4 runs of slow-subscriber written to" in text and "runs  depth" in text
    df = pd.read_csv(out)
    assert len(df) == 4 and "wall_s" in df.columns
    assert main(["sweep", "slow-subscriber", "-p", "depth=1", "-p", "depth=2"]) == 2
    assert main(["sweep", "slow-subscriber", "--scheduler", "tcp://x:1"]) == 2


# -- plots -----------------------------------------------------------------------------------------

def test_each_plot_is_titled_labelled_in_seconds_and_has_the_data(tmp_path):
    trace = run_scenario("slow-subscriber", {"depth": 3}).trace
    fig = plots.queue_occupancy(trace)
    ax = fig.axes[0]
    assert ax.get_title() == "reader history occupancy" and ax.get_xlabel() == "simulated time (s)"
    assert max(ax.lines[0].get_ydata()) == 3  # KEEP_LAST(3): never more
    fig = plots.timeline(trace)
    assert len(fig.axes[0].get_yticklabels()) == 2
    fig = plots.latency(trace)
    hist, cdf = fig.axes
    assert hist.get_title() == "latency histogram" and sum(p.get_height() for p in hist.patches) > 0
    assert cdf.lines[0].get_ydata()[-1] == pytest.approx(1.0)
    gantt = plots.executor_gantt(trace)
    assert len(gantt.axes[0].patches) == sum(1 for e in trace.events() if e["kind"] == "callback_end")
    goals = plots.goal_states(run_scenario("mid-goal-cancel").trace)
    assert [t.get_text() for t in goals.axes[0].get_yticklabels()][:3] == ["ACCEPTED", "EXECUTING", "CANCELING"]
    assert list(goals.axes[0].lines[0].get_ydata()) == [0, 1, 2, 5]  # ... then CANCELED
    for kind in plots.KINDS:
        path = tmp_path / f"{kind}.png"
        plots.save(plots.plot(trace, kind), path)
        assert path.stat().st_size > 5000
    plots.save(plots.overview(trace), tmp_path / "o.svg")
    assert (tmp_path / "o.svg").read_text().startswith("<?xml")


def test_drop_rate_against_depth_from_a_sweep():
    df = graphsim.sweep("slow-subscriber", {"depth": [1, 5, 20], "cost_s": [0.05, 0.25]}, seeds=[0, 1])
    fig = plots.drop_rate_vs_depth(df)
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["cost_s=0.05", "cost_s=0.25"]
    assert ax.get_xlabel() == "depth" and ax.get_ylabel() == "fraction dropped"
    with pytest.raises(plots.PlotError, match="no column 'queue'"):
        plots.drop_rate_vs_depth(df, depth="queue")


def test_plot_from_the_cli(tmp_path, capsys):
    trace = tmp_path / "t.jsonl"
    assert main(["run", "slow-subscriber", "--trace", str(trace), "--plot", str(tmp_path / "run.png")]) == 0
    assert (tmp_path / "run.png").stat().st_size > 10000
    assert main(["plot", str(trace), "--kind", "gantt", "-o", str(tmp_path / "g.svg")]) == 0
    assert main(["plot", str(trace), "-o", str(tmp_path / "g.pdf")]) == 2
    assert main(["run", "greeting", "--plot", "x.jpg"]) == 2


# -- MCAP and bags ---------------------------------------------------------------------------------

def test_mcap_export_reads_back_with_the_ros2_decoder(tmp_path):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    path = tmp_path / "run.mcap"
    assert main(["run", "slow-subscriber", "--mcap", str(path)]) == 0
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        decoded = [(c.topic, m.log_time, d.data) for _, c, m, d in reader.iter_decoded_messages(topics=["/chatter"])]
    published = [(e["t"], e["msg"]["data"]) for e in run_scenario("slow-subscriber", trace_messages=True).trace.events()
                 if e["kind"] == "publish"]
    assert [(t, data) for _, t, data in decoded] == published  # every message, its CDR, at its simulated time
    with open(path, "rb") as f:
        reader = make_reader(f)
        own = [json.loads(m.data) for _, c, m in reader.iter_messages(topics=["/graphsim/drops"])]
        meta = next(iter(reader.iter_metadata())).metadata
    assert own and {d["reason"] for d in own} == {"queue_full"}
    assert meta["scenario"] == "slow-subscriber" and len(meta["digest"]) == 64


def test_a_bag_written_by_graphsim_plays_into_programs(tmp_path):
    bag = tmp_path / "greeting.mcap"
    assert main(["run", "greeting", "--mcap", str(bag), "--until", "3.5"]) == 0
    from graphsim.tools.bag_play import BagError, bag_play

    result = bag_play(bag, [str(SEED_PROGRAMS / "greeting_subscriber.py")], until=5.0, echo=False)
    heard = [line for line in result.lines() if "greeting_subscriber" in line or "I heard" in line.lower()]
    assert result.played == {"/greetings": 3}
    assert heard, result.lines()
    slow = bag_play(bag, [str(SEED_PROGRAMS / "greeting_subscriber.py")], rate=0.5, until=8.0, echo=False)
    assert slow.lines() != result.lines()  # half speed: the same messages, later
    with pytest.raises(BagError, match="not found"):
        bag_play(tmp_path / "nope.mcap", ["x.py"])
    (tmp_path / "junk.mcap").write_bytes(b"not an mcap file at all")
    with pytest.raises(BagError, match="not a readable MCAP"):
        bag_play(tmp_path / "junk.mcap", [str(SEED_PROGRAMS / "greeting_subscriber.py")], echo=False)


def test_a_rosbag2_recorded_by_rosbags_plays_too(tmp_path):
    """A rosbag2 folder (SQLite) written with rosbags' own writer, as `ros2 bag record` would leave it."""
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore

    from graphsim.tools.bag_play import bag_play

    store = get_typestore(Stores.ROS2_HUMBLE)
    String = store.types["std_msgs/msg/String"]
    folder = tmp_path / "bag"
    with Writer(folder, version=8) as writer:
        connection = writer.add_connection("/greetings", String.__msgtype__, typestore=store)
        for i in range(4):
            raw = store.serialize_cdr(String(data=f"Hello World: {i}"), String.__msgtype__)
            writer.write(connection, 1_700_000_000_000_000_000 + i * 500_000_000, raw)
    result = bag_play(folder, [str(SEED_PROGRAMS / "greeting_subscriber.py")], until=3.0, echo=False)
    assert result.played == {"/greetings": 4}
    assert any("Hello World: 3" in line for line in result.lines())


def test_launch_writes_mcap_too(tmp_path, monkeypatch):
    from mcap.reader import make_reader

    path = tmp_path / "launch.mcap"
    assert main(["launch", str(SEED_PROGRAMS / "greeting_publisher.py"), "--until", "2.5", "--quiet",
                 "--mcap", str(path)]) == 0
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    assert "/greetings" in {c.topic for c in summary.channels.values()}
