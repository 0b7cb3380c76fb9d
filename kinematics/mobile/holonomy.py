"""Holonomy by the Lie algebra rank condition (chapter §3.2.1).

The controls of a wheeled robot span, at each configuration q, the instantaneous freedoms
g_1(q) … g_m(q) (Eq. 3.5): ``instantaneous_dof`` is their rank. Switching between controls
also moves the robot along Lie brackets

    [f, g](q) = Dg(q) f(q) − Df(q) g(q)

(forward along f, along g, back along f, back along g nets ``[f, g] · t²``), and along
brackets of brackets. The dimension of the span of all of them, the Lie algebra of the
fields, is the number of *reachable* degrees of freedom (the Chow–Rashevskii / Frobenius
theorem). Equal counts mean every velocity constraint integrates to a position constraint
f(q) = 0 (Eq. 3.15): a holonomic system; a larger reachable count means nonholonomic.

Everything here is numeric: directional derivatives by central differences of the fields,
brackets nested by composing those differences, ranks by SVD at sampled configurations.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import KinematicsError
from ..validation import check_array, check_scalar

VectorField = Callable[[NDArray[np.float64]], NDArray[np.float64]]

DIFFERENCE_STEP = 1e-4
"""Central-difference step along a unit direction [in q's units]; with nested brackets two
levels deep the error stays near 1e-8 (truncation ~h², round-off ~eps/h²)."""

RANK_TOL = 1e-6
"""Vectors shorter than this count as zero; singular values of the normalised span above it count."""

SAMPLE_CONFIGURATIONS = np.array([[0.0, 0.0, 0.0], [0.7, -0.4, 1.1], [-1.3, 2.1, -2.6]])
"""Configurations (x, y, θ) at which the generic rank of a planar base's fields is taken (the largest rank
found)."""


def directional_derivative(
    f: VectorField, q: ArrayLike, direction: ArrayLike, step: float = DIFFERENCE_STEP
) -> NDArray[np.float64]:
    """Directional derivative ``Df(q) · direction`` of a vector field, by a central difference.

    Parameters
    ----------
    f : callable
        The vector field, ``q → (n,)``.
    q : array_like, shape (n,)
        The configuration.
    direction : array_like, shape (n,)
        The direction; zero gives zero.
    step : float, default 1e-4
        Difference step along the unit direction, in q's units (``DIFFERENCE_STEP``).

    Returns
    -------
    ndarray, shape (n,)
        The derivative.
    """
    q, direction = np.asarray(q, dtype=float), np.asarray(direction, dtype=float)
    size = np.linalg.norm(direction)
    if size == 0.0:
        return np.zeros_like(np.asarray(f(q), dtype=float))
    h = step / size
    return (np.asarray(f(q + h * direction)) - np.asarray(f(q - h * direction))) / (2.0 * h)


def lie_bracket(f: VectorField, g: VectorField, step: float = DIFFERENCE_STEP) -> VectorField:
    """The Lie bracket ``[f, g](q) = Dg(q) f(q) − Df(q) g(q)`` of two vector fields.

    Switching between the two motions nets ``[f, g] · t²`` (forward along f, along g, back along f, back
    along g), the direction that decides holonomy (§3.2.1).

    Parameters
    ----------
    f, g : callable
        Vector fields, ``q → (n,)``.
    step : float, default 1e-4
        Difference step of the derivatives (``DIFFERENCE_STEP``).

    Returns
    -------
    callable
        The bracket, a vector field ``q → (n,)``.

    Raises
    ------
    KinematicsError
        If ``f`` or ``g`` is not callable, or ``step`` is not a number > 0.
    """
    for name, field in (("f", f), ("g", g)):
        if not callable(field):
            raise KinematicsError(f"{name} must be a vector field, a callable q → (n,); got {type(field).__name__}")
    step = check_scalar(step, "step", positive=True)

    def bracket(q: ArrayLike) -> NDArray[np.float64]:
        q = np.asarray(q, dtype=float)
        return directional_derivative(g, q, f(q), step) - directional_derivative(f, q, g(q), step)

    return bracket


def span_rank(vectors: ArrayLike, tol: float = RANK_TOL) -> int:
    """Rank of a set of vectors, each normalised first; vectors shorter than ``tol`` count as zero.

    Parameters
    ----------
    vectors : array_like, shape (n, k)
        The vectors, as columns.
    tol : float, default 1e-6
        Length below which a column is zero, and singular-value threshold of the normalised span
        (``RANK_TOL``).

    Returns
    -------
    int
        The rank.
    """
    vectors = np.asarray(vectors, dtype=float)
    if vectors.size == 0:
        return 0
    norms = np.linalg.norm(vectors, axis=0)
    kept = vectors[:, norms > tol] / norms[norms > tol]
    if kept.shape[1] == 0:
        return 0
    return int(np.sum(np.linalg.svd(kept, compute_uv=False) > tol))


def lie_algebra_rank(
    fields: Sequence[VectorField], q: ArrayLike, tol: float = RANK_TOL, step: float = DIFFERENCE_STEP
) -> int:
    """Dimension at ``q`` of the span of vector fields and all their iterated Lie brackets.

    Each field is first divided by its largest entry at ``q`` (a constant, which changes no span): the rank then
    does not depend on the units of the controls, although brackets scale with the square of the fields' size.
    Brackets are added level by level, ``[g_i, b]`` for every field g_i and every bracket b of the previous
    level (these left-nested brackets span the whole Lie algebra), until the rank reaches ``len(q)`` or a
    level adds no direction (then the span is closed under brackets and no deeper level can add one).

    Parameters
    ----------
    fields : sequence of callable
        The vector fields, ``q → (n,)``: the columns ``g_i`` of ``G(q)`` (chapter Eq. 3.5).
    q : array_like, shape (n,)
        A generic configuration.
    tol : float, default 1e-6
        Rank tolerance, as for ``span_rank``.
    step : float, default 1e-4
        Difference step of the brackets.

    Returns
    -------
    int
        The rank of the Lie algebra at ``q``: the reachable degrees of freedom.

    Raises
    ------
    KinematicsError
        If ``q`` is not a finite vector, ``fields`` is not a non-empty list of callables whose values (and
        brackets) are finite vectors like ``q``, or ``tol`` or ``step`` is not a number > 0.
    """
    q = check_array(q, "q", (None,), batch=False)
    fields = list(fields) if isinstance(fields, Sequence) and not isinstance(fields, str) else []
    if not fields or not all(callable(f) for f in fields):
        raise KinematicsError("fields must be a non-empty list of vector fields, callables q → (n,)")
    tol, step = check_scalar(tol, "tol", positive=True), check_scalar(step, "step", positive=True)
    columns = [check_array(f(q), "a vector field's value", (len(q),), batch=False) for f in fields]
    sizes = [float(np.abs(c).max()) or 1.0 for c in columns]  # a field zero at q stays as it is
    fields = [_divided(f, size) for f, size in zip(fields, sizes, strict=True)]
    columns = [c / size for c, size in zip(columns, sizes, strict=True)]
    rank, level = span_rank(np.array(columns).T, tol), fields
    while 0 < rank < len(q):
        level = [lie_bracket(f, b, step) for f in fields for b in level]
        columns += [check_array(b(q), "a Lie bracket's value", (len(q),), batch=False) for b in level]
        new_rank = span_rank(np.array(columns).T, tol)
        if new_rank == rank:
            break
        rank = new_rank
    return rank


def _divided(f: VectorField, size: float) -> VectorField:
    """The vector field ``f / size``."""

    def divided(q: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.asarray(f(q), dtype=float) / size

    return divided


def generic_rank(
    fields: Sequence[VectorField], samples: ArrayLike = SAMPLE_CONFIGURATIONS, tol: float = RANK_TOL
) -> int:
    """The number of reachable degrees of freedom: the largest :func:`lie_algebra_rank` over sample configurations.

    Parameters
    ----------
    fields : sequence of callable
        The vector fields, ``q → (3,)``.
    samples : array_like, shape (k, 3), default SAMPLE_CONFIGURATIONS
        Configurations ``(x, y, θ)`` at which the rank is taken.
    tol : float, default 1e-6
        Rank tolerance, as for ``span_rank``.

    Returns
    -------
    int
        The largest rank found.
    """
    return max(lie_algebra_rank(fields, q, tol) for q in np.atleast_2d(samples))
