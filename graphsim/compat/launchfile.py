"""Layer 7: ROS 2 Python launch files, run in simulated time.

`graphsim launch robot_launch.py [name:=value ...]` evaluates the file's
generate_launch_description() against a mirror of the common part of
`launch` and `launch_ros` (the modules exist only while the file is read),
turns the description into processes (graphsim.compat.launcher.ProcessSpec:
each Node becomes its program with the ROS arguments launch_ros would give
it), and launches them. Mirrored:

- launch: LaunchDescription, LaunchContext; actions DeclareLaunchArgument, IncludeLaunchDescription,
  TimerAction, GroupAction, LogInfo, RegisterEventHandler, OpaqueFunction (run when the file is planned,
  where it stands), ExecuteProcess of ros2 commands (graphsim.compat.executables.ros2_command) and of
  Python programs (python3 prog.py; env=, additional_env= and on_exit= as a Node's too), SetLaunchConfiguration,
  SetEnvironmentVariable, UnsetEnvironmentVariable, AppendEnvironmentVariable (each process starts with the
  environment so made, and a scoped GroupAction's changes end with it);
  substitutions LaunchConfiguration, TextSubstitution, PathJoinSubstitution, ThisLaunchFileDir,
  FindExecutable, PythonExpression (math's names, no builtins, no '__' names; each with perform(context));
  EqualsSubstitution, NotEqualsSubstitution, And/Or/Not/All/AnySubstitution;
  conditions IfCondition, UnlessCondition, LaunchConfigurationEquals, LaunchConfigurationNotEquals
  (condition= on an action); Python, Any, XML and YAML launch description sources; event
  handlers OnProcessStart, OnProcessExit, OnExecutionComplete, OnProcessIO (each chunk a pipe would carry)
  and OnShutdown, with actions or a function of the event, run when the event comes; EmitEvent of
  launch.events.Shutdown and launch.actions.Shutdown; LocalSubstitution ('event.reason' in a handler's
  actions) and EnvironmentVariable;
- launch_ros: actions Node (package, executable, name, namespace, parameters as dicts and YAML files,
  remappings, arguments, ros_arguments, respawn, respawn_delay), LifecycleNode, PushRosNamespace,
  SetParameter; substitutions FindPackageShare; parameter_descriptions ParameterValue, ParameterFile;
  event handler OnStateTransition and events lifecycle.ChangeState and StateTransition (with
  launch.events.matches_action); ament_index_python's get_package_share_directory.

Anything else fails with one line naming it. A Node's program is found in its package's folder:
`--package NAME=DIR`, or a folder NAME beside the launch file (or above it); in it a setup.py's
console_scripts (read as text, never run), or NAME/EXECUTABLE.py, EXECUTABLE.py, scripts/EXECUTABLE.py.
"""

from __future__ import annotations

import math
import os
import re
import shlex
import sys
import types
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from graphsim.compat.launch_frontend import FrontendError, build_actions, is_frontend_file, read_entities
from graphsim.compat.launcher import (
    LaunchError,
    LaunchResult,
    LaunchShutdown,
    ProcessSpec,
    compile_program,
    launch_processes,
)
from graphsim.compat.process_events import LaunchEvent

LAUNCH_SUFFIXES = (".launch.py", "_launch.py")


class LaunchFileError(LaunchError):
    """A launch file graphsim cannot run: its line says what and where."""


def is_launch_file(command: str) -> bool:
    """A launch file: Python (by its name, or a .py file defining generate_launch_description), XML or
    YAML (by its name, or an .xml/.yaml file whose root is launch)."""
    path = command.split()[0] if command.strip() else command
    if path.endswith(LAUNCH_SUFFIXES) or is_frontend_file(path):
        return True
    if path.endswith((".xml", ".yaml", ".yml")) and os.path.isfile(path):
        try:
            with open(path, encoding="utf-8", errors="replace") as f:
                head = f.read(4096)
        except OSError:
            return False
        return re.search(r"^\s*(<\?xml[^>]*>\s*)?(<!--.*?-->\s*)*<launch[\s>/]", head, re.S) is not None or \
            re.search(r"^launch:", head, re.M) is not None
    if path.endswith(".py") and os.path.isfile(path):
        try:
            with open(path, encoding="utf-8", errors="replace") as f:
                return "def generate_launch_description" in f.read(200_000)
        except OSError:
            return False
    return False


# -- the mirrored API ------------------------------------------------------------------------------
class LaunchDescription:
    def __init__(self, initial_entities: Iterable[Any] | None = None) -> None:
        self.entities: list[Any] = list(initial_entities or [])

    def add_action(self, action: Any) -> None:
        self.entities.append(action)

    def add_entity(self, entity: Any) -> None:
        self.entities.append(entity)


class Action:
    """What every mirrored action is."""


class Substitution:
    """What every mirrored substitution is: perform(context) is its text (as an OpaqueFunction asks)."""

    def perform(self, context: LaunchContext) -> str:
        return context.perform_substitution(self)


class LaunchConfiguration(Substitution):
    def __init__(self, variable_name: Any, *, default: Any = None) -> None:
        self.variable_name = variable_name
        self.default = default


class TextSubstitution(Substitution):
    def __init__(self, *, text: str) -> None:
        self.text = text


class PathJoinSubstitution(Substitution):
    def __init__(self, substitutions: Sequence[Any]) -> None:
        self.substitutions = list(substitutions)


class ThisLaunchFileDir(Substitution):
    pass


class FindPackageShare(Substitution):
    def __init__(self, package: Any) -> None:
        self.package = package


class LaunchContext:
    """What an OpaqueFunction's function is given. graphsim plans a launch file before anything runs, so
    the function runs then, where it stands in the file: it sees the launch configurations so far."""

    def __init__(self, planner: _Planner, scope: _Scope) -> None:
        self._planner = planner
        self._scope = scope

    @property
    def launch_configurations(self) -> dict[str, str]:
        return self._scope.configs

    def perform_substitution(self, substitution: Any) -> str:
        return self._planner.text(substitution, self._scope)


class OpaqueFunction(Action):
    """launch's OpaqueFunction(function=f, args=..., kwargs=...): f(context, *args, **kwargs) returns more
    actions (or None), launched where it stands."""

    def __init__(self, *, function: Callable[..., Any], args: Sequence[Any] | None = None,
                 kwargs: Mapping[str, Any] | None = None, **_: Any) -> None:
        self.function = function
        self.args = list(args or [])
        self.kwargs = dict(kwargs or {})


class PythonLaunchDescriptionSource:
    def __init__(self, launch_file_path: Any) -> None:
        self.launch_file_path = launch_file_path


class AnyLaunchDescriptionSource(PythonLaunchDescriptionSource):
    """A launch file of any format, told by its name (Python, XML or YAML)."""


class FrontendLaunchDescriptionSource(AnyLaunchDescriptionSource):
    pass


class XMLLaunchDescriptionSource(AnyLaunchDescriptionSource):
    pass


class YAMLLaunchDescriptionSource(AnyLaunchDescriptionSource):
    pass


class SetLaunchConfiguration(Action):
    def __init__(self, name: Any, value: Any, *, condition: Any = None, **_: Any) -> None:
        self.name, self.value, self.condition = name, value, condition


class SetEnvironmentVariable(Action):
    def __init__(self, name: Any, value: Any, *, condition: Any = None, **_: Any) -> None:
        self.name, self.value, self.condition = name, value, condition


class UnsetEnvironmentVariable(Action):
    def __init__(self, name: Any, *, condition: Any = None, **_: Any) -> None:
        self.name, self.condition = name, condition


class AppendEnvironmentVariable(Action):
    """launch's: the value added after (prepend=True: before) the variable's, with `separator` (os.pathsep)
    between them; the value alone if the variable is unset."""

    def __init__(self, name: Any, value: Any, *, prepend: Any = False, separator: Any = os.pathsep,
                 condition: Any = None, **_: Any) -> None:
        self.name, self.value, self.prepend, self.separator, self.condition = name, value, prepend, separator, condition


class DeclareLaunchArgument(Action):
    def __init__(self, name: str, *, default_value: Any = None, description: str = "",
                 choices: Sequence[str] | None = None, **_: Any) -> None:
        self.name, self.default_value, self.description, self.choices = name, default_value, description, choices


class IncludeLaunchDescription(Action):
    def __init__(self, launch_description_source: Any, *, launch_arguments: Iterable[tuple[Any, Any]] | None = None,
                 condition: Any = None, **_: Any) -> None:
        self.source, self.condition = launch_description_source, condition
        self.launch_arguments = list(launch_arguments or [])


class TimerAction(Action):
    def __init__(self, *, period: Any, actions: Iterable[Any], condition: Any = None, **_: Any) -> None:
        self.period, self.actions, self.condition = period, list(actions), condition


class GroupAction(Action):
    def __init__(self, actions: Iterable[Any], *, scoped: bool = True, forwarding: bool = True,
                 launch_configurations: Mapping[Any, Any] | None = None, condition: Any = None, **_: Any) -> None:
        self.actions, self.scoped, self.condition = list(actions), scoped, condition
        self.launch_configurations = dict(launch_configurations or {})


class LogInfo(Action):
    def __init__(self, *, msg: Any, condition: Any = None, **_: Any) -> None:
        self.msg, self.condition = msg, condition


class EventHandler:
    """What launch's event handlers are to graphsim: for each kind of LaunchEvent
    (graphsim.compat.process_events) it answers, what it does then. That is actions, or a function of the
    event (and, but for OnProcessIO's, the launch context) that returns actions (or None)."""

    def __init__(self, target_action: Any, then: Mapping[str, Any]) -> None:
        self.target = target_action  # an action, a predicate of actions, or None: every process
        self.then = {kind: what for kind, what in then.items() if what is not None}


class OnProcessStart(EventHandler):
    def __init__(self, *, target_action: Any = None, on_start: Any, **_: Any) -> None:
        super().__init__(target_action, {"start": on_start})


class OnProcessExit(EventHandler):
    def __init__(self, *, target_action: Any = None, on_exit: Any, **_: Any) -> None:
        super().__init__(target_action, {"exit": on_exit})


class OnExecutionComplete(EventHandler):
    """Its target's execution is complete when its process has exited for good (no respawn follows)."""

    def __init__(self, *, target_action: Any = None, on_completion: Any, **_: Any) -> None:
        super().__init__(target_action, {"complete": on_completion})


class OnProcessIO(EventHandler):
    """on_stdout(event) and on_stderr(event), with each chunk of output as event.text (bytes); nothing is
    written to a process's stdin, so on_stdin is never called."""

    def __init__(self, *, target_action: Any = None, on_stdin: Any = None, on_stdout: Any = None,
                 on_stderr: Any = None, **_: Any) -> None:
        super().__init__(target_action, {"stdout": on_stdout, "stderr": on_stderr})


class OnShutdown(EventHandler):
    def __init__(self, *, on_shutdown: Any, **_: Any) -> None:
        super().__init__(None, {"shutdown": on_shutdown})


class OnStateTransition(EventHandler):
    """launch_ros's: the entities, when a LifecycleNode's process changes state (each of transition, start_state
    and goal_state that is given, a label such as 'configure' or 'inactive', must match; or a matcher of the
    event decides)."""

    def __init__(self, *, entities: Any, target_lifecycle_node: Any = None, transition: Any = None,
                 start_state: Any = None, goal_state: Any = None, matcher: Any = None, **_: Any) -> None:
        if target_lifecycle_node is not None and not isinstance(target_lifecycle_node, LifecycleNode):
            raise LaunchFileError("OnStateTransition requires a \"LifecycleNode\" action as the target, "
                                  "target_lifecycle_node is not a node type.")
        super().__init__(target_lifecycle_node, {"state_transition": entities})
        self.transition, self.start_state, self.goal_state, self.matcher = transition, start_state, goal_state, matcher


class RegisterEventHandler(Action):
    def __init__(self, event_handler: Any, **_: Any) -> None:
        self.handler = event_handler


# launch's events, as its handlers' functions and LocalSubstitution('event.…') see them
class Event:
    pass


class Shutdown(Event):
    def __init__(self, *, reason: str = "reason not given", due_to_sigint: bool = False) -> None:
        self.reason, self.due_to_sigint = reason, due_to_sigint


class RunningProcessEvent(Event):
    def __init__(self, event: LaunchEvent) -> None:
        spec = event.spec
        self.action = spec.action
        self.name = event.name
        self.cmd = list(spec.argv)
        self.cwd = spec.folder or None
        self.env = None
        self.pid = event.pid


class ProcessStarted(RunningProcessEvent):
    pass


class ProcessExited(RunningProcessEvent):
    def __init__(self, event: LaunchEvent) -> None:
        super().__init__(event)
        self.returncode = event.returncode


class ProcessIO(RunningProcessEvent):
    def __init__(self, event: LaunchEvent) -> None:
        super().__init__(event)
        self.text = event.text
        self.fd = 1 if event.kind == "stdout" else 2
        self.from_stdin, self.from_stdout, self.from_stderr = False, self.fd == 1, self.fd == 2


class EmitEvent(Action):
    """EmitEvent(event=Shutdown(...)): the one event graphsim's launch files emit."""

    def __init__(self, *, event: Any, condition: Any = None, **_: Any) -> None:
        self.event, self.condition = event, condition


class StateTransition(RunningProcessEvent):
    """launch_ros.events.lifecycle.StateTransition: a LifecycleNode's transition, from its ~/transition_event."""

    def __init__(self, event: LaunchEvent) -> None:
        super().__init__(event)
        msg = event.transition
        self.msg, self.timestamp = msg, msg.timestamp
        self.transition, self.start_state, self.goal_state = msg.transition.label, msg.start_state.label, \
            msg.goal_state.label


class ChangeState(Event):
    """launch_ros.events.lifecycle.ChangeState: ask the matching LifecycleNodes for a transition (launch_ros
    calls each one's ~/change_state, once its service is there)."""

    def __init__(self, *, lifecycle_node_matcher: Callable[[Any], bool], transition_id: int) -> None:
        if transition_id not in _TRANSITION_LABELS:
            raise LaunchFileError(f"ChangeState: given transition_id of '{transition_id}', expected one of "
                                  f"{{{', '.join(map(str, _TRANSITION_LABELS))}}} (lifecycle_msgs.msg.Transition's)")
        self.lifecycle_node_matcher, self.transition_id = lifecycle_node_matcher, transition_id


def matches_action(target_action: Any) -> Callable[[Any], bool]:
    """launch.events.matches_action: a matcher of that very action."""
    return lambda action: action is target_action


class ShutdownAction(EmitEvent):
    """launch.actions.Shutdown(reason=...): EmitEvent(event=Shutdown(reason=...))."""

    def __init__(self, *, reason: Any = "reason not given", condition: Any = None, **_: Any) -> None:
        super().__init__(event=Shutdown(reason=reason), condition=condition)


class LocalSubstitution(Substitution):
    """The text of a local of an event handler's actions: 'event.reason', 'event.returncode'…"""

    def __init__(self, expression: str, description: str | None = None) -> None:
        self.expression = expression


class EnvironmentVariable(Substitution):
    def __init__(self, name: Any, *, default_value: Any = None) -> None:
        self.name, self.default_value = name, default_value


class Node(Action):
    def __init__(self, *, executable: Any, package: Any = None, name: Any = None, namespace: Any = None,
                 parameters: Sequence[Any] | None = None, remappings: Sequence[tuple[Any, Any]] | None = None,
                 arguments: Sequence[Any] | None = None, ros_arguments: Sequence[Any] | None = None,
                 respawn: Any = False, respawn_delay: float | None = None, output: Any = None,
                 exec_name: Any = None, emulate_tty: Any = None, condition: Any = None,
                 env: Mapping[Any, Any] | None = None, additional_env: Mapping[Any, Any] | None = None,
                 on_exit: Any = None, **unknown: Any) -> None:
        if unknown:
            raise LaunchFileError(f"launch_ros.actions.Node: graphsim does not mirror the argument(s) "
                                  f"{', '.join(sorted(unknown))}")
        self.env, self.additional_env, self.on_exit = env, additional_env, on_exit
        self.executable, self.package, self.name, self.namespace = executable, package, name, namespace
        self.parameters = list(parameters or [])
        self.remappings = list(remappings or [])
        self.arguments = list(arguments or [])
        self.ros_arguments = list(ros_arguments or [])
        self.respawn, self.respawn_delay = respawn, respawn_delay or 0.0
        self.condition = condition


class LifecycleNode(Node):
    """launch_ros's LifecycleNode: a Node whose name and namespace must be given (its program makes the managed
    node; transitions come from `ros2 lifecycle set` or its own code)."""

    def __init__(self, *, name: Any, namespace: Any, **kwargs: Any) -> None:
        super().__init__(name=name, namespace=namespace, **kwargs)


class ExecuteProcess(Action):
    """launch's ExecuteProcess: graphsim runs the ros2 commands of it (see executables.ros2_command) and Python
    programs (`python3 prog.py args`, relative to cwd=, else the working directory)."""

    def __init__(self, *, cmd: Sequence[Any], shell: bool = False, name: Any = None, output: Any = None,
                 cwd: Any = None, emulate_tty: Any = None, condition: Any = None,
                 env: Mapping[Any, Any] | None = None, additional_env: Mapping[Any, Any] | None = None,
                 on_exit: Any = None, **unknown: Any) -> None:
        if unknown:
            raise LaunchFileError(f"launch.actions.ExecuteProcess: graphsim does not mirror the argument(s) "
                                  f"{', '.join(sorted(unknown))}")
        self.env, self.additional_env, self.on_exit = env, additional_env, on_exit
        self.cmd, self.shell, self.name, self.condition = list(cmd), shell, name, condition
        self.cwd = cwd


class FindExecutable(Substitution):
    def __init__(self, *, name: Any) -> None:
        self.name = name


class PythonExpression(Substitution):
    """Its text is the value of a Python expression (math's names only, no builtins), as launch's is."""

    def __init__(self, expression: Sequence[Any]) -> None:
        self.expression = list(expression) if isinstance(expression, (list, tuple)) else [expression]


class IfCondition:
    def __init__(self, predicate_expression: Any) -> None:
        self.predicate, self.negate = predicate_expression, False


class UnlessCondition(IfCondition):
    def __init__(self, predicate_expression: Any) -> None:
        super().__init__(predicate_expression)
        self.negate = True


class LaunchConfigurationEquals(IfCondition):
    """True when the launch configuration's value is expected_value (None: when it is not set)."""

    def __init__(self, launch_configuration_name: str, expected_value: Any) -> None:
        super().__init__(None)
        self.name, self.expected = launch_configuration_name, expected_value


class LaunchConfigurationNotEquals(LaunchConfigurationEquals):
    def __init__(self, launch_configuration_name: str, expected_value: Any) -> None:
        super().__init__(launch_configuration_name, expected_value)
        self.negate = True


class EqualsSubstitution(Substitution):
    """'true' when both sides are equal (as numbers, or as true/false, when both read as such), else 'false'."""

    def __init__(self, left: Any, right: Any) -> None:
        self.left, self.right = left, right


class NotEqualsSubstitution(EqualsSubstitution):
    pass


class NotSubstitution(Substitution):
    def __init__(self, value: Any) -> None:
        self.value = value


class AndSubstitution(Substitution):
    def __init__(self, left: Any, right: Any) -> None:
        self.values, self.every = [left, right], True


class OrSubstitution(AndSubstitution):
    def __init__(self, left: Any, right: Any) -> None:
        super().__init__(left, right)
        self.every = False


class AllSubstitution(AndSubstitution):
    def __init__(self, *args: Any) -> None:
        self.values, self.every = list(args), True


class AnySubstitution(AndSubstitution):
    def __init__(self, *args: Any) -> None:
        self.values, self.every = list(args), False


class PushRosNamespace(Action):
    def __init__(self, namespace: Any) -> None:
        self.namespace = namespace


class SetParameter(Action):
    def __init__(self, name: Any, value: Any) -> None:
        self.name, self.value = name, value


_EVENTS: dict[str, Callable[[LaunchEvent], Event]] = {
    "start": ProcessStarted, "exit": ProcessExited, "complete": ProcessExited, "stdout": ProcessIO,
    "stderr": ProcessIO, "shutdown": lambda event: Shutdown(reason=event.reason, due_to_sigint=event.due_to_sigint),
    "state_transition": StateTransition,
}

# What to do instead, for what users reach for most
_HINTS = {
    "launch.substitutions.Command": "a Command runs a process (xacro, say) while the launch is planned, and graphsim "
    "runs none: read the description in the launch file (open(path).read()), or expand the xacro beforehand "
    "(xacro robot.urdf.xacro > robot.urdf)",
}


class ParameterValue:
    """launch_ros's ParameterValue(value, value_type=...): a substituted value read as that type (str: as it is,
    never as YAML), or as YAML when no type is given."""

    def __init__(self, value: Any, *, value_type: Any = None) -> None:
        self.value, self.value_type = value, value_type


class ParameterFile:
    """launch_ros's ParameterFile(path, allow_substs=...): a parameters file, its $(...) substitutions performed
    first when allowed."""

    def __init__(self, param_file: Any, *, allow_substs: Any = False) -> None:
        self.param_file, self.allow_substs = param_file, allow_substs


_MODULES: dict[str, dict[str, Any]] = {
    "launch": {"LaunchDescription": LaunchDescription, "LaunchContext": LaunchContext},
    "launch.actions": {c.__name__: c for c in (DeclareLaunchArgument, IncludeLaunchDescription, TimerAction,
                                               GroupAction, LogInfo, RegisterEventHandler, OpaqueFunction,
                                               ExecuteProcess, EmitEvent, SetLaunchConfiguration,
                                               SetEnvironmentVariable, UnsetEnvironmentVariable,
                                               AppendEnvironmentVariable)}
                      | {"Shutdown": ShutdownAction},
    "launch.substitutions": {c.__name__: c for c in (LaunchConfiguration, TextSubstitution, PathJoinSubstitution,
                                                     ThisLaunchFileDir, FindExecutable, PythonExpression,
                                                     LocalSubstitution, EnvironmentVariable, EqualsSubstitution,
                                                     NotEqualsSubstitution, NotSubstitution, AndSubstitution,
                                                     OrSubstitution, AllSubstitution, AnySubstitution)},
    "launch.conditions": {c.__name__: c for c in (IfCondition, UnlessCondition, LaunchConfigurationEquals,
                                                  LaunchConfigurationNotEquals)},
    "launch.launch_description_sources": {c.__name__: c for c in (PythonLaunchDescriptionSource,
                                                                   AnyLaunchDescriptionSource,
                                                                   FrontendLaunchDescriptionSource)},
    "launch_xml": {},
    "launch_xml.launch_description_sources": {"XMLLaunchDescriptionSource": XMLLaunchDescriptionSource},
    "launch_yaml": {},
    "launch_yaml.launch_description_sources": {"YAMLLaunchDescriptionSource": YAMLLaunchDescriptionSource},
    "launch.event_handlers": {c.__name__: c for c in (OnProcessStart, OnProcessExit, OnExecutionComplete, OnProcessIO,
                                                      OnShutdown)},
    "launch.events": {"Shutdown": Shutdown, "matches_action": matches_action},
    "launch.events.process": {c.__name__: c for c in (ProcessStarted, ProcessExited, ProcessIO)},
    "launch_ros": {},
    "launch_ros.actions": {c.__name__: c for c in (Node, LifecycleNode, PushRosNamespace, SetParameter)},
    "launch_ros.substitutions": {"FindPackageShare": FindPackageShare},
    "launch_ros.event_handlers": {"OnStateTransition": OnStateTransition},
    "launch_ros.events": {},
    "launch_ros.events.lifecycle": {"ChangeState": ChangeState, "StateTransition": StateTransition},
    "launch_ros.parameter_descriptions": {"ParameterValue": ParameterValue, "ParameterFile": ParameterFile},
    "ament_index_python": {},
    "ament_index_python.packages": {},
}


def _module(name: str, names: dict[str, Any]) -> types.ModuleType:
    module = types.ModuleType(name, f"graphsim's mirror of {name} (launch files only)")
    module.__dict__.update(names)
    module.__path__ = []  # a package: its submodules import

    def missing(attr: str) -> Any:
        if attr.startswith("__"):
            raise AttributeError(attr)
        have = ", ".join(sorted(names)) or "nothing of its own"
        hint = _HINTS.get(f"{name}.{attr}", "see graphsim.compat.launchfile")
        raise LaunchFileError(f"{name}.{attr} is not mirrored by graphsim's launch support (it has {have}); {hint}")

    module.__getattr__ = missing  # type: ignore[method-assign]
    return module


# -- evaluation ------------------------------------------------------------------------------------
@dataclass
class _Scope:
    file: str
    configs: dict[str, str]
    namespace: str = ""
    params: list[tuple[str, Any]] = field(default_factory=list)
    locals: dict[str, Any] = field(default_factory=dict)  # an event handler's: {"event": the event}
    # The environment its processes start with: the launch's own, as SetEnvironmentVariable and its kin leave it.
    env: dict[str, str] = field(default_factory=lambda: dict(os.environ))

    def child(self, file: str | None = None) -> _Scope:
        return _Scope(file or self.file, dict(self.configs), self.namespace, list(self.params), dict(self.locals),
                      dict(self.env))


class _Planner:
    def __init__(self, packages: Mapping[str, str]) -> None:
        self.packages = dict(packages)
        self.top: list[Any] = []  # what the launch starts: ProcessSpecs and callables, with their delays
        self.reactions: list[tuple[EventHandler, _Scope]] = []  # every registered handler, in order
        self.depth = 0
        self.lifecycle: list[tuple[LifecycleNode, str, ProcessSpec]] = []  # each LifecycleNode: its node's fqn
        self._launch_node: Any = None  # launch_ros's own node (made at the first lifecycle event it needs)
        self.change_state_clients: dict[str, Any] = {}  # a LifecycleNode's fqn -> the launch's client of it

    def text(self, value: Any, scope: _Scope) -> str:
        if value is None:
            return ""
        if isinstance(value, str):
            return value
        if isinstance(value, (int, float, bool)):
            return str(value)
        if isinstance(value, TextSubstitution):
            return value.text
        if isinstance(value, LaunchConfiguration):
            key = self.text(value.variable_name, scope)
            if key in scope.configs:
                return scope.configs[key]
            if value.default is not None:
                return self.text(value.default, scope)
            raise LaunchFileError(f"{scope.file}: launch configuration {key!r} is not set; declare it "
                                  f"(DeclareLaunchArgument) or pass {key}:=VALUE")
        if isinstance(value, PathJoinSubstitution):
            return os.path.join(*(self.text(v, scope) for v in value.substitutions))
        if isinstance(value, ThisLaunchFileDir):
            return os.path.dirname(scope.file)
        if isinstance(value, FindPackageShare):
            return self.package_dir(self.text(value.package, scope), scope)
        if isinstance(value, FindExecutable):
            return self.text(value.name, scope)
        if isinstance(value, PythonExpression):
            expression = "".join(self.text(v, scope) for v in value.expression)
            if "__" in expression:  # no way out of the names given: no dunders, no builtins
                raise LaunchFileError(f"{scope.file}: PythonExpression {expression!r}: graphsim evaluates "
                                      "expressions of launch values and math's names, without '__' names")
            try:  # launch evaluates it with math's names
                return str(eval(expression, {"__builtins__": {}}, dict(vars(math))))
            except Exception as exc:
                raise LaunchFileError(f"{scope.file}: PythonExpression {expression!r} failed: "
                                      f"{type(exc).__name__}: {exc}") from None
        if isinstance(value, LocalSubstitution):
            return self.local(value.expression, scope)
        if isinstance(value, EqualsSubstitution):
            same = self.equal(value.left, value.right, scope)
            return str(same != isinstance(value, NotEqualsSubstitution)).lower()
        if isinstance(value, NotSubstitution):
            return str(not self.truth(value.value, scope)).lower()
        if isinstance(value, AndSubstitution):
            truths = [self.truth(v, scope) for v in value.values]
            return str(all(truths) if value.every else any(truths)).lower()
        if isinstance(value, EnvironmentVariable):
            name = self.text(value.name, scope)
            found = scope.env.get(name)
            if found is None:
                if value.default_value is None:
                    raise LaunchFileError(f"{scope.file}: environment variable {name!r} does not exist; set it, or "
                                          "give EnvironmentVariable a default_value")
                return self.text(value.default_value, scope)
            return found
        if isinstance(value, (list, tuple)):
            return "".join(self.text(v, scope) for v in value)
        raise LaunchFileError(f"{scope.file}: {type(value).__name__} is not a substitution graphsim mirrors")

    def local(self, expression: str, scope: _Scope) -> str:
        """LocalSubstitution: a local of an event handler's actions, and attributes of it ('event.reason')."""
        name, *attributes = expression.split(".")
        if name not in scope.locals:
            where = "of this event handler's actions" if scope.locals else "outside an event handler's actions"
            raise LaunchFileError(f"{scope.file}: LocalSubstitution({expression!r}): there is no local {name!r} "
                                  f"{where} (an event handler's actions have 'event')")
        value = scope.locals[name]
        for attribute in attributes:
            if attribute.startswith("_") or not hasattr(value, attribute):
                raise LaunchFileError(f"{scope.file}: LocalSubstitution({expression!r}): "
                                      f"{type(value).__name__} has no attribute {attribute!r}")
            value = getattr(value, attribute)
        return str(value)

    def on_event(self, event: LaunchEvent) -> list[Any]:
        """What the registered handlers answer to a launch event, in the order they were registered: the
        steps of their actions (a handler's function is called with the event)."""
        steps: list[Any] = []
        for handler, scope in list(self.reactions):  # a handler may register more: they see later events
            then = handler.then.get(event.kind)
            if then is None or not self._targets(handler, event):
                continue
            launch_event = _EVENTS[event.kind](event)
            if isinstance(handler, OnStateTransition) and not self._transition_matches(handler, launch_event, scope):
                continue
            inner = scope.child()
            inner.locals["event"] = launch_event
            if callable(then) and not isinstance(then, Action):
                kind = type(handler).__name__
                try:
                    then = then(launch_event) if isinstance(handler, OnProcessIO) else then(
                        launch_event, LaunchContext(self, inner))
                except LaunchFileError:
                    raise
                except Exception as exc:
                    raise LaunchFileError(f"{scope.file}: the {kind} handler's function raised "
                                          f"{type(exc).__name__}: {exc}") from exc
            actions = [] if then is None else list(then) if isinstance(then, (list, tuple)) else [then]
            steps += self.visit(actions, inner, 0.0)
        return steps

    def _transition_matches(self, handler: OnStateTransition, event: Any, scope: _Scope) -> bool:
        if handler.matcher is not None:
            return bool(handler.matcher(event))
        return all(want is None or self.text(want, scope) == got for want, got in (
            (handler.transition, event.transition), (handler.start_state, event.start_state),
            (handler.goal_state, event.goal_state)))

    @staticmethod
    def _targets(handler: EventHandler, event: LaunchEvent) -> bool:
        target = handler.target
        if event.spec is None or target is None:
            return True
        if isinstance(target, Action):
            return event.spec.action is target
        return bool(target(event.spec.action))  # launch also takes a predicate of the action

    def holds_text(self, value: Any, scope: _Scope) -> bool:
        return value is True or self.text(value, scope).strip().lower() in ("true", "1")

    def substituted_file(self, path: str, scope: _Scope) -> str:
        """A copy of a parameters file with its $(...) substitutions performed (as launch_ros writes one)."""
        import tempfile

        from graphsim.compat.launch_frontend import FrontendError, parse_substitutions

        with open(path, encoding="utf-8") as f:
            text = f.read()
        try:
            parts = parse_substitutions(text, sys.modules[__name__], path)
        except FrontendError as exc:
            raise LaunchFileError(str(exc)) from None
        fd, out = tempfile.mkstemp(prefix="launch_params_", suffix=".yaml")
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(self.text(parts, scope))
        return out

    def holds(self, condition: Any, scope: _Scope) -> bool:
        """An action's condition (IfCondition, UnlessCondition, LaunchConfiguration[Not]Equals): launch's rule,
        true/false or 1/0."""
        if condition is None:
            return True
        if isinstance(condition, LaunchConfigurationEquals):
            value = scope.configs.get(self.text(condition.name, scope))
            expected = None if condition.expected is None else self.text(condition.expected, scope)
            return (value == expected) != condition.negate
        if not isinstance(condition, IfCondition):
            raise LaunchFileError(f"{scope.file}: condition {type(condition).__name__} is not mirrored (graphsim "
                                  "has IfCondition, UnlessCondition, LaunchConfigurationEquals and "
                                  "LaunchConfigurationNotEquals)")
        return self.truth(condition.predicate, scope) != condition.negate

    def truth(self, value: Any, scope: _Scope) -> bool:
        """A value read as launch reads a condition: true/false or 1/0, any case."""
        word = self.text(value, scope).strip().lower()
        if word not in ("true", "false", "1", "0"):
            raise LaunchFileError(f"{scope.file}: a condition's expression must be true, false, 1 or 0, got "
                                  f"{word!r}")
        return word in ("true", "1")

    def equal(self, left: Any, right: Any, scope: _Scope) -> bool:
        a, b = self.text(left, scope), self.text(right, scope)
        words = {"true": True, "false": False}
        if a.lower() in words and b.lower() in words:
            return words[a.lower()] == words[b.lower()]
        try:
            return float(a) == float(b)
        except ValueError:
            return a == b

    def package_dir(self, package: str, scope: _Scope) -> str:
        if package in self.packages:
            return self.packages[package]
        here = os.path.dirname(scope.file)
        for folder in (here, os.path.dirname(here), os.path.dirname(os.path.dirname(here))):
            if os.path.basename(folder) == package:
                return folder
            for inner in (os.path.join(folder, package), os.path.join(folder, "src", package)):  # a workspace's src/
                if os.path.isdir(inner):
                    return inner
        raise LaunchFileError(f"{scope.file}: package {package!r} not found beside the launch file; pass "
                              f"--package {package}=DIR")

    def program(self, package: str, executable: str, scope: _Scope) -> tuple[str, Any, str]:
        """(the file it runs, its code, the folder for its imports): the package's own program, or, for a
        standard package that is not beside the launch file, the one graphsim ships (compat.executables)."""
        try:
            folder = self.package_dir(package, scope)
        except LaunchFileError:
            from graphsim.compat.executables import builtin_program, builtin_programs

            builtin = builtin_program(package, executable)
            if builtin is None:
                raise LaunchFileError(
                    f"{scope.file}: package {package!r} not found beside the launch file; pass --package "
                    f"{package}=DIR (graphsim ships these standard programs: {', '.join(builtin_programs())})"
                ) from None
            return str(builtin), compile_program(str(builtin))[0], str(builtin.parent)
        setup = os.path.join(folder, "setup.py")
        if os.path.isfile(setup):
            with open(setup, encoding="utf-8", errors="replace") as f:
                text = f.read()
            for name, module, func in re.findall(r"['\"]\s*([\w.-]+)\s*=\s*([\w.]+)\s*:\s*(\w+)\s*['\"]", text):
                if name == executable:
                    path = os.path.join(folder, *module.split(".")) + ".py"
                    if not os.path.isfile(path):
                        raise LaunchFileError(f"{setup}: console script {name} names {module}, but {path} "
                                              "does not exist")
                    stub = (f"import sys\nsys.path.insert(0, {folder!r})\nfrom {module} import {func} as _main\n"
                            "sys.exit(_main())\n")
                    return path, compile(stub, path, "exec"), folder
        for candidate in (os.path.join(folder, package, executable + ".py"), os.path.join(folder, executable),
                          os.path.join(folder, executable + ".py"), os.path.join(folder, "scripts", executable),
                          os.path.join(folder, "scripts", executable + ".py")):
            if os.path.isfile(candidate):
                return candidate, compile_program(candidate)[0], os.path.dirname(candidate)
        raise LaunchFileError(f"{scope.file}: no program {executable!r} in package {package!r} (looked in {folder}: "
                              "setup.py console_scripts, {package}/{executable}.py, {executable}.py, scripts/)"
                              .replace("{package}", package).replace("{executable}", executable))

    def evaluate(self, path: str, configs: dict[str, str], scope: _Scope | None = None) -> list[Any]:
        self.depth += 1
        if self.depth > 20:
            raise LaunchFileError(f"{path}: launch files include each other more than 20 deep (a cycle?)")
        path = os.path.abspath(path)
        if not os.path.isfile(path):
            raise LaunchFileError(f"launch file {path} not found")
        if path.endswith((".xml", ".yaml", ".yml")):
            description = self.read_frontend(path)
        else:
            description = self.run_python(path)
        inner = scope.child(path) if scope is not None else _Scope(path, dict(configs))
        inner.configs.update(configs)
        out = self.visit(description.entities, inner, 0.0)
        self.depth -= 1
        return out

    @staticmethod
    def read_frontend(path: str) -> LaunchDescription:
        """An XML or YAML launch file's description: read as data, nothing in it runs."""
        try:
            return LaunchDescription(build_actions(read_entities(path), sys.modules[__name__]))
        except FrontendError as exc:
            raise LaunchFileError(str(exc)) from None

    def run_python(self, path: str) -> LaunchDescription:
        """A Python launch file's description: generate_launch_description(), the mirror's modules in place."""
        with open(path, "rb") as f:
            code = compile(f.read(), path, "exec")
        saved = {name: sys.modules.get(name) for name in _MODULES}
        made = {name: _module(name, names) for name, names in _MODULES.items()}
        for name, module in made.items():  # `import launch_ros.actions` then launch_ros.actions.Node
            parent, _, child = name.rpartition(".")
            if parent:
                setattr(made[parent], child, module)
        sys.modules.update(made)
        sys.modules["ament_index_python.packages"].get_package_share_directory = (  # type: ignore[attr-defined]
            lambda package: self.package_dir(package, _Scope(path, {})))
        g: dict[str, Any] = {"__name__": "__launch__", "__file__": path}
        from graphsim.compat import mirror

        try:
            with mirror():  # its imports of interface packages (lifecycle_msgs.msg, ...) are graphsim's
                exec(code, g)
                make = g.get("generate_launch_description")
                if not callable(make):
                    raise LaunchFileError(f"{path} defines no generate_launch_description()")
                description = make()
        except ModuleNotFoundError as exc:
            raise LaunchFileError(f"{path} imports {exc.name!r}, which graphsim does not have: it mirrors launch, "
                                  "launch_ros, ament_index_python and the interface packages (std_msgs, "
                                  "lifecycle_msgs, ...); see graphsim.compat.launchfile") from None
        except LaunchFileError:
            raise
        except Exception as exc:  # the launch file's own mistake: one line naming it
            raise LaunchFileError(f"{path}: generate_launch_description() raised {type(exc).__name__}: {exc}") from exc
        finally:
            for name, previous in saved.items():
                if previous is None:
                    sys.modules.pop(name, None)
                else:
                    sys.modules[name] = previous
        if not isinstance(description, LaunchDescription):
            raise LaunchFileError(f"{path}: generate_launch_description() returned {type(description).__name__}, "
                                  "not a LaunchDescription")
        return description

    def visit(self, actions: Iterable[Any], scope: _Scope, delay: float) -> list[Any]:
        """The actions' processes and log lines (ProcessSpecs and callables), each with its delay."""
        out: list[Any] = []
        for action in actions:
            if not self.holds(getattr(action, "condition", None), scope):
                continue
            if isinstance(action, DeclareLaunchArgument):
                if action.name not in scope.configs:
                    if action.default_value is None:
                        raise LaunchFileError(f"{scope.file}: launch argument {action.name!r} is required; pass "
                                              f"{action.name}:=VALUE")
                    scope.configs[action.name] = self.text(action.default_value, scope)
                if action.choices and scope.configs[action.name] not in action.choices:
                    raise LaunchFileError(f"{scope.file}: launch argument {action.name}:={scope.configs[action.name]} "
                                          f"is not one of {', '.join(action.choices)}")
            elif isinstance(action, (Node, ExecuteProcess)):
                out.append(self.node(action, scope, delay) if isinstance(action, Node)
                           else self.process(action, scope, delay))
                if action.on_exit is not None:  # launch's on_exit=: an OnProcessExit handler of this process
                    self.reactions.append((OnProcessExit(target_action=action, on_exit=action.on_exit),
                                           scope.child()))
            elif isinstance(action, TimerAction):
                out += self.visit(action.actions, scope, delay + float(self.text(action.period, scope)))
            elif isinstance(action, GroupAction):
                inner = scope.child() if action.scoped else scope
                for key, value in action.launch_configurations.items():
                    inner.configs[self.text(key, scope)] = self.text(value, scope)
                out += self.visit(action.actions, inner, delay)
            elif isinstance(action, PushRosNamespace):
                ns = self.text(action.namespace, scope).strip("/")
                scope.namespace = ("/" + ns) if not scope.namespace else f"{scope.namespace}/{ns}"
            elif isinstance(action, SetLaunchConfiguration):
                scope.configs[self.text(action.name, scope)] = self.text(action.value, scope)
            elif isinstance(action, SetEnvironmentVariable):
                scope.env[self.text(action.name, scope)] = self.text(action.value, scope)
            elif isinstance(action, UnsetEnvironmentVariable):
                scope.env.pop(self.text(action.name, scope), None)
            elif isinstance(action, AppendEnvironmentVariable):
                name, value = self.text(action.name, scope), self.text(action.value, scope)
                old = scope.env.get(name)
                separator = self.text(action.separator, scope)
                scope.env[name] = value if not old else (
                    f"{value}{separator}{old}" if self.truth(action.prepend, scope) else f"{old}{separator}{value}")
            elif isinstance(action, SetParameter):
                scope.params.append((self.text(action.name, scope), action.value))
            elif isinstance(action, IncludeLaunchDescription):
                source = action.source
                if not isinstance(source, PythonLaunchDescriptionSource):
                    raise LaunchFileError(f"{scope.file}: IncludeLaunchDescription of {type(source).__name__}; "
                                          "graphsim includes launch files by path (PythonLaunchDescriptionSource, "
                                          "AnyLaunchDescriptionSource, XML... and YAMLLaunchDescriptionSource)")
                target = self.text(source.launch_file_path, scope)
                if not os.path.isabs(target):
                    target = os.path.join(os.path.dirname(scope.file), target)
                args = {self.text(k, scope): self.text(v, scope) for k, v in action.launch_arguments}
                for item in self.evaluate(target, args, scope):
                    out.append(_delayed(item, delay))
            elif isinstance(action, LogInfo):
                text = self.text(action.msg, scope)
                out.append(_LogStep(text, delay))
            elif isinstance(action, OpaqueFunction):
                more = action.function(LaunchContext(self, scope), *action.args, **action.kwargs)
                if more is not None and not isinstance(more, (list, tuple)):
                    raise LaunchFileError(f"{scope.file}: an OpaqueFunction's function must return a list of "
                                          f"actions (or None), got {type(more).__name__}")
                out += self.visit(more or [], scope, delay)
            elif isinstance(action, RegisterEventHandler):
                handler = action.handler
                if not isinstance(handler, EventHandler):
                    raise LaunchFileError(f"{scope.file}: event handler {type(handler).__name__} is not mirrored "
                                          "(graphsim has OnProcessStart, OnProcessExit, OnExecutionComplete, "
                                          "OnProcessIO and OnShutdown)")
                if isinstance(handler.target, Action) and not isinstance(handler.target, (Node, ExecuteProcess)):
                    raise LaunchFileError(f"{scope.file}: {type(handler).__name__}'s target_action is a "
                                          f"{type(handler.target).__name__}; graphsim's event handlers watch "
                                          "processes (a Node or an ExecuteProcess)")
                self.reactions.append((handler, scope.child()))
            elif isinstance(action, EmitEvent):
                if isinstance(action.event, ChangeState):
                    out.append(_ChangeStateStep(self, action.event, delay))
                    continue
                if not isinstance(action.event, Shutdown):
                    raise LaunchFileError(f"{scope.file}: EmitEvent of {type(action.event).__name__}: graphsim's "
                                          "launch files emit launch.events.Shutdown and launch_ros's ChangeState")
                out.append(LaunchShutdown(self.text(action.event.reason, scope), delay))
            else:
                raise LaunchFileError(f"{scope.file}: unknown launch action {type(action).__module__}."
                                      f"{type(action).__name__}; graphsim mirrors LaunchDescription's common actions "
                                      "(see graphsim.compat.launchfile)")
        return out

    def process(self, action: ExecuteProcess, scope: _Scope, delay: float) -> ProcessSpec:
        """An ExecuteProcess of a ros2 command: the program graphsim has for it (as a shell would split it)."""
        from graphsim.compat.executables import ros2_command, ros2_verbs

        parts = [self.text(part, scope) for part in action.cmd]
        words = shlex.split(" ".join(parts)) if action.shell else parts
        found = ros2_command(words) or self.python_program(words, action, scope)
        if found is None:
            raise LaunchFileError(f"{scope.file}: ExecuteProcess {' '.join(words)!r}: graphsim runs the ros2 commands "
                                  f"{ros2_verbs()} (ros2 run of its standard programs) and Python programs (python3 "
                                  "prog.py ...); it runs no other process")
        path, args = found
        name = self.text(action.name, scope) if action.name is not None else (
            path.name if path.suffix == ".py" and words[0] != "ros2" else " ".join(words[:3]))
        exec_name = self.text(action.name, scope) if action.name is not None else os.path.basename(words[0])
        return ProcessSpec(" ".join(words), str(path), [str(path), *args], compile_program(str(path))[0], name,
                           delay=delay, folder=str(path.parent), action=action, exec_name=exec_name,
                           env=self.environment(action, scope))

    def environment(self, action: Node | ExecuteProcess, scope: _Scope) -> dict[str, str]:
        """A process's environment, as launch gives it: env= replaces the launch's, additional_env= adds to it."""
        env = dict(scope.env) if action.env is None else {self.text(k, scope): self.text(v, scope)
                                                          for k, v in action.env.items()}
        env.update({self.text(k, scope): self.text(v, scope) for k, v in (action.additional_env or {}).items()})
        return env

    def python_program(self, words: list[str], action: ExecuteProcess, scope: _Scope) -> tuple[Any, list[str]] | None:
        """`python3 prog.py args` (python, or a path ending in python3): the program and its arguments."""
        from pathlib import Path

        if len(words) < 2 or not re.fullmatch(r"python(3(\.\d+)?)?", os.path.basename(words[0])) \
                or not words[1].endswith(".py"):
            return None
        cwd = self.text(action.cwd, scope) if action.cwd is not None else os.getcwd()
        path = Path(words[1]) if os.path.isabs(words[1]) else Path(cwd) / words[1]
        if not path.is_file():
            raise LaunchFileError(f"{scope.file}: ExecuteProcess {' '.join(words)!r}: {path} not found")
        return path, words[2:]

    def node(self, action: Node, scope: _Scope, delay: float) -> ProcessSpec:
        package = self.text(action.package, scope)
        executable = self.text(action.executable, scope)
        path, code, folder = self.program(package, executable, scope)
        argv = [path, *(self.text(a, scope) for a in action.arguments), "--ros-args"]
        name = self.text(action.name, scope) if action.name is not None else ""
        if name:
            argv += ["-r", f"__node:={name}"]
        ns = self.text(action.namespace, scope) if action.namespace is not None else ""
        full_ns = ns if ns.startswith("/") else "/".join(x for x in (scope.namespace, ns.strip("/")) if x)
        if full_ns:
            argv += ["-r", f"__ns:={'/' + full_ns.lstrip('/')}"]
        for key, value in _flatten(dict(scope.params), scope, self):  # SetParameter's, typed as the node's own
            argv += ["-p", f"{key}:={_yaml(value)}"]
        for entry in action.parameters:
            if isinstance(entry, Mapping):
                for key, value in _flatten(entry, scope, self):
                    argv += ["-p", f"{key}:={_yaml(value)}"]
            else:
                substituted = isinstance(entry, ParameterFile) and self.holds_text(entry.allow_substs, scope)
                file = self.text(entry.param_file if isinstance(entry, ParameterFile) else entry, scope)
                if not os.path.isabs(file):
                    file = os.path.join(os.path.dirname(scope.file), file)
                if not os.path.isfile(file):
                    raise LaunchFileError(f"{scope.file}: parameter file {file} not found")
                argv += ["--params-file", self.substituted_file(file, scope) if substituted else file]
        for src, dst in action.remappings:
            argv += ["-r", f"{self.text(src, scope)}:={self.text(dst, scope)}"]
        argv += [self.text(a, scope) for a in action.ros_arguments]
        respawn = self.text(action.respawn, scope).lower() in ("true", "1", "yes")
        respawn_delay = float(self.text(action.respawn_delay, scope) or 0.0)
        label = name or executable
        spec = ProcessSpec(f"{package}/{executable}", path, argv, code, label, delay=delay, respawn=respawn,
                           respawn_delay=respawn_delay, folder=folder, action=action,
                           exec_name=executable, env=self.environment(action, scope))
        if isinstance(action, LifecycleNode):  # launch_ros follows its transitions and asks for them
            self.lifecycle.append((action, f"{'/' + full_ns.lstrip('/') if full_ns else ''}/{name}", spec))
        return spec

    # -- launch_ros's lifecycle side: one node of the launch's own, as launch_ros has -------------------------
    def launch_node(self, world: Any) -> Any:
        if self._launch_node is None:
            self._launch_node = world.create_node("launch_ros_1000")  # launch_ros_<pid>: the launch is 1000
        return self._launch_node

    def watch(self, world: Any, tell: Callable[[LaunchEvent], None]) -> None:
        """Each LifecycleNode's ~/transition_event, told to the handlers as a state_transition event."""
        from graphsim.msgs.lifecycle_msgs import TransitionEvent

        for _, fqn, spec in self.lifecycle:
            def heard(msg: Any, spec: ProcessSpec = spec) -> None:
                tell(LaunchEvent("state_transition", spec, transition=msg))

            self.launch_node(world).create_subscription(TransitionEvent, f"{fqn}/transition_event", heard, 10)


def _flatten(values: Mapping[Any, Any], scope: _Scope, planner: _Planner, prefix: str = "") -> list[tuple[str, Any]]:
    out: list[tuple[str, Any]] = []
    for key, value in values.items():
        name = prefix + planner.text(key, scope)
        if isinstance(value, Mapping):
            out += _flatten(value, scope, planner, name + ".")
        elif isinstance(value, ParameterValue):
            out.append((name, _typed(value, scope, planner)))
        elif isinstance(value, (list, tuple)) and not any(isinstance(v, Substitution) for v in value):
            out.append((name, _array(value)))
        elif isinstance(value, (Substitution, list, tuple)):
            # launch_ros reads a substituted value (a list with a substitution in it: the items joined) as YAML
            # text, as rcl reads -p name:=value
            out.append((name, _Raw(planner.text(value, scope))))
        else:
            out.append((name, value))
    return out


def _typed(value: ParameterValue, scope: _Scope, planner: _Planner) -> Any:
    """A ParameterValue's value, of its value_type."""
    import typing

    raw = value.value
    if not isinstance(raw, (Substitution, list, tuple)):
        return raw if value.value_type is None else value.value_type(raw)
    text = planner.text(raw, scope)
    kind = value.value_type
    if kind is None:
        return _Raw(text)
    if kind is str:
        return text  # passed quoted: never read as YAML (a URDF stays one string)
    import yaml

    try:
        parsed = yaml.safe_load(text)
        if typing.get_origin(kind) is list:
            (item,) = typing.get_args(kind) or (str,)
            return [item(v) for v in parsed]
        return kind(parsed)
    except (yaml.YAMLError, TypeError, ValueError):
        raise LaunchFileError(f"{scope.file}: ParameterValue {text!r} is not a {getattr(kind, '__name__', kind)}") \
            from None


def _array(values: Sequence[Any]) -> list[Any]:
    """A list parameter as launch_ros types it: floats if any item is one (ints with them), else ints, bools, or
    strings (also when the kinds are mixed)."""
    kinds = {bool if isinstance(v, bool) else float if isinstance(v, float) else int if isinstance(v, int) else str
             for v in values}
    if kinds <= {int, float} and kinds:
        return [float(v) for v in values] if float in kinds else [int(v) for v in values]
    if kinds == {bool}:
        return [bool(v) for v in values]
    return [str(v) for v in values]


class _Raw(str):
    """A substituted parameter value: passed on as written (rcl reads it as YAML)."""


def _yaml(value: Any) -> str:
    if isinstance(value, _Raw):
        return str(value)
    import yaml

    text: str = yaml.safe_dump(value, default_flow_style=True, width=10_000).strip()
    return text[:-4].strip() if text.endswith("\n...") or text.endswith(" ...") else text.removesuffix("...").strip()


class _ChangeStateStep:
    """EmitEvent(ChangeState(...)): each matching LifecycleNode asked for the transition through its
    ~/change_state, once the service is there (launch_ros waits for it a second at a time), from a thread of
    the launch's own; a refused transition is logged, as launch_ros logs it."""

    def __init__(self, planner: _Planner, event: ChangeState, delay: float) -> None:
        self.planner, self.event, self.delay = planner, event, delay

    def __call__(self, world: Any) -> None:
        from graphsim.logs import LoggingSeverity
        from graphsim.msgs.lifecycle_msgs import ChangeState as ChangeStateSrv

        transition_id = self.event.transition_id
        for action, fqn, _ in self.planner.lifecycle:
            if not self.event.lifecycle_node_matcher(action):
                continue
            clients = self.planner.change_state_clients
            if fqn not in clients:  # one per LifecycleNode, as launch_ros has
                clients[fqn] = self.planner.launch_node(world).create_client(ChangeStateSrv, f"{fqn}/change_state")
            client = clients[fqn]

            def ask(client: Any = client, fqn: str = fqn) -> None:
                while not client.wait_for_service(timeout_sec=1.0):
                    pass
                request = ChangeStateSrv.Request()
                request.transition.id = transition_id
                if not client.call(request).success:
                    world.log(LoggingSeverity.ERROR, "launch_ros.actions.lifecycle_node",
                              f"Failed to make transition '{_TRANSITION_LABELS[transition_id]}' "
                              f"for LifecycleNode '{fqn.rsplit('/', 1)[-1]}'")

            world.kernel.spawn(f"launch_ros change_state {fqn}", ask)


# launch_ros's ChangeState.valid_transitions: lifecycle_msgs' Transition ids and their constants' names
_TRANSITION_LABELS = {i: f"TRANSITION_{name}" for i, name in enumerate((
    "CREATE", "CONFIGURE", "CLEANUP", "ACTIVATE", "DEACTIVATE", "UNCONFIGURED_SHUTDOWN", "INACTIVE_SHUTDOWN",
    "ACTIVE_SHUTDOWN", "DESTROY"))}


@dataclass
class _LogStep:
    text: str
    delay: float

    def __call__(self, world: Any) -> None:
        from graphsim.logs import LoggingSeverity

        world.log(LoggingSeverity.INFO, "launch.user", self.text)  # launch's logger for LogInfo


def _delayed(item: Any, delay: float) -> Any:
    item.delay += delay
    return item


def ros2_run_package(words: Sequence[str], cwd: str) -> ProcessSpec | None:
    """`ros2 run PACKAGE EXECUTABLE ARGS` of a package of one's own, found as a launch file's Node finds it from
    the working directory (a folder PACKAGE there, or in its src/; its setup.py's console_scripts); None if
    `words` is another command, or names a standard program."""
    from graphsim.compat.executables import builtin_program

    if len(words) < 4 or os.path.basename(words[0]) != "ros2" or words[1] != "run" \
            or builtin_program(words[2], words[3]) is not None:
        return None
    package, executable = words[2], words[3]
    try:
        path, code, folder = _Planner({}).program(package, executable, _Scope(os.path.join(cwd, "ros2 run"), {}))
    except LaunchFileError as exc:
        raise LaunchFileError(f"ros2 run: {str(exc).split(': ', 1)[1]}") from None
    return ProcessSpec(shlex.join(words), path, [path, *words[4:]], code, executable, folder=folder,
                       exec_name=executable)


def ros2_launch(words: Sequence[str], packages: Mapping[str, str] | None = None) -> list[str] | None:
    """`ros2 launch PACKAGE FILE [name:=value ...]` (or `ros2 launch PATH ...`) as [the launch file's path, its
    arguments]; None if `words` is not that command. The package is a --package folder, a folder of that name
    in the working directory (or its src/), or a standard package graphsim ships a launch file for
    (turtlesim's multisim.launch.py)."""
    if len(words) == 1 and " " in words[0]:
        words = shlex.split(words[0])
    if len(words) < 2 or os.path.basename(words[0]) != "ros2" or words[1] != "launch":
        return None
    if len(words) >= 3 and os.path.isfile(words[2]):  # ros2launch's single-file mode: a path, no package
        return [os.path.abspath(words[2]), *words[3:]]
    if len(words) < 4:
        raise LaunchFileError("ros2 launch needs a package and a launch file, or a launch file's path: "
                              "ros2 launch PACKAGE FILE [name:=value], ros2 launch PATH [name:=value]")
    package, file, rest = words[2], words[3], list(words[4:])
    from graphsim.compat.executables import HERE

    folders = [d for d in ((packages or {}).get(package), os.path.join(os.getcwd(), package),
                           os.path.join(os.getcwd(), "src", package), str(HERE / package)) if d]
    for folder in folders:
        for candidate in (os.path.join(folder, "launch", file), os.path.join(folder, file)):
            if os.path.isfile(candidate):
                return [candidate, *rest]
    raise LaunchFileError(f"ros2 launch: no launch file {file!r} in package {package!r} (looked in "
                          f"{', '.join(folders)}); pass --package {package}=DIR")


def plan_launch_file(path: str, arguments: Sequence[str] = (), *,
                     packages: Mapping[str, str] | None = None) -> list[Any]:
    """The processes (and log steps) a launch file describes, given `name:=value` arguments."""
    return _plan(path, arguments, packages)[1]


def _plan(path: str, arguments: Sequence[str], packages: Mapping[str, str] | None) -> tuple[_Planner, list[Any]]:
    configs: dict[str, str] = {}
    for arg in arguments:
        name, sep, value = arg.partition(":=")
        if not sep or not name:
            raise LaunchFileError(f"launch argument {arg!r} must be name:=value")
        configs[name] = value
    planner = _Planner(packages or {})
    return planner, planner.evaluate(path, configs)


def launch_file(path: str, arguments: Sequence[str] = (), *, packages: Mapping[str, str] | None = None,
                **options: Any) -> LaunchResult:
    """Run a Python launch file in simulated time (options as graphsim.compat.launcher.launch's)."""
    planner, steps = _plan(path, arguments, packages)
    specs = [s for s in steps if isinstance(s, ProcessSpec)]
    if not specs:
        raise LaunchFileError(f"{path} launches no Node; graphsim runs launch files that start rclpy programs")
    others = [s for s in steps if not isinstance(s, ProcessSpec)]  # log lines, shutdowns, each at its delay
    result = launch_processes(specs, steps=others, on_event=planner.on_event,
                              watch=planner.watch if planner.lifecycle else None, **options)
    result.launch_file = {"path": os.path.abspath(path), "sha256": compile_program(path)[1],
                          "arguments": list(arguments), "packages": dict(packages or {})}
    return result
