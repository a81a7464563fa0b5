"""4x4 affine transforms in the canonical convention: row-major arrays, column
vectors (p' = M @ p), right-handed, angles in degrees. Shared by every reader
and writer so that Translate/Rotate/Scale/LookAt mean one thing everywhere."""
from __future__ import annotations

import math
import os

import numpy as np

IDENTITY = np.eye(4)

try:
    from . import _affine
except ImportError:  # built without a C compiler: numpy's product
    _affine = None
if os.environ.get("TRANSPILER_PURE_PYTHON"):
    _affine = None


def compose(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a @ b of two 4x4 float64 matrices (b acts first), as a new array.

    Compiled (transpiler/_affine.c) when it was built: each entry a fused multiply-add chain over k from +0.0,
    which is what numpy's `@` gives on x86-64 OpenBLAS, for a third of its cost on one small product, and the
    same on every machine; otherwise numpy's `@`. A readers' composition of thousands of small transforms is
    most of what it costs."""
    if _affine is not None:
        out = np.empty((4, 4))
        try:
            _affine.mul4(a, b, out)
            return out
        except (TypeError, BufferError, ValueError):  # not C-contiguous float64 4x4: numpy's way
            pass
    return np.asarray(a, dtype=np.float64) @ np.asarray(b, dtype=np.float64)


def translate(x: float, y: float, z: float) -> np.ndarray:
    m = IDENTITY.copy()  # a copy and three items cost a third of np.eye and a slice
    m[0, 3], m[1, 3], m[2, 3] = x, y, z
    return m


def scale(x: float, y: float, z: float) -> np.ndarray:
    m = IDENTITY.copy()
    m[0, 0], m[1, 1], m[2, 2] = float(x), float(y), float(z)
    return m


def rotate(angle_deg: float, axis) -> np.ndarray:
    """Counter-clockwise rotation (right-hand rule) about a normalised axis.

    Same formula as pbrt-v3 `Rotate` (src/core/transform.cpp) and Mitsuba's
    `Transform::rotate`; a zero axis is an error in both, so it raises here.
    In Python floats, to the bits numpy's arithmetic gives: the axis length is
    sqrt(x*x + y*y + z*z) summed left to right, as np.linalg.norm's dot does.
    """
    x, y, z = (float(v) for v in axis)
    n = math.sqrt(x * x + y * y + z * z) if all(map(math.isfinite, (x, y, z))) else math.nan
    if not math.isfinite(n) or n == 0.0:
        raise ValueError("rotation axis has zero length")
    x, y, z = x / n, y / n, z / n
    t = math.radians(angle_deg)
    s, c = math.sin(t), math.cos(t)
    m = IDENTITY.copy()
    m[0, 0], m[0, 1], m[0, 2] = x * x + (1 - x * x) * c, x * y * (1 - c) - z * s, x * z * (1 - c) + y * s
    m[1, 0], m[1, 1], m[1, 2] = x * y * (1 - c) + z * s, y * y + (1 - y * y) * c, y * z * (1 - c) - x * s
    m[2, 0], m[2, 1], m[2, 2] = x * z * (1 - c) - y * s, y * z * (1 - c) + x * s, z * z + (1 - z * z) * c
    return m


def look_at_to_world(eye, target, up) -> np.ndarray:
    """Camera-to-world of a look-at: columns (cross(up, dir), new_up, dir, eye).

    pbrt's `LookAt` builds this matrix and post-multiplies the CTM by its
    inverse (pbrt-v3 src/core/transform.cpp LookAt); Mitsuba's `lookat` uses it
    as to_world directly (mitsuba3 include/mitsuba/core/transform.h look_at).
    """
    eye = np.asarray(eye, dtype=np.float64)
    d = np.asarray(target, dtype=np.float64) - eye
    dn = np.linalg.norm(d)
    if dn == 0.0:
        raise ValueError("look-at eye and target coincide")
    d /= dn
    u = np.asarray(up, dtype=np.float64)
    un = np.linalg.norm(u)
    if un == 0.0:
        u = _any_perpendicular(d)
    else:
        u = u / un
    right = np.cross(u, d)
    rn = np.linalg.norm(right)
    if rn < 1e-12:
        # up parallel to the viewing direction: both renderers choose some
        # perpendicular; do the same rather than produce NaN.
        right = np.cross(_any_perpendicular(d), d)
        rn = np.linalg.norm(right)
    right /= rn
    new_up = np.cross(d, right)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = right, new_up, d, eye
    return m


def _any_perpendicular(d: np.ndarray) -> np.ndarray:
    a = np.array([1.0, 0.0, 0.0]) if abs(d[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    p = np.cross(d, a)
    return p / np.linalg.norm(p)


def from_column_major(values) -> np.ndarray:
    """pbrt `Transform`/`ConcatTransform` list the matrix column by column
    (pbrt-v3 src/core/api.cpp pbrtTransform builds Matrix4x4(a0, a4, a8, a12, ...))."""
    a = np.asarray(values, dtype=np.float64).reshape(4, 4)
    return a.T.copy()


def to_column_major(m: np.ndarray) -> np.ndarray:
    return np.asarray(m, dtype=np.float64).T.reshape(16)


def from_row_major(values) -> np.ndarray:
    """Mitsuba `<matrix value="...">` is row-major: m[i][j] = token[4i + j]."""
    a = np.asarray(values, dtype=np.float64)
    if a.size == 9:
        m = np.eye(4)
        m[:3, :3] = a.reshape(3, 3)
        return m
    return a.reshape(4, 4).copy()


def det(m: np.ndarray) -> float:
    """The determinant, without numpy's floating-point warnings: LAPACK's LU of a matrix of subnormal entries (a
    scale of 1e-320) divides by a zero pivot and warns; the value it returns (0, or a non-finite one) is what a
    caller tests for singularity anyway."""
    with np.errstate(all="ignore"):
        return float(np.linalg.det(np.asarray(m, dtype=np.float64)))


def inverse(m: np.ndarray) -> np.ndarray:
    """Inverse that refuses singular matrices instead of returning inf/NaN."""
    m = np.asarray(m, dtype=np.float64)
    d = det(m)
    if not np.isfinite(d) or d == 0.0:
        raise ValueError("transform is singular and has no inverse")
    with np.errstate(all="ignore"):
        inv = np.linalg.inv(m)
    if not np.all(np.isfinite(inv)):
        raise ValueError("transform is too close to singular to invert")
    return inv


def is_rigid(m: np.ndarray, tol: float = 1e-5) -> bool:
    """True when the 3x3 part is orthonormal (rotation or mirror), as Mitsuba's
    camera `has_scale()` test (M M^T = I) requires."""
    r = np.asarray(m, dtype=np.float64)[:3, :3]
    return bool(np.allclose(r @ r.T, np.eye(3), atol=tol))
