"""The teaching notebooks' conventions, and their student edition.

Exercises are headed ``### Exercise N`` (N = 1, 2, …) in a markdown cell. A worked solution is hidden by
default in two ways a generator can find:

* a markdown block ``<details class="solution"><summary>Solution</summary> … </details>`` (collapsed on
  GitHub, in JupyterLab and in the docs);
* code cells tagged ``solution`` (with ``"jupyter": {"source_hidden": true, "outputs_hidden": true}`` and the
  tag ``hide-cell``, so JupyterLab and the docs show them folded). They end with
  ``assert kin.exercises.check("NN.k", answer)``, so the test suite runs every solution and checks it against
  the hidden reference.

:func:`student_edition` removes both and clears every output (students run the notebook themselves); the
exercise headings, the prompts and the answer cells (which call ``kin.exercises.check`` on ``None`` until the
student fills them in) stay. :func:`write_student_editions` writes one per notebook.

Every notebook starts with :data:`INSTALL_CELL`, which installs the package where it is missing (a hosted
Jupyter such as Colab or Binder): from a checkout of the repository the checkout itself, elsewhere the
distribution ``kinematics-toolkit`` (the name ``kinematics`` on PyPI belongs to an unrelated project).
"""

from __future__ import annotations

import copy
import json
import re
from pathlib import Path
from typing import Any

from ..errors import KinematicsError

SOLUTION_TAG = "solution"
"""Tag of the code cells that hold a worked solution."""
SOLUTION_METADATA: dict[str, Any] = {"tags": [SOLUTION_TAG, "hide-cell"],
                                     "jupyter": {"source_hidden": True, "outputs_hidden": True}}
"""The metadata of a solution cell: tagged, its source and outputs collapsed (JupyterLab, Notebook 7; the tag
``hide-cell`` folds it in the docs)."""
SOLUTION_BLOCK = re.compile(r"\s*<details class=\"solution\">.*?</details>[ \t]*\n?", re.DOTALL)
"""A collapsed worked solution in a markdown cell."""
EXERCISE_HEADING = re.compile(r"^### Exercise (\d+)\b", re.MULTILINE)
INSTALL_CELL = """\
# Run first on a hosted Jupyter (Colab, Binder, …): installs the package if this kernel lacks it —
# from a checkout of the repository the checkout itself, elsewhere the distribution kinematics-toolkit
# (on PyPI the name `kinematics` is an unrelated project).
import importlib.util
import pathlib

if importlib.util.find_spec("kinematics") is None:
    source = ".." if pathlib.Path("../pyproject.toml").is_file() else "kinematics-toolkit"
    %pip install --quiet "{source}[notebooks]"
"""
"""The first code cell of every notebook."""


def source(cell: dict[str, Any]) -> str:
    """A cell's source as one string, whether nbformat stored it as a string or a list of lines.

    Parameters
    ----------
    cell : dict
        A notebook cell (nbformat 4 JSON); a cell without ``source`` is empty.

    Returns
    -------
    str
        The source text.
    """
    text = cell.get("source", "")
    return "".join(text) if isinstance(text, list) else str(text)


def is_solution(cell: dict[str, Any]) -> bool:
    """Whether a cell is tagged ``solution``.

    Parameters
    ----------
    cell : dict
        A notebook cell (nbformat 4 JSON).

    Returns
    -------
    bool
        True when ``metadata.tags`` holds ``SOLUTION_TAG``, whatever the cell type.
    """
    return SOLUTION_TAG in cell.get("metadata", {}).get("tags", [])


def exercise_numbers(notebook: dict[str, Any]) -> list[int]:
    """The N of every ``### Exercise N`` heading of a notebook's markdown cells, in order.

    Parameters
    ----------
    notebook : dict
        A notebook (nbformat 4 JSON) with ``cells``.

    Returns
    -------
    list of int
        The exercise numbers, repeats included.
    """
    return [int(n) for cell in notebook["cells"] if cell["cell_type"] == "markdown"
            for n in EXERCISE_HEADING.findall(source(cell))]


def student_edition(notebook: dict[str, Any]) -> dict[str, Any]:
    """A copy of a notebook without its solutions and with every output cleared.

    Removes the code cells tagged ``solution`` and the ``<details class="solution">`` blocks of markdown cells
    (a markdown cell left empty goes too), clears the outputs and execution counts of the code cells and the
    attachments of the markdown cells, and marks the notebook ``metadata.kinematics.edition = "student"``.
    ``notebook`` itself is not changed.

    Parameters
    ----------
    notebook : dict
        A notebook (nbformat 4 JSON) with ``cells``.

    Returns
    -------
    dict
        The student edition.

    Raises
    ------
    KinematicsError
        If ``notebook`` is not a dict with ``cells``, or removing the solutions would remove an
        ``### Exercise N`` heading.
    """
    if not isinstance(notebook, dict) or "cells" not in notebook:
        raise KinematicsError(
            f"notebook must be a notebook's JSON (a dict with 'cells'); got {type(notebook).__name__}")
    out = copy.deepcopy(notebook)
    cells = []
    for cell in out["cells"]:
        if cell["cell_type"] == "code" and is_solution(cell):
            continue
        if cell["cell_type"] == "markdown":
            text = SOLUTION_BLOCK.sub("\n", source(cell)).rstrip() + "\n"
            if not text.strip():
                continue
            cell["source"] = text.splitlines(keepends=True)
            cell.get("attachments", {}).clear()
        if cell["cell_type"] == "code":
            cell["outputs"], cell["execution_count"] = [], None
        cells.append(cell)
    out["cells"] = cells
    out.setdefault("metadata", {})["kinematics"] = {"edition": "student"}
    if exercise_numbers(out) != exercise_numbers(notebook):
        raise KinematicsError("notebook: removing the solutions would remove an exercise heading; keep the "
                              "'### Exercise N' heading outside the <details class=\"solution\"> block")
    return out


def write_student_editions(source_dir: str | Path, target_dir: str | Path) -> list[Path]:
    """Write the student edition of every ``*.ipynb`` of a folder to another folder.

    Each file keeps its name; an existing file of that name in ``target_dir`` is overwritten.

    Parameters
    ----------
    source_dir : str or pathlib.Path
        The folder of the notebooks (not searched recursively).
    target_dir : str or pathlib.Path
        The folder written to, created with its parents if missing.

    Returns
    -------
    list of pathlib.Path
        The files written, in the order of their names.

    Raises
    ------
    KinematicsError
        If ``source_dir`` is not a folder, or ``student_edition`` rejects a notebook.
    """
    source_dir, target_dir = Path(source_dir), Path(target_dir)
    if not source_dir.is_dir():
        raise KinematicsError(f"source_dir must be a folder of notebooks; got {str(source_dir)!r}")
    target_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for path in sorted(source_dir.glob("*.ipynb")):
        notebook = json.loads(path.read_text(encoding="utf-8"))
        target = target_dir / path.name
        target.write_text(json.dumps(student_edition(notebook), indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
        written.append(target)
    return written
