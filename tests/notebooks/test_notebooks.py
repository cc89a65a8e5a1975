"""The notebooks in notebooks/: each runs top to bottom, is stored without outputs, and uses
only the package's public names (what a notebook does, a script can do).

The notebooks are executed in memory with nbclient in a python3 kernel of the interpreter
running the tests (ipykernel's own kernel spec, not whatever `python3` kernel a user may
have registered elsewhere), from the notebooks/ folder; outputs are never written back.
"""

from __future__ import annotations

import ast
import importlib
import sys
import time
from pathlib import Path

import nbformat
import pytest
from jupyter_client.kernelspec import KernelSpecManager
from jupyter_client.manager import KernelManager
from nbclient import NotebookClient
from traitlets import default

REPO = Path(__file__).resolve().parents[2]
NOTEBOOK_DIR = REPO / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("*.ipynb"))
TIMEOUT = 180.0  # s, per notebook (a walk-through runs in under three minutes)

ids = [p.name for p in NOTEBOOKS]


class ThisPythonKernelManager(KernelManager):
    """Starts ipykernel's python3 kernel of this interpreter.

    With no kernel folders to search, jupyter_client falls back on ipykernel's native
    spec, whose command is `sys.executable -m ipykernel_launcher`: the venv's Python, with
    the package installed, whatever other `python3` kernels are registered on the machine.
    """

    @default("kernel_spec_manager")
    def _kernel_spec_manager_default(self):
        return KernelSpecManager(kernel_dirs=[])


def execute(nb, cwd: Path, timeout: float = TIMEOUT):
    """Run every cell of ``nb`` in memory (nothing written back), in folder ``cwd``; the
    client owns the kernel, so it is shut down afterwards."""
    client = NotebookClient(nb, kernel_name="python3", timeout=timeout,
                            kernel_manager_class=ThisPythonKernelManager,
                            resources={"metadata": {"path": str(cwd)}})
    client.execute()  # raises CellExecutionError at the first failing cell
    return nb


def test_notebooks_exist():
    names = {p.name for p in NOTEBOOKS}
    assert "01_scenario1_walkthrough.ipynb" in names
    assert "02_rough_sea_launch.ipynb" in names
    assert "04_operability.ipynb" in names


def test_kernel_is_this_interpreter(tmp_path):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("import sys, drake_launch; print(sys.prefix)")]
    execute(nb, tmp_path, timeout=60)
    out = "".join(o.get("text", "") for o in nb.cells[0].outputs if o.output_type == "stream")
    assert Path(out.strip()).resolve() == Path(sys.prefix).resolve()


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_stored_without_outputs(path):
    """The repository keeps notebooks clean: no outputs, no execution counts."""
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        assert cell.outputs == [], f"{path.name}: cell {i} has stored outputs"
        assert cell.execution_count is None, f"{path.name}: cell {i} has an execution count"


def _private(name: str) -> bool:
    return name.startswith("_") and name != "_" and not (name.startswith("__")
                                                          and name.endswith("__"))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_uses_public_names_only(path):
    """Plain Python (no magics or shell escapes), and no name starting with `_`: nothing
    private of drake_launch (or of anything else) is touched. Every name imported from
    drake_launch exists in a public module."""
    nb = nbformat.read(path, as_version=4)
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        where = f"{path.name}, cell {i}"
        tree = ast.parse(cell.source, filename=where)  # a %magic or !shell fails here
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute):
                assert not _private(node.attr), f"{where}: uses private attribute {node.attr}"
            elif isinstance(node, ast.Name):
                assert not _private(node.id), f"{where}: uses private name {node.id}"
            elif isinstance(node, (ast.FunctionDef, ast.ClassDef, ast.arg)):
                name = node.arg if isinstance(node, ast.arg) else node.name
                assert not _private(name), f"{where}: defines private name {name}"
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    parts = alias.name.split(".")
                    assert not any(_private(p) for p in parts), f"{where}: imports {alias.name}"
                    if parts[0] == "drake_launch":
                        importlib.import_module(alias.name)
            elif isinstance(node, ast.ImportFrom):
                module = node.module or ""
                assert node.level == 0, f"{where}: relative import"
                assert not any(_private(p) for p in module.split(".")), \
                    f"{where}: imports from {module}"
                for alias in node.names:
                    assert alias.name != "*", f"{where}: star import from {module}"
                    assert not _private(alias.name), f"{where}: imports {module}.{alias.name}"
                if module.split(".")[0] == "drake_launch":
                    mod = importlib.import_module(module)
                    for alias in node.names:
                        assert hasattr(mod, alias.name), f"{where}: {module}.{alias.name}?"


@pytest.mark.slow
@pytest.mark.timeout(TIMEOUT + 120)
@pytest.mark.parametrize("path", NOTEBOOKS, ids=ids)
def test_runs_top_to_bottom(path, tmp_path, monkeypatch):
    # The notebooks write their outputs into tempfile.mkdtemp(): under pytest's tmp_path here.
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    nb = nbformat.read(path, as_version=4)
    t0 = time.perf_counter()
    execute(nb, NOTEBOOK_DIR)
    elapsed = time.perf_counter() - t0
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs
              if o.output_type == "error"]
    assert not errors, f"{path.name}: {errors[0].ename}: {errors[0].evalue}"
    print(f"{path.name}: {elapsed:.1f} s")  # the time bound is pytest-timeout's
