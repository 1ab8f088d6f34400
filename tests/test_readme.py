"""The README's tour is code users will paste: it must run."""

import re
from pathlib import Path


def test_the_readme_tour_runs(capsys):
    text = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    code = re.search(r"## A tour of the Python API\n\n```python\n(.*?)```", text, re.S).group(1)
    exec(compile(code, "README.md tour", "exec"), {})
    assert "SubscriptionStatistics(node='/robot/listener'" in capsys.readouterr().out
