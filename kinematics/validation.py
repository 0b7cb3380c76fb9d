"""Validators used at every public entry: they check and return clean float64 arrays.

Each ``check_*`` function raises :class:`~kinematics.errors.KinematicsError` with a
message that names the argument, states what was expected and shows what was received.
"""

from __future__ import annotations

import math
import re
from collections.abc import Collection, Sequence
from typing import TypeAlias, TypeVar, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._layout import Entry, chunks, entries, normalised
from .errors import KinematicsError

ROTATION_TOL = 1e-6
"""Default tolerance on orthonormality and ``det = +1`` for input rotations."""

NEAR_ROTATION = 1e-2
"""Below this ``max|RᵀR − I|`` a refused matrix is a rotation with rounded entries: the message says how to
project it."""

QUATERNION_TOL = 1e-6
"""Default tolerance on the norm of input unit quaternions."""

T = TypeVar("T")


def _describe(value: object) -> str:
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape}"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _shape_text(shape: tuple[int | None, ...]) -> str:
    return "(" + ", ".join("N" if s is None else str(s) for s in shape) + (",)" if len(shape) == 1 else ")")


def check_array(value: ArrayLike, name: str, shape: tuple[int | None, ...], batch: bool = True) -> NDArray[np.float64]:
    """Validate an array argument: finite float64 of a given shape, or a batch of them.

    Parameters
    ----------
    value : array_like
        The argument as given.
    name : str
        The argument's name in error messages.
    shape : tuple of int or None
        The shape of one item; ``None`` entries take any length.
    batch : bool, default True
        Also accept ``(N, *shape)``.

    Returns
    -------
    ndarray
        ``value`` as a finite float64 array of ``shape`` (or ``(N, *shape)``); an array that already is one is
        not copied.

    Raises
    ------
    KinematicsError
        If ``value`` is not real and numeric, of another shape, or not finite (naming the first bad entry).
    """
    try:
        array = np.asarray(value)
        if array.dtype.kind not in "iuf":  # reject complex, strings, booleans and objects
            raise TypeError
        array = array.astype(np.float64, copy=False)
    except (TypeError, ValueError):
        raise KinematicsError(
            f"{name} must be a numeric array of real numbers, shape {_shape_text(shape)}; got {_describe(value)}"
        ) from None
    allowed = [shape] + ([(None, *shape)] if batch else [])
    if not any(_matches(array.shape, s) for s in allowed):
        expected = " or ".join(_shape_text(s) for s in allowed)
        raise KinematicsError(f"{name} must have shape {expected}, got shape {array.shape}")
    if not np.isfinite(array).all():
        index = tuple(int(i) for i in np.argwhere(~np.isfinite(array))[0])
        raise KinematicsError(f"{name} must be finite, got {array[index]} at index {index}")
    return array


def _matches(actual: tuple[int, ...], expected: tuple[int | None, ...]) -> bool:
    return len(actual) == len(expected) and all(e is None or a == e for a, e in zip(actual, expected, strict=True))


def check_scalar(value: object, name: str, positive: bool = False, nonnegative: bool = False) -> float:
    """Validate a number argument: a finite Python float, optionally > 0 or >= 0.

    Parameters
    ----------
    value : object
        The argument as given; strings, bytes, booleans and complex numbers are refused.
    name : str
        The argument's name in error messages.
    positive : bool, default False
        Require ``value > 0``.
    nonnegative : bool, default False
        Require ``value >= 0``.

    Returns
    -------
    float
        ``value`` as a float.

    Raises
    ------
    KinematicsError
        If ``value`` is not a finite real number, or breaks the sign requirement.
    """
    try:
        if isinstance(value, (str, bytes, bool, complex, np.complexfloating, np.bool_)):
            raise TypeError
        number = float(value)  # type: ignore[arg-type]  # any object: float() rejects the bad ones
    except (TypeError, ValueError, OverflowError):  # OverflowError: an int beyond the float range
        raise KinematicsError(f"{name} must be a real number, got {_describe(value)}") from None
    if not np.isfinite(number):
        raise KinematicsError(f"{name} must be finite, got {number}")
    if positive and not number > 0:
        raise KinematicsError(f"{name} must be > 0, got {number}")
    if nonnegative and not number >= 0:
        raise KinematicsError(f"{name} must be >= 0, got {number}")
    return number


def check_count(value: object, name: str, minimum: int = 1, maximum: int | None = None) -> int:
    """Validate a count argument: an integer (not a bool) in ``minimum..maximum``.

    Parameters
    ----------
    value : object
        The argument as given.
    name : str
        The argument's name in error messages.
    minimum : int, default 1
        The smallest value accepted.
    maximum : int, optional
        The largest value accepted; None for no bound.

    Returns
    -------
    int
        ``value`` as a Python int.

    Raises
    ------
    KinematicsError
        If ``value`` is not an integer or lies outside the range.
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise KinematicsError(f"{name} must be an integer >= {minimum}; got {_describe(value)}")
    if maximum is not None and value > maximum:
        raise KinematicsError(f"{name} must be an integer in {minimum}..{maximum}; got {_describe(value)}")
    return int(value)


NAME_PATTERN = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-]*")
"""Names the package writes into URDF (robots, joints, links): a letter or ``_``, then letters, digits, ``_ . -``."""


def check_name(value: object, name: str) -> str:
    """Validate a name the package writes into URDF: it must match ``NAME_PATTERN``.

    Parameters
    ----------
    value : object
        The argument as given.
    name : str
        The argument's name in error messages.

    Returns
    -------
    str
        ``value``: a letter or ``_``, then letters, digits, ``_``, ``.`` or ``-``.

    Raises
    ------
    KinematicsError
        If ``value`` is not such a string.
    """
    if not isinstance(value, str) or not NAME_PATTERN.fullmatch(value):
        raise KinematicsError(
            f"{name} must be a name of letters, digits, '_', '.' or '-' that starts with a letter or '_'; "
            f"got {value!r:.80}"
        )
    return value


def check_kind(value: T, name: str, attributes: Collection[str], what: str) -> T:
    """Validate an object argument by what it has (duck typing: a layer need not import another's class).

    Parameters
    ----------
    value : object
        The argument as given.
    name : str
        The argument's name in error messages.
    attributes : collection of str
        Attributes every object of the kind has, e.g. ``("model", "coordinates")`` for a Robot.
    what : str
        The kind in error messages, e.g. ``"a kinematics Robot (kin.load(...))"``.

    Returns
    -------
    object
        ``value`` itself.

    Raises
    ------
    KinematicsError
        If ``value`` lacks one of ``attributes``.
    """
    if not all(hasattr(value, attribute) for attribute in attributes):
        raise KinematicsError(f"{name} must be {what}; got {_describe(value)}")
    return value


ROBOT = (("model", "coordinates", "fk_batch"), "a kinematics Robot (kin.load(...))")
"""``check_kind(robot, "robot", *ROBOT)``: the attributes and the name of a Robot."""


def check_rng(rng: object, name: str = "rng") -> np.random.Generator:
    """Validate a random-generator argument and return a numpy Generator.

    Parameters
    ----------
    rng : None, int or numpy.random.Generator
        None (fresh entropy), a non-negative integer seed, or a Generator (returned as it is).
    name : str, default "rng"
        The argument's name in error messages.

    Returns
    -------
    numpy.random.Generator
        The generator.

    Raises
    ------
    KinematicsError
        If ``rng`` is none of these.
    """
    if isinstance(rng, np.random.Generator):
        return rng
    try:
        if isinstance(rng, (bool, float, str, bytes)):
            raise TypeError
        return np.random.default_rng(rng)  # type: ignore[arg-type]  # any object: default_rng rejects the bad ones
    except (TypeError, ValueError):
        raise KinematicsError(
            f"{name} must be None, a non-negative integer seed or a numpy Generator; got {_describe(rng)}"
        ) from None


def check_choice(value: object, name: str, choices: Collection[str]) -> str:
    """Validate a string argument that must be one of ``choices``.

    Parameters
    ----------
    value : object
        The argument as given.
    name : str
        The argument's name in error messages.
    choices : collection of str
        The valid values, listed in the message.

    Returns
    -------
    str
        ``value``.

    Raises
    ------
    KinematicsError
        If ``value`` is not one of ``choices``.
    """
    if not isinstance(value, str) or value not in choices:
        raise KinematicsError(f"{name} must be one of {', '.join(choices)}; got {value!r:.80}")
    return value


def rotation_errors(
    R: NDArray[np.float64],
) -> tuple[np.float64 | NDArray[np.float64], np.float64 | NDArray[np.float64]]:
    """How far matrices are from rotations: ``max |RᵀR − I|`` and ``|det R − 1|`` per matrix.

    Parameters
    ----------
    R : ndarray, shape (3, 3) or (..., 3, 3)
        Finite float64 matrices.

    Returns
    -------
    ortho : numpy.float64 or ndarray
        The largest entry of ``|RᵀR − I|`` of each matrix, shape ``R.shape[:-2]``.
    det : numpy.float64 or ndarray
        ``|det R − 1|`` of each matrix, shape ``R.shape[:-2]``.
    """
    if R.ndim == 2:  # on Python floats: a dozen numbers are cheaper there than in numpy
        *single_gram, single_det = _deviations(*zip(*R.tolist(), strict=True))
        return np.float64(max(map(abs, single_gram))), np.float64(abs(single_det))
    flat = R.reshape(-1, 3, 3)
    ortho, det = np.empty(len(flat)), np.empty(len(flat))
    for part in chunks(len(flat)):
        e = entries(flat[part])
        *gram, det[part] = _deviations(e[:, 0], e[:, 1], e[:, 2])
        ortho[part] = np.abs(gram[0])
        for deviation in gram[1:]:
            np.maximum(ortho[part], np.abs(deviation), out=ortho[part])
    np.abs(det, out=det)
    return ortho.reshape(R.shape[:-2]), det.reshape(R.shape[:-2])


_Column: TypeAlias = Sequence[float] | NDArray[np.float64]
"""Three entries of a matrix column: numbers, or arrays of length M (one entry of M matrices each)."""


@overload
def _deviations(c0: Sequence[float], c1: Sequence[float], c2: Sequence[float]) -> tuple[float, ...]: ...
@overload
def _deviations(
    c0: NDArray[np.float64], c1: NDArray[np.float64], c2: NDArray[np.float64]
) -> tuple[NDArray[np.float64], ...]: ...
def _deviations(c0: _Column, c1: _Column, c2: _Column) -> tuple[Entry, ...]:
    """The entries of RᵀR − I (diagonal, then above it) and det R − 1, for the columns ``c0, c1, c2`` of R
    (each three numbers, or three arrays of length M)."""
    cross = (c0[1] * c1[2] - c0[2] * c1[1], c0[2] * c1[0] - c0[0] * c1[2], c0[0] * c1[1] - c0[1] * c1[0])
    return (_dot(c0, c0) - 1.0, _dot(c1, c1) - 1.0, _dot(c2, c2) - 1.0, _dot(c0, c1), _dot(c0, c2), _dot(c1, c2),
            _dot(cross, c2) - 1.0)


def _dot(a: _Column, b: _Column) -> Entry:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def check_rotation(value: ArrayLike, name: str = "R", tol: float = ROTATION_TOL, dim: int = 3) -> NDArray[np.float64]:
    """Validate a rotation-matrix argument: orthonormal with det +1 within ``tol``.

    Parameters
    ----------
    value : array_like, shape (dim, dim) or (N, dim, dim)
        The argument as given.
    name : str, default "R"
        The argument's name in error messages.
    tol : float, default 1e-6
        Largest deviation accepted in ``|RᵀR − I|`` and ``|det R − 1|`` (``ROTATION_TOL``).
    dim : {3, 2}, default 3
        The dimension of the rotation.

    Returns
    -------
    ndarray, shape (dim, dim) or (N, dim, dim)
        The rotation(s) as finite float64 (not re-orthonormalised).

    Raises
    ------
    KinematicsError
        If ``value`` is not finite, of a wrong shape, or not a rotation (a reflection included).
    """
    R = check_array(value, name, (dim, dim))
    if dim == 2:
        R3 = np.zeros((*R.shape[:-2], 3, 3))
        R3[..., :2, :2] = R
        R3[..., 2, 2] = 1.0
    else:
        R3 = R
    ortho, det = rotation_errors(R3)
    bad = (ortho > tol) | (det > tol)
    if bad.any():
        index = np.unravel_index(np.argmax(bad), bad.shape) if bad.ndim else ()
        where = f" (matrix {tuple(int(i) for i in index)})" if bad.ndim else ""
        deviation, d = float(np.asarray(ortho)[index]), float(np.linalg.det(R3[index]))
        rounded = deviation < NEAR_ROTATION and d > 0.0
        raise KinematicsError(
            f"{name} must be a rotation matrix (orthonormal with det +1 within {tol:g}){where}; "
            f"got max|RᵀR − I| = {deviation:.3g} and det = {d:.6g}"
            + ("; rounded digits (a printed matrix)? kin.project_to_rotation(R) gives the nearest rotation"
               if rounded else "")
        )
    return R


def check_unit_quaternion(value: ArrayLike, name: str = "q", tol: float = QUATERNION_TOL) -> NDArray[np.float64]:
    """Validate a unit-quaternion argument ``[w, x, y, z]`` and normalise it.

    Parameters
    ----------
    value : array_like, shape (4,) or (N, 4)
        The argument as given.
    name : str, default "q"
        The argument's name in error messages.
    tol : float, default 1e-6
        Largest ``|‖q‖ − 1|`` accepted (``QUATERNION_TOL``).

    Returns
    -------
    ndarray, shape (4,) or (N, 4)
        The quaternion(s) normalised to unit length.

    Raises
    ------
    KinematicsError
        If ``value`` is not finite, of a wrong shape, or its norm differs from 1 by more than ``tol``.
    """
    q, norm = normalised(check_array(value, name, (4,)))
    off = np.abs(norm - 1.0)
    if (off > tol).any():
        worst = norm.flat[int(np.argmax(off))]
        shown = f"{worst:.6g}" if f"{worst:.6g}" != "1" else f"{worst:.12g}"  # never "1" for a norm that is not
        raise KinematicsError(
            f"{name} must be a unit quaternion [w, x, y, z] (norm 1 within {tol:g}); got norm {shown}"
        )
    return q


def check_transform(value: ArrayLike, name: str = "H", tol: float = ROTATION_TOL) -> NDArray[np.float64]:
    """Validate a homogeneous-transform argument ``[[R, p], [0, 1]]``, as chapter equation 3.133 writes it.

    One float64 4×4 array is tested on Python floats first (a dozen numbers are cheaper there than in
    numpy) and returned as it is when it passes; anything else goes through the full checks.

    Parameters
    ----------
    value : array_like, shape (4, 4) or (N, 4, 4)
        The argument as given.
    name : str, default "H"
        The argument's name in error messages.
    tol : float, default 1e-6
        Tolerance on the last row and on the rotation block (``ROTATION_TOL``).

    Returns
    -------
    ndarray, shape (4, 4) or (N, 4, 4)
        The transform(s) as finite float64.

    Raises
    ------
    KinematicsError
        If ``value`` is not finite, of a wrong shape, its last row is not ``[0, 0, 0, 1]`` or its rotation
        block is not a rotation.
    """
    if (
        type(value) is np.ndarray
        and value.shape == (4, 4)
        and value.dtype == np.float64
        and _is_transform(value.tolist(), tol)
    ):
        return value
    H = check_array(value, name, (4, 4))
    bottom = H[..., 3, :]
    if (np.abs(bottom - (0.0, 0.0, 0.0, 1.0)) > tol).any():  # np.allclose's test, at a third of its cost
        raise KinematicsError(
            f"{name} must be a homogeneous transform with last row [0, 0, 0, 1]; "
            f"got {bottom.reshape(-1, 4)[0].tolist()}"
        )
    check_rotation(H[..., :3, :3], f"rotation part of {name}", tol)
    return H


def _is_transform(rows: list[list[float]], tol: float) -> bool:
    """Whether the nested list ``rows`` of a 4×4 is a finite homogeneous transform within ``tol``."""
    (a, b, c, x), (d, e, f, y), (g, h, i, z), bottom = rows
    if bottom != [0.0, 0.0, 0.0, 1.0] or not math.isfinite(a + b + c + x + d + e + f + y + g + h + i + z):
        return False
    # _deviations written out: this runs on every transform a public function takes
    gram = max(abs(a * a + d * d + g * g - 1.0), abs(b * b + e * e + h * h - 1.0), abs(c * c + f * f + i * i - 1.0),
               abs(a * b + d * e + g * h), abs(a * c + d * f + g * i), abs(b * c + e * f + h * i))
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    return gram <= tol and abs(det - 1.0) <= tol


def check_axis_angle(axis: ArrayLike, angle: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Validate an axis-angle pair: normalise the axis and broadcast it with the angle.

    Parameters
    ----------
    axis : array_like, shape (3,) or (N, 3)
        Rotation axis, non-zero.
    angle : float or array_like, shape (N,)
        Rotation angle [rad].

    Returns
    -------
    axis : ndarray, shape (..., 3)
        The unit axis, broadcast to the common batch shape.
    angle : ndarray, shape (...)
        The angle, broadcast to the same batch shape.

    Raises
    ------
    KinematicsError
        If ``axis`` is zero (a norm below 1e-12 has no direction to trust), an argument is not finite or of a
        wrong shape, or the batch sizes differ.
    """
    k = check_array(axis, "axis", (3,))
    theta = check_array(angle, "angle", (), batch=True)
    k, norm = normalised(k)
    if (norm < 1e-12).any():
        raise KinematicsError(f"axis must be a non-zero 3-vector (norm at least 1e-12); got norm {norm.min():.3g}")
    shape = check_batch(("axis", k.shape[:-1]), ("angle", theta.shape))
    return np.broadcast_to(k, (*shape, 3)), np.broadcast_to(theta, shape)


def check_batch(*named_shapes: tuple[str, tuple[int, ...]]) -> tuple[int, ...]:
    """The broadcast of the batch shapes of several arguments.

    Parameters
    ----------
    *named_shapes : tuple of (str, tuple of int)
        One ``(name, batch shape)`` pair per argument.

    Returns
    -------
    tuple of int
        The common batch shape.

    Raises
    ------
    KinematicsError
        If the batch shapes do not broadcast, naming every argument and its shape.
    """
    try:
        return np.broadcast_shapes(*(shape for _, shape in named_shapes))
    except ValueError:
        listed = " and ".join(f"{name} {shape}" for name, shape in named_shapes)
        raise KinematicsError(f"batch sizes must match or be single items; got {listed}") from None


def check_flag(value: object, name: str) -> bool:
    """Validate a True/False argument (numpy's bools too; not 0, 1 or a string).

    Parameters
    ----------
    value : object
        The argument as given.
    name : str
        The argument's name in error messages.

    Returns
    -------
    bool
        The flag.

    Raises
    ------
    KinematicsError
        If ``value`` is not a bool.
    """
    if not isinstance(value, (bool, np.bool_)):
        raise KinematicsError(f"{name} must be True or False; got {value!r:.80}")
    return bool(value)


def check_fraction(value: ArrayLike, name: str = "t") -> NDArray[np.float64]:
    """Validate a fraction argument: finite float64 number(s) in [0, 1].

    Parameters
    ----------
    value : float or array_like, shape (N,)
        The argument as given.
    name : str, default "t"
        The argument's name in error messages.

    Returns
    -------
    ndarray, shape () or (N,)
        The fraction(s).

    Raises
    ------
    KinematicsError
        If ``value`` is not finite, of a wrong shape, or outside [0, 1].
    """
    t = check_array(value, name, (), batch=True)
    outside = (t < 0.0) | (t > 1.0)
    if outside.any():
        raise KinematicsError(f"{name} must lie in [0, 1]; got {t[outside].flat[0]}")
    return t
