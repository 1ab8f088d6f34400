"""Every notebook runs top to bottom (nbclient), in under a minute, and is stored without outputs."""

import time
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))


def test_the_six_notebooks_are_there():
    assert [p.stem for p in NOTEBOOKS] == ["01-queue-drops", "02-services-and-actions", "03-qos",
                                           "04-property-testing", "05-sweeps", "06-faults"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_runs_and_is_stored_clean(path):
    nb = nbformat.read(path, as_version=4)
    assert all(not c.get("outputs") and c.get("execution_count") is None for c in nb.cells if c.cell_type == "code")
    client = NotebookClient(nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}})
    with client.setup_kernel():  # the kernel's start (a process, once per notebook) is not the notebook's time
        started = time.monotonic()
        for index, cell in enumerate(nb.cells):
            client.execute_cell(cell, index)
        took = time.monotonic() - started
    assert took < 60, f"{path.name} took {took:.0f} s to run; a notebook should run in under a minute"
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert [o for o in outputs if o.output_type == "error"] == []
    if "plots." in "".join(c.source for c in nb.cells):  # its figures are drawn, not just named
        assert any("image/png" in o.get("data", {}) for o in outputs)
