"""Layer 7: each launched program imports its own copy of its own modules, as separate processes would.

A module found on a program's path that is the user's code (not the standard library, not an installed
package, not graphsim or its interface packages) belongs to the program that imported it: two programs
importing `helper` get two modules with two states. They share one sys.modules, so its entries for
program modules are swapped in and out as control passes from one program's threads to another's.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import os
import site
import sys
import sysconfig
from typing import Any


def _shared_roots() -> tuple[str, ...]:
    paths = {sysconfig.get_path(key) for key in ("stdlib", "platstdlib", "purelib", "platlib")}
    paths.update(site.getsitepackages() if hasattr(site, "getsitepackages") else [])
    paths.add(site.getusersitepackages())
    paths.add(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # graphsim itself
    return tuple(sorted(os.path.join(os.path.abspath(p), "") for p in paths if p))


class ProgramModules(importlib.abc.MetaPathFinder):
    """The meta-path finder that notes which program imports which of its own modules, and the swap."""

    def __init__(self) -> None:
        self._shared = _shared_roots()
        self.current: Any = None  # the program whose modules sys.modules holds now

    def find_spec(self, fullname: str, path: Any, target: Any = None) -> Any:
        program = self.current
        if program is None:
            return None
        spec = importlib.machinery.PathFinder.find_spec(fullname, path)
        if spec is None or spec.origin is None or not os.path.isfile(spec.origin):
            return None
        if os.path.abspath(spec.origin).startswith(self._shared):
            return None  # shared by every program, as the interpreter's own modules are
        program.modules.setdefault(fullname, None)
        return spec

    def switch(self, program: Any) -> None:
        """Control passes to a thread of `program` (None: graphsim's own)."""
        old = self.current
        if program is old:
            return
        modules = sys.modules
        if old is not None:
            for name in old.modules:
                old.modules[name] = modules.pop(name, None)
        if program is not None:
            for name, module in program.modules.items():
                if module is not None:
                    modules[name] = module
        self.current = program
