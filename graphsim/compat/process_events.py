"""Layer 7: what a launch tells its event handlers about its processes, and the pipes their output takes.

ros2 launch reads each process's stdout and stderr through pipes and hands
each chunk it reads to OnProcessIO handlers; it also announces a process's
start, its exit, the end of its action and the launch's shutdown. The launcher
(graphsim.compat.launcher) makes these LaunchEvents; a launch file's handlers
(graphsim.compat.launchfile) answer them with more steps.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import IO, Any

from graphsim.kernel import current_thread

STDOUT, STDERR = 1, 2
PIPE_BLOCK = 8192  # Python's buffer for a stdout that is a pipe: a chunk goes out when it fills


@dataclass
class LaunchEvent:
    """One event of a launch.

    kind: "start" (the process started), "stdout" or "stderr" (a chunk of its
    output), "exit" (it exited), "complete" (its action is over: it exited and
    will not respawn), "state_transition" (a LifecycleNode's process changed state: launch_ros's
    StateTransition), or "shutdown" (the launch shuts down; no process).
    """

    kind: str
    spec: Any = None  # the ProcessSpec
    name: str = ""  # launch's name of the process: its executable and a launch-wide count, "talker-1"
    pid: int = 0
    returncode: int | None = None
    text: bytes = b""
    reason: str = ""
    due_to_sigint: bool = False
    transition: Any = None  # "state_transition" (a LifecycleNode's): the lifecycle_msgs TransitionEvent


class Pipes:
    """Each program's output as a pipe carries it to the launch: stdout in the blocks Python buffers a
    pipe in (sent at flush(), when 8 KiB are waiting, and at the program's end), stderr a line at a time
    (Python's stderr and rcutils' log lines are line-buffered). `send(program, fd, chunk)` gets each."""

    def __init__(self, send: Callable[[Any, int, bytes], None]) -> None:
        self._send = send
        self._waiting: dict[tuple[int, int], tuple[Any, list[str], int]] = {}  # (id(program), fd)

    def wrote(self, program: Any, fd: int, text: str) -> None:
        key = (id(program), fd)
        _, parts, size = self._waiting.get(key) or (program, [], 0)
        parts.append(text)
        size += len(text)
        self._waiting[key] = (program, parts, size)
        if (fd == STDERR and "\n" in text) or size >= PIPE_BLOCK:
            self.flush(program, fd)

    def flush(self, program: Any, fd: int) -> None:
        waiting = self._waiting.pop((id(program), fd), None)
        if waiting is not None and waiting[2]:
            self._send(program, fd, "".join(waiting[1]).encode())

    def close(self, program: Any) -> None:
        """The program ended: what it left in its buffers goes out (as Python flushes at exit)."""
        self.flush(program, STDOUT)
        self.flush(program, STDERR)


class PipedStream:
    """A stream programs write to during a launch file's run (sys.stdout, sys.stderr, the log stream).
    Text goes where it went before (nowhere if `target` is None); what a program writes also goes into
    its pipe `fd`."""

    def __init__(self, target: IO[str] | None, fd: int, pipes: Pipes) -> None:
        self._target = target
        self._fd = fd
        self._pipes = pipes

    def write(self, text: str) -> int:
        n = self._target.write(text) if self._target is not None else len(text)
        program = _writer()
        if program is not None:
            self._pipes.wrote(program, self._fd, text)
        return n

    def flush(self) -> None:
        if self._target is not None:
            self._target.flush()
        program = _writer()
        if program is not None:
            self._pipes.flush(program, self._fd)

    def __getattr__(self, name: str) -> Any:  # encoding, isatty(), fileno(): the stream's own
        return getattr(self._target, name)


_launch_speaking = [0]  # >0 while the launch itself writes: its lines are no program's output


@contextlib.contextmanager
def launch_speaks() -> Iterator[None]:
    """Around the launch's own lines written while a program's thread runs (its exit code, say)."""
    _launch_speaking[0] += 1
    try:
        yield
    finally:
        _launch_speaking[0] -= 1


def _writer() -> Any:
    thread = current_thread()
    return thread.program if thread is not None and not _launch_speaking[0] else None
