"""Generic value converters: identity, gray and number forms, halves and doubles, flat and row arrays,
and the index-of-refraction and RGB forms that more than one format reads. Also `equal`, the value comparison that
converters and the engine share."""
from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from .. import Approx, converter
from .ior import named


@converter(inverse="common.values.identity")
def identity(v: Any, *_: Any) -> Any:
    """The value unchanged (used where only the name or slot changes).

    Domain: any value, returned unchanged (exact; its own inverse)."""
    return v


@converter(inverse=identity)
def to_gray(v: Any) -> Any:
    """A blend weight as one number: an rgb becomes its mean (approximated unless gray); textures pass.

    Domain: a number or texture (passed, exact) or an {rgb} colour: a gray one is exact, a coloured one (components
    differing by more than 1e-9) becomes its mean, reported."""
    if isinstance(v, dict) and "rgb" in v:
        r = v["rgb"]
        mean = float(sum(r) / 3.0)
        if max(r) - min(r) > 1e-9:
            return Approx(mean, "a coloured blend weight became its mean")
        return mean
    return v


@converter(inverse="common.values.double")
def half(v: Any) -> Any:
    """x / 2 (pbrt's checkerboard has 1-uv checks, Mitsuba's 0.5-uv checks; Mitsuba src/textures/checkerboard.cpp).

    Domain: any finite x: exact for |x| >= 4.5e-308 (a subnormal loses its last bit); round trip with common.values.double
    exact there; a non-number raises ValueError."""
    return float(v) / 2.0


@converter(inverse=half)
def double(v: Any) -> Any:
    """x * 2.

    Domain: finite x with |x| <= 8.99e307, exact (round trip with common.values.half exact); beyond, 2x overflows and is
    clamped to +-1.797e308 (the largest double), reported; a non-number raises."""
    x = float(v) * 2.0
    if math.isinf(x) and math.isfinite(float(v)):
        return Approx(math.copysign(sys.float_info.max, x),
                      f"{float(v):g} x 2 overflows a double; clamped to the largest")
    return x


IOR_NOT_POSITIVE = ("{what} {v:g} <= 0 taken as 1 (index matched), as pbrt-v4 takes an eta of 0 "
                     "(src/pbrt/materials.h: if (sampledEta == 0) sampledEta = 1)")


@converter(inverse=identity)
def mitsuba_ior(v: Any) -> float:
    """Mitsuba intIOR/extIOR: a number or a named material (`bk7`, `air`; Mitsuba 0.6 src/bsdfs/ior.h).

    Domain: a positive finite number (or its text), or a name common.ior.named knows (bk7, air, water ...): exact; an IOR
    <= 0 is clamped to 1 (index matched), reported; an unknown name or a non-finite number raises ValueError."""
    if isinstance(v, str):
        try:
            x = float(v)
        except ValueError:
            return named(v)
    else:
        x = float(v)
    if not math.isfinite(x):
        raise ValueError(f"an IOR must be a finite number, got {v!r}")
    if x <= 0:
        return Approx(1.0, IOR_NOT_POSITIVE.format(what="Mitsuba IOR", v=x))
    return x


def _uniform(a: np.ndarray, to: float | None = None) -> bool:
    """All entries equal (to `to` if given) within 1e-12 relative: no absolute tolerance, which would make a dim
    colour (components below 1e-8) gray or a scale of 1 + 1e-9 one."""
    ref = a.reshape(-1)[0] if to is None else to
    return bool(np.all(np.abs(a - ref) <= 1e-12 * np.maximum(np.abs(a), abs(ref))))


def times_scale(v: Any, s: Any) -> Any:
    """An emission value times a scale (number or rgb); a product with three equal components is gray."""
    if s is None:
        return v
    if isinstance(s, dict) and "rgb" in s:
        s_rgb = np.asarray(s["rgb"], dtype=np.float64)
    elif isinstance(s, (list, tuple, np.ndarray)):
        s_rgb = np.resize(np.asarray(s, dtype=np.float64).reshape(-1), 3)
    else:
        s_rgb = np.full(3, float(s))
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        out = float(v) * s_rgb
    elif isinstance(v, dict) and "rgb" in v:
        out = np.asarray(v["rgb"], dtype=np.float64) * s_rgb
    elif isinstance(v, dict) and "blackbody" in v and _uniform(s_rgb):
        return {"blackbody": v["blackbody"], "scale": v.get("scale", 1.0) * float(s_rgb[0])}
    elif isinstance(v, dict) and "spectrum" in v and _uniform(s_rgb):
        pairs = np.asarray(v["spectrum"], dtype=np.float64).reshape(-1, 2).copy()
        pairs[:, 1] *= s_rgb[0]
        return {"spectrum": pairs.tolist()}
    elif _uniform(s_rgb, 1.0):
        return v
    else:
        return Approx(v, "a scale on a texture or spectrum file was not applied")
    if _uniform(out):
        return float(out[0])
    return {"rgb": [float(x) for x in out]}


SRGB_EXT = {".png", ".tga", ".jpg", ".jpeg", ".bmp"}


def _rows(v: Any, n: int) -> np.ndarray:
    """A flat list of n-vectors as an N x n array; a count that is not a multiple of n raises ValueError."""
    a = np.asarray(v)
    if a.size % n:
        raise ValueError(f"{a.size} values are not a whole number of {n}-vectors")
    return a.reshape(-1, n)


@converter(inverse="common.values.flat")
def rows3(v: Any) -> np.ndarray:
    """A flat list of 3-vectors (pbrt P, N, S, indices) as an N x 3 array, the canonical mesh layout.

    Domain: a flat list of numbers whose count is a multiple of 3: an N x 3 array, exact; another count raises
    ValueError."""
    return _rows(v, 3)


@converter(inverse="common.values.flat")
def rows2(v: Any) -> np.ndarray:
    """A flat list of 2-vectors (pbrt uv) as an N x 2 array.

    Domain: a flat list of numbers whose count is a multiple of 2: an N x 2 array, exact; another count raises
    ValueError."""
    return _rows(v, 2)


@converter(inverse=rows3)
def flat(v: Any, *_: Any) -> np.ndarray:
    """Canonical N x k mesh arrays flattened the way pbrt lists them.

    Domain: any array, flattened in row order: exact."""
    return np.asarray(v).reshape(-1)


@converter
def raw_rgb(v: Any) -> Any:
    """Mitsuba 0.6 `<spectrum>` with bare numbers: in RGB builds three numbers are raw RGB (Mitsuba 0.6 src/librender/scenehandler.cpp).

    Domain: 3 numbers: raw RGB, exact; any other count of spectral bins is averaged to a gray, reported; no values
    raises ValueError."""
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.size == 3:
        return a
    if a.size == 0:
        raise ValueError("a Mitsuba <spectrum> without values")
    return Approx(np.full(3, float(a.mean())), f"{a.size} raw spectral bins averaged to a gray value")


def equal(a: Any, b: Any, rtol: float = 1e-9) -> bool:
    """Value equality that treats a gray rgb as its number and compares arrays numerically."""
    if isinstance(a, dict) and "rgb" in a and not isinstance(b, dict):
        return all(_close(x, b, rtol) for x in a["rgb"])
    if isinstance(b, dict) and "rgb" in b and not isinstance(a, dict):
        return equal(b, a, rtol)
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(equal(a[k], b[k], rtol) for k in a)
    if isinstance(a, (list, tuple, np.ndarray)) or isinstance(b, (list, tuple, np.ndarray)):
        try:
            return bool(np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), rtol=rtol, atol=1e-12))
        except (TypeError, ValueError):
            return False
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool) and not isinstance(b, bool):
        return _close(a, b, rtol)
    return a == b


def _close(a: Any, b: Any, rtol: float) -> bool:
    try:
        return abs(float(a) - float(b)) <= rtol * max(abs(float(a)), abs(float(b))) + 1e-12
    except (TypeError, ValueError):
        return False
