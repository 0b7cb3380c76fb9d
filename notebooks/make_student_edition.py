"""Write the student edition of the teaching notebooks: every worked solution removed, every output cleared.

    python notebooks/make_student_edition.py [TARGET]    # default: notebooks_student/ beside notebooks/

Generated from the notebooks by :func:`kinematics.exercises.notebooks.student_edition` — never copied by hand —
so the two editions cannot drift apart. The default folder sits beside ``notebooks/``, at the same depth, so that
the notebooks' relative paths (``../robots/…``, the install cell's ``../pyproject.toml``) still hold. Students check their answers with ``kin.exercises.check("NN.k", answer)``,
which says what is off without showing the solution.
"""

from __future__ import annotations

import sys
from pathlib import Path

from kinematics.exercises.notebooks import write_student_editions

HERE = Path(__file__).resolve().parent


def main(argv: list[str]) -> int:
    target = Path(argv[0]) if argv else HERE.parent / "notebooks_student"
    for path in write_student_editions(HERE, target):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
