"""Layer 7: graphsim's pytest plugin (installed with graphsim, entry point `pytest11`).

Fixtures:

- `world`: a World seeded from `--graphsim-seed N`, or else from the test's id (so each test has its own
  seed and keeps it), with a trace recorder attached (`world.recorder`);
- `launch`: `launch("talker.py", "listener.py", until=5)` or `launch("robot_launch.py", "name:=value")`
  runs programs or a Python launch file in simulated time; the result has `programs` (exit codes),
  `logs`, `trace`, `statistics` and launch_testing's helpers `wait_for_output(node, regex, within=S)`
  and `assert_exit_codes(allowed=(0,))`;
- `sim`: the activated rclpy mirror for in-process rclpy code (`import rclpy` inside the test), on `world`.

A failing test that used them prints its seed and the one command that replays it; with
`--graphsim-trace-dir DIR` its traces are kept there. An `always` (graphsim.testing) that failed during
a test fails it; the session ends with the always/sometimes report.
"""

from __future__ import annotations

import hashlib
import os
import re
import shlex
from collections.abc import Iterator, Sequence
from typing import Any

import pytest

from graphsim import testing
from graphsim.logs import LogRecord
from graphsim.observe.trace import Recorder
from graphsim.world import World

_RUNS = pytest.StashKey[list[Any]]()  # what the graphsim fixtures of a test made (worlds, launches)
_SEED = pytest.StashKey[int]()


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("graphsim", "graphsim: deterministic ROS 2 graphs")
    group.addoption("--graphsim-seed", type=int, default=None, metavar="N",
                    help="seed every graphsim fixture with N (default: derived from each test's id)")
    group.addoption("--graphsim-trace-dir", default=None, metavar="DIR",
                    help="keep the traces of failing tests in DIR")


def _seed_for(request: pytest.FixtureRequest) -> int:
    given = request.config.getoption("--graphsim-seed")
    if given is not None:
        if given < 0:
            raise pytest.UsageError(f"--graphsim-seed must be >= 0, got {given}")
        seed: int = given
    else:
        seed = int.from_bytes(hashlib.sha256(request.node.nodeid.encode()).digest()[:4], "big")
    request.node.stash[_SEED] = seed
    return seed


def _runs(request: pytest.FixtureRequest) -> list[Any]:
    runs: list[Any] = request.node.stash.setdefault(_RUNS, [])
    return runs


@pytest.fixture
def world(request: pytest.FixtureRequest) -> Iterator[World]:
    """A World seeded from --graphsim-seed or the test id, recording its trace."""
    recorder = Recorder()
    w = World(seed=_seed_for(request), instruments=[recorder])
    w.recorder = recorder  # type: ignore[attr-defined]
    _runs(request).append(w)
    yield w
    w.close()


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item: pytest.Item) -> Any:
    """A test during which an `always` failed fails (its own assertions passed or not)."""
    before = testing.snapshot()
    outcome = yield
    if isinstance(item, pytest.Function):
        broken = [f"always {text}" for (kind, text), (n, held) in testing.snapshot().items()
                  if kind == "always" and n - before.get((kind, text), (0, 0))[0]
                  > held - before.get((kind, text), (0, 0))[1]]
        if broken:
            pytest.fail("graphsim assertion(s) failed during this test: " + "; ".join(broken), pytrace=False)
    return outcome


class LaunchOutcome:
    """A launch's result with launch_testing's helpers (the LaunchResult's fields are reachable too)."""

    def __init__(self, result: Any) -> None:
        self.result = result

    def __getattr__(self, name: str) -> Any:
        return getattr(self.result, name)

    def wait_for_output(self, node: str, pattern: str, *, within: float | None = None) -> LogRecord:
        """The first log record of `node` (its logger name, with or without the leading slash) whose text
        matches `pattern`, by simulated time `within` (seconds since the start; None: the whole launch).
        AssertionError, listing what the node did log, otherwise."""
        name = node.lstrip("/")
        regex = re.compile(pattern)
        mine = [r for r in self.result.logs if r.name == name or r.name.endswith("." + name)]
        for record in mine:
            if within is not None and record.t_ns > within * 1e9:
                break
            if regex.search(record.text):
                return record  # type: ignore[no-any-return]
        said = "; ".join(r.line() for r in mine[:5]) or "nothing"
        by = f" by t={within:g} s" if within is not None else ""
        raise AssertionError(f"{node} logged nothing matching {pattern!r}{by}; it logged: {said}")

    def assert_exit_codes(self, allowed: Sequence[int] = (0,)) -> None:
        """Every program ended with one of the allowed exit codes (launch_testing's assertExitCodes)."""
        bad = [f"{p.name} exited {p.exit_code} ({p.status})" for p in self.result.programs
               if p.exit_code not in allowed]
        if bad:
            raise AssertionError(f"exit codes not in {list(allowed)}: " + ", ".join(bad))


@pytest.fixture
def launch(request: pytest.FixtureRequest) -> Iterator[Any]:
    """Run programs ("prog.py args") or one Python launch file (with name:=value arguments) in simulated
    time: launch(*commands, until=10.0, **options) -> LaunchOutcome."""
    from graphsim.compat.launcher import launch as run_launch
    from graphsim.compat.launchfile import is_launch_file, launch_file

    seed = _seed_for(request)

    def start(*commands: str, until: float = 10.0, **options: Any) -> LaunchOutcome:
        options.setdefault("seed", seed)
        options.setdefault("echo", False)
        options.setdefault("wall_timeout", 60.0)
        if commands and is_launch_file(commands[0]):
            result = launch_file(commands[0], list(commands[1:]), until=until, **options)
        else:
            result = run_launch(list(commands), until=until, **options)
        outcome = LaunchOutcome(result)
        outcome.command = "graphsim launch --seed {} --until {:g} {}".format(  # type: ignore[attr-defined]
            options["seed"], until, " ".join(shlex.quote(c) for c in commands))
        _runs(request).append(outcome)
        return outcome

    yield start


@pytest.fixture
def sim(world: World) -> Iterator[Any]:
    """The rclpy mirror, active for this test, on the `world` fixture: `import rclpy` works in the test."""
    from graphsim.compat import activate

    with activate(world) as simulation:
        yield simulation


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo[Any]) -> Any:
    report = yield
    runs = item.stash.get(_RUNS, None)
    if report.failed and runs:
        seed = item.stash.get(_SEED, None)
        lines = [f"graphsim seed {seed}; replay this test: pytest {shlex.quote(item.nodeid)} --graphsim-seed {seed}"]
        for run in runs:
            command = getattr(run, "command", None)
            if command:
                lines.append(f"replay the launch: {command}")
        folder = item.config.getoption("--graphsim-trace-dir")
        if folder:
            lines += _keep_traces(folder, item.nodeid, runs)
        report.sections.append(("graphsim", "\n".join(lines)))
    return report


def _keep_traces(folder: str, nodeid: str, runs: list[Any]) -> list[str]:
    os.makedirs(folder, exist_ok=True)
    stem = re.sub(r"[^A-Za-z0-9_.-]+", "_", nodeid).strip("_")
    out = []
    for i, run in enumerate(runs):
        path = os.path.join(folder, f"{stem}{'' if i == 0 else f'-{i}'}.jsonl")
        if isinstance(run, World):
            from graphsim.observe.trace import make_header

            run.recorder.write_jsonl(path, make_header(  # type: ignore[attr-defined]
                scenario=None, params={}, seed=run.seed, until=max(run.now, 1e-9), test=nodeid))
        else:
            run.result.write_trace(path)
        out.append(f"trace kept: {path}")
    return out


def pytest_terminal_summary(terminalreporter: Any) -> None:
    lines = testing.report()
    if lines:
        terminalreporter.section("graphsim assertions")
        for line in lines:
            terminalreporter.write_line(line)
