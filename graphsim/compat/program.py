"""Layer 7: simulated processes (launched programs) and their rclpy contexts.

Each program runs on its own simulated thread; every thread it starts (an
executor's workers) inherits it, so rclpy's global functions find "their"
program's context, as separate processes would.
"""

from __future__ import annotations

from typing import Any

from graphsim.compat.rosargs import RosArgs, parse_ros_args
from graphsim.errors import GraphsimError
from graphsim.kernel import current_thread
from graphsim.logs import LogLevels
from graphsim.world import World


class Context:
    """An rclpy context: init/shutdown state, the ROS arguments, its nodes and executors."""

    def __init__(self, world: World, program: Program | None = None) -> None:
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

    def init(self, args: list[str] | None = None, *, domain_id: int | None = None) -> None:
        if self._was_init:
            raise RuntimeError("Context.init() must only be called once")
        argv = list(args) if args is not None else list(self.program.argv if self.program else [])
        self.ros_args, _ = parse_ros_args(argv)
        self._was_init = True
        self._ok = True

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

    # `with rclpy.init():` shuts down on exit, as rclpy's InitContextManager does.
    def __enter__(self) -> Context:
        return self

    def __exit__(self, *exc: object) -> None:
        self.try_shutdown()


class Program:
    """One simulated process: a script with its own argv, module and rclpy context."""

    def __init__(self, world: World, name: str, argv: list[str]) -> None:
        self.world = world
        self.name = name
        self.argv = argv
        self.context = Context(world, self)
        self.log_levels = LogLevels()  # rcutils' severities are per process
        self._root_logger: Any = None  # rclpy.logging._root_logger, made on first use
        self.status = "created"  # running, exited, ended (by the launch), failed
        self.exit_code: int | None = None
        self.error: str | None = None
        self.ended_at: float | None = None
        self.thread: Any = None

    @property
    def nodes(self) -> list[Any]:
        return self.context.nodes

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
