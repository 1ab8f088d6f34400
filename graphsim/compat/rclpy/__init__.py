"""graphsim's mirror of rclpy: what `import rclpy` resolves to inside a launch.

Facts from rclpy carry over (names, signatures, defaults, semantics); the
implementation is graphsim's, in simulated time.
"""

from __future__ import annotations

from typing import Any

from graphsim.compat.program import Context, current_context, current_program


class InitContextManager:
    """What init() returns: `with rclpy.init():` shuts the context down at the end of the block."""

    def __init__(self, context: Context, uninstall_handlers: bool) -> None:
        self.context = context
        self._uninstall = uninstall_handlers

    def __enter__(self) -> InitContextManager:
        return self

    def __exit__(self, *exc: object) -> None:
        try_shutdown(context=self.context, uninstall_handlers=self._uninstall)


def init(*, args: list[str] | None = None, context: Context | None = None, domain_id: int | None = None,
         signal_handler_options: Any = None) -> InitContextManager:
    """Initialise the program's context (the default one unless `context` is given)."""
    ctx = context or current_context()
    ctx.init(args, domain_id=domain_id)
    if signal_handler_options is None:  # rclpy installs them for the default context only
        signal_handler_options = 3 if ctx is current_context() else 0
    current_program().signal_handlers = int(signal_handler_options)
    return InitContextManager(ctx, bool(signal_handler_options))


def shutdown(*, context: Context | None = None, uninstall_handlers: bool | None = None) -> None:
    _shut(context, uninstall_handlers, lambda ctx: ctx.shutdown())


def try_shutdown(*, context: Context | None = None, uninstall_handlers: bool | None = None) -> None:
    _shut(context, uninstall_handlers, lambda ctx: ctx.try_shutdown())


def _shut(context: Context | None, uninstall_handlers: bool | None, how: Any) -> None:
    program = current_program()
    default = context is None or context is program.context
    ctx = context or program.context
    try:
        how(ctx)
    finally:
        if default and not ctx.ended_by_launch and not ctx.ok():
            # As rclpy's default context: after a shutdown the next init() gets a fresh one.
            program.context = Context(program.world, program)
        if uninstall_handlers or (uninstall_handlers is None and default):
            program.signal_handlers = 0


def ok(*, context: Context | None = None) -> bool:
    from graphsim.kernel import current_thread

    thread = current_thread()
    if thread is not None:
        thread.busy_poll()  # `while rclpy.ok(): ...` that never blocks must still let time pass
    return (context or current_context()).ok()


def get_default_context() -> Context:
    return current_context()


def create_node(node_name: str, *, context: Context | None = None, cli_args: list[str] | None = None,
                namespace: str | None = None, **kwargs: Any) -> Any:
    from graphsim.compat.rclpy.node import Node

    return Node(node_name, context=context, cli_args=cli_args, namespace=namespace, **kwargs)


def get_global_executor() -> Any:
    from graphsim.compat.rclpy.executors import SingleThreadedExecutor

    ctx = current_context()
    if ctx.global_executor is None:
        ctx.global_executor = SingleThreadedExecutor(context=ctx)
    return ctx.global_executor


def spin(node: Any, executor: Any = None) -> None:
    """Process the node's callbacks until the context shuts down."""
    executor = executor or get_global_executor()
    try:
        executor.add_node(node)
        if executor.num_threads > 1:
            executor.spin()
        else:
            while executor.context.ok():
                executor.spin_once()
    finally:
        executor.remove_node(node)


def spin_once(node: Any, *, executor: Any = None, timeout_sec: float | None = None) -> None:
    executor = executor or get_global_executor()
    try:
        executor.add_node(node)
        executor.spin_once(timeout_sec=timeout_sec)
    finally:
        executor.remove_node(node)


def spin_until_future_complete(node: Any, future: Any, executor: Any = None, timeout_sec: float | None = None) -> None:
    executor = executor or get_global_executor()
    try:
        executor.add_node(node)
        executor.spin_until_future_complete(future, timeout_sec)
    finally:
        executor.remove_node(node)


_SUBMODULES = ("action", "callback_groups", "client", "clock", "clock_type", "constants", "context", "duration",
               "event_handler", "exceptions", "executors", "expand_topic_name", "guard_condition", "lifecycle",
               "logging", "node", "parameter", "parameter_client", "publisher", "qos", "qos_event",
               "qos_overriding_options", "serialization", "service", "service_introspection", "signals",
               "subscription", "task", "time", "time_source", "timer", "topic_or_service_is_hidden",
               "type_description_service", "type_support", "utilities", "validate_full_topic_name",
               "validate_namespace", "validate_node_name", "validate_topic_name", "wait_for_message")


def __getattr__(name: str) -> Any:
    # rclpy's own submodules import one another, so `import rclpy` then rclpy.parameter.X works there too.
    import importlib

    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    if name == "Parameter":
        from graphsim.transport.parameters import Parameter

        return Parameter
    raise AttributeError(f"module 'rclpy' has no attribute {name!r} (in graphsim's mirror)")


__all__ = ["create_node", "get_default_context", "get_global_executor", "init", "ok", "shutdown", "spin",
           "spin_once", "spin_until_future_complete", "try_shutdown"]
