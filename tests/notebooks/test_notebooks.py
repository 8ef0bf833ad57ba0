"""The notebooks: stored without outputs, importing from biped9, and every cell executes.

Each notebook runs in a fresh kernel of this test's own interpreter (a "python3" kernel spec
written for the test, so an installed spec pointing at another Python is not used), with
notebooks/ as the working directory, the way a reader runs it, and its temporary files in the
test's own directory.
"""

from __future__ import annotations

import ast
import json
import os
import sys
from pathlib import Path

import nbformat
import pytest
from jupyter_client.kernelspec import KernelSpecManager
from jupyter_client.manager import KernelManager
from nbclient import NotebookClient

NOTEBOOKS_DIR = Path(__file__).resolve().parents[2] / "notebooks"
NOTEBOOKS = sorted(NOTEBOOKS_DIR.glob("*.ipynb"))
EXPECTED = (
    "01_model",
    "02_walking_pattern",
    "03_sliding_mode_walking",
    "04_uncertainty_sweep",
    "05_animation",
    "06_stability",
)
#: Per-cell timeout [s]: generous, a notebook takes well under a minute.
CELL_TIMEOUT_S = 600
#: What a notebook may import besides biped9: the standard library and the plotting stack.
ALLOWED_IMPORTS = {"biped9", "numpy", "pandas", "matplotlib", "IPython"} | set(
    sys.stdlib_module_names
)


def _id(path: Path) -> str:
    return path.stem


def _code_cells(path: Path) -> list[str]:
    nb = nbformat.read(path, as_version=4)
    return [cell.source for cell in nb.cells if cell.cell_type == "code"]


def test_the_notebooks_are_there() -> None:
    assert tuple(path.stem for path in NOTEBOOKS) == EXPECTED


@pytest.mark.parametrize("path", NOTEBOOKS, ids=_id)
def test_stored_without_outputs(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, cell.source[:60]
    assert nb.metadata["kernelspec"]["name"] == "python3"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=_id)
def test_imports_from_biped9_and_defines_no_algorithm(path: Path) -> None:
    imported = set()
    modules = set()
    for source in _code_cells(path):
        for node in ast.walk(ast.parse(source)):
            assert not isinstance(
                node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef | ast.Lambda
            ), f"{path.name} defines code: {ast.unparse(node)[:60]}"
            if isinstance(node, ast.Import):
                imported |= {alias.name.split(".")[0] for alias in node.names}
            elif isinstance(node, ast.ImportFrom):
                imported.add((node.module or "").split(".")[0])
                modules.add(node.module or "")
    assert "biped9" in imported
    assert imported <= ALLOWED_IMPORTS, imported - ALLOWED_IMPORTS
    # the library, not the command line's internals
    assert not [m for m in modules if m.startswith("biped9.cli")], modules


@pytest.mark.parametrize("path", NOTEBOOKS, ids=_id)
def test_names_the_paper_s_authors_right(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "markdown" and "Tzafestas" in cell.source:
            assert "Tzafestas, Krikochoritis and Tzafestas" in cell.source, cell.source[:120]


@pytest.fixture(scope="session")
def kernel_specs(tmp_path_factory: pytest.TempPathFactory) -> KernelSpecManager:
    """Kernel specs with one "python3": this interpreter, running ipykernel."""
    spec_dir = tmp_path_factory.mktemp("kernels") / "python3"
    spec_dir.mkdir()
    spec = {
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "Python 3 (biped9 tests)",
        "language": "python",
    }
    (spec_dir / "kernel.json").write_text(json.dumps(spec))
    return KernelSpecManager(kernel_dirs=[str(spec_dir.parent)], ensure_native_kernel=False)


@pytest.mark.notebook
@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=_id)
def test_notebook_executes(path: Path, kernel_specs: KernelSpecManager, tmp_path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    km = KernelManager(kernel_name="python3", kernel_spec_manager=kernel_specs)
    assert km.kernel_spec is not None and km.kernel_spec.argv[0] == sys.executable
    client = NotebookClient(
        nb,
        km=km,
        timeout=CELL_TIMEOUT_S,
        resources={"metadata": {"path": str(NOTEBOOKS_DIR)}},
    )
    # raises CellExecutionError, with the cell and its traceback, on failure; what a notebook
    # writes to the temporary directory goes to this test's
    client.execute(env={**os.environ, "TMPDIR": str(tmp_path)})
    errors = [
        output
        for cell in nb.cells
        if cell.cell_type == "code"
        for output in cell.outputs
        if output.output_type == "error"
    ]
    assert errors == []
