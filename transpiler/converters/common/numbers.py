"""Helpers shared by the converter modules: array coercion, domain checks, matrix inversion with a condition
clamp, and Approx wrapping. Registers no converter."""
from __future__ import annotations

from typing import Any

import numpy as np

from .. import Approx


Number = float | int | np.ndarray


def as_array(x: Any, what: str) -> tuple[np.ndarray, bool]:
    """Return `x` as a float64 array and whether it was a scalar; non-finite
    or non-numeric input raises ValueError."""
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be a number, got {x!r}") from None
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what} must be finite, got {x!r}")
    return a, a.ndim == 0


def out(a: np.ndarray, scalar: bool) -> Number:
    """Give a Python float back for scalar input, the array otherwise; a result that
    overflowed (input far outside the domain) raises ValueError instead of giving inf."""
    if not np.all(np.isfinite(a)):
        raise ValueError("input out of range: the converted value overflows")
    if scalar:
        return float(a)
    return a


def wrap(value: Any, approx: bool, reason: str) -> Any:
    """Wrap `value` in Approx(value, reason) when `approx` is true."""
    return Approx(value, reason) if approx else value


def as_bool(v: Any, default: bool | None = None) -> bool:
    """Accept a bool, a pbrt-v3 style "true"/"false" string, or 0/1; None gives `default`
    (an argument the engine could not find), or raises when there is no default."""
    if v is None and default is not None:
        return default
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, str):
        s = v.strip().lower()
        if s in ("true", "1", "yes"):
            return True
        if s in ("false", "0", "no"):
            return False
        raise ValueError(f"expected a boolean, got {v!r}")
    if isinstance(v, (int, float, np.integer, np.floating)) and v in (0, 1):
        return bool(v)
    raise ValueError(f"expected a boolean, got {v!r}")


def as_float(v: Any, what: str, kind: str = "a number") -> float:
    """One plain number as a float; a texture, a string that is no number or None raises ValueError saying
    that `what` must be `kind`."""
    try:
        return float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be {kind}, got {v!r}") from None


def as_int(v: Any, what: str) -> int:
    """An integer, or a float with an integral value; anything else raises."""
    if isinstance(v, (bool, np.bool_)):
        raise ValueError(f"{what} must be an integer, got {v!r}")
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be an integer, got {v!r}") from None
    if not np.isfinite(f) or f != int(f):
        raise ValueError(f"{what} must be an integer, got {v!r}")
    return int(f)


def as_vec3(v: Any, what: str) -> np.ndarray:
    a, _ = as_array(v, what)
    if a.shape != (3,):
        raise ValueError(f"{what} must have 3 components, got shape {a.shape}")
    return a


# Condition number above which a matrix is treated as singular: inverting it
# would lose more than ~4 of the 16 significant digits.
MAX_CONDITION = 1e12


def as_matrix4(m: Any, what: str = "matrix") -> np.ndarray:
    """A 4x4 float64 matrix (row-major, 16 values or 4x4); non-finite raises."""
    a, _ = as_array(m, what)
    if a.size != 16:
        raise ValueError(f"{what} must have 16 values, got {a.size}")
    return a.reshape(4, 4).copy()


def invert4(m: Any, what: str = "matrix") -> np.ndarray:
    """Inverse of a 4x4 matrix; singular, ill-conditioned or non-finite raises ValueError.

    An affine matrix (last row 0 0 0 1) is judged by the condition number of
    its 3x3 part and inverted as [A^-1, -A^-1 t], so a large translation does
    not count as ill-conditioning."""
    a = as_matrix4(m, what)
    affine = np.array_equal(a[3], [0.0, 0.0, 0.0, 1.0])
    part = a[:3, :3] if affine else a
    with np.errstate(all="ignore"):
        cond = np.linalg.cond(part)
    if not np.isfinite(cond) or cond > MAX_CONDITION:
        raise ValueError(f"{what} is singular or too ill-conditioned to invert (condition {cond:.3g})")
    return matrix_inverse(a, affine, what)


def matrix_inverse(a: np.ndarray, affine: bool, what: str) -> np.ndarray:
    """The inverse of a finite 4x4 already judged invertible; an affine one as [A^-1, -A^-1 t]."""
    part = a[:3, :3] if affine else a
    if affine:
        lin = np.linalg.inv(part)
        inv = np.eye(4)
        inv[:3, :3] = lin
        inv[:3, 3] = -lin @ a[:3, 3]
    else:
        inv = np.linalg.inv(a)
    if not np.all(np.isfinite(inv)):
        raise ValueError(f"{what} is too close to singular to invert")
    return inv


def condition_clamped(part: np.ndarray) -> tuple[np.ndarray, float]:
    """`part` (a square matrix) with its singular values raised to at least 1/MAX_CONDITION of the
    largest, and the condition number it had; an all-zero or non-finite part becomes the identity
    (condition inf). A matrix already inside the domain comes back unchanged (the same values)."""
    with np.errstate(all="ignore"):
        cond = float(np.linalg.cond(part)) if np.all(np.isfinite(part)) else float("inf")
    if np.isfinite(cond) and cond <= MAX_CONDITION:
        return part, cond
    u, s, vt = np.linalg.svd(part)
    if not np.all(np.isfinite(s)) or s[0] == 0.0:
        return np.eye(part.shape[0]), float("inf")
    s = np.maximum(s, s[0] / MAX_CONDITION)
    return (u * s) @ vt, cond


def invert4_clamped(m: Any, what: str = "matrix") -> tuple[np.ndarray, str | None]:
    """Inverse of a 4x4 matrix and None, or, for a singular or ill-conditioned one (condition number
    above MAX_CONDITION), the inverse of the nearest matrix of condition MAX_CONDITION (its smallest
    singular values raised to 1e-12 of the largest) and the reason to report.

    This is the clamp of issue 7 item 3 for transforms: a scale of 0 (a flattened object, a camera
    with a degenerate CTM) converts to a scale of 1e-12 of the others, never to NaN or a refused file."""
    a = as_matrix4(m, what)
    affine = np.array_equal(a[3], [0.0, 0.0, 0.0, 1.0])
    part = a[:3, :3] if affine else a
    fixed, cond = condition_clamped(part)
    reason = None
    if fixed is not part:
        reason = (f"{what} is singular or ill-conditioned (condition {cond:.3g}); its smallest singular "
                  f"values were raised to 1/{MAX_CONDITION:.0e} of the largest to invert it")
        if affine:
            a = a.copy()
            a[:3, :3] = fixed
        else:
            a = fixed
    return matrix_inverse(a, affine, what), reason


def number_or(v: Any, default: float) -> float:
    """`v` as a float when it is a number (not a bool), else `default`."""
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else default
