"""Sphinx configuration of the kinematics documentation.

Build: ``pip install ".[docs]" && sphinx-build -W --keep-going -b html docs docs/_build/html``.
The notebooks are rendered from their saved outputs (no execution here); the gallery takes the first
figure of each. Nothing is fetched from the network: MathJax is bundled (sphinx-mathjax-offline) and
there is no intersphinx.
"""

from __future__ import annotations

import base64
import json
import shutil
import sys
from pathlib import Path

DOCS = Path(__file__).parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(DOCS))

import docstring_rules  # noqa: E402
import kinematics  # noqa: E402

project = "kinematics"
author = "the kinematics developers"
copyright = "2026, the kinematics developers"  # noqa: A001
release = kinematics.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "numpydoc",
    "myst_nb",
    "sphinxarg.ext",
    "sphinx-mathjax-offline",
]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}  # .rst first: autosummary writes its stubs in it
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "**.ipynb_checkpoints"]
html_theme = "furo"
html_title = f"kinematics {release}"
html_static_path = ["_static"]
templates_path = ["_templates"]

# the notebooks: rendered from their saved outputs, never executed by the docs build
nb_execution_mode = "off"
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

autosummary_generate = True
autosummary_ignore_module_all = False  # a submodule's page lists the names of its __all__
autodoc_default_options = {"members": True, "show-inheritance": True}
autodoc_typehints = "none"  # the numpydoc sections say the types; signatures stay readable
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
# every docstring of the API reference passes numpydoc's validation (a failure is a warning, so -W fails the build);
# the check set and the names excluded are in docs/docstring_rules.py, shared with tests/test_docstrings.py
numpydoc_validation_checks = docstring_rules.CHECKS
numpydoc_validation_exclude = set(docstring_rules.EXCLUDE)
nitpicky = True
nitpick_ignore_regex = [
    (r"py:.*", r"(np|numpy|pin|pinocchio|meshcat|numpy\.typing|collections\.abc|typing|pathlib|argparse)\..*"),
    (r"py:.*", r"(ArrayLike|NDArray|Path|Any|Callable|Sequence|Iterator|optional|default|array_like|array-like)"),
    (r"py:.*", r"(float|int|str|bool|dict|list|tuple|None|object|callable|Generator)"),
]


def _copy_notebooks() -> None:
    """notebooks/*.ipynb → docs/notebooks/ (rendered as saved), and docs/gallery.md: each notebook's first
    figure, linked to the notebook (both generated here, neither committed)."""
    target, gallery = DOCS / "notebooks", DOCS / "_static" / "gallery"
    for folder in (target, gallery):
        shutil.rmtree(folder, ignore_errors=True)
        folder.mkdir(parents=True)
    page = ["# Gallery", "", "One picture per teaching notebook — its first figure, as saved with the notebook;",
            "the title links to the notebook.", ""]
    for notebook in sorted((ROOT / "notebooks").glob("*.ipynb")):
        shutil.copy(notebook, target / notebook.name)
        cells = json.loads(notebook.read_text(encoding="utf-8"))["cells"]
        title = next(("".join(c["source"]).splitlines()[0].lstrip("# ") for c in cells if c["cell_type"] == "markdown"),
                     notebook.stem)
        pictures = [output["data"]["image/png"] for cell in cells for output in cell.get("outputs", [])
                    if "image/png" in output.get("data", {})]
        page += [f"## [{title}](notebooks/{notebook.stem}.ipynb)", ""]
        if pictures:
            (gallery / f"{notebook.stem}.png").write_bytes(base64.b64decode("".join(pictures[0])))
            page += [f"```{{image}} _static/gallery/{notebook.stem}.png", f":alt: {title}", ":width: 480px",
                     f":target: notebooks/{notebook.stem}.html", "```", ""]
    (DOCS / "gallery.md").write_text("\n".join(page), encoding="utf-8")


_copy_notebooks()
