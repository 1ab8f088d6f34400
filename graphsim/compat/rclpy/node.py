"""rclpy.node.Node: subclass it as in rclpy; it lives in the program's simulated World."""

from __future__ import annotations

from typing import Any

from graphsim.compat.program import Context, current_context
from graphsim.compat.rclpy.clock import ROSClock
from graphsim.compat.rosargs import parse_ros_args
from graphsim.errors import GraphsimError
from graphsim.kernel_errors import InvalidArgumentTypeError
from graphsim.logs import Logger, LoggingSeverity
from graphsim.node import Node as _CoreNode
from graphsim.transport.entity import EntityHandle
from graphsim.transport.parameters import PARAM_REL_TOL

_LEVELS = {"debug": LoggingSeverity.DEBUG, "info": LoggingSeverity.INFO, "warn": LoggingSeverity.WARN,
           "warning": LoggingSeverity.WARN, "error": LoggingSeverity.ERROR, "fatal": LoggingSeverity.FATAL}


class Node(_CoreNode):
    PARAM_REL_TOL = PARAM_REL_TOL  # rclpy's tolerance for a double parameter on a range's end or step

    def __init__(
        self,
        node_name: str,
        *,
        context: Context | None = None,
        cli_args: list[str] | None = None,
        namespace: str | None = None,
        use_global_arguments: bool = True,
        enable_rosout: bool = True,
        start_parameter_services: bool = True,
        parameter_overrides: list[Any] | None = None,
        allow_undeclared_parameters: bool = False,
        automatically_declare_parameters_from_overrides: bool = False,
        enable_logger_service: bool = False,
    ) -> None:
        ctx = context or current_context()
        if not ctx.ok():
            from graphsim.compat.rclpy.exceptions import NotInitializedException

            raise NotInitializedException(f"cannot create node {node_name!r}: rclpy.init() was not called (or the "
                                          "context was shut down); call rclpy.init() first")
        args = ctx.ros_args if use_global_arguments else parse_ros_args([])[0]
        local = parse_ros_args(["--ros-args", *cli_args])[0] if cli_args else None
        name = (local.node_name if local and local.node_name else None) or args.node_name or node_name
        ns = (local.namespace if local and local.namespace else None) or args.namespace or namespace or ""
        remaps = [*(local.remaps_for(name) if local else []), *args.remaps_for(name)]
        super().__init__(ctx.world, name, ns, on_exception="raise", remappings=remaps, domain_id=ctx._domain_id)
        # rclpy's node clock is a ROSClock (jump callbacks, sleeps that end at shutdown); it reads simulated
        # time, and follows /clock only if a TimeSource the program makes is attached to it (D3).
        self._clock = ROSClock(_kernel=ctx.world.kernel)
        self._context = ctx
        self._last_executor: Any = None  # the executor it was last removed from (see the executor property)
        ctx.world._register_node(self, allow_duplicate=True)
        ctx.nodes.append(self)
        level = args.log_levels.get(name) or args.log_level
        if local is not None:
            level = local.log_levels.get(name) or local.log_level or level
        program = ctx.program
        self._logger = Logger(self._logger.name, program.log_sink if program else ctx.world,
                              program.log_levels if program else None)
        if level:
            if level.lower() not in _LEVELS:
                raise GraphsimError(f"unknown log level {level!r}; use debug, info, warn, error or fatal")
            self.get_logger().set_level(_LEVELS[level.lower()])
        fqn = self.get_fully_qualified_name()
        overrides = {**args.params_for(name, fqn), **(local.params_for(name, fqn) if local else {})}
        self._setup_parameters(overrides, parameter_overrides or [], allow_undeclared_parameters,
                               automatically_declare_parameters_from_overrides,
                               enable_rosout and (program is None or program.rosout_logs), start_parameter_services)
        if enable_logger_service:
            self._start_logger_service()

    def _setup_parameters(self, overrides: dict[str, Any], parameter_overrides: list[Any],
                          allow_undeclared: bool, auto_declare: bool, rosout: bool = True,
                          parameter_services: bool = True) -> None:
        store = self._parameters
        # Overrides given to the constructor win over the command line and parameter files, as in rclpy.
        store.overrides = {**overrides, **{p.name: p.value for p in parameter_overrides}}
        store.allow_undeclared = allow_undeclared
        self._setup_ros_endpoints(rosout=rosout, parameter_services=parameter_services)
        if auto_declare:
            for name, value in store.overrides.items():
                if not store.has(name):
                    store.declare(name, value)

    @property
    def context(self) -> Context:
        return self._context

    def create_publisher(self, msg_type: Any, topic: str, qos_profile: Any, *, qos_overriding_options: Any = None,
                         **kwargs: Any) -> Any:
        from graphsim.transport.topics import Publisher

        qos = self._overridden_qos(Publisher, topic, qos_profile, qos_overriding_options)
        return super().create_publisher(msg_type, topic, qos, **kwargs)

    def create_subscription(self, msg_type: Any, topic: str, callback: Any, qos_profile: Any, *,
                            qos_overriding_options: Any = None, **kwargs: Any) -> Any:
        from graphsim.transport.topics import Subscription

        qos = self._overridden_qos(Subscription, topic, qos_profile, qos_overriding_options)
        return super().create_subscription(msg_type, topic, callback, qos, **kwargs)

    def _overridden_qos(self, entity_type: type, topic: str, qos_profile: Any, options: Any) -> Any:
        """The profile with its qos_overrides.* parameters applied (declared now), when options are given."""
        if options is None:
            return qos_profile
        from graphsim.compat.rclpy.qos_overriding_options import _declare_qos_parameters
        from graphsim.qos import qos_from

        qos = qos_from(qos_profile).copy()
        _declare_qos_parameters(entity_type, self, self.resolve_topic_name(topic), qos, options)
        return qos

    def create_rate(self, frequency: float, clock: Any = None) -> Any:
        rate = super().create_rate(frequency, clock)
        self._context.on_shutdown(rate.destroy)  # shutdown wakes a sleeping Rate, as in rclpy
        return rate

    def _endpoint_warning(self, text: str) -> None:
        # rclpy's default QoS-event callbacks warn through rclpy.logging, under the node's logger name.
        from graphsim.compat.rclpy.logging import get_logger

        get_logger(self.get_logger().name or "rclpy").warn(text)

    def _start_logger_service(self) -> None:
        """~/get_logger_levels and ~/set_logger_levels over the program's logger severities (rclpy's
        enable_logger_service=True)."""
        from graphsim.compat.rclpy.logging import get_logger_effective_level, set_logger_level
        from graphsim.msgs import rcl_interfaces as rcl

        def get_levels(req: Any, res: Any) -> Any:
            res.levels = [rcl.LoggerLevel(name=n, level=int(get_logger_effective_level(n))) for n in req.names]
            return res

        def set_levels(req: Any, res: Any) -> Any:
            results = []
            for level in req.levels:
                if level.level not in LoggingSeverity._value2member_map_:
                    results.append(rcl.SetLoggerLevelsResult(successful=False,
                                                             reason="Failed reason: Invalid logger level."))
                    continue
                set_logger_level(level.name, level.level)
                results.append(rcl.SetLoggerLevelsResult(successful=True))
            res.results = results
            return res

        self.create_service(rcl.GetLoggerLevels, "~/get_logger_levels", get_levels)
        self.create_service(rcl.SetLoggerLevels, "~/set_logger_levels", set_levels)

    # rclpy keeps the parameter callbacks in these lists; programs and tests look at them.
    @property
    def _on_set_parameters_callbacks(self) -> list[Any]:
        return self._parameters.on_set_callbacks

    @property
    def _pre_set_parameters_callbacks(self) -> list[Any]:
        return self._parameters.pre_set_callbacks

    @property
    def _post_set_parameters_callbacks(self) -> list[Any]:
        return self._parameters.post_set_callbacks

    def add_waitable(self, waitable: Any) -> None:
        """graphsim's own waitables are the node's already; a Waitable of a program's own runs as rclpy's
        executor runs one (rclpy.waitable)."""
        from graphsim.compat.rclpy.waitable import ProgramWaitable

        if waitable in self._action_waitables or waitable in self._event_queues or self._adapter_of(waitable):
            return
        for method in ("add_to_wait_set", "is_ready", "take_data", "execute"):
            if not callable(getattr(waitable, method, None)):
                raise InvalidArgumentTypeError(f"node {self.fqn}: add_waitable needs an rclpy.waitable.Waitable "
                                               f"(it has no {method}()), got {waitable!r}")
        self._add_waitable(ProgramWaitable(self, waitable))

    def remove_waitable(self, waitable: Any) -> None:
        self._remove_waitable(self._adapter_of(waitable) or waitable)

    def _adapter_of(self, waitable: Any) -> Any:
        return next((w for w in self._action_waitables if getattr(w, "program_waitable", None) is waitable), None)

    @property
    def waitables(self) -> list[Any]:
        """rclpy's: its action servers and clients and the program's own waitables, then its QoS event
        handlers."""
        return [getattr(w, "program_waitable", w) for w in super().waitables]

    def destroy_node(self) -> None:
        super().destroy_node()
        if self in self._context.nodes:
            self._context.nodes.remove(self)  # a program making and destroying nodes for days stays flat

    @property
    def executor(self) -> Any:
        # rclpy's node keeps its executor after executor.remove_node() (rclpy.spin_until_future_complete()
        # removes it at the end): goal_handle.execute() between spins still schedules on it.
        return self._executor if self._executor is not None else self._last_executor

    @executor.setter
    def executor(self, new_executor: Any) -> None:
        if new_executor is self._executor:
            return
        if self._executor is not None:
            self._executor.remove_node(self)
            self._executor = None
        self._last_executor = None
        if new_executor is not None:
            new_executor.add_node(self)
            self._executor = new_executor  # graphsim's executors attach themselves; any other kind is kept too

    def _attach_executor(self, executor: Any) -> None:
        # As rclpy's node.executor setter: joining an executor leaves the one that has the node now (the
        # core World API refuses that instead, to catch a graph built wrong).
        current = self._executor
        if executor is not None and current is not None and current is not executor \
                and current is not self._private_executor:
            current.remove_node(self)
        super()._attach_executor(executor)

    @property
    def handle(self) -> EntityHandle:
        return EntityHandle(self, lambda: self._destroyed)
