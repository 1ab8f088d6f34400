"""DESIGN.md's layers: every graphsim import points down (or sideways within a layer), never up."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "graphsim"
LAYERS = [
    ("kernel", "kernel_errors", "simthread", "eventkinds", "records"),
    ("errors", "qos", "names", "msgs", "logs", "stats", "timebase", "theory", "_version"),
    ("transport",),
    ("executor",),
    ("node", "world"),
    ("observe", "faults", "liveness"),
    ("tools", "compat", "testing", "plots"),
]


def layer_of(module: str) -> int:
    parts = module.split(".")
    head = parts[1] if len(parts) > 1 and parts[0] == "graphsim" else ""
    for level, names in enumerate(LAYERS):
        if head in names:
            return level
    raise AssertionError(f"module {module} belongs to no layer; add it to LAYERS in {__file__}")


def test_imports_point_down():
    wrong = []
    for path in sorted(ROOT.rglob("*.py")):
        rel = path.relative_to(ROOT.parent).with_suffix("")
        module = ".".join(rel.parts)
        if module in ("graphsim.__init__", "graphsim.__main__"):
            continue  # the package front imports the public API from every layer
        mine = layer_of(module)
        for node in ast.walk(ast.parse(path.read_text())):
            targets = []
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("graphsim."):
                targets = [node.module]
            elif isinstance(node, ast.Import):
                targets = [a.name for a in node.names if a.name.startswith("graphsim.")]
            for target in targets:
                if layer_of(target) > mine:
                    wrong.append(f"{module} imports {target} (layer {mine} -> {layer_of(target)})")
    assert wrong == []
