"""graphsim replay: a trace is data, never code; canonical lines are compared; bounded memory."""

import json
import subprocess
import sys

from graphsim.tools.cli import main

TALKER = """
import rclpy
from std_msgs.msg import String

rclpy.init()
node = rclpy.create_node("talker")
pub = node.create_publisher(String, "chatter", 10)
node.create_timer(0.5, lambda: pub.publish(String(data="hi")))
rclpy.spin(node)
"""


def _launch_trace(tmp_path, monkeypatch, capsys):
    (tmp_path / "talker.py").write_text(TALKER)
    monkeypatch.chdir(tmp_path)
    assert main(["launch", "--until", "2", "--trace", "t.jsonl", "talker.py"]) == 0
    capsys.readouterr()
    return tmp_path / "t.jsonl"


def test_a_launch_trace_records_each_program_and_its_hash(tmp_path, monkeypatch, capsys):
    import hashlib

    trace = _launch_trace(tmp_path, monkeypatch, capsys)
    header = json.loads(trace.read_text().splitlines()[0])
    digest = hashlib.sha256((tmp_path / "talker.py").read_bytes()).hexdigest()
    assert header["programs"] == [{"command": "talker.py", "sha256": digest, "path": str(tmp_path / "talker.py")}]
    assert header["format"] == 3


def test_replay_never_runs_what_the_trace_names_by_itself(tmp_path, monkeypatch, capsys):
    trace = _launch_trace(tmp_path, monkeypatch, capsys)
    assert main(["replay", str(trace)]) == 2
    err = capsys.readouterr().err
    assert "a trace never runs code by itself" in err and "--programs-from-trace" in err


def test_replay_runs_the_programs_named_on_the_command_line(tmp_path, monkeypatch, capsys):
    trace = _launch_trace(tmp_path, monkeypatch, capsys)
    assert main(["replay", str(trace), "talker.py"]) == 0
    assert capsys.readouterr().out.startswith("identical:")


def test_programs_from_trace_checks_each_hash(tmp_path, monkeypatch, capsys):
    trace = _launch_trace(tmp_path, monkeypatch, capsys)
    assert main(["replay", str(trace), "--programs-from-trace"]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"running {tmp_path / 'talker.py'}\nidentical:")
    (tmp_path / "talker.py").write_text(TALKER + "\nimport os  # a changed program\n")
    assert main(["replay", str(trace), "--programs-from-trace"]) == 2
    assert "is not the file the trace recorded" in capsys.readouterr().err


def test_a_crafted_header_cannot_name_any_file(tmp_path, monkeypatch, capsys):
    evil = tmp_path / "evil.py"
    evil.write_text("open('pwned', 'w').write('x')\n")
    header = {"format": 2, "graphsim": "0.1.0", "scenario": None, "params": {}, "seed": 0, "until": 1.0,
              "programs": [{"command": "evil.py", "sha256": "0" * 64}]}
    trace = tmp_path / "crafted.jsonl"
    end = {"end": {"events": 0, "digest": "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"}}
    trace.write_text(json.dumps(header) + "\n" + json.dumps(end) + "\n")
    monkeypatch.chdir(tmp_path)
    assert main(["replay", str(trace)]) == 2
    assert main(["replay", str(trace), "--programs-from-trace"]) == 2
    assert not (tmp_path / "pwned").exists()


def test_one_versus_true_is_a_divergence(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "greeting", "--trace", "g.jsonl"]) == 0
    capsys.readouterr()
    lines = (tmp_path / "g.jsonl").read_text().splitlines()
    at = next(i for i, line in enumerate(lines) if '"kind":"publish"' in line)
    lines[at] = lines[at].replace('"n":1,', '"n":true,')
    (tmp_path / "g.jsonl").write_text("\n".join(lines) + "\n")
    assert main(["replay", "g.jsonl"]) == 1
    out = capsys.readouterr().out
    assert f"diverged at line {at + 1}: recorded" in out and '"n":true' in out and "the file was changed" in out


def test_a_truncated_trace_says_so(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "greeting", "--trace", "g.jsonl"]) == 0
    lines = (tmp_path / "g.jsonl").read_text().splitlines()
    (tmp_path / "g.jsonl").write_text("\n".join(lines[:10]) + "\n")
    capsys.readouterr()
    assert main(["replay", "g.jsonl"]) == 2
    assert "truncated at line 11" in capsys.readouterr().err


def test_replay_works_from_another_folder(tmp_path, monkeypatch, capsys):
    trace = _launch_trace(tmp_path, monkeypatch, capsys)
    other = tmp_path / "elsewhere"
    other.mkdir()
    monkeypatch.chdir(other)
    assert main(["replay", str(trace), str(tmp_path / "talker.py")]) == 0
    assert main(["replay", str(trace), "--programs-from-trace"]) == 0  # the header knows where the program is


def test_a_scenario_trace_replays_in_a_fresh_process(tmp_path):
    done = subprocess.run([sys.executable, "-m", "graphsim", "run", "fibonacci", "--trace", "f.jsonl"], cwd=tmp_path,
                          capture_output=True, text=True)
    assert done.returncode == 0
    again = subprocess.run([sys.executable, "-m", "graphsim", "replay", "f.jsonl"], cwd=tmp_path,
                           capture_output=True, text=True)
    assert again.returncode == 0 and again.stdout.startswith("identical:")
