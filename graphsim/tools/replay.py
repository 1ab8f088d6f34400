"""Layer 7: `graphsim replay`: re-run what a trace records and compare, line by line.

A trace is data: replaying a scenario's trace runs graphsim's own scenario of
that name; a launch's trace runs only programs the user names on the command
line, or, with `programs_from_trace`, the command lines the header lists once
each file's sha256 matches the one recorded. The fresh run streams its lines
into a comparison with the file's (its canonical text: `1` and `true`, or
`100000000` and `100000000.0`, differ), so memory stays bounded.
"""

from __future__ import annotations

import hashlib
import os
import shlex
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

from graphsim.errors import GraphsimError
from graphsim.observe.trace import Recorder, TraceReader


class ReplayError(GraphsimError, ValueError):
    """A trace that cannot be replayed as asked."""


@dataclass
class Divergence:
    line: int  # in the recorded file
    recorded: str | None  # None: the recorded trace had ended
    fresh: str | None  # None: the re-run had ended


class _Comparison:
    """The stream a fresh Recorder writes to: each line is checked against the next recorded one."""

    def __init__(self, recorded: Iterator[tuple[int, str, dict[str, object]]]) -> None:
        self._recorded = recorded
        self.first: Divergence | None = None
        self.fresh_count = 0
        self._last_line = 1

    def write(self, text: str) -> int:
        for line in text.splitlines():
            self.fresh_count += 1
            if self.first is not None:
                continue  # the first divergence is what counts; keep counting
            item = next(self._recorded, None)
            if item is None:
                self.first = Divergence(self._last_line + 1, None, line)
                continue
            self._last_line = item[0]
            if item[1] != line:
                self.first = Divergence(item[0], item[1], line)
        return len(text)

    def finish(self) -> int:
        """After the re-run: what the recorded trace still has (all of it is checked, to its end line)."""
        rest = 0
        for lineno, text, _ in self._recorded:
            if self.first is None:
                self.first = Divergence(lineno, text, None)
            rest += 1
        return rest


def _check_recorded(what: str, path: str, expected: str, fix: str) -> None:
    """The file the trace names must still be the file it ran (its sha256), or replay refuses to run it."""
    try:
        with open(path, "rb") as f:
            actual = hashlib.sha256(f.read()).hexdigest()
    except OSError as exc:
        raise ReplayError(f"{what} named by the trace cannot be read ({exc.strerror}); {fix}") from None
    if actual != expected:
        raise ReplayError(f"{what} is not the file the trace recorded (sha256 {actual[:12]}..., recorded "
                          f"{expected[:12]}...); refusing to run it; {fix}, to replay it anyway")


def programs_from_trace(header: dict[str, object], *, say: Callable[[str], None]) -> list[str]:
    """The header's command lines, once every program file's content matches its recorded sha256."""
    programs = header.get("programs")
    assert isinstance(programs, list)
    commands: list[str] = []
    for entry in programs:
        if not isinstance(entry, dict):
            raise ReplayError("this trace (format 1) records no hashes of its programs, so it cannot say which "
                              "files to trust; name the programs: graphsim replay TRACE \"prog.py args\" ...")
        command, expected = str(entry["command"]), str(entry["sha256"])
        words = shlex.split(command) if command.strip() else [""]
        recorded = entry.get("path")
        if isinstance(recorded, str) and os.path.isabs(recorded) and os.path.isfile(recorded):
            words[0] = recorded  # where the launch found it: replay works from any folder
            command = shlex.join(words)
        _check_recorded(f"program {words[0]!r}", words[0], expected,
                        "run replay from the folder the launch ran in, or name the programs yourself")
        commands.append(command)
    for command in commands:
        say(f"running {command}")
    return commands


def _header_faults(path: str, header: dict[str, object]) -> list[dict[str, object]]:
    faults = header.get("faults") or []
    if not isinstance(faults, list) or not all(isinstance(f, dict) for f in faults):
        raise ReplayError(f"trace {path!r}: header field 'faults' must list fault tables")
    return faults


def _replay_launch_file(path: str, header: dict[str, object], programs: list[str], from_header: bool,
                        fresh: Recorder, seed: int, until: float, say: Callable[[str], None]) -> None:
    """A launch file's run: the launch file named again (with its arguments), or the recorded one once its
    sha256 matches (the programs it starts are checked by their own hashes as they are planned)."""
    entry = header["launch_file"]
    assert isinstance(entry, dict)
    if programs:
        launch_path, arguments = programs[0], programs[1:]
    elif from_header:
        launch_path, arguments = str(entry.get("path", "")), [str(a) for a in entry.get("arguments") or []]
        _check_recorded(f"launch file {launch_path!r}", launch_path, str(entry.get("sha256")),
                        "name it yourself: graphsim replay TRACE x_launch.py [name:=value]")
        say(f"running {shlex.join([launch_path, *arguments])}")
    else:
        listed = shlex.join([str(entry.get("path", "x_launch.py")), *map(str, entry.get("arguments") or [])])
        raise ReplayError("this is a launch file's trace, and a trace never runs code by itself: name the launch "
                          f"file (graphsim replay {path} {listed}) or pass --programs-from-trace")
    packages = entry.get("packages") or {}
    from graphsim.compat.launchfile import launch_file

    with open(os.devnull, "w") as sink:
        result = launch_file(launch_path, arguments, packages=dict(packages), until=until, seed=seed, stdout=sink,
                             stderr=sink, echo=False, recorder=fresh, keep_logs=False,
                             faults=_header_faults(path, header))
    recorded = {p["path"]: p["sha256"] for p in header.get("programs") or [] if isinstance(p, dict)}  # type: ignore[attr-defined]
    for program_path, digest in result.sources:
        if recorded.get(program_path, digest) != digest:
            say(f"note: program {program_path} changed since the trace was recorded")


def replay(path: str, programs: Sequence[str] = (), *, programs_from_header: bool = False,
           say: Callable[[str], None] = print) -> int:
    """Re-run the trace at `path` and compare: 0 identical, 1 diverged (said in words through `say`)."""
    with TraceReader(path, strict_end=False) as reader:
        header = reader.header
        comparison = _Comparison(iter(reader))
        fresh = Recorder(keep=False, stream=comparison)  # type: ignore[arg-type]
        seed, until = int(header["seed"]), float(header["until"])
        if isinstance(header.get("launch_file"), dict):
            _replay_launch_file(path, header, list(programs), programs_from_header, fresh, seed, until, say)
        elif header.get("programs"):
            if programs:
                commands = list(programs)
            elif programs_from_header:
                commands = programs_from_trace(header, say=say)
            else:
                listed = " ".join(shlex.quote(str(p["command"] if isinstance(p, dict) else p))
                                  for p in header["programs"])  # type: ignore[attr-defined]
                raise ReplayError("this is a launch's trace, and a trace never runs code by itself: name the "
                                  f"programs (graphsim replay {path} {listed}) or pass --programs-from-trace, "
                                  "which checks each file's hash first")
            from graphsim.compat.launcher import launch

            with open(os.devnull, "w") as sink:
                launch(commands, until=until, seed=seed, stdout=sink, stderr=sink, echo=False, recorder=fresh,
                       keep_logs=False, faults=_header_faults(path, header))
        elif header.get("scenario"):
            if programs:
                raise ReplayError("this is a scenario's trace: it re-runs graphsim's own scenario, with no programs")
            from graphsim.tools.scenario import run_scenario

            params = header.get("params") or {}
            faults = _header_faults(path, header)
            schedule_seed = header.get("schedule_seed")
            if schedule_seed is not None and (not isinstance(schedule_seed, int) or isinstance(schedule_seed, bool)):
                raise ReplayError(f"trace {path!r}: header field 'schedule_seed' must be an int or null")
            run_scenario(str(header["scenario"]), params, seed=seed, until=until,  # type: ignore[arg-type]
                         recorder=fresh, faults=faults, schedule_seed=schedule_seed)
        else:
            raise ReplayError(f"trace {path!r} names neither a scenario nor programs, so there is nothing to re-run")
        fresh.flush()
        comparison.finish()
        if reader.end_mismatch:
            say(f"note: {reader.end_mismatch}")
        first = comparison.first
        if first is None:
            say(f"identical: {reader.events} events, digest {fresh.digest()}")
            return 0
        if first.recorded is None:
            say(f"diverged after line {first.line - 1}: the recorded trace ends there; the re-run goes on with "
                f"{first.fresh}")
        elif first.fresh is None:
            say(f"diverged at line {first.line}: the re-run ended; the trace goes on with {first.recorded}")
        else:
            say(f"diverged at line {first.line}: recorded {first.recorded}")
            say(f"{' ' * len(f'diverged at line {first.line}: ')}now      {first.fresh}")
        say(f"recorded {reader.events} events, the re-run {comparison.fresh_count}")
        return 1
