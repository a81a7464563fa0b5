"""pbrt-v4 roughness to and from the canonical microfacet alpha.

pbrt-v4 has one microfacet model, Trowbridge-Reitz (GGX). With
`remaproughness` true (its default) a material's roughness r gives
alpha = sqrt(r) (pbrt-v4 src/pbrt/util/scattering.h
TrowbridgeReitzDistribution::RoughnessToAlpha); with it false, r is the alpha.
VERIFIED.md ("Conductor roughness") confirmed both by rendering against
Mitsuba 3. pbrt-v3's polynomial remap (roughness.py) does not apply to v4,
which is exactly what pbrt-v4's `--upgrade` gets wrong (pbrt.md 5.1, 12.6).

Export convention (chosen once, stated in rules/pbrt-v4.materials.yaml):
`remaproughness true` with roughness = alpha^2 for constant values, so the
file reads like a native pbrt-v4 scene; when a roughness slot holds a texture,
`remaproughness false` with roughness = alpha, which stays exact per texel.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from . import Approx, converter
from ._common import Number, as_array, as_bool, out, wrap


def _is_texture(v: Any) -> bool:
    """A canonical texture reference {"texture": id}."""
    return isinstance(v, dict) and "texture" in v


_TEXTURE_REMAP = ("textured roughness kept unconverted: pbrt-v4 takes the square root of every texel, "
                  "a texture reference cannot")


def _tidy(a: np.ndarray) -> np.ndarray:
    """Round to 15 significant digits: sqrt then square leaves round-off (0.1^2 = 0.010000000000000002); 15 digits
    keep every real digit and give back the roughness the source wrote. Non-finite values are left for out()."""
    flat = [float(f"{x:.15g}") if np.isfinite(x) else x for x in np.asarray(a, dtype=np.float64).reshape(-1)]
    return np.asarray(flat, dtype=np.float64).reshape(np.shape(a))


@converter("roughness.pbrt4_to_alpha", inverse="roughness.alpha_to_pbrt4")
def pbrt4_to_alpha(r: Number, remap: bool | None = True) -> Number | Approx:
    """pbrt-v4 roughness to alpha: sqrt(r) with remaproughness true (src/pbrt/util/scattering.h), else r itself.

    Domain: r >= 0; a negative roughness has no meaning (sqrt would give NaN): clamped to 0 and reported."""
    if _is_texture(r):
        return r if not as_bool(remap, True) else Approx(r, _TEXTURE_REMAP)
    a, scalar = as_array(r, "roughness")
    neg = bool(np.any(a < 0))
    a = np.maximum(a, 0.0)
    res = np.sqrt(a) if as_bool(remap, True) else a
    return wrap(out(res, scalar), neg, "negative roughness clamped to 0")


@converter("roughness.alpha_to_pbrt4", inverse="roughness.pbrt4_to_alpha")
def alpha_to_pbrt4(alpha: Number, remap: bool | None = True, *_: Any) -> Number | Approx:
    """Alpha to pbrt-v4 roughness: alpha^2 when remaproughness is written true, alpha itself when false.

    Domain: alpha in [0, 1e154] (alpha^2 finite; below 1e-154 it squares to 0, still smooth); a negative alpha
    is clamped to 0 and reported. Round trip with pbrt4_to_alpha: 1e-14 relative."""
    if _is_texture(alpha):
        return alpha if not as_bool(remap, True) else Approx(alpha, _TEXTURE_REMAP)
    a, scalar = as_array(alpha, "alpha")
    neg = bool(np.any(a < 0))
    a = np.maximum(a, 0.0)
    if as_bool(remap, True):
        with np.errstate(over="ignore"):
            res = _tidy(a * a)
    else:
        res = a
    return wrap(out(res, scalar), neg, "negative alpha clamped to 0")


@converter("roughness.pbrt4_remap_ok")
def pbrt4_remap_ok(*alphas: Any) -> bool:
    """The remaproughness flag to write: true unless some roughness slot is a texture (or not a finite number),
    whose texels could not be squared.

    Domain: any values (None slots ignored); a texture, non-number or an alpha whose square overflows gives
    False. Never raises."""
    present = [a for a in alphas if a is not None]
    for v in present:
        if _is_texture(v):
            return False
        try:
            arr = np.asarray(v, dtype=np.float64)
        except (TypeError, ValueError):
            return False
        if arr.size == 0 or not np.all(np.isfinite(arr)):
            return False
        with np.errstate(over="ignore"):
            if not np.all(np.isfinite(arr * arr)):
                return False
    return True
