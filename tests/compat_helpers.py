"""Run rclpy program texts under the launcher and read their log lines."""

from __future__ import annotations

import io
import os
import textwrap
from pathlib import Path
from typing import Any

from graphsim.compat.launcher import LaunchResult, launch

SEED = Path(__file__).parent / "programs" / "seed"


def run_programs(tmp_path: Path, programs: dict[str, str], commands: list[str], *, until: float,
                 seed: int = 0, **options: Any) -> tuple[LaunchResult, list[tuple[float, str, str]], str]:
    for name, text in programs.items():
        (tmp_path / name).write_text(textwrap.dedent(text) if not text.startswith("@") else
                                     Path(text[1:]).read_text())
    out, err = io.StringIO(), io.StringIO()
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        result = launch(commands, until=until, seed=seed, stdout=out, stderr=err, **options)
    finally:
        os.chdir(cwd)
    logs = [(r.t_ns / 1e9, r.name, r.text) for r in result.logs]
    return result, logs, out.getvalue() + err.getvalue()


def seed(name: str) -> str:
    return "@" + str(SEED / name)
