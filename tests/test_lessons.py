"""The teaching notebooks as lessons: exercises with hidden, executed and checked solutions, the install cell,
the shared plotting module, figures at dpi ≥ 110 saved as static images, and a generated student edition.

Every notebook with a "### Exercise" heading is held to this; LESSONS lists those that must have them.
(The notebooks' execution itself is tests/test_notebooks.py: a solution that asserts something false fails there.)
"""

import ast
import base64
import json
import re
import struct
from pathlib import Path

import pytest

import kinematics as kin
from kinematics.exercises import notebooks as nbtools

NOTEBOOK_DIR = Path(__file__).resolve().parent.parent / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("*.ipynb"))
LESSONS = {"01_rigid_bodies_and_rotations.ipynb", "02_homogeneous_transforms.ipynb", "03_configuration_spaces.ipynb",
           "04_forward_kinematics_dh.ipynb", "05_inverse_kinematics.ipynb", "06_velocity_kinematics.ipynb",
           "07_mobile_robots.ipynb"}
"""Notebooks that must be full lessons: all seven."""
MIN_DPI = 110
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


def read(path):
    return json.loads(path.read_text(encoding="utf-8"))


def lessons():
    found = [p for p in NOTEBOOKS if nbtools.exercise_numbers(read(p))]
    assert {p.name for p in found} >= LESSONS, "a notebook of LESSONS has no exercise"
    return found


LESSON_PATHS = lessons()


def test_every_notebook_is_a_lesson():
    assert {p.name for p in NOTEBOOKS} == LESSONS


def png_dpi(data):
    """The resolution a PNG declares in its pHYs chunk [dots per inch], or None."""
    raw = base64.b64decode(data)
    at = raw.find(b"pHYs")
    if at < 0:
        return None
    x, _, unit = struct.unpack(">IIB", raw[at + 4: at + 13])
    return x * 0.0254 if unit == 1 else None


@pytest.mark.parametrize("path", LESSON_PATHS, ids=[p.name for p in LESSON_PATHS])
def test_every_exercise_has_an_answer_cell_and_a_hidden_solution_that_checks_itself(path):
    notebook = read(path)
    number = path.name[:2]
    cells = notebook["cells"]
    numbers = nbtools.exercise_numbers(notebook)
    assert len(numbers) >= 3 and numbers == list(range(1, len(numbers) + 1))
    starts = [i for i, c in enumerate(cells) if c["cell_type"] == "markdown" and nbtools.EXERCISE_HEADING.search(
        nbtools.source(c))]
    for n, start in zip(numbers, starts, strict=True):
        end = next((i for i in range(start + 1, len(cells)) if cells[i]["cell_type"] == "markdown"
                    and re.match(r"#{1,3} ", nbtools.source(cells[i]))), len(cells))
        block = cells[start:end]
        exercise = f"{number}.{n}"
        assert exercise in kin.exercises.exercises(), exercise
        call = f'kin.exercises.check("{exercise}", '
        student = [c for c in block if c["cell_type"] == "code" and not nbtools.is_solution(c)]
        assert any(call in nbtools.source(c) and "answer = None" in nbtools.source(c) for c in student), exercise
        assert any(nbtools.SOLUTION_BLOCK.search(nbtools.source(c)) for c in block if c["cell_type"] == "markdown")
        solutions = [c for c in block if c["cell_type"] == "code" and nbtools.is_solution(c)]
        assert solutions, f"exercise {exercise} has no solution cell"
        for cell in solutions:
            assert cell["metadata"]["jupyter"] == {"source_hidden": True, "outputs_hidden": True}  # folded
            assert f"assert {call}" in nbtools.source(cell), exercise
            shown = "".join("".join(o.get("data", {}).get("text/plain", "")) for o in cell["outputs"])
            assert "✔" in shown, f"the saved solution of {exercise} does not show a correct check"


@pytest.mark.parametrize("path", LESSON_PATHS, ids=[p.name for p in LESSON_PATHS])
def test_lessons_start_with_the_install_cell_and_draw_with_the_plotting_module(path):
    notebook = read(path)
    code = [nbtools.source(c) for c in notebook["cells"] if c["cell_type"] == "code"]
    assert code[0].strip() == nbtools.INSTALL_CELL.strip()
    assert "plotting.use_style()" in code[1]
    everything = "\n".join(code)
    assert not re.search(r"^def (draw|plot)_", everything, re.MULTILINE), "a local drawing helper: use kin.plotting"
    assert '"figure.dpi": 80' not in everything
    text = "\n".join(nbtools.source(c) for c in notebook["cells"] if c["cell_type"] == "markdown")
    assert "Predict before you run" in text


@pytest.mark.parametrize("path", LESSON_PATHS, ids=[p.name for p in LESSON_PATHS])
def test_lessons_are_saved_executed_with_static_figures_at_110_dpi(path):
    notebook = read(path)
    assert "widgets" not in notebook.get("metadata", {})
    figures = 0
    for cell in notebook["cells"]:
        if cell["cell_type"] != "code":
            continue
        assert cell["execution_count"] is not None, "the notebook is not saved executed"
        for output in cell["outputs"]:
            assert output["output_type"] != "error"
            data = output.get("data", {})
            assert WIDGET_VIEW not in data, "a live widget view was saved: save with notebooks/execute.py"
            if "image/png" in data:
                figures += 1
                assert png_dpi(data["image/png"]) >= MIN_DPI - 0.5
    assert figures >= 4


def test_lessons_have_explorers():
    found = {p.name for p in LESSON_PATHS
             if re.search(r"plotting\.\w+_explorer\(", "\n".join(nbtools.source(c) for c in read(p)["cells"]))}
    assert {"01_rigid_bodies_and_rotations.ipynb", "03_configuration_spaces.ipynb", "04_forward_kinematics_dh.ipynb",
            "05_inverse_kinematics.ipynb", "06_velocity_kinematics.ipynb", "07_mobile_robots.ipynb"} <= found


def names(text):
    """(assigned, loaded) names of a code cell; IPython magics skipped."""
    tree = ast.parse("\n".join(line for line in text.splitlines() if not line.lstrip().startswith(("%", "!"))))
    assigned, loaded = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name):
            (assigned if isinstance(node.ctx, ast.Store) else loaded).add(node.id)
        elif isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            assigned.add(node.name)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            assigned |= {(a.asname or a.name).split(".")[0] for a in node.names}
        elif isinstance(node, ast.arg):
            assigned.add(node.arg)
    return assigned, loaded


@pytest.mark.parametrize("path", LESSON_PATHS, ids=[p.name for p in LESSON_PATHS])
def test_the_student_edition_has_no_solutions_and_needs_none(path):
    notebook = read(path)
    student = nbtools.student_edition(notebook)
    assert student["metadata"]["kinematics"] == {"edition": "student"}
    assert nbtools.exercise_numbers(student) == nbtools.exercise_numbers(notebook)
    for cell in student["cells"]:
        assert not nbtools.is_solution(cell)
        assert 'class="solution"' not in nbtools.source(cell)
        if cell["cell_type"] == "code":
            assert cell["outputs"] == [] and cell["execution_count"] is None
    solution_only, student_defined = set(), set()
    for cell in notebook["cells"]:
        if cell["cell_type"] != "code":
            continue
        assigned, loaded = names(nbtools.source(cell))
        if nbtools.is_solution(cell):
            solution_only |= assigned - student_defined
            continue
        missing = (loaded - assigned) & (solution_only - student_defined)
        assert not missing, f"a student cell uses {sorted(missing)}, which only a solution defines"
        student_defined |= assigned
    kept = sum(c["cell_type"] == "code" for c in student["cells"])
    removed = sum(nbtools.is_solution(c) for c in notebook["cells"])
    assert kept + removed == sum(c["cell_type"] == "code" for c in notebook["cells"]) and removed >= 3


def test_write_student_editions(tmp_path):
    written = nbtools.write_student_editions(NOTEBOOK_DIR, tmp_path / "student")
    assert [p.name for p in written] == [p.name for p in NOTEBOOKS]
    for path in written:
        text = path.read_text(encoding="utf-8")
        assert 'class=\\"solution\\"' not in text and '"solution"' not in text
    with pytest.raises(kin.KinematicsError, match="source_dir"):
        nbtools.write_student_editions(tmp_path / "missing", tmp_path)
    bad = {"cells": [{"cell_type": "markdown", "metadata": {}, "source":
                      '<details class="solution">\n\n### Exercise 1\n</details>'}]}
    with pytest.raises(kin.KinematicsError, match="heading"):
        nbtools.student_edition(bad)
