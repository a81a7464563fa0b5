"""Helpers for the property-based converter tests (tests/properties/test_properties*.py).

`covers(*names)` records which registered converters a property test exercises, so that
tests/properties/test_properties_registry.py can fail for a converter with neither a property test nor an
exemption. `run(name, *args)` calls a registered converter with every numpy floating-point warning
and every Python warning turned into an error: a converter may not compute garbage silently.
"""
from __future__ import annotations

import math
import warnings
from typing import Any, Callable

import numpy as np
from hypothesis import strategies as st

from transpiler.converters import Approx, Note, get, load_all

load_all()

COVERED: set[str] = set()


def covers(*names: str) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Mark a test as the property test of the converters `names` (each must be registered)."""
    for n in names:
        get(n)  # unknown names fail at import
    COVERED.update(names)

    def mark(func: Callable[..., Any]) -> Callable[..., Any]:
        return func

    return mark


class Result:
    """A converter's output split into the value and the Approx reason (None when exact)."""

    def __init__(self, raw: Any):
        self.raw = raw
        self.approx = isinstance(raw, Approx)
        self.reason = raw.reason if isinstance(raw, Approx) else None
        self.value = raw.value if isinstance(raw, (Approx, Note)) else raw

    def __repr__(self) -> str:
        return f"Result({self.raw!r})"


def run(name: str, *args: Any) -> Result:
    """Call converter `name`; numpy over/invalid/divide and any warning raise; the result must be finite."""
    func = get(name).func
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(over="raise", invalid="raise", divide="raise"):
            raw = func(*args)
    res = Result(raw)
    assert finite(res.value), f"{name}{args!r} gave a non-finite value {raw!r}"
    if res.approx:
        assert isinstance(res.reason, str) and res.reason.strip(), f"{name}: an Approx without a reason"
    return res


def finite(v: Any) -> bool:
    """Every number inside `v` (nested dicts, lists, tuples, arrays) is finite."""
    if v is None or isinstance(v, (str, bool)):
        return True
    if isinstance(v, dict):
        return all(finite(x) for x in v.values())
    if isinstance(v, (list, tuple)):
        return all(finite(x) for x in v)
    if isinstance(v, np.ndarray):
        return v.dtype.kind not in "fc" or bool(np.all(np.isfinite(v)))
    if isinstance(v, (int, float, np.integer, np.floating)):
        return math.isfinite(float(v))
    return True


def close(a: float, b: float, rel: float, abs_: float = 0.0) -> bool:
    return abs(a - b) <= max(rel * max(abs(a), abs(b)), abs_)


def edges(lo: float, hi: float, *special: float) -> st.SearchStrategy[float]:
    """Floats in [lo, hi] with the interval's ends and the `special` values drawn often."""
    picks = [x for x in (lo, hi, *special) if lo <= x <= hi]
    return st.one_of(st.sampled_from(picks), st.floats(min_value=lo, max_value=hi, allow_nan=False,
                                                        allow_infinity=False))


def log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Positive floats spread evenly over the decades of [lo, hi], ends included."""
    a, b = math.log10(lo), math.log10(hi)
    return st.one_of(st.sampled_from([lo, hi]),
                     st.floats(min_value=a, max_value=b).map(lambda e: min(max(10.0 ** e, lo), hi)))


# -- transforms with the hard cases: mirrors, near-singular, huge translations, tiny scales ------

def rotation(q: tuple[float, float, float, float]) -> np.ndarray:
    """The 3x3 rotation of a (not necessarily unit, nonzero) quaternion."""
    w, x, y, z = np.asarray(q, dtype=np.float64) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


quaternions = st.tuples(*[st.floats(-1, 1) for _ in range(4)]).filter(lambda q: sum(c * c for c in q) > 1e-2)
translations = st.one_of(
    st.sampled_from([(0.0, 0.0, 0.0), (1e8, 0.0, 0.0), (-1e8, 1e8, 1e8), (1e-8, 0.0, -1e-8)]),
    st.tuples(*[st.floats(-1e8, 1e8) for _ in range(3)]))
# Uniform scales (det s^3): 1e-8 and 1e8 magnitudes; 1e-4 gives det 1e-12 with condition number 1.
uniform_scales = st.one_of(st.sampled_from([1.0, 1e-8, 1e-4, 1e8]), log_uniform(1e-8, 1e8))


@st.composite
def affine(draw: Any, mirror: bool | None = None, rigid: bool = False, anisotropic: bool = True) -> np.ndarray:
    """A 4x4 affine matrix: rotation x scale (optionally a mirror, det < 0) + translation up to 1e8.

    Anisotropic scales (one axis squeezed to 1e-12 of the others: determinant 1e-12 at unit scale)
    are drawn unless `rigid`."""
    r = rotation(draw(quaternions))
    if rigid:
        s = np.ones(3)
    else:
        k = draw(uniform_scales)
        s = np.full(3, k)
        if anisotropic and draw(st.booleans()):
            s[draw(st.integers(0, 2))] *= draw(st.sampled_from([1e-12, 1e-6, 1e6]))
    flip = draw(st.booleans()) if mirror is None else mirror
    if flip:
        s[0] = -s[0]
    m = np.eye(4)
    m[:3, :3] = r @ np.diag(s)
    m[:3, 3] = draw(translations)
    return m
