"""graphsim's mirror of rclpy: what `import rclpy` resolves to inside a launch.

Facts from rclpy carry over (names, signatures, defaults, semantics); the
implementation is graphsim's, in simulated time.
"""

from __future__ import annotations

from typing import Any

from graphsim.compat.program import Context, current_context


def init(*, args: list[str] | None = None, context: Context | None = None, domain_id: int | None = None,
         signal_handler_options: Any = None) -> Context:
    """Initialise the program's context; usable as `with rclpy.init():`."""
    ctx = context or current_context()
    ctx.init(args, domain_id=domain_id)
    return ctx


def shutdown(*, context: Context | None = None, uninstall_handlers: bool | None = None) -> None:
    (context or current_context()).shutdown()


def try_shutdown(*, context: Context | None = None, uninstall_handlers: bool | None = None) -> None:
    (context or current_context()).try_shutdown()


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
               "event_handler", "exceptions", "executors", "expand_topic_name", "guard_condition", "logging", "node",
               "parameter", "publisher", "qos", "qos_event", "service", "signals", "subscription", "task", "time",
               "time_source", "timer", "topic_or_service_is_hidden", "type_description_service", "utilities",
               "validate_full_topic_name", "validate_namespace", "validate_node_name", "validate_topic_name",
               "wait_for_message")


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
