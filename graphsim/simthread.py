"""Layer 1: simulated threads of control, greenlets the kernel's event loop resumes.

A module of its own because SimThread subclasses greenlet, which a compiled
(mypyc) module cannot do: it stays interpreted in every build.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from greenlet import getcurrent, greenlet

if TYPE_CHECKING:
    from graphsim.kernel import Kernel


class SimThread(greenlet):  # type: ignore[misc]
    """A simulated thread of control: a program's main, a program's thread, or a driver.

    It runs only when an event resumes it and gives control back whenever it
    blocks on a simulated event, so exactly one runs at a time. A driver is a
    thread that carries the event loop (see Kernel.run): executors run their
    callbacks on it directly, and it becomes that callback's thread if the
    callback blocks, while another driver carries the loop on.
    """

    # Slots: the executor marks the callback it runs (`running`) twice per callback.
    __slots__ = ("_paying", "_polls", "driving", "kernel", "killed", "name", "program", "running", "view")

    def __init__(self, kernel: Kernel, name: str, run: Callable[[], None], *, driving: bool = False) -> None:
        super().__init__(run)
        self.kernel = kernel
        self.name = name
        self.driving = driving  # a driver: carries the event loop
        from graphsim.kernel import Running  # (kernel imports this module)

        self.running = Running()  # the executor and entity of the callback it is running now, if any
        parent = getcurrent()
        # The simulated process (a launched program) it belongs to: inherited from its creator.
        self.program: Any = parent.program if isinstance(parent, SimThread) else None
        self._polls = 0  # non-blocking polls since this thread last really waited (see busy_poll)
        self._paying = False
        self.killed = False  # its process ended: it unwinds (GreenletExit) when next resumed
        self.view: Any = None  # the threading.Thread that programs see for it (made when first asked for)

    @property
    def executor(self) -> Any:
        """The executor whose callback it is running now, if any."""
        return self.running.executor

    @property
    def entity(self) -> Any:
        """The entity whose callback it is running now, if any."""
        return self.running.entity

    # A loop that polls without ever blocking would run forever at one simulated instant (and hang the
    # wall clock). After this many polls at one instant, each further poll costs this much simulated time.
    POLLS_BEFORE_COST = 1000
    POLL_COST_NS = 1_000_000

    def busy_poll(self) -> None:
        """Record a non-blocking poll (spin_once(timeout_sec=0), rclpy.ok()); let time pass if it loops."""
        self._polls += 1
        if self._polls > self.POLLS_BEFORE_COST:
            self._paying = True
            try:
                self.kernel.sleep_ns(self.POLL_COST_NS)
            finally:
                self._paying = False

    def resume(self, _: object = None) -> None:
        """An event callback: run this thread now, until it blocks again (or ends)."""
        current = getcurrent()
        if self.driving:
            # A blocked callback on a driver: when it is done, this driver carries the loop on, so the
            # one resuming it now is spare until another blocking callback needs it.
            self.kernel._spare.append(current)
        else:
            # Where it goes back to when it blocks, ends or raises (greenlet's own attribute, not a slot).
            self.parent = current  # type: ignore[misc]
        self.switch()

    def throw(self, *args: Any) -> Any:
        """Raise in this thread (ending a launch, closing a world): control comes back here when it is done."""
        if not self.driving:
            self.parent = getcurrent()
        return super().throw(*args)
