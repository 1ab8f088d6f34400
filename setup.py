"""The optional compiled build; everything else about the package is in pyproject.toml.

`pip install .` (or `-e .`) installs pure Python, the reference build: no compiler needed. With
GRAPHSIM_COMPILE=1, mypyc compiles the hot path (publish -> deliver -> callback) to C extension modules;
the build then needs a C compiler, mypy, and what mypy follows imports into, in the build environment:

    pip install mypy numpy greenlet wheel "setuptools>=68" && GRAPHSIM_COMPILE=1 pip install --no-build-isolation .

or, in a checkout, `GRAPHSIM_COMPILE=1 python setup.py build_ext --inplace` (the .so files beside the
sources take precedence; delete them to go back to pure Python). Both builds run the same tests and give
the same traces, digest for digest; `graphsim bench` says which one it measured.

What compiles becomes native classes: no builtin base besides Exception (graphsim.kernel_errors stays
interpreted for that), no greenlet subclass (graphsim.simthread), no weak references to their instances;
classes that programs or interpreted modules subclass say so with @mypyc_attr(allow_interpreted_subclasses=True).
A native class has a fixed attribute layout, as __slots__ give the pure build, and mypyc refuses __slots__:
the compiled modules are built from a copy of the package (build/mypyc-src) with their __slots__ taken out,
the only difference from the sources.
"""

from __future__ import annotations

import ast
import os
import shutil
from pathlib import Path

from setuptools import setup

COMPILED = [
    "graphsim/kernel.py",
    "graphsim/eventkinds.py",
    "graphsim/executor/executor.py",
    "graphsim/executor/groups.py",
    "graphsim/transport/entity.py",
    "graphsim/transport/topics.py",
    "graphsim/transport/timers.py",
]


def ext_modules() -> list[object]:
    if os.environ.get("GRAPHSIM_COMPILE") != "1":
        return []
    try:
        from mypyc.build import mypycify
    except ImportError as exc:
        raise SystemExit("GRAPHSIM_COMPILE=1 needs mypy in the build environment: pip install mypy, then "
                         "pip install --no-build-isolation ... (or unset GRAPHSIM_COMPILE for pure Python)") from exc
    here = Path(__file__).resolve().parent
    src = here / "build" / "mypyc-src"
    shutil.rmtree(src, ignore_errors=True)
    for package in ("graphsim", "scenarios"):  # all that mypy follows imports into
        shutil.copytree(here / package, src / package, ignore=shutil.ignore_patterns("__pycache__", "*.so"))
    shutil.copy(here / "pyproject.toml", src)  # mypy's settings
    for module in COMPILED:
        without_slots(src / module)
    cwd = os.getcwd()
    os.chdir(src)
    try:
        return list(mypycify(COMPILED, opt_level="3", target_dir=str(here / "build" / "mypyc")))
    finally:
        os.chdir(cwd)


def without_slots(path: Path) -> None:
    """Take every class's `__slots__ = ...` statement out of the module at path."""
    source = path.read_text()
    drop: set[int] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ClassDef):
            for stmt in node.body:
                if isinstance(stmt, ast.Assign) and [getattr(t, "id", None) for t in stmt.targets] == ["__slots__"]:
                    drop.update(range(stmt.lineno, (stmt.end_lineno or stmt.lineno) + 1))
    lines = source.splitlines(keepends=True)
    path.write_text("".join(line for number, line in enumerate(lines, 1) if number not in drop))


setup(ext_modules=ext_modules())
