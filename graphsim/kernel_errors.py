"""Layer 1: the root of graphsim's errors, and the kernel's own.

They live below everything (every layer's errors derive from GraphsimError)
in a module of their own, which the compiled build leaves interpreted: an
exception with a builtin base besides Exception (ValueError, KeyError...)
cannot be a native class. graphsim.errors re-exports them beside the rest of
the hierarchy.
"""

from __future__ import annotations


class GraphsimError(Exception):
    """The root of graphsim's own errors: bad input to graphsim, or misuse of it."""


class GraphsimInternalError(GraphsimError):
    """A bug in graphsim itself, not in the simulated program: please report it."""


class KernelError(GraphsimError):
    """Misuse of the kernel (waiting outside a simulated thread, running a closed world...)."""


class InstantLoopError(GraphsimError):
    """The event loop spent its whole budget at one simulated instant: something loops without time passing."""


class InvalidArgumentError(GraphsimError, ValueError):
    """A value graphsim cannot use (out of range, not finite, ...): the message names it and the fix."""


class InvalidArgumentTypeError(GraphsimError, TypeError):
    """A value of the wrong type."""


class NotFoundError(GraphsimError, KeyError):
    """No such node, subscription, type...: the message lists what there is."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else "not found"
