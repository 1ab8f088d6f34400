import json
import subprocess
import sys

import pytest

from graphsim.tools.cli import main


def gs(*args):
    return subprocess.run([sys.executable, "-m", "graphsim", *args], capture_output=True, text=True)


def test_list(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    assert lines[:2] == ["Nodes:", lines[1]] and lines[1].startswith("  greeting ")  # the chapter's order
    assert "slow-subscriber" in out and "goal-preempt" in out and "Other:" not in out


def test_late_responses_are_explained():
    from graphsim.tools.explain import explain_services
    from graphsim.tools.scenario import run_scenario

    # the careful request waits behind the patient one (3 s of work each) and is answered at 6.1 s, long after
    # its 1 s deadline
    r = run_scenario("server-gone", {"crash_at": 20.0, "work_s": 3.0, "deadline_s": 1.0}, until=10.0)
    (careful,) = [line for line in explain_services(r.world) if line.startswith("/careful_client")]
    assert "1 gave up at graphsim's deadline" in careful and "came after their request was given up" in careful


def test_list_one_scenario_shows_its_parameters(capsys):
    assert main(["list", "slow-subscriber"]) == 0
    out = capsys.readouterr().out
    assert "history    str    keep_last  keep_last, keep_all" in out and "depth" in out and ">= 1" in out
    assert gs("list", "nope").returncode == 2


def test_run_human_output_explains_drops(capsys):
    assert main(["run", "slow-subscriber"]) == 0
    out = capsys.readouterr().out
    # The publisher's period, not the run's length over the count (0.101 s "on average").
    assert ("/listener lost 49 of 99 messages on /chatter: its KEEP_LAST(10) history was full because each "
            "callback took 0.25 s while its publisher /talker sent one every 0.1 s; the oldest were dropped") in out
    assert "published  received  taken  dropped" in out
    assert "[ok] conservation" in out and "trace digest a2abdce4" in out


def test_run_json_contract(capsys, tmp_path):
    trace = tmp_path / "t.jsonl"
    assert main(["run", "qos-mismatch", "--seed", "2", "--until", "1", "--json", "--trace", str(trace)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert {"scenario", "seed", "until", "trace_digest", "checks", "topics"} <= doc.keys()
    assert doc["scenario"] == "qos-mismatch" and doc["seed"] == 2 and doc["until"] == 1.0
    assert set(doc["topics"]["/scan"]) >= {"published", "sent", "received", "taken", "dropped", "dropped_by_reason"}
    assert doc["topics"]["/scan"]["dropped_by_reason"] == {"incompatible_qos": 9}
    assert all(doc["checks"].values())
    assert trace.read_text().splitlines()[0].startswith('{"format": 3')


@pytest.mark.parametrize("args, fragment", [
    (["run", "nope"], "unknown scenario 'nope'"),
    (["run", "slow-subscriber", "-p", "depth=x"], "must be int, got 'x'"),
    (["run", "slow-subscriber", "-p", "zzz=1"], "has no parameter 'zzz'"),
    (["run", "slow-subscriber", "-p", "depth=-4"], "must be >= 1"),
    (["run", "slow-subscriber", "-p", "novalue"], "must be key=value"),
    (["run", "greeting", "--until", "soon"], "must be seconds"),
    (["run", "greeting", "--seed", "-1"], "integer >= 0"),
    (["frobnicate"], "invalid choice"),
    (["replay", "/nonexistent.jsonl"], "cannot read trace"),
    (["graph", "greeting", "--format", "png"], "needs a file: pass --output graph.png"),
])
def test_bad_input_is_one_line_and_exit_2(args, fragment):
    p = gs(*args)
    assert p.returncode == 2, p.stderr
    assert fragment in p.stderr and len(p.stderr.strip().splitlines()) == 1 and "Traceback" not in p.stderr


def test_replay_identical_and_diverged(tmp_path, capsys):
    path = tmp_path / "t.jsonl"
    assert main(["run", "slow-subscriber", "--until", "2", "--trace", str(path)]) == 0
    capsys.readouterr()
    assert main(["replay", str(path)]) == 0
    assert capsys.readouterr().out.startswith("identical:")
    lines = path.read_text().splitlines()
    ev = json.loads(lines[20])
    ev["t"] += 1
    lines[20] = json.dumps(ev)
    path.write_text("\n".join(lines) + "\n")
    assert main(["replay", str(path)]) == 1
    assert "diverged at line 21: recorded" in capsys.readouterr().out


@pytest.mark.parametrize("fmt, marker", [("text", "/scan [std_msgs/msg/String]"), ("dot", "digraph"),
                                         ("mermaid", "flowchart LR"), ("json", '"edges"')])
def test_graph_formats(capsys, fmt, marker):
    assert main(["graph", "qos-mismatch", "--format", fmt]) == 0
    out = capsys.readouterr().out
    assert marker in out
    if fmt == "text":
        assert "NOT connected to 1" in out


def test_python_dash_m_entry_point():
    p = gs("list")
    assert p.returncode == 0 and "late-joiner" in p.stdout


def test_a_failing_check_fails_the_command(monkeypatch, capsys):
    import scenarios.greeting as greeting

    monkeypatch.setattr(greeting, "check", lambda result: {"an impossible lesson": False})
    assert main(["run", "greeting"]) == 1
    assert "[FAILED] an impossible lesson" in capsys.readouterr().out
    assert main(["run", "greeting", "--json"]) == 1


def test_graphsims_own_bug_is_a_traceback_and_exit_70(monkeypatch, capsys):
    import graphsim.tools.scenario as sc

    def broken(*args, **kwargs):
        raise KeyError("an internal slip")

    monkeypatch.setattr(sc, "run_scenario", broken)
    assert main(["run", "greeting"]) == 70
    err = capsys.readouterr().err
    assert "Traceback" in err and "this is a bug in graphsim" in err


def test_version_and_a_closed_pipe():
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "graphsim", "--version"], capture_output=True, text=True)
    assert done.returncode == 0 and done.stdout.startswith("graphsim ")
    piped = subprocess.run(f"{sys.executable} -m graphsim list | head -1", shell=True, capture_output=True,
                           text=True)
    assert piped.stderr == "" and len(piped.stdout.splitlines()) == 1
    # a launch's programs printing into a pipe whose reader went away: no program fails of it
    piped = subprocess.run(f"{sys.executable} -m graphsim launch turtlesim/turtlesim_node 'ros2 topic echo "
                           "/turtle1/pose' --until 2 | head -1; exit ${PIPESTATUS[0]}", shell=True,
                           executable="/bin/bash", capture_output=True, text=True)
    assert (piped.returncode, piped.stderr) == (0, "") and len(piped.stdout.splitlines()) == 1


@pytest.mark.parametrize("args, fragment", [
    (["run", "greeting", "--until", "1e308"], "until must be at most"),
    (["ros2", "greeting", "topic", "hz", "/greetings", "--at", "1e308"], "--at must be at most 9223372036 s"),
    (["graph", "greeting", "--until", "nan"], "must be seconds > 0"),
    (["run", "slow-subscriber", "-p", "cost_s=1e300"], "must be at most"),
    (["run", "slow-subscriber", "-p", f"depth={2**63}"], "QoS depth must be in [0, 2147483647]"),
    (["run", "greeting", "--trace", ""], "--trace needs a file name"),
    # checked before the run: a long run does not end in it
    (["run", "greeting", "--until", "1e6", "--trace", "/no/such/folder/t.jsonl"], "folder '/no/such/folder' does not"),
    (["launch", "--trace", "/no/such/folder/t.jsonl", "missing.py"], "folder '/no/such/folder' does not exist"),
])
def test_bad_numbers_get_one_line(args, fragment, capsys):  # the hostile inputs
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and fragment in err and "Traceback" not in err


def test_launch_help_documents_every_option_with_its_default():
    import argparse

    from graphsim.tools.cli import _parser

    sub = next(a for a in _parser()._actions if isinstance(a, argparse._SubParsersAction))
    options = [a for a in sub.choices["launch"]._actions if a.option_strings and a.dest != "help"]
    assert {a.dest for a in options} == {"until", "seed", "trace", "stdin", "quiet", "trace_messages", "wall_timeout",
                                          "package", "fault", "fault_file", "check_determinism", "mcap"}
    for action in options:
        assert action.help and "default" in action.help, action.dest


def test_a_launch_ends_with_a_summary_in_launch_log_lines(tmp_path, monkeypatch, capsys):
    import shutil
    from pathlib import Path

    from graphsim.tools.cli import main

    seed = Path(__file__).parent / "programs" / "seed"
    for name in ("greeting_publisher.py", "greeting_subscriber.py"):
        shutil.copy(seed / name, tmp_path / name)
    monkeypatch.chdir(tmp_path)
    assert main(["launch", "--until", "2.5", "greeting_publisher.py", "greeting_subscriber.py"]) == 0
    out = capsys.readouterr().out.splitlines()
    summary = [line for line in out if line.startswith("[INFO] [2.500000000] [launch]: ")]
    assert summary[0].endswith("summary (seed 0): greeting_publisher.py exited (0), greeting_subscriber.py exited (0)")
    assert any("topic /greetings (std_msgs/msg/String): 1 publisher(s), 1 subscription(s); published 2" in line
               for line in summary)
    assert not any("/rosout" in line or "/parameter_events" in line for line in summary)  # ROS's own topics
    assert out[-1].startswith("[INFO] [2.500000000] [launch]: trace digest ")
    assert all(line.startswith("[") for line in out)  # every line reads as a log line, as a log reader expects
    assert main(["launch", "--until", "2.5", "--quiet", "greeting_publisher.py", "greeting_subscriber.py"]) == 0
    assert "[launch]" not in capsys.readouterr().out


def test_a_launch_program_may_be_written_as_its_python_command(tmp_path, monkeypatch, capsys):
    import shutil
    from pathlib import Path

    from graphsim.tools.cli import main

    shutil.copy(Path(__file__).parent / "programs" / "seed" / "greeting_publisher.py", tmp_path / "pub.py")
    monkeypatch.chdir(tmp_path)
    assert main(["launch", "--until", "1.5", "python3 -u pub.py", "python pub.py --ros-args -r __node:=other"]) == 0
    summary = capsys.readouterr().out
    assert "summary (seed 0): pub.py exited (0), pub.py exited (0)" in summary  # named by the file, as without
    assert main(["launch", "--until", "1", "python3 -m pub"]) == 2
    assert "graphsim launch runs a Python file (python [-u] FILE ARGS)" in capsys.readouterr().err


def test_graph_shows_services_and_actions_folded_or_expanded(capsys):
    assert main(["graph", "fibonacci"]) == 0
    folded = capsys.readouterr().out
    assert folded.splitlines() == ["action /fibonacci [action_tutorials_interfaces/action/Fibonacci]",
                                   "  client      /fibonacci_client", "  server      /fibonacci_action_server"]
    assert main(["graph", "fibonacci", "--expand"]) == 0
    expanded = capsys.readouterr().out
    assert "service /fibonacci/_action/send_goal" in expanded and "/fibonacci/_action/feedback [" in expanded
    assert main(["graph", "add-two-ints", "--format", "mermaid"]) == 0
    assert 'n2{"/add_two_ints"}' in capsys.readouterr().out  # a service is a diamond


def test_graph_of_a_launch_trace_at_an_instant_and_drawn(tmp_path, monkeypatch, capsys):
    import shutil
    from pathlib import Path

    seed = Path(__file__).parent / "programs" / "seed"
    for name in ("addition_server.py", "addition_client.py", "greeting_subscriber.py"):
        shutil.copy(seed / name, tmp_path / name)
    monkeypatch.chdir(tmp_path)
    assert main(["launch", "--quiet", "--until", "3", "--trace", "t.jsonl", "addition_server.py",
                 "addition_client.py 2 3", "greeting_subscriber.py"]) == 0
    capsys.readouterr()
    assert main(["graph", "t.jsonl"]) == 0
    out = capsys.readouterr().out
    assert "service /add_two_ints [example_interfaces/srv/AddTwoInts]" in out and "/greetings [" in out
    assert "/rosout" not in out and "describe_parameters" not in out  # ROS's own plumbing, as rqt_graph hides it
    assert main(["graph", "t.jsonl", "--expand"]) == 0
    assert "/rosout" in capsys.readouterr().out
    assert main(["graph", "t.jsonl", "--format", "png", "--output", "g.png"]) == 0
    assert (tmp_path / "g.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["graph", "t.jsonl", "--format", "svg", "--output", "g.svg"]) == 0
    assert b"<svg" in (tmp_path / "g.svg").read_bytes()
    assert main(["graph", "t.jsonl", "-p", "x=1"]) == 2
    assert main(["graph", "greeting", "--at", "1"]) == 2


def test_explain_tells_a_traces_story_with_runs_numbers(tmp_path, monkeypatch, capsys):
    from graphsim.tools.scenario import run_scenario

    monkeypatch.chdir(tmp_path)
    assert main(["run", "slow-subscriber", "--trace", "s.jsonl"]) == 0
    capsys.readouterr()
    stats = run_scenario("slow-subscriber").statistics.subscription("/listener", "/chatter")
    assert main(["explain", "s.jsonl", "--timeline"]) == 0
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.startswith("/listener"))
    assert row.split()[:6] == ["/listener", "/chatter", str(stats.received), str(stats.taken), str(stats.dropped),
                               str(stats.high_water)]
    assert row.split()[6] == f"{stats.latency_p50_ns / 1e6:.1f}/{stats.latency_p99_ns / 1e6:.1f}"
    assert "/listener lost 49 of 99 messages on /chatter: its KEEP_LAST(10) history was full" in out
    assert "/listener sub /chatter" in out  # the timeline
    assert main(["run", "server-gone", "--trace", "g.jsonl"]) == 0
    capsys.readouterr()
    assert main(["explain", "g.jsonl"]) == 0
    assert "/flaky_server crashed at t=0.5 s" in capsys.readouterr().out


def test_run_says_what_its_numbers_mean(capsys):
    assert main(["run", "greeting"]) == 0
    reading = capsys.readouterr().out.rstrip().splitlines()[-1]
    assert reading.startswith("Reading this: latency p50/p99 is how old a message is when its callback takes it")
    assert "a deeper queue under load means older data" in reading and "the same digest is the same run" in reading
