"""The numpydoc rules the docstrings are held to: one source for the docs build and for the test.

``docs/conf.py`` sets ``numpydoc_validation_checks = CHECKS`` and ``numpydoc_validation_exclude = EXCLUDE``,
so ``sphinx-build -W`` fails on a docstring of the API reference that breaks a rule;
``tests/test_docstrings.py`` runs ``numpydoc.validate.validate`` with the same checks on every public name
of the package, without building the docs.

Methods that ``Robot`` binds from the algorithm modules (``Robot.jacobian_dot = jacobian_dot``) document
the parameters after ``robot``, the method's ``self``: their ``def`` line carries ``# numpydoc ignore=PR01``
(numpydoc's own per-object switch), and the test checks that every other parameter is documented.
"""

CHECKS = {
    "all",  # every numpydoc check, except these four:
    "ES01",  # an extended summary only where it helps; most functions are said by their summary and sections
    "EX01",  # examples where a worked number helps (they run as doctests), not on every function
    "SA01",  # See Also is optional: the text cross-references what matters
    "SS05",  # a summary may name what a function returns ("Rotation about the x axis."); numpydoc's test of an
    # infinitive (the first word does not end in "s") also rejects nouns and possessives ("Poses", "Pinocchio's")
}
"""``numpydoc_validation_checks``: all of numpydoc's checks but ES01, EX01, SA01 and SS05."""

EXCLUDE = (r"^kinematics\.(ik\.)?IKResult\.(q|success|iterations|position_error|orientation_error|message|in_collision)$",)
"""``numpydoc_validation_exclude``: the fields of the named tuple ``IKResult``, whose docstrings are Python's
("Alias for field number N"); the class docstring documents them."""
