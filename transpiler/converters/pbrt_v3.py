"""Converters of pbrt-v3 (rules/pbrt-v3*.yaml): blackbody spectra, texture gamma, filter and wrap names, IOR and
conductor values, the dielectric roughness and XYZ colours as pbrt-v3 spells them."""
from __future__ import annotations

import math
import sys
from pathlib import PurePosixPath
from typing import Any

import numpy as np

from . import Approx, converter
from .common.numbers import as_array
from .common.roughness import alpha_to_pbrt3, pbrt3_to_alpha
from .common.spectrum import canonical_pair, clamp_finite, clamp_temperature, join_reasons, peak_radiance
from .common.values import IOR_NOT_POSITIVE


def _pairs(values: Any) -> np.ndarray:
    a, _ = as_array(values, "blackbody values")
    a = a.reshape(-1)
    if a.size == 0 or a.size % 2:
        raise ValueError("pbrt-v3 blackbody takes (temperature, scale) pairs")
    return a.reshape(-1, 2)


@converter(inverse="pbrt_v3.planck_to_pbrt3_blackbody")
def pbrt3_blackbody_to_planck(values: Any) -> dict | Approx:
    """pbrt-v3 "blackbody [T s]" (Planck normalised to 1 at Wien's peak, times s) to canonical {"blackbody": T, "scale": s / B_nm(lambda_max, T)} (pbrt-v3 src/core/paramset.cpp AddBlackbodySpectrum, src/core/spectrum.cpp BlackbodyNormalized).

    Domain: T in [T_MIN, T_MAX] = [1, 1e7] K, any finite s: exact (round trip 1e-12 relative, 100 K..1e5 K). T <= 0
    becomes black ({"blackbody": 1, "scale": 0}), other T outside the range are clamped to it, a scale that overflows
    is clamped to the largest finite float, more than one pair keeps the first: each Approx. Values that are not
    numbers or not (T, s) pairs raise ValueError."""
    p = _pairs(values)
    t, black, why = clamp_temperature(p[0, 0])
    if black:
        scale, over = 0.0, None
    else:
        with np.errstate(over="ignore"):
            scale, over = clamp_finite(float(p[0, 1]) / float(peak_radiance(np.float64(t))), "the blackbody scale")
    res = {"blackbody": float(t), "scale": float(scale)}
    more = ("only the first (temperature, scale) pair is kept, as pbrt-v3 lights and materials read one spectrum"
            if len(p) > 1 else None)
    reason = join_reasons(why, over, more)
    return Approx(res, reason) if reason else res


@converter(inverse=pbrt3_blackbody_to_planck)
def planck_to_pbrt3_blackbody(value: Any) -> list[float] | Approx:
    """Canonical {"blackbody": T, "scale": s} to pbrt-v3 "blackbody [T s*B_nm(lambda_max, T)]" (pbrt-v3 src/core/spectrum.cpp BlackbodyNormalized).

    Domain: T in [1, 1e7] K, any finite s (or T, or (T, s)): exact (round trip 1e-12 relative). T <= 0 is written
    black ([1, 0]), other T are clamped into the range, an overflowing s x B is clamped to the largest finite float:
    each Approx. A value that is not a blackbody raises ValueError."""
    T, s = canonical_pair(value)
    t, black, why = clamp_temperature(T)
    if black:
        return Approx([float(t), 0.0], why)
    with np.errstate(over="ignore"):
        sv, over = clamp_finite(s * float(peak_radiance(np.float64(t))), "the pbrt-v3 blackbody scale")
    reason = join_reasons(why, over)
    res = [float(t), float(sv)]
    return Approx(res, reason) if reason else res


@converter(inverse="pbrt_v3.eta_over_ext")
def pbrt_eta(v: Any) -> Any:
    """pbrt glass `eta` (relative IOR, outside = vacuum) as the interior IOR.

    Domain: eta > 0, exact (round trip with pbrt_v3.eta_over_ext in vacuum exact); eta <= 0 is clamped to 1 (index
    matched), reported, as pbrt-v4 renders eta 0 (src/pbrt/materials.h: sampledEta 0 -> 1)."""
    x = float(v)
    if x <= 0:
        return Approx(1.0, IOR_NOT_POSITIVE.format(what="pbrt glass eta", v=x))
    return x


@converter(inverse=pbrt_eta)
def eta_over_ext(int_ior: Any, ext_ior: Any = 1.0) -> Any:
    """Interior over exterior IOR: pbrt's relative eta.

    Domain: int_ior > 0 and ext_ior > 0 (a non-number ext_ior is vacuum, 1): int/ext to 1e-12 relative (exact in
    vacuum); an IOR <= 0 is clamped to 1, reported (pbrt-v4 takes eta 0 as 1)."""
    ext = float(ext_ior) if isinstance(ext_ior, (int, float, np.floating, np.integer)) else 1.0
    n = float(int_ior)
    reasons = []
    if ext <= 0:
        reasons.append(IOR_NOT_POSITIVE.format(what="exterior IOR", v=ext))
        ext = 1.0
    if n <= 0:
        reasons.append(IOR_NOT_POSITIVE.format(what="interior IOR", v=n))
        n = 1.0
    rel = n / ext
    if math.isinf(rel):
        reasons.append(f"relative IOR {n:g} / {ext:g} overflows; clamped to the largest double")
        rel = sys.float_info.max
    return Approx(rel, "; ".join(reasons)) if reasons else rel


@converter(inverse="pbrt_v3.gamma_to_pbrt3")
def pbrt3_gamma(flag: Any, filename: Any = None) -> Any:
    """pbrt-v3 imagemap `gamma` bool (default true for .png/.tga): canonical gamma "srgb" or 1.0 (pbrt-v3 src/textures/imagemap.cpp CreateImageTexture).

    Domain: pbrt-v3's gamma bool (None: true for .png/.tga file names): "srgb" or 1.0; exact."""
    if flag is None:
        ext = PurePosixPath(str((filename or {}).get("file", "") if isinstance(filename, dict) else filename or "")).suffix.lower()
        flag = ext in (".png", ".tga")
    return "srgb" if flag else 1.0


@converter(inverse=pbrt3_gamma)
def gamma_to_pbrt3(gamma: Any, *_: Any) -> Any:
    """Canonical gamma as pbrt-v3's bool: sRGB -> true, 1 -> false; other gammas approximated.

    Domain: canonical gamma "srgb" (true) or 1 (false, within 1e-9): exact; any other number is approximated by sRGB
    above 1.5, else linear, reported; a non-number raises ValueError."""
    if gamma == "srgb":
        return True
    g = float(gamma)
    if abs(g - 1.0) < 1e-9:
        return False
    return Approx(g > 1.5, f"pbrt-v3 images are sRGB or linear; gamma {g} approximated by {'sRGB' if g > 1.5 else 'linear'}")


@converter(inverse="pbrt_v3.wrap_to_pbrt")
def pbrt_wrap(v: Any) -> str:
    """pbrt wrap (repeat, black, clamp) is already canonical.

    Domain: pbrt wrap names repeat, black, clamp (passed as text; exact)."""
    return str(v)


@converter(inverse=pbrt_wrap)
def wrap_to_pbrt(v: Any) -> Any:
    """Canonical wrap as pbrt's: mirror and one have no pbrt counterpart.

    Domain: canonical wraps repeat, black, clamp exact; mirror becomes repeat and any other name (one) clamp,
    reported."""
    v = str(v)
    if v in ("repeat", "black", "clamp"):
        return v
    return Approx("repeat" if v == "mirror" else "clamp", f"pbrt-v3 has no {v!r} wrap mode")


@converter(inverse="pbrt_v3.filter_to_pbrt3")
def pbrt3_filter(trilinear: Any) -> str:
    """pbrt-v3 imagemap `trilinear` (false = EWA) as a canonical filter name.

    Domain: pbrt-v3's trilinear bool: true -> trilinear, false -> ewa; exact."""
    return "trilinear" if trilinear else "ewa"


@converter(inverse=pbrt3_filter)
def filter_to_pbrt3(name: Any) -> Any:
    """Canonical filter as pbrt-v3's trilinear flag (bilinear and nearest become trilinear).

    Domain: canonical filters ewa (false) and trilinear (true): exact; any other (bilinear, nearest) becomes
    trilinear, reported."""
    if name == "ewa":
        return False
    if name == "trilinear":
        return True
    return Approx(True, f"pbrt-v3 filters images with EWA or trilinear MIP-mapping, not {name}")


@converter(inverse="pbrt_v3.alpha_to_pbrt3_dielectric")
def pbrt3_dielectric_to_alpha(r: Any, remap: Any = True) -> Any:
    """pbrt-v3 glass roughness: exactly 0 is perfectly specular before any remapping (src/materials/glass.cpp), else the v3 polynomial.

    Domain: as common.roughness.pbrt3_to_alpha, except that exactly 0 stays 0 (perfectly specular, pbrt-v3 glass.cpp): any
    finite r, below 1e-3 rendered as 1e-3 when remapping; round trip 1e-9."""
    if isinstance(r, (int, float)) and float(r) == 0.0:
        return 0.0
    return pbrt3_to_alpha(r, remap)


@converter(inverse=pbrt3_dielectric_to_alpha)
def alpha_to_pbrt3_dielectric(alpha: Any, remap: Any = True, *rest: Any) -> Any:
    """Canonical alpha as pbrt-v3 glass roughness: 0 stays 0 (specular).

    Domain: as common.roughness.alpha_to_pbrt3, except that alpha exactly 0 stays 0 (specular): remapping, alpha in
    [~0.0471, ~1.6e8], clamped into it and reported outside."""
    if isinstance(alpha, (int, float)) and float(alpha) == 0.0:
        return 0.0
    return alpha_to_pbrt3(alpha, remap, *rest)


# XYZ to linear sRGB (Rec. 709 primaries, D65), the matrix pbrt-v3 uses (src/core/spectrum.h XYZToRGB).
_XYZ_TO_RGB = np.array([[3.240479, -1.537150, -0.498535],
                        [-0.969256, 1.875991, 0.041556],
                        [0.055648, -0.204043, 1.057311]])


@converter
def xyz_to_rgb(v: Any) -> Any:
    """pbrt-v3 `xyz` values as linear sRGB (src/core/spectrum.h XYZToRGB).

    Domain: an XYZ 3-vector: linear sRGB by pbrt-v3's XYZToRGB matrix, exact to rounding; a colour outside the sRGB
    gamut has its negative components clipped to 0, reported; a wrong count raises ValueError."""
    rgb = _XYZ_TO_RGB @ np.asarray(v, dtype=np.float64).reshape(3)
    if (rgb < 0).any():
        return Approx(np.maximum(rgb, 0.0), "an XYZ colour outside the sRGB gamut was clipped")
    return rgb
