"""rclpy.context."""

from __future__ import annotations

from graphsim.compat.program import Context as _Context
from graphsim.compat.program import current_program


class Context(_Context):
    """rclpy.context.Context(): a further context in the calling program (pass it to init(context=...))."""

    def __init__(self) -> None:
        program = current_program()
        super().__init__(program.world, program)


__all__ = ["Context"]
