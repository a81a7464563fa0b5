"""Roughness conversions to and from the canonical microfacet alpha.

Canonical roughness is the microfacet width alpha (GGX/Trowbridge-Reitz or
Beckmann alpha, the distribution named separately), as Mitsuba's `alpha`.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from .. import Approx, converter
from .numbers import Number, as_array, as_bool, out, wrap


# pbrt-v3 src/core/microfacet.h TrowbridgeReitzDistribution::RoughnessToAlpha
_C = (1.62142, 0.819955, 0.1734, 0.0171201, 0.000640711)


R_MIN = 1e-3  # roughness <- max(roughness, 1e-3) before the polynomial


X_MIN = float(np.log(R_MIN))


def _is_texture(v: Any) -> bool:
    """A canonical texture reference {"texture": id}: the engine may pass one for a float_texture slot."""
    return isinstance(v, dict) and "texture" in v


_TEXTURE_REMAP = "textured roughness kept unconverted: pbrt-v3 remaps every texel, a texture reference cannot"


def _poly(x: np.ndarray) -> np.ndarray:
    c0, c1, c2, c3, c4 = _C
    return c0 + x * (c1 + x * (c2 + x * (c3 + x * c4)))


def _dpoly(x: np.ndarray) -> np.ndarray:
    _, c1, c2, c3, c4 = _C
    return c1 + x * (2 * c2 + x * (3 * c3 + x * 4 * c4))


# Smallest alpha the remapping can produce (r = 1e-3): about 0.0471.
ALPHA_MIN_REMAP = float(_poly(np.float64(X_MIN)))


# Largest log-roughness whose exp() is finite, and the alpha it gives (~1.6e8).
_X_MAX = 709.0


ALPHA_MAX_REMAP = float(_poly(np.float64(_X_MAX)))


def _unremapped(a: np.ndarray, scalar: bool, what: str) -> Any:
    """A value taken as it is (no remapping): negatives clamped to 0, reported."""
    return wrap(out(np.maximum(a, 0.0), scalar), bool(np.any(a < 0)), f"negative {what} clamped to 0")


@converter(inverse="common.roughness.alpha_to_pbrt3")
def pbrt3_to_alpha(r: Number, remap: bool | None = True) -> Number | Approx:
    """pbrt-v3 roughness to alpha: polynomial in ln(max(r, 1e-3)) when remapping (pbrt-v3 src/core/microfacet.h RoughnessToAlpha), else identity.

    Domain: any finite r. Remapping, r below 1e-3 (0 and negatives included) is what pbrt renders as 1e-3: exact;
    not remapping, a negative r is clamped to 0 and reported. Round trip with alpha_to_pbrt3: max(r, 1e-3) to 1e-9."""
    if _is_texture(r):
        return r if not as_bool(remap, True) else Approx(r, _TEXTURE_REMAP)
    a, scalar = as_array(r, "roughness")
    if not as_bool(remap, True):
        return _unremapped(a, scalar, "roughness")
    # Values below 1e-3 (negative included) are what pbrt itself renders as 1e-3: exact.
    x = np.log(np.maximum(a, R_MIN))
    return out(_poly(x), scalar)


def _solve_log_roughness(alpha: np.ndarray) -> np.ndarray:
    """x >= ln(1e-3) with poly(x) = alpha (alpha >= ALPHA_MIN_REMAP): safeguarded Newton on a bracket.

    poly is strictly increasing on [ln 1e-3, inf) (poly'' > 0 everywhere and
    poly'(ln 1e-3) > 0), so the root is unique and the bracket never loses it.
    """
    lo = np.full(alpha.shape, X_MIN)
    # For x >= 0 every term is >= 0, so poly(x) >= c0 + c4 x^4 > alpha at this x.
    hi = np.maximum(0.0, (alpha / _C[4]) ** 0.25)
    x = np.clip(np.log(np.maximum(alpha, 1e-300)), lo, hi)  # rough start
    for _ in range(100):
        f = _poly(x) - alpha
        lo = np.where(f <= 0, x, lo)
        hi = np.where(f > 0, x, hi)
        xn = x - f / _dpoly(x)
        outside = ~((xn >= lo) & (xn <= hi))
        xn = np.where(outside, 0.5 * (lo + hi), xn)
        # Stop at round-off level: poly is evaluated to a few ulps of alpha.
        converged = (np.abs(f) <= 8e-16 * alpha) | (np.abs(xn - x) <= 1e-14 * np.maximum(1.0, np.abs(x)))
        x = xn
        if np.all(converged):
            break
    return x


@converter(inverse=pbrt3_to_alpha)
def alpha_to_pbrt3(alpha: Number, remap: bool | None = True) -> Number | Approx:
    """Alpha to pbrt-v3 roughness: inverse of the RoughnessToAlpha polynomial (pbrt-v3 src/core/microfacet.h) when remapping, else identity.

    Domain: remapping, alpha in [ALPHA_MIN_REMAP ~0.0471, ALPHA_MAX_REMAP ~1.6e8], inverted to 1e-12 relative;
    below, roughness 1e-3 and above, the largest roughness, both reported. Not remapping: alpha >= 0 (exact),
    a negative alpha clamped to 0 and reported."""
    if _is_texture(alpha):
        return alpha if not as_bool(remap, True) else Approx(alpha, _TEXTURE_REMAP)
    a, scalar = as_array(alpha, "alpha")
    if not as_bool(remap, True):
        return _unremapped(a, scalar, "alpha")
    low = a < ALPHA_MIN_REMAP
    huge = a > ALPHA_MAX_REMAP
    x = _solve_log_roughness(np.clip(a, ALPHA_MIN_REMAP, ALPHA_MAX_REMAP))
    r = np.where(low, R_MIN, np.exp(x))
    if np.any(low):
        return Approx(out(r, scalar), f"alpha below {ALPHA_MIN_REMAP:.4f} cannot be reached with pbrt-v3 remapping; roughness 1e-3 used (write remaproughness false)")
    return wrap(out(r, scalar), bool(np.any(huge)), "alpha too large for pbrt-v3 remapping; roughness clamped")


@converter
def pbrt3_remap_ok(alpha_u: Number, alpha_v: Number | None = None) -> bool:
    """True when every alpha is finite and >= the smallest remapped alpha (~0.0471, pbrt-v3 src/core/microfacet.h), so remaproughness true can be written.

    Domain: any values (numbers, arrays, textures, None for a missing alpha_v); anything not a finite number
    gives False (write remaproughness false). Never raises."""
    vals = [alpha_u] if alpha_v is None else [alpha_u, alpha_v]
    for v in vals:
        try:
            a = np.asarray(v, dtype=np.float64)
        except (TypeError, ValueError):
            return False
        if a.size == 0 or not np.all(np.isfinite(a)) or np.any(a < ALPHA_MIN_REMAP):
            return False
    return True


@converter(inverse="common.roughness.mitsuba_alpha_to_oren_nayar_sigma")
def oren_nayar_sigma_to_mitsuba_alpha(sigma_deg: Number) -> Number | Approx:
    """Oren-Nayar sigma in degrees (pbrt matte) to Mitsuba 0.6 roughdiffuse alpha = sqrt(2)*radians(sigma) (Mitsuba 0.6 src/bsdfs/roughdiffuse.cpp).

    Domain: sigma >= 0 (exact, round trip 1e-12); a negative sigma is taken by its magnitude, reported."""
    if _is_texture(sigma_deg):
        return Approx(sigma_deg, "textured sigma kept unconverted: the factor sqrt(2)*pi/180 is not applied per texel")
    a, scalar = as_array(sigma_deg, "sigma")
    neg = bool(np.any(a < 0))
    res = np.sqrt(2.0) * np.radians(np.abs(a))
    return wrap(out(res, scalar), neg, "negative sigma taken by magnitude (the model depends on sigma^2)")


@converter(inverse=oren_nayar_sigma_to_mitsuba_alpha)
def mitsuba_alpha_to_oren_nayar_sigma(alpha: Number) -> Number | Approx:
    """Mitsuba 0.6 roughdiffuse alpha to Oren-Nayar sigma in degrees, sigma = alpha/sqrt(2) radians (Mitsuba 0.6 src/bsdfs/roughdiffuse.cpp).

    Domain: alpha >= 0 (exact); a negative alpha is taken by its magnitude, reported."""
    if _is_texture(alpha):
        return Approx(alpha, "textured alpha kept unconverted: the factor 180/(sqrt(2)*pi) is not applied per texel")
    a, scalar = as_array(alpha, "alpha")
    neg = bool(np.any(a < 0))
    with np.errstate(over="ignore"):
        res = np.degrees(np.abs(a) / np.sqrt(2.0))
    return wrap(out(res, scalar), neg, "negative alpha taken by magnitude (the model depends on alpha^2)")


# Mitsuba clamps microfacet alpha to >= 1e-4 (0.6 src/bsdfs/microfacet.h, 3 include/mitsuba/render/microfacet.h).
_MITSUBA_ALPHA_MIN = 1e-4


@converter(inverse="common.roughness.alpha_to_phong_exponent")
def phong_exponent_to_alpha(n: Number) -> Number | Approx:
    """Phong exponent to microfacet alpha = sqrt(2/(n+2)) (Mitsuba 0.6 src/bsdfs/microfacet.h).

    Domain: n >= 0 (alpha in (0, 1]); a negative n is clamped to 0 (alpha 1), reported."""
    a, scalar = as_array(n, "phong exponent")
    neg = bool(np.any(a < 0))
    a = np.maximum(a, 0.0)
    return wrap(out(np.sqrt(2.0 / (a + 2.0)), scalar), neg, "negative Phong exponent clamped to 0")


@converter(inverse=phong_exponent_to_alpha)
def alpha_to_phong_exponent(alpha: Number) -> Number | Approx:
    """Microfacet alpha to Phong exponent n = 2/alpha^2 - 2, alpha in [1e-4, 1] (Mitsuba 0.6 src/bsdfs/microfacet.h).

    Domain: alpha in [1e-4, 1] (n in [0, 2e8 - 2]); outside, alpha is clamped into it and reported."""
    a, scalar = as_array(alpha, "alpha")
    clamped = bool(np.any((a < _MITSUBA_ALPHA_MIN) | (a > 1.0)))
    a = np.clip(a, _MITSUBA_ALPHA_MIN, 1.0)
    res = 2.0 / (a * a) - 2.0
    return wrap(out(np.maximum(res, 0.0), scalar), clamped,
                "alpha outside [1e-4, 1] clamped (a Phong exponent cannot be negative or infinite)")


def is_texture(v: Any) -> bool:
    """A canonical texture reference {"texture": id}."""
    return isinstance(v, dict) and "texture" in v


@converter(inverse="common.roughness.isotropic_out")
def isotropic_in(*_: Any) -> Any:
    """Import side of an export-only check (never read on import: the rule says `import: false`).

    Domain: none: it has no value to convert and returns None."""
    return None


@converter(inverse=isotropic_in)
def isotropic_out(alpha_u: Any = None, alpha_v: Any = None, *_: Any) -> Any:
    """A single-alpha target (Mitsuba's plastic and roughplastic) given a canonical plastic's alpha_u/alpha_v: nothing
    is written (the rule writes `alpha`, their geometric mean); unequal ones are reported as approximated.

    Domain: any values; returns None (an Approx of None when alpha_u and alpha_v differ)."""
    if alpha_u is None or alpha_v is None or alpha_u == alpha_v:
        return None
    shown = [a["texture"] if is_texture(a) else f"{float(np.asarray(a).reshape(-1)[0]):g}" for a in (alpha_u, alpha_v)]
    return Approx(None, f"the target's plastic is isotropic: u and v alphas {shown[0]} and {shown[1]} are written as "
                        "the single alpha (their geometric mean)")
