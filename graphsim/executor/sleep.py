"""Layer 4: cooperative sleep in simulated time."""

from __future__ import annotations

from graphsim.kernel import current_thread, seconds_to_ns
from graphsim.kernel_errors import KernelError


def sleep(seconds: float) -> None:
    """Occupy the calling callback's worker for `seconds` of simulated time.

    Other workers, timers and deliveries go on meanwhile; the wall clock does not wait.
    """
    thread = current_thread()
    if thread is None:
        raise KernelError(
            "graphsim.sleep() was called outside a simulated callback; call it from a callback "
            "(or program), or advance time with world.run(until=...)"
        )
    thread.kernel.sleep_ns(seconds_to_ns(seconds, what="sleep"))
