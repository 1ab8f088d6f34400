"""Layer 7: rclpy compatibility: unmodified ROS 2 programs in simulated time.

Inside a launch (or `activate()`), an import hook makes `rclpy`, `std_msgs.msg`
and the other interface packages resolve to graphsim's mirror; outside, nothing
named like a ROS package exists. While active, time.sleep/time.time/monotonic
called from a simulated thread use simulated time (elsewhere they are untouched).
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
import sys
import time as _time
import types
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from graphsim.kernel import NS_PER_S, current_thread, seconds_to_ns

# ROS module -> graphsim module. Message packages map 'pkg.msg' / 'pkg.srv' / 'pkg.action'.
INTERFACES: dict[str, str] = {
    "std_msgs.msg": "graphsim.msgs.std_msgs",
    "builtin_interfaces.msg": "graphsim.msgs.builtin_interfaces",
    "example_interfaces.msg": "graphsim.msgs.example_interfaces",
    "example_interfaces.srv": "graphsim.msgs.example_interfaces",
    "example_interfaces.action": "graphsim.msgs.example_interfaces",
    "action_tutorials_interfaces.action": "graphsim.msgs.action_tutorials_interfaces",
    "action_msgs.msg": "graphsim.msgs.action_msgs",
    "action_msgs.srv": "graphsim.msgs.action_msgs",
    "unique_identifier_msgs.msg": "graphsim.msgs.unique_identifier_msgs",
    "geometry_msgs.msg": "graphsim.msgs.geometry_msgs",
    "sensor_msgs.msg": "graphsim.msgs.sensor_msgs",
    "nav_msgs.msg": "graphsim.msgs.nav_msgs",
    "nav_msgs.srv": "graphsim.msgs.nav_msgs",
    "std_srvs.srv": "graphsim.msgs.std_srvs",
    "rcl_interfaces.msg": "graphsim.msgs.rcl_interfaces",
    "rcl_interfaces.srv": "graphsim.msgs.rcl_interfaces",
    "rosgraph_msgs.msg": "graphsim.msgs.rosgraph_msgs",
    "lifecycle_msgs.msg": "graphsim.msgs.lifecycle_msgs",
    "lifecycle_msgs.srv": "graphsim.msgs.lifecycle_msgs",
    "service_msgs.msg": "graphsim.msgs.service_msgs",
    "visualization_msgs.msg": "graphsim.msgs.visualization_msgs",
    "diagnostic_msgs.msg": "graphsim.msgs.diagnostic_msgs",
    "diagnostic_msgs.srv": "graphsim.msgs.diagnostic_msgs",
    "trajectory_msgs.msg": "graphsim.msgs.trajectory_msgs",
    "tf2_msgs.msg": "graphsim.msgs.tf2_msgs",
    "tf2_msgs.srv": "graphsim.msgs.tf2_msgs",
    "turtlesim.msg": "graphsim.msgs.turtlesim",
    "turtlesim.srv": "graphsim.msgs.turtlesim",
    "turtlesim.action": "graphsim.msgs.turtlesim",
}
_ROOTS = sorted({name.split(".")[0] for name in INTERFACES})
# Python packages of ROS that graphsim mirrors as packages of its own (graphsim.compat.<name>).
MIRRORED = ("rclpy", "rosidl_runtime_py", "tf2_ros", "tf2_py", "tf2_geometry_msgs", "message_filters",
            "sensor_msgs_py", "tf_transformations", "rosbag2_py", "ament_index_python")
_KINDS = ("msg", "srv", "action")
_USER: dict[str, types.ModuleType] = {}  # 'pkg.msg' -> module of user-defined types


def register_interfaces(package: str, *, msg: dict[str, str] | None = None, srv: dict[str, str] | None = None,
                        action: dict[str, str] | None = None) -> None:
    """Make `from package.msg import Name` work in launches, from .msg/.srv/.action text."""
    from graphsim.msgs.idl import define_package

    made = define_package(package, msg=msg, srv=srv, action=action)
    for key, cls in made.items():
        kind, name = key.split("/")
        module = _USER.setdefault(f"{package}.{kind}", types.ModuleType(f"{package}.{kind}"))
        setattr(module, name, cls)


def _workspace_folders() -> list[str]:
    """Where a colcon workspace keeps its packages, seen from the running program and the working directory:
    the folders above them (three up) and the src/ in each."""
    import os

    starts = [os.getcwd()]
    try:
        from graphsim.compat.program import current_program

        argv = current_program().argv
        if argv:
            starts.insert(0, os.path.dirname(os.path.abspath(argv[0])))
    except Exception:  # no program runs (an import outside a launch): the working directory only
        pass
    found: list[str] = []
    for start in starts:
        folder = start
        for _ in range(4):
            for candidate in (folder, os.path.join(folder, "src")):
                if candidate not in found:
                    found.append(candidate)
            folder = os.path.dirname(folder)
    return found


def _discover(fullname: str) -> bool:
    """A ROS package folder (pkg/msg/*.msg, pkg/srv/*.srv, pkg/action/*.action) defines pkg.*: on sys.path,
    or, with its package.xml, in the colcon workspace around the program (_workspace_folders)."""
    import os

    package, _, kind = fullname.partition(".")
    if kind and kind not in _KINDS:
        return False
    roots = [(entry, False) for entry in sys.path] + [(folder, True) for folder in _workspace_folders()]
    for entry, needs_manifest in roots:
        root = os.path.join(entry or ".", package)
        if not os.path.isdir(root) or os.path.isfile(os.path.join(root, "__init__.py")):
            continue
        if needs_manifest and not os.path.isfile(os.path.join(root, "package.xml")):
            continue
        texts: dict[str, dict[str, str]] = {k: {} for k in _KINDS}
        for k in _KINDS:
            folder = os.path.join(root, k)
            if os.path.isdir(folder):
                for file in sorted(os.listdir(folder)):
                    name, ext = os.path.splitext(file)
                    if ext == f".{k}":
                        with open(os.path.join(folder, file), encoding="utf-8") as f:
                            texts[k][name] = f.read()
        if any(texts.values()):
            register_interfaces(package, msg=texts["msg"], srv=texts["srv"], action=texts["action"])
            for k in _KINDS:
                _USER.setdefault(f"{package}.{k}", types.ModuleType(f"{package}.{k}"))
            _USER.setdefault(package, types.ModuleType(package))
            return True
    return False


def _target(fullname: str) -> str | None:
    if fullname.split(".")[0] in MIRRORED:
        return "graphsim.compat." + fullname
    if fullname in INTERFACES:
        return INTERFACES[fullname]
    if fullname in _ROOTS or any(k.startswith(fullname + ".") for k in _USER):
        return ""  # a synthetic package
    if fullname in _USER:
        return "user:" + fullname
    return None


class _AliasLoader(importlib.abc.Loader):
    def __init__(self, target: str) -> None:
        self.target = target

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> types.ModuleType:
        if self.target.startswith("user:"):
            return _USER[self.target[5:]]
        if not self.target:
            module = types.ModuleType(spec.name, f"graphsim's stand-in for the ROS package {spec.name}")
            module.__path__ = []
            return module
        return importlib.import_module(self.target)

    def exec_module(self, module: types.ModuleType) -> None:
        pass


# ROS packages a program may import that graphsim does not simulate: a clear word instead of a bare ImportError.
UNSUPPORTED = ("cv_bridge", "launch", "launch_ros", "rclpy_components", "image_transport", "shape_msgs",
               "stereo_msgs")


class _MirrorFinder(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname: str, path: Sequence[str] | None, target: types.ModuleType | None = None
                  ) -> importlib.machinery.ModuleSpec | None:
        dest = _target(fullname)
        if (dest is None and "." not in fullname.strip(".")) or fullname.split(".")[-1] in _KINDS:
            if dest is None and _discover(fullname):
                dest = _target(fullname)
        if dest is None:
            root = fullname.split(".")[0]
            if root in UNSUPPORTED and importlib.machinery.PathFinder.find_spec(root) is None:
                raise ModuleNotFoundError(
                    f"No module named {fullname!r}: graphsim's ROS mirror does not simulate {root} (yet); it has "
                    f"rclpy and the interface packages {', '.join(_ROOTS)}", name=fullname)
            return None
        return importlib.util.spec_from_loader(fullname, _AliasLoader(dest), is_package=True)


# -- simulated time for the time module ------------------------------------------------------
_REAL = {name: getattr(_time, name) for name in ("sleep", "time", "monotonic", "perf_counter", "time_ns",
                                                  "monotonic_ns")}


def _sim_sleep(seconds: float) -> None:
    thread = current_thread()
    if thread is None or thread.kernel.closed:
        _REAL["sleep"](seconds)
        return
    thread.kernel.sleep_ns(seconds_to_ns(max(0.0, float(seconds)), what="time.sleep"))


def _sim_clock(name: str, as_ns: bool) -> Callable[[], Any]:
    real = _REAL[name]

    def clock() -> Any:
        thread = current_thread()
        if thread is None:
            return real()
        return thread.kernel.now if as_ns else thread.kernel.now / NS_PER_S

    return clock


_PATCHES = {"sleep": _sim_sleep, "time": _sim_clock("time", False), "monotonic": _sim_clock("monotonic", False),
            "perf_counter": _sim_clock("perf_counter", False), "time_ns": _sim_clock("time_ns", True),
            "monotonic_ns": _sim_clock("monotonic_ns", True)}
_depth = [0]
_previous_trace: list[Any] = [None]  # greenlet's switch hook before mirror() installed its own


@contextmanager
def mirror() -> Iterator[None]:
    """Install the import hook and the simulated time functions (re-entrant)."""
    finder = _MirrorFinder()
    sys.meta_path.insert(0, finder)
    _depth[0] += 1
    if _depth[0] == 1:
        import greenlet

        from graphsim.compat import threads

        for name, fn in _PATCHES.items():
            setattr(_time, name, fn)
        for (module, name), obj in threads.session_patches().items():
            setattr(module, name, obj)
        previous = _previous_trace[0] = greenlet.gettrace()

        def on_switch(event: str, args: Any) -> None:  # each simulated thread its own asyncio running loop
            threads.swap_running_loop(event, args)
            if previous is not None:
                previous(event, args)

        greenlet.settrace(on_switch)
    try:
        yield
    finally:
        sys.meta_path.remove(finder)
        _depth[0] -= 1
        if _depth[0] == 0:
            import greenlet

            from graphsim.compat import threads

            for name, fn in _REAL.items():
                setattr(_time, name, fn)
            for (module, name), obj in threads.REAL.items():
                setattr(module, name, obj)
            greenlet.settrace(_previous_trace[0])
            for name in list(sys.modules):
                if _target(name) is not None:
                    del sys.modules[name]


class Simulation:
    """What activate() yields: a World whose rclpy programs you start and run."""

    def __init__(self, world: Any) -> None:
        from graphsim.compat.program import Program

        self.world = world
        self.default_program = Program(world, "interactive", [sys.argv[0] if sys.argv else "python"])
        self.programs: list[Any] = []

    def program(self, main: Callable[..., Any], *args: Any, name: str | None = None,
                argv: list[str] | None = None) -> Any:
        """Run main(*args) as a simulated program (its own rclpy context), starting now."""
        from graphsim.compat.launcher import start_program

        label: str = name or getattr(main, "__name__", None) or "program"
        prog = start_program(self.world, label, argv or [label], lambda: main(*args))
        self.programs.append(prog)
        return prog

    def run(self, until: float) -> None:
        self.world.run(until=until)


@contextmanager
def activate(world: Any = None, *, seed: int = 0) -> Iterator[Simulation]:
    """rclpy for tests and notebooks: `with activate() as sim: import rclpy; ...; sim.run(until=5)`."""
    from graphsim.compat.program import _interactive
    from graphsim.world import World

    sim = Simulation(world if world is not None else World(seed=seed))
    with mirror():
        _interactive.append(sim.default_program)
        try:
            yield sim
        finally:
            _interactive.remove(sim.default_program)
