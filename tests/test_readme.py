"""The README's tour is code users will paste: it must run."""

import re
from pathlib import Path


def test_the_readme_tour_runs(capsys):
    text = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    code = re.search(r"## A tour of the Python API\n\n```python\n(.*?)```", text, re.S).group(1)
    exec(compile(code, "README.md tour", "exec"), {})
    assert "SubscriptionStatistics(node='/robot/listener'" in capsys.readouterr().out


def test_the_readme_launch_examples_run_as_written(tmp_path, monkeypatch, capsys):
    import shlex

    from graphsim.tools.cli import main

    text = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    block = re.search(r"## Unmodified rclpy programs: `graphsim launch`\n\n```\n(.*?)```", text, re.S).group(1)
    monkeypatch.chdir(Path(__file__).parent / "programs" / "seed")  # the textbook's programs
    for line in block.splitlines():
        words = shlex.split(line)[1:]  # after "graphsim"
        words = [str(tmp_path / w) if w.endswith(".jsonl") else w for w in words]
        assert main(words) == 0, line
        out = capsys.readouterr().out
        assert "Usage:" not in out and "[INFO]" in out, (line, out)


def test_the_readme_bag_example_runs_as_written(tmp_path, monkeypatch, capsys):
    import shlex

    import pytest

    from graphsim.tools.cli import main

    pytest.importorskip("rosbags")
    text = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    block = re.search(r"rosbag2's verbs run too.*?```bash\n(.*?)```", text, re.S).group(1)
    monkeypatch.chdir(tmp_path)
    for line in block.replace("\\\n", " ").splitlines():
        assert main(shlex.split(line)[1:]) == 0, line
    out = capsys.readouterr().out
    assert "Topic information: Topic: /turtle1/cmd_vel | Type: geometry_msgs/msg/Twist | Count: 9 |" in out
    # the player has played all 9 into the turtle, then exited
    assert ("topic /turtle1/cmd_vel (geometry_msgs/msg/Twist): 0 publisher(s), 1 subscription(s); published 9, "
            "received 9, taken 9") in out
