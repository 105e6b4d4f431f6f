# SPDX-License-Identifier: MIT
"""docs/tutorial.ipynb runs from top to bottom (its cells check their own numbers), so it cannot rot."""

import pathlib

import nbformat
from nbclient import NotebookClient

TUTORIAL = pathlib.Path(__file__).parents[2] / "docs" / "tutorial.ipynb"


def test_tutorial_runs(tmp_path):
    notebook = nbformat.read(TUTORIAL, as_version=4)
    assert all(not cell.get("outputs") for cell in notebook.cells if cell.cell_type == "code")  # stored clean
    # the kernel is this interpreter (jupyter_client maps the kernel's "python" to sys.executable)
    NotebookClient(notebook, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
                   ).execute()
    outputs = [output for cell in notebook.cells if cell.cell_type == "code" for output in cell.outputs]
    assert not [output for output in outputs if output.output_type == "error"]
    figures = [output for output in outputs if "image/png" in output.get("data", {})]
    assert len(figures) == 3  # the sweeps, the stresses, the two readings
    assert (tmp_path / "my_soil.toml").is_file()
