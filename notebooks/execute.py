"""Execute teaching notebooks in place and save them with their outputs.

    python notebooks/execute.py                      # every notebook in notebooks/
    python notebooks/execute.py 03 07                # the notebooks whose names start with 03 or 07

Each notebook runs top to bottom with nbclient (kernel ``python3``, working directory ``notebooks/``,
matplotlib on the Agg backend), as tests/test_notebooks.py runs it. Before saving, the live-widget views of
the explorers are dropped from the outputs: what stays is the static PNG of each explorer's first state (and
no widget state), so the saved notebook reads the same on GitHub, in the docs and in a kernel-less JupyterLab;
running the cell again brings the sliders back.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

HERE = Path(__file__).resolve().parent
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
CELL_TIMEOUT = 600  # [s]


def strip_widget_views(notebook: nbformat.NotebookNode) -> int:
    """Drop widget views from the outputs (keeping their static image and text); returns how many were dropped."""
    dropped = 0
    for cell in notebook.cells:
        for output in cell.get("outputs", []):
            if WIDGET_VIEW in output.get("data", {}):
                del output["data"][WIDGET_VIEW]
                dropped += 1
    notebook.metadata.pop("widgets", None)
    return dropped


def execute(path: Path) -> float:
    """Run the notebook at ``path`` and save it with its outputs; returns the seconds it took."""
    os.environ["MPLBACKEND"] = "Agg"
    notebook = nbformat.read(path, as_version=4)
    client = NotebookClient(notebook, kernel_name="python3", timeout=CELL_TIMEOUT, store_widget_state=False,
                            resources={"metadata": {"path": str(path.parent)}})
    start = time.perf_counter()
    client.execute()
    elapsed = time.perf_counter() - start
    strip_widget_views(notebook)
    nbformat.write(notebook, path)
    return elapsed


def main(argv: list[str]) -> int:
    paths = sorted(HERE.glob("*.ipynb"))
    if argv:
        paths = [p for p in paths if any(p.name.startswith(prefix) for prefix in argv)]
    if not paths:
        print(f"no notebook in {HERE} starts with {' or '.join(argv)}", file=sys.stderr)
        return 2
    for path in paths:
        print(f"{path.name}: {execute(path):.1f} s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
