"""Layer 7: `graphsim launch`: unmodified rclpy programs, each its own simulated process.

Each program gets its own sys.argv (swapped whenever its threads run), runs as
`__main__` with its folder on sys.path, and has its own rclpy context. At
`until` graphsim does what a launch's Ctrl-C does: every context shuts down and
each program blocked in spin/sleep gets an exception that is both
KeyboardInterrupt and rclpy's ExternalShutdownException, so `except` and
`finally:` blocks run. A program that raises is reported with its name, the
simulated time and the traceback; its nodes crash and the others run on.
"""

from __future__ import annotations

import builtins
import contextlib
import dataclasses
import hashlib
import io
import os
import random
import re
import shlex
import sys
import traceback
import uuid
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import IO, Any, NoReturn, cast

import greenlet

from graphsim.compat import mirror
from graphsim.compat.modules import ProgramModules
from graphsim.compat.process_events import STDERR, STDOUT, LaunchEvent, PipedStream, Pipes, launch_speaks
from graphsim.compat.program import Program
from graphsim.compat.rclpy.executors import ExternalShutdownException
from graphsim.compat.watchdog import EXIT_STUCK, LaunchStuck, Watchdog
from graphsim.errors import GraphsimError
from graphsim.logs import LogRecord
from graphsim.observe.trace import Recorder, make_header
from graphsim.qos import presets_kept
from graphsim.world import World

_GRAPHSIM_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


DEFAULT_WALL_TIMEOUT = 60.0


class LaunchEnded(KeyboardInterrupt, ExternalShutdownException):
    """Raised in programs still running at `until`, as a launch's SIGINT would be."""


class LaunchError(GraphsimError, ValueError):
    pass


class ProgramExit(BaseException):
    """os._exit(n) in a launched program: that program (only) ends at once with status n."""

    def __init__(self, code: int) -> None:
        super().__init__(code)
        self.code = code


EXIT_INTERRUPTED = 130  # a program killed by its own KeyboardInterrupt, as a shell reports SIGINT


def sim_os_exit(status: int) -> NoReturn:
    """os._exit inside a launch: end the calling program, not graphsim's process."""
    from graphsim.kernel import current_thread

    thread = current_thread()
    if thread is None or thread.program is None:
        _REAL_OS_EXIT(status)
    program = thread.program
    if thread is not program.thread:  # from another of its threads: the main thread ends, this one parks
        program.thread.throw(ProgramExit(int(status)))
        thread.kernel.block(thread.kernel.signal())
    raise ProgramExit(int(status))


_REAL_OS_EXIT = os._exit


@dataclass
class LaunchResult:
    programs: list[Program]
    logs: list[LogRecord]
    trace: Recorder
    until: float
    seed: int
    ended_at: float
    failures: list[str] = field(default_factory=list)
    stuck: str | None = None  # the watchdog's one line, when a program kept simulated time from moving
    commands: list[str] = field(default_factory=list)  # as given: "prog.py args"
    sources: list[tuple[str, str]] = field(default_factory=list)  # (path, sha256 of its content) per program
    statistics: Any = None  # the World's statistics at the end (WorldStatistics)
    story: list[str] = field(default_factory=list)  # what happened, in words (graphsim.tools.explain)
    launch_file: dict[str, Any] | None = None  # a launch file's run: its path, sha256, arguments and packages
    faults: list[dict[str, Any]] = field(default_factory=list)  # the faults given (as mappings), for replay

    def header(self) -> dict[str, Any]:
        """The trace header: each program's command line, the absolute path and hash of the file it ran, so
        that a replay (from any folder) can check it runs the same code (it never runs code the user did not
        name)."""
        extra: dict[str, Any] = {"launch_file": self.launch_file} if self.launch_file is not None else {}
        if self.faults:
            extra["faults"] = self.faults
        return make_header(scenario=None, params={}, seed=self.seed, until=self.until, programs=[
            {"command": c, "sha256": h, "path": p} for c, (p, h) in zip(self.commands, self.sources, strict=True)],
            **extra)

    def write_trace(self, path: str) -> None:
        """The trace, atomically; never over one of the programs' own files."""
        self.trace.write_jsonl(path, self.header(), protect=[p for p, _ in self.sources])

    @property
    def exit_code(self) -> int:
        if self.stuck is not None:
            return EXIT_STUCK
        return 0 if all(p.exit_code == 0 for p in self.programs) else 1

    def lines(self) -> list[str]:
        return [r.line() for r in self.logs]


def _user_traceback(exc: BaseException) -> str:
    """The traceback without graphsim's own frames in the middle (kept if the error is raised in graphsim)."""
    te = traceback.TracebackException.from_exception(exc)
    frames = list(te.stack)
    keep = [f for f in frames if not f.filename.startswith(_GRAPHSIM_DIR)]
    if frames and frames[-1].filename.startswith(_GRAPHSIM_DIR):
        keep.append(frames[-1])
    te.stack = traceback.StackSummary.from_list(keep)
    return "".join(te.format())


def _wait_for_threads(prog: Program) -> None:
    """What Python does once a program's main code ends (it returns, or raises SystemExit or
    KeyboardInterrupt): concurrent.futures' exit hook shuts down its thread pools (their workers return
    once their current item is done), then it waits for its non-daemon threads, those workers included."""
    from graphsim.compat.threads import Thread, end_pool_worker

    def threads() -> list[Thread]:
        return [t.view for t in prog.world.kernel.threads
                if t.program is prog and t is not prog.thread and not t.dead and isinstance(t.view, Thread)]

    for view in threads():
        end_pool_worker(view)
    while True:
        alive = [view for view in threads() if not view.daemon]
        if not alive:
            return
        alive[0].join()


def start_program(world: World, name: str, argv: list[str], body: Callable[[], Any],
                  on_done: Callable[[Program], None] | None = None, stderr: IO[str] | None = None,
                  environ: Mapping[str, str] | None = None) -> Program:
    """Run body() as a new simulated program now, in its own copy of `environ` (default: this process's
    environment as it is now); record how it ends."""
    prog = Program(world, name, argv)
    prog.environ = ({os.environ.encodekey(k): os.environ.encodevalue(v)  # type: ignore[attr-defined]
                     for k, v in environ.items()} if environ is not None
                    else dict(os.environ._data))  # type: ignore[attr-defined]
    err = stderr or sys.stderr

    def stamp() -> str:
        sec, nsec = divmod(world.now_ns, 1_000_000_000)
        return f"{sec}.{nsec:09d}"

    def main() -> None:
        prog.status = "running"
        try:
            body()
            _wait_for_threads(prog)
            prog.status, prog.exit_code = "exited", 0
        except SystemExit as exc:
            code = exc.code
            if isinstance(code, str):
                print(code, file=err)
            with contextlib.suppress(LaunchEnded):  # the launch's end while it waits: it ends then
                _wait_for_threads(prog)
            prog.status = "exited"
            prog.exit_code = code if isinstance(code, int) else (0 if code is None else 1)
        except LaunchEnded:  # the launch's end (its Ctrl-C) ended it: a clean end
            with contextlib.suppress(LaunchEnded):
                _wait_for_threads(prog)
            prog.status, prog.exit_code = "ended", 0
        except KeyboardInterrupt as exc:  # the program's own: Python dies of it (SIGINT, shell status 130)
            prog.status, prog.exit_code = "failed", EXIT_INTERRUPTED
            prog.error = _user_traceback(exc)
            with launch_speaks():
                print(f"[ERROR] [{stamp()}] [launch]: program {name} was interrupted (KeyboardInterrupt escaped it): "
                      f"exit code {EXIT_INTERRUPTED}; the other programs run on", file=err)
            print(prog.error, file=err, end="")
        except ProgramExit as exc:  # os._exit(n): this program ends now, the others run on
            prog.status, prog.exit_code = "exited", exc.code
        except ProgramKilled:  # a fault's crash: its nodes have crashed already (SIGKILL, exit -9)
            prog.status, prog.exit_code = "killed", -9
        except (greenlet.GreenletExit, LaunchStuck):
            raise
        except BaseException as exc:
            prog.status, prog.exit_code = "failed", 1
            t = world.now_ns
            prog.error = _user_traceback(exc)
            sec, nsec = divmod(t, 1_000_000_000)
            with launch_speaks():
                print(f"[ERROR] [{sec}.{nsec:09d}] [launch]: program {name} raised {type(exc).__name__}: {exc} "
                      f"at t={t / 1e9:.9f} s; the other programs run on", file=err)
            print(prog.error, file=err, end="")
            for node in prog.nodes:
                node.crash(f"its program {name} raised {type(exc).__name__}")
        finally:
            prog.ended_at = world.now
            for closing in prog.at_exit:  # as objects are at the end of a process (a bag's writer closes)
                try:
                    closing()
                except Exception as exc:
                    with launch_speaks():
                        print(f"[ERROR] [{stamp()}] [launch]: program {name}: at its end, "
                              f"{type(exc).__name__}: {exc}", file=err)
            prog.at_exit.clear()
            if prog.exit_code and prog.status not in ("failed", "killed"):  # those have said so already
                with launch_speaks():
                    print(f"[ERROR] [{stamp()}] [launch]: program {name} exited with code {prog.exit_code}", file=err)
            for other in world.kernel.threads:  # the process ends, and its threads with it
                if other.program is prog and other is not prog.thread:
                    other.killed = True
            for node in list(prog.nodes):  # the process is gone, and its nodes with it
                if not node._destroyed and not node.crashed:  # a crashed one is dropped after its lease
                    node.destroy_node()
            prog.end_contexts()
            if on_done is not None:
                on_done(prog)

    thread = world.kernel.spawn(f"program {name}", main)
    thread.program = prog
    prog.thread = thread
    return prog


# How long programs have to end after the launch's end, in simulated seconds: ros2 launch waits this long
# after SIGINT before it sends SIGTERM.
END_GRACE_S = 5.0
EXIT_KILLED = -15  # how ros2 launch reports a process it had to SIGTERM


def _end_programs(world: World, programs: list[Program], err: IO[str]) -> None:
    """The end of the launch, as Ctrl-C under ros2 launch: each running program's contexts shut down (its
    spins return) and KeyboardInterrupt (LaunchEnded) is raised in each of its threads where it waits;
    then simulated time runs on until they have all ended, for at most END_GRACE_S. A program still
    running then is named with where it is, and counts as killed."""
    running = [p for p in programs if p.status == "running"]
    for prog in running:
        for ctx in prog.contexts:
            ctx.ended_by_launch = True
        prog.end_contexts()
    from graphsim.compat.threads import Thread, is_pool_worker

    for prog in running:
        # Its main thread and the threads it started itself; executors' own threads return as their spins do,
        # and a thread pool's workers once the program's end shuts their pool down (_wait_for_threads).
        threads = [t for t in world.kernel.threads if t.program is prog and isinstance(t.view, Thread)
                   and not is_pool_worker(t.view)]
        for thread in [prog.thread, *threads]:
            if thread is not None and not thread.dead and thread.gr_frame is not None:
                try:
                    thread.throw(LaunchEnded())
                except LaunchEnded:
                    pass  # it did not catch it: that thread is over
    deadline = world.kernel.now + round(END_GRACE_S * 1e9)
    step = 1  # first the wind-down at this same instant, then in growing steps
    while any(p.status == "running" for p in programs) and world.kernel.now < deadline:
        world.kernel.run(min(deadline, world.kernel.now + step))
        step = min(step * 10, 100_000_000)
    for prog in programs:
        if prog.status != "running":
            continue
        prog.status, prog.exit_code = "killed", EXIT_KILLED
        frame = prog.thread.gr_frame if prog.thread is not None else None
        where = "; ".join(f"{os.path.basename(f.filename)}:{f.lineno} in {f.name}"
                          for f in traceback.extract_stack(frame) if not f.filename.startswith(_GRAPHSIM_DIR)
                          ) if frame is not None else "unknown"
        sec, nsec = divmod(world.now_ns, 1_000_000_000)
        print(f"[ERROR] [{sec}.{nsec:09d}] [launch]: program {prog.name} did not end within {END_GRACE_S:g} s "
              f"of the launch's end (ros2 launch would now SIGTERM it): it is at {where or 'graphsim'}", file=err)


_INTERPRETER = re.compile(r"python(3(\.\d+)?)?")
_PLAIN_FLAGS = frozenset(("-u", "-B", "-O", "-OO", "-s", "-E", "-I", "-b", "-bb", "-d", "-q", "-v"))


def _without_interpreter(words: list[str], command: str) -> list[str]:
    """`python3 [-u ...] FILE ARGS` as FILE ARGS: each program runs in graphsim's own interpreter."""
    rest = words[1:]
    while rest and (rest[0] in _PLAIN_FLAGS or rest[0] in ("-W", "-X")):
        rest = rest[2:] if rest[0] in ("-W", "-X") else rest[1:]
    if not rest or rest[0].startswith("-"):
        raise LaunchError(f"cannot run {command!r}: graphsim launch runs a Python file (python [-u] FILE ARGS); "
                          "for -m or -c, write the code in a file and pass that file")
    return rest


def parse_command(command: str, cwd: str) -> tuple[str, list[str]]:
    try:
        words = shlex.split(command)
    except ValueError as exc:
        raise LaunchError(f"cannot read program {command!r}: {exc}") from None
    if not words:
        raise LaunchError("an empty program; pass e.g. \"talker.py --ros-args -p rate:=2\"")
    path = os.path.abspath(os.path.join(cwd, words[0]))
    if not os.path.isfile(path) and _INTERPRETER.fullmatch(os.path.basename(words[0])):
        words = _without_interpreter(words, command)  # "python3 talker.py": the file is what runs
        path = os.path.abspath(os.path.join(cwd, words[0]))
    if not os.path.isfile(path):
        from graphsim.compat.executables import builtin_program, builtin_programs, ros2_command, ros2_verbs

        if words[0] == "ros2":
            found = ros2_command(words)
            if found is None:
                raise LaunchError(f"graphsim runs these ros2 commands: {ros2_verbs()} (ros2 run for "
                                  f"{', '.join(builtin_programs())}); got {command!r}")
            return str(found[0]), [str(found[0]), *found[1]]
        package, _, executable = words[0].partition("/")
        builtin = builtin_program(package, executable) if executable else None
        if builtin is None:
            raise LaunchError(f"program {words[0]!r} not found (looked at {path}); pass a path to a Python file, "
                              f"or a standard program as PACKAGE/EXECUTABLE ({', '.join(builtin_programs())})")
        return str(builtin), [str(builtin), *words[1:]]  # as `ros2 run PACKAGE EXECUTABLE` would run it
    return path, words


@dataclass
class ProcessSpec:
    """One process of a launch: what it runs, when, and what follows it (launch files' actions)."""

    command: str  # as given or as made from a launch file: shown, recorded in the trace header
    path: str  # the Python file run (hashed into the header)
    argv: list[str]
    code: Any  # compiled code, or the SyntaxError it fails with
    name: str  # the program's label
    delay: float = 0.0  # seconds after whatever starts it (the launch, a TimerAction, an event)
    respawn: bool = False  # launch_ros: start it again whenever it exits, respawn_delay later
    respawn_delay: float = 0.0
    folder: str = ""  # put on sys.path for its imports
    action: Any = None  # the launch file's action it comes from (what its event handlers name as target)
    exec_name: str = ""  # launch's name for it, before its count: the executable's, or the action's name=
    env: dict[str, str] | None = None  # its environment (a launch file's making); None: the launch's own


@dataclass
class LaunchShutdown:
    """A launch file's EmitEvent(Shutdown(reason=...)): the launch shuts down, `delay` s after what asked."""

    reason: str
    delay: float = 0.0


# How many Shutdown events one launch handles: OnShutdown handlers that emit Shutdown would go on for ever.
MAX_SHUTDOWN_EVENTS = 100


def compile_program(path: str) -> tuple[Any, str]:
    """A program file's code (or its SyntaxError, the program's failure when it starts) and sha256."""
    with open(path, "rb") as f:
        data = f.read()
    digest = hashlib.sha256(data).hexdigest()
    try:
        return compile(data, path, "exec"), digest
    except SyntaxError as exc:
        return exc, digest


def launch(
    commands: Sequence[str],
    *,
    until: float = 10.0,
    seed: int = 0,
    trace: str | None = None,
    stdout: IO[str] | None = None,
    stderr: IO[str] | None = None,
    echo: bool = True,
    wall_timeout: float | None = DEFAULT_WALL_TIMEOUT,
    hard_exit: bool = False,
    recorder: Recorder | None = None,
    keep_logs: bool = True,
    stdin: str = "",
    trace_messages: bool = False,
    faults: Sequence[Any] = (),
) -> LaunchResult:
    """Run rclpy programs ("prog.py args") together in one simulated world until `until` seconds.

    `wall_timeout`: stop the launch when a program keeps simulated time from moving for that many
    wall seconds (stuck in pure Python); None never does. `hard_exit`: end the whole process (status 124)
    if the program swallows being stopped (the CLI's choice; see graphsim.compat.watchdog). `stdin`: what
    the programs read from standard input (end of file after it; never the terminal, which would block
    the simulation). `random` and `uuid.uuid4` draw from streams of the World's seed, so a launch repeats.
    `faults`: graphsim.faults faults (words, mappings or Faults); a crash of a program's node kills the
    program, and a restart runs it again.
    """
    if not commands:
        raise LaunchError("no programs to launch; pass at least one \"prog.py args\"")
    cwd = os.getcwd()
    specs = []
    for command in commands:
        from graphsim.compat.launchfile import ros2_run_package  # launch files' package rules (imports this)

        own = ros2_run_package(shlex.split(command), cwd) if command.lstrip().startswith("ros2 run ") else None
        if own is not None:
            specs.append(own)
            continue
        path, words = parse_command(command, cwd)
        code, _ = compile_program(path)
        typed = shlex.split(command)
        from graphsim.compat.executables import HERE as standard

        label = (" ".join(typed[:3]) if typed[:1] == ["ros2"]  # "ros2 topic echo", as a launch file names it
                 else os.path.splitext(os.path.basename(path))[0] if path.startswith(str(standard))  # as ros2 run
                 else os.path.basename(path))
        specs.append(ProcessSpec(command, path, [path, *words[1:]], code, label,
                                 folder=os.path.dirname(path)))
    return launch_processes(specs, until=until, seed=seed, stdout=stdout, stderr=stderr, echo=echo,
                            wall_timeout=wall_timeout, hard_exit=hard_exit, recorder=recorder, keep_logs=keep_logs,
                            stdin=stdin, trace_messages=trace_messages, faults=faults)


class ProgramKilled(BaseException):
    """A fault's crash (SIGKILL) of a launched program: it unwinds at once, its nodes crashed."""


class _ProgramProcess:
    """A launched program as graphsim.faults sees a process: kill it, start it again."""

    def __init__(self, name: str, current: Callable[[], Program | None], restart: Callable[[], None]) -> None:
        self.name = name
        self._current = current
        self._restart = restart
        self.restartable = True

    def owns(self, node: Any) -> bool:
        prog = self._current()
        return prog is not None and node in prog.nodes

    def kill(self, reason: str) -> None:
        prog = self._current()
        if prog is None or prog.status != "running":
            return
        for node in list(prog.nodes):
            node.crash(reason)
        prog.killed_by_fault = True
        thread = prog.thread
        if thread is not None and not thread.dead:
            if thread is getcurrent_thread():
                raise ProgramKilled()
            thread.throw(ProgramKilled())

    def restart(self) -> None:
        self._restart()


def getcurrent_thread() -> Any:
    return greenlet.getcurrent()


def launch_processes(
    specs: Sequence[ProcessSpec],
    *,
    until: float = 10.0,
    seed: int = 0,
    stdout: IO[str] | None = None,
    stderr: IO[str] | None = None,
    echo: bool = True,
    wall_timeout: float | None = DEFAULT_WALL_TIMEOUT,
    hard_exit: bool = False,
    recorder: Recorder | None = None,
    keep_logs: bool = True,
    stdin: str = "",
    trace_messages: bool = False,
    faults: Sequence[Any] = (),
    on_world: Callable[[World], None] | None = None,
    on_event: Callable[[LaunchEvent], Sequence[Any]] | None = None,
    steps: Sequence[Any] = (),
    watch: Callable[[World, Callable[[LaunchEvent], None]], None] | None = None,
) -> LaunchResult:
    """launch(), for processes planned beforehand (a launch file's): each starts after its delay and
    respawns if asked; the launch ends at `until` (its Ctrl-C), once no program runs and none is due to
    start (idle), or when a step asks (LaunchShutdown). `on_event` (a launch file's handlers) is told each
    LaunchEvent, each program's output through its pipe included, and answers with more steps:
    ProcessSpecs, LaunchShutdowns, or callables of the World with a `delay`; `steps` are such steps to take
    from the start (each at its delay); `watch(world, tell)` may tell the handlers events of its own (a
    LifecycleNode's state transitions)."""
    if isinstance(until, bool) or not isinstance(until, (int, float)) or not until > 0:
        raise LaunchError(f"until must be seconds > 0, got {until!r}")
    if wall_timeout is not None and (isinstance(wall_timeout, bool) or not isinstance(wall_timeout, (int, float))
                                     or not wall_timeout > 0):
        raise LaunchError(f"wall_timeout must be seconds > 0 or None, got {wall_timeout!r}")
    if not specs:
        raise LaunchError("no programs to launch; pass at least one \"prog.py args\"")
    digests: dict[str, str] = {}
    commands: list[str] = []  # one per process the launch can start (each spec once, its respawns not)
    hashes: list[tuple[str, str]] = []
    names: list[tuple[str, str]] = []  # for the watchdog
    listed: dict[int, ProcessSpec] = {}  # id of each spec's action (or of the spec): listed once

    def list_spec(spec: ProcessSpec) -> None:
        key = id(spec.action) if spec.action is not None else id(spec)
        if key in listed:
            return
        listed[key] = spec  # kept alive, so its id stays its own
        if spec.path not in digests:
            digests[spec.path] = compile_program(spec.path)[1]
        commands.append(spec.command)
        hashes.append((spec.path, digests[spec.path]))
        names.append((spec.name, spec.path))
        if dog is not None:
            dog.programs.append((spec.name, spec.path))
        if spec.folder and spec.folder not in sys.path:
            sys.path.insert(0, spec.folder)

    dog: Watchdog | None = None
    if recorder is None:
        recorder = Recorder()
    out = stdout or sys.stdout
    err = stderr or sys.stderr
    piped = Pipes(lambda prog, fd, text: tell(LaunchEvent("stdout" if fd == STDOUT else "stderr", *process[id(prog)],
                                                          text=text))) if on_event is not None else None
    # Log lines are rcutils' stderr: with handlers, they reach the pipe even when not echoed.
    log_out = ((out if echo else None) if piped is None
               else cast(IO[str], PipedStream(out if echo else None, STDERR, piped)))
    # The result has every log line unless told otherwise (a replay keeps none: it only compares).
    world = World(seed=seed, instruments=[recorder], log_stream=log_out,
                  log_history=None if keep_logs else 0, trace_messages=trace_messages)
    programs: list[Program] = []
    process: dict[int, tuple[ProcessSpec, str, int]] = {}  # id(program): its spec, launch's name, its pid
    state = {"running": 0, "pending": 0, "ending": False, "started": 0, "shutdowns": 0}

    def maybe_done() -> None:
        if state["running"] == 0 and state["pending"] == 0 and not state["ending"]:
            shutdown("idle")  # launch's own reason when nothing is left to run

    def schedule(item: Any, delay: float) -> None:
        at = world.now_ns + round((delay + item.delay) * 1e9)
        if isinstance(item, ProcessSpec):
            if state["ending"]:
                return  # launch starts nothing once it shuts down
            state["pending"] += 1
            world.kernel.call_at(at, lambda _: start(item))
        elif isinstance(item, LaunchShutdown):
            if state["ending"]:
                shutdown(item.reason)
            else:  # an event: it waits behind the events already due, as in launch's queue
                world.kernel.call_at(at, lambda _: shutdown(item.reason))
        else:
            world.kernel.call_at(at, lambda _: item(world))

    def answer(event: LaunchEvent) -> None:
        """The handlers' answer to an event: what is due now runs now (as launch runs a handler's actions
        while it handles the event), the rest is scheduled."""
        assert on_event is not None
        for item in on_event(event):
            if not isinstance(item, (ProcessSpec, LaunchShutdown)) and item.delay == 0:
                item(world)
            else:
                schedule(item, 0.0)

    def tell(event: LaunchEvent) -> None:
        """Hand an event to the launch file's handlers: at once while the launch shuts down (ros2 launch
        handles those events then too), else at this instant, after the events already due."""
        if on_event is None:
            return
        if state["ending"]:
            answer(event)
            return

        def handle(_: object) -> None:
            state["pending"] -= 1
            answer(event)
            maybe_done()

        state["pending"] += 1  # the launch is not idle while its handlers have an event to answer
        world.kernel.call_at(world.now_ns, handle)

    def shutdown(reason: str, due_to_sigint: bool = False, *, stop: bool = True) -> None:
        """launch's Shutdown event: its handlers answer it, no process starts from now on, the run ends
        (`stop`: the run in progress ends after what is due now)."""
        state["shutdowns"] += 1
        if state["shutdowns"] > MAX_SHUTDOWN_EVENTS:
            raise LaunchError(f"the launch handled {MAX_SHUTDOWN_EVENTS} Shutdown events: an OnShutdown handler "
                              "emits Shutdown again each time; emit it from another event")
        first = not state["ending"]
        state["ending"] = True
        tell(LaunchEvent("shutdown", reason=reason, due_to_sigint=due_to_sigint))
        if first and stop:
            world.kernel.stop_soon()

    def start(spec: ProcessSpec) -> None:
        state["pending"] -= 1
        if state["ending"]:
            return
        list_spec(spec)

        def run_module(code: Any = spec.code, path: str = spec.path) -> None:
            if isinstance(code, SyntaxError):
                raise code
            g: dict[str, Any] = {"__name__": "__main__", "__file__": path, "__builtins__": builtins,
                                 "__package__": None, "__spec__": None}
            exec(code, g)

        def finished(prog: Program, spec: ProcessSpec = spec) -> None:
            state["running"] -= 1
            if piped is not None:
                piped.close(prog)
            respawns = spec.respawn and not getattr(prog, "killed_by_fault", False) and not state["ending"]
            tell(LaunchEvent("exit", *process[id(prog)], returncode=prog.exit_code))
            if not respawns:
                tell(LaunchEvent("complete", *process[id(prog)], returncode=prog.exit_code))
            if respawns:
                schedule(dataclasses.replace(spec, delay=spec.respawn_delay), 0.0)
            maybe_done()

        state["running"] += 1
        state["started"] += 1
        prog = start_program(world, spec.name, list(spec.argv), run_module, on_done=finished, stderr=stderr,
                             environ=spec.env)
        # launch's name and a pid: counted in the order processes start, so a run repeats
        process[id(prog)] = (spec, f"{spec.exec_name or os.path.basename(spec.argv[0])}-{state['started']}",
                             1000 + state["started"])
        programs.append(prog)
        if faults_schedule is not None:
            def restart(spec: ProcessSpec = spec) -> None:
                schedule(dataclasses.replace(spec, delay=0.0), 0.0)

            def this(prog: Program = prog) -> Program | None:
                return prog

            faults_schedule.register(_ProgramProcess(spec.name, this, restart))
        tell(LaunchEvent("start", *process[id(prog)]))

    saved_argv, saved_path = sys.argv, list(sys.path)
    saved_environ = os.environ._data  # type: ignore[attr-defined]
    for spec in specs:
        list_spec(spec)

    own_modules = ProgramModules()

    def swap_argv(event: str, args: Any) -> None:
        if event in ("switch", "throw"):
            prog = getattr(args[1], "program", None)
            sys.argv = prog.argv if prog is not None else saved_argv
            # Each process has its environment: os.environ reads (and writes) the running program's.
            os.environ._data = prog.environ if prog is not None else saved_environ  # type: ignore[attr-defined]
            own_modules.switch(prog)
        if previous_trace is not None:  # e.g. an activate() around this launch: its hook keeps working
            previous_trace(event, args)

    from graphsim.faults import Fault, RandomFaults, parse_faults

    given_faults = [(f if isinstance(f, (Fault, RandomFaults)) else parse_faults([f])[0] if isinstance(f, str)
                     else (RandomFaults.from_mapping(f, where="random faults") if f.get("kind") == "random"
                           else Fault.from_mapping(f))).to_mapping() for f in faults]
    faults_schedule = None
    if faults:
        from graphsim.faults import Faults

        faults_schedule = Faults.of(world)
    previous_trace = greenlet.settrace(swap_argv)
    saved_streams = sys.stdout, sys.stderr
    # programs' print() goes where the log lines go (through its pipe to the launch file's handlers)
    sys.stdout = out if piped is None else PipedStream(out, STDOUT, piped)
    saved_stdin = sys.stdin
    sys.stdin = io.StringIO(stdin)
    # Programs' randomness from the seed: the global random module and uuid4 (goal ids), restored after.
    saved_random, saved_uuid4 = random.getstate(), uuid.uuid4
    random.seed(world.rng("launch: random").getrandbits(64))
    uuids = world.rng("launch: uuid4")
    uuid.uuid4 = lambda: uuid.UUID(bytes=uuids.randbytes(16), version=4)
    os._exit = sim_os_exit  # ends only the program that calls it
    sys.stderr = err if piped is None else PipedStream(err, STDERR, piped)
    try:
        with mirror(), presets_kept():
            sys.meta_path.insert(1, own_modules)  # after the mirror's finder: rclpy and interfaces are shared
            if on_world is not None:
                on_world(world)
            if watch is not None:
                watch(world, tell)
            for item in steps:  # what a launch file does besides its processes (a LogInfo, a Shutdown)
                schedule(item, 0.0)
            for spec in specs:
                schedule(spec, 0.0)
            if faults_schedule is not None:
                for fault in faults:
                    faults_schedule.add(fault)
            stuck = None
            dog = None if wall_timeout is None else Watchdog(world.kernel, wall_timeout, names, hard_exit=hard_exit)
            try:
                # The watchdog also covers the wind-down: a program that loops without waiting after the
                # launch's end (catching every exception, say) would otherwise hang the launch.
                with dog or contextlib.nullcontext():
                    world.run(until=until)
                    statistics, story = _account(world, recorder)  # the graph as it ran, before programs end
                    if not state["ending"]:
                        shutdown("ctrl-c (SIGINT)", due_to_sigint=True, stop=False)  # the launch's end is its Ctrl-C
                    _end_programs(world, programs, err)
            except LaunchStuck:
                stuck = (dog.report if dog is not None else None) or "a program kept simulated time from moving"
                for prog in programs:
                    if prog.status == "running":
                        prog.status, prog.exit_code = "stuck", EXIT_STUCK
                world.close()
                return LaunchResult(programs, list(world.logs), recorder, float(until), seed, world.now,
                                    [p.name for p in programs if p.status == "failed"], stuck=stuck,
                                    commands=commands, sources=hashes)
            ended_at = world.now
            world.close()
    finally:
        own_modules.switch(None)
        if own_modules in sys.meta_path:
            sys.meta_path.remove(own_modules)
        greenlet.settrace(previous_trace)
        sys.stdout, sys.stderr = saved_streams
        sys.stdin = saved_stdin
        random.setstate(saved_random)
        uuid.uuid4 = saved_uuid4
        os._exit = _REAL_OS_EXIT
        sys.argv = saved_argv
        sys.path[:] = saved_path
        os.environ._data = saved_environ  # type: ignore[attr-defined]
    return LaunchResult(programs, list(world.logs), recorder, float(until), seed, ended_at,
                        [p.name for p in programs if p.status == "failed"], commands=commands, sources=hashes,
                        statistics=statistics, story=story, faults=given_faults)


def _account(world: World, recorder: Any) -> tuple[Any, list[str]]:
    """The world's statistics and what happened in words, taken before the world closes."""
    from graphsim.names import INFRASTRUCTURE_TOPICS
    from graphsim.tools.explain import explain_run
    from graphsim.tools.lint import lint_world, queueing

    kept = recorder if recorder is not None and recorder.keeps_events else None
    story = [f"lint {item.line()}" for item in lint_world(world)]
    story += explain_run(world, kept, skip_topics=INFRASTRUCTURE_TOPICS)
    story += [model.line() for model in queueing(world, world.now)]
    return world.statistics(), story
