"""Layer 7: simulated processes (launched programs) and their rclpy contexts.

Each program runs on its own simulated thread; every thread it starts (an
executor's workers) inherits it, so rclpy's global functions find "their"
program's context, as separate processes would.
"""

from __future__ import annotations

import os
from typing import Any

from graphsim.compat.rosargs import RosArgs, parse_ros_args
from graphsim.errors import GraphsimError
from graphsim.kernel import current_thread
from graphsim.logs import LogLevels
from graphsim.transport.entity import EntityHandle
from graphsim.world import MAX_DOMAIN_ID, World


class ContextError(GraphsimError, RuntimeError):
    """rclpy's RuntimeError from rcl for a context used wrongly (not initialized, bad domain id)."""


class Context:
    """An rclpy context: init/shutdown state, the ROS arguments, its nodes and executors."""

    def __init__(self, world: World | None = None, program: Program | None = None) -> None:
        if world is None:  # rclpy.Context(): a further context of the calling program
            program = current_program()
            world = program.world
        self.world = world
        self.program = program
        self._ok = False
        self._was_init = False
        self.destroyed = False
        self.ended_by_launch = False
        self.ros_args = RosArgs()
        self.nodes: list[Any] = []
        self.executors: list[Any] = []
        self.global_executor: Any = None
        self._on_shutdown: list[Any] = []
        self._domain_id = 0
        if program is not None:
            # Forget contexts that are over and hold no nodes, so a program making contexts in a loop stays flat.
            program.contexts = [c for c in program.contexts if c._ok or not c._was_init or c.nodes]
            program.contexts.append(self)

    @property
    def handle(self) -> EntityHandle:
        """rclpy's C handle of the context: `with context.handle:`, and what the C API's timers and guard
        conditions are made on (InvalidHandle once destroyed)."""
        return EntityHandle(self, lambda: self.destroyed)

    def init(self, args: list[str] | None = None, *, domain_id: int | None = None) -> None:
        if self._was_init:
            raise RuntimeError("Context.init() must only be called once; make a new rclpy.Context() instead")
        argv = list(args) if args is not None else list(self.program.argv if self.program else [])
        for arg in argv:
            arg.encode("utf-8")  # rcl takes C strings: an undecodable argument raises UnicodeEncodeError
        if domain_id is None:
            text = os.environ.get("ROS_DOMAIN_ID") or "0"
            if not text.strip().isdigit():
                raise ContextError(f"ROS_DOMAIN_ID={text!r} is not a domain id; set it to a number from 0 to "
                                   f"{MAX_DOMAIN_ID}, or unset it")
            domain_id = int(text)
        if isinstance(domain_id, bool) or not isinstance(domain_id, int) or not 0 <= domain_id <= MAX_DOMAIN_ID:
            raise ContextError(f"domain_id must be an int from 0 to {MAX_DOMAIN_ID}, got {domain_id!r}")
        self.ros_args, _ = parse_ros_args(argv)
        self._domain_id = domain_id
        self._was_init = True
        self._ok = True
        program = self.program
        if program is not None and not program.logging_configured:  # rcl configures logging once a process
            program.logging_configured = True
            program.rosout_logs = self.ros_args.rosout_logs
            if not self.ros_args.stdout_logs:
                program.log_sink = _KeptNotPrinted(program.world)
            else:  # rcutils reads its console format from the process's environment, once
                program.log_sink = _Printed(program.world, os.environ.get("RCUTILS_CONSOLE_OUTPUT_FORMAT") or "")

    def get_domain_id(self) -> int:
        """The ROS domain id given to init() (or ROS_DOMAIN_ID, or 0): its nodes see only that domain's graph."""
        if not self._was_init:
            raise ContextError("the context is not initialized: call rclpy.init(context=...) first")
        return self._domain_id

    def ok(self) -> bool:
        return self._ok

    def shutdown(self) -> None:
        if not self._ok and self.ended_by_launch:
            return  # the launch's end already shut it down (as SIGINT would); a finally: block may say it again
        if not self._ok:
            raise RuntimeError("Context.shutdown() called on a context that is not initialized or already shut down")
        self._shutdown()

    def try_shutdown(self) -> None:
        if self._ok:
            self._shutdown()

    def destroy(self) -> None:
        """rclpy's Context.destroy(): release it; shut down first if it is still initialized."""
        self.try_shutdown()
        self.destroyed = True

    def _shutdown(self) -> None:
        self._ok = False
        for callback in self._on_shutdown:
            callback()
        for executor in self.executors:
            executor.notify()  # idle spins wake and see ok() is False

    def on_shutdown(self, callback: Any) -> None:
        self._on_shutdown.append(callback)

    def forget_on_shutdown(self, callback: Any) -> None:
        """Undo on_shutdown(callback) (a wait that ended by itself), if it is still there."""
        if callback in self._on_shutdown:
            self._on_shutdown.remove(callback)

    # `with Context() as ctx:` initialises it (without arguments) and shuts it down at the end.
    def __enter__(self) -> Context:
        if not self._was_init:
            self.init()
        return self

    def __exit__(self, *exc: object) -> None:
        self.try_shutdown()


class _Printed:
    """A program's log sink: its lines printed in the console format its environment gave rcutils."""

    def __init__(self, world: World, console_format: str) -> None:
        self._world = world
        self._format = console_format

    @property
    def now_ns(self) -> int:
        return self._world.now_ns

    def log(self, severity: Any, name: str, text: str) -> None:
        self._world.log(severity, name, text, console_format=self._format)


class _KeptNotPrinted:
    """A program's log sink under --disable-stdout-logs: its lines are kept and traced, not printed."""

    def __init__(self, world: World) -> None:
        self._world = world

    @property
    def now_ns(self) -> int:
        return self._world.now_ns

    def log(self, severity: Any, name: str, text: str) -> None:
        self._world.log(severity, name, text, echo=False)


class Program:
    """One simulated process: a script with its own argv, module and rclpy context."""

    def __init__(self, world: World, name: str, argv: list[str]) -> None:
        self.world = world
        self.name = name
        self.argv = argv
        self.contexts: list[Context] = []  # every context it made (each Context() adds itself)
        self.context = Context(world, self)  # the default context (a fresh one after each shutdown)
        self.log_levels = LogLevels()  # rcutils' severities are per process
        self.signal_handlers = 0  # rclpy.signals.SignalHandlerOptions: NO until init() installs them
        self._root_logger: Any = None  # rclpy.logging._root_logger, made on first use
        # Where its loggers write, and whether its nodes publish /rosout: rcl's logging switches, set by its
        # first rclpy.init (--disable-stdout-logs, --disable-rosout-logs).
        self.log_sink: Any = world
        self.rosout_logs = True
        self.logging_configured = False
        self.modules: dict[str, Any] = {}  # its own modules by name (see graphsim.compat.modules)
        self.thread_pools = 0  # thread pools started (multi-threaded executors): their threads' names count them
        self.status = "created"  # running, exited, ended (by the launch), failed
        self.exit_code: int | None = None
        self.error: str | None = None
        self.ended_at: float | None = None
        self.thread: Any = None
        self.killed_by_fault = False  # ended by a fault's crash (graphsim.faults): not respawned for it
        self.at_exit: list[Any] = []  # what ends with the process (rosbag2_py's writers close then), in order
        # Its environment, as os.environ keeps one (encoded): the launcher swaps it in while the program runs.
        self.environ: dict[Any, Any] = dict(os.environ._data)  # type: ignore[attr-defined]

    @property
    def nodes(self) -> list[Any]:
        return [node for ctx in self.contexts for node in ctx.nodes]

    def end_contexts(self) -> None:
        """What the launch's end (Ctrl-C) does to the program's contexts: shut them down."""
        for ctx in list(self.contexts):
            ctx.ended_by_launch = ctx.ended_by_launch or not ctx.ok()
            ctx.try_shutdown()

    def __repr__(self) -> str:
        return f"<Program {self.name} {self.status}>"


# The program whose rclpy calls come from outside any simulated thread (graphsim.compat.activate()).
_interactive: list[Program] = []


def current_program() -> Program:
    thread = current_thread()
    program = thread.program if thread is not None else None
    if program is None and _interactive:
        program = _interactive[-1]
    if program is None:
        raise GraphsimError(
            "graphsim's rclpy works inside `graphsim launch`, graphsim.launch() or graphsim.compat.activate(); "
            "this call came from outside all of them"
        )
    return program  # type: ignore[no-any-return]


def current_context() -> Context:
    return current_program().context
