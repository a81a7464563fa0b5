"""Converters of Mitsuba 0.6 (rules/mitsuba-0.6*.yaml): film formats and exposure, texture gamma and wrap
names, medium coefficients, blackbody emitters and number lists as Mitsuba 0.6 spells them."""
from __future__ import annotations

import math
from pathlib import PurePosixPath
from typing import Any

import numpy as np

from . import Approx, converter
from .common.color import srgb_to_linear
from .common.spectrum import clamp_temperature
from .common.values import SRGB_EXT, times_scale


@converter(inverse="mitsuba_0_6.blackbody_to_mitsuba")
def mitsuba_blackbody(v: Any) -> dict:
    """Mitsuba 0.6 <blackbody temperature scale>: absolute Planck radiance x scale, already canonical (Mitsuba 0.6 src/libcore/spectrum.cpp BlackBodySpectrum).

    Domain: one or two numbers [temperature K in [1, 1e7], scale (default 1)]: exact; round trip with
    mitsuba_0_6.blackbody_to_mitsuba exact. A temperature <= 0 (black: Planck's law gives 0 or, below 0, negative radiance)
    is {blackbody: 1, scale: 0}, one outside [1, 1e7] K is clamped into it (spectrum.clamp_temperature), reported;
    another count of values or a non-number raises ValueError."""
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.size not in (1, 2):
        raise ValueError(f"a Mitsuba blackbody is a temperature and an optional scale, got {a.size} values")
    t, black, why = clamp_temperature(a[0])
    value = {"blackbody": t, "scale": 0.0 if black else (float(a[1]) if a.size > 1 else 1.0)}
    return Approx(value, why) if why else value


@converter(inverse=mitsuba_blackbody)
def blackbody_to_mitsuba(v: dict) -> dict:
    """Canonical blackbody as Mitsuba 0.6 writes it (same units).

    Domain: a canonical {blackbody, scale (default 1)} dict: exact; round trip exact; anything else or a non-number
    raises ValueError."""
    if not isinstance(v, dict) or "blackbody" not in v:
        raise ValueError(f"expected a canonical blackbody {{blackbody, scale}}, got {v!r}")
    return {"blackbody": float(v["blackbody"]), "scale": float(v.get("scale", 1.0))}


@converter
def srgb(v: Any) -> Any:
    """Mitsuba 0.6 <srgb>: sRGB-encoded values, linearised (IEC 61966-2-1), Mitsuba 0.6 src/librender/scenehandler.cpp.

    Domain: a list of sRGB-encoded numbers, decoded as common.color.srgb_to_linear: exact to the IEC curve, negatives
    clamped to 0 and values above 1e128 to 1e128, reported; non-finite raises ValueError."""
    out = srgb_to_linear(np.asarray(v, dtype=np.float64).reshape(-1))
    return out


@converter(inverse="mitsuba_0_6.numbers_text")
def numbers(v: Any) -> list:
    """A comma/space separated list of numbers in a string (Mitsuba mixturebsdf weights).

    Domain: a comma/space separated string or a list of numbers: exact; round trip with mitsuba_0_6.numbers_text exact
    (repr); a word that is not a number raises ValueError."""
    if isinstance(v, str):
        return [float(x) for x in v.replace(",", " ").split()]
    return [float(x) for x in np.asarray(v, dtype=np.float64).reshape(-1)]


@converter(inverse=numbers)
def numbers_text(v: Any) -> str:
    """Numbers written back as Mitsuba's comma separated string.

    Domain: a list of finite numbers, written with repr: exact; round trip with mitsuba_0_6.numbers exact."""
    return ", ".join(repr(float(x)) for x in v)


_MTS_FMT = {"openexr": "exr", "exr": "exr", "rgbe": "hdr", "hdr": "hdr", "pfm": "pfm", "png": "png", "jpeg": "jpeg",
            "jpg": "jpeg"}


@converter(inverse="mitsuba_0_6.format_to_mitsuba")
def mitsuba_format(v: Any) -> str:
    """Mitsuba fileFormat names to canonical file formats.

    Domain: Mitsuba fileFormat names openexr/exr, rgbe/hdr, pfm, png, jpeg/jpg (any case) to the canonical format;
    another name passes lower-cased."""
    return _MTS_FMT.get(str(v).lower(), str(v).lower())


@converter(inverse=mitsuba_format)
def format_to_mitsuba(v: Any) -> Any:
    """Canonical file format as Mitsuba's fileFormat.

    Domain: canonical formats: exr -> openexr, hdr -> rgbe; any other name passes unchanged."""
    return {"exr": "openexr", "hdr": "rgbe"}.get(str(v), str(v))


_STOPS_MAX = 1000.0


@converter(inverse="mitsuba_0_6.scale_to_stops")
def stops_to_scale(e: Any) -> float:
    """Mitsuba ldrfilm `exposure` in stops -> a linear multiplier 2^e (Mitsuba 0.6 src/films/ldrfilm.cpp).

    Domain: |e| <= 1000 stops, exact (round trip with mitsuba_0_6.scale_to_stops 1e-12 absolute); beyond (+-inf included;
    2^1024 overflows a double), clamped to +-1000 and reported; NaN or a non-number raises ValueError."""
    x = float(e)
    if math.isnan(x):
        raise ValueError(f"exposure must be a number, got {e!r}")
    if abs(x) > _STOPS_MAX:
        return Approx(float(2.0 ** math.copysign(_STOPS_MAX, x)), f"exposure beyond +-{_STOPS_MAX:g} stops clamped")
    return float(2.0 ** x)


@converter(inverse=stops_to_scale)
def scale_to_stops(s: Any) -> Any:
    """A linear multiplier as stops, log2(s).

    Domain: s > 0, log2(s) (round trip 1e-12 relative); s <= 0 has no stops: 0, reported; s = inf is +1000 stops,
    reported; NaN raises ValueError."""
    s = float(s)
    if math.isnan(s):
        raise ValueError(f"a film scale must be a number, got {s!r}")
    if s <= 0:
        return Approx(0.0, "a film scale <= 0 has no exposure in stops")
    if math.isinf(s):
        return Approx(_STOPS_MAX, f"an infinite film scale clamped to +{_STOPS_MAX:g} stops")
    return math.log2(s)


@converter(inverse="mitsuba_0_6.gamma_to_mitsuba")
def mitsuba_gamma(g: Any, filename: Any = None) -> Any:
    """Mitsuba bitmap `gamma`: absent = sRGB for 8-bit formats and linear for EXR/HDR, -1 = sRGB (Mitsuba 0.6 src/textures/bitmap.cpp).

    Domain: Mitsuba bitmap gamma: None follows the file extension (sRGB for 8-bit formats, else 1), -1 is "srgb",
    any other number passes; exact."""
    if g is None:
        ext = PurePosixPath(str(filename.get("file", "") if isinstance(filename, dict) else filename or "")).suffix.lower()
        return "srgb" if ext in SRGB_EXT else 1.0
    g = float(g)
    return "srgb" if g == -1.0 else g


@converter(inverse=mitsuba_gamma)
def gamma_to_mitsuba(gamma: Any, *_: Any) -> float:
    """Canonical gamma as Mitsuba's: sRGB -> -1.

    Domain: canonical gamma: "srgb" -> -1, a number passes; exact; a non-number raises ValueError."""
    return -1.0 if gamma == "srgb" else float(gamma)


@converter(inverse="mitsuba_0_6.wrap_to_mitsuba")
def mitsuba_wrap(v: Any) -> str:
    """Mitsuba wrapMode (repeat, mirror, clamp, zero, one) in canonical names (zero -> black).

    Domain: Mitsuba wrapMode names repeat, mirror, clamp, zero (-> black), one; other names pass unchanged; exact."""
    return {"zero": "black"}.get(str(v), str(v))


@converter(inverse=mitsuba_wrap)
def wrap_to_mitsuba(v: Any) -> str:
    """Canonical wrap mode as Mitsuba's.

    Domain: canonical wrap names: black -> zero, others pass unchanged; exact."""
    return {"black": "zero"}.get(str(v), str(v))


@converter(inverse="mitsuba_0_6.sigma_s_of")
def sigma_t_albedo(sigma_t: Any, albedo: Any) -> Any:
    """Mitsuba sigmaT + albedo -> sigma_s = albedo * sigma_t (sigma_a is the rest).

    Domain: sigma_t and albedo (numbers or {rgb}; albedo None is 1): sigma_s = albedo x sigma_t, exact to rounding
    (round trip 1e-9 relative of the largest coefficient); a texture is passed, reported."""
    return times_scale(albedo if albedo is not None else 1.0, sigma_t)


@converter(inverse=sigma_t_albedo)
def sigma_s_of(sigma_s: Any, *_: Any) -> Any:
    """Canonical sigma_s unchanged.

    Domain: canonical sigma_s, returned unchanged (exact)."""
    return sigma_s


@converter(inverse="common.values.identity")
def sigma_a_of(sigma_t: Any, albedo: Any = None) -> Any:
    """Mitsuba sigmaT + albedo -> sigma_a = (1 - albedo) * sigma_t.

    Domain: sigma_t and albedo (numbers, {rgb} or lists; None: sigma_a = sigma_t): sigma_a = (1 - albedo) x sigma_t,
    exact to rounding (round trip 1e-9 relative of the largest coefficient); an albedo above 1 is clamped to 1
    (sigma_a 0, not negative), reported."""
    if albedo is None:
        return sigma_t
    if isinstance(albedo, dict) and "rgb" in albedo:
        comps = [float(c) for c in albedo["rgb"]]
    elif isinstance(albedo, (list, tuple, np.ndarray)):
        comps = [float(c) for c in np.resize(np.asarray(albedo, dtype=float), 3)]
    else:
        comps = None
    if comps is None:
        a = float(albedo)
        one_minus, over = max(1.0 - a, 0.0), a > 1
    else:
        one_minus, over = {"rgb": [max(1.0 - c, 0.0) for c in comps]}, max(comps) > 1
    res = times_scale(one_minus, sigma_t)
    if over:
        why = "an albedo above 1 (more scattering than extinction) clamped to 1: sigma_a 0, not negative"
        if isinstance(res, Approx):
            return Approx(res.value, f"{res.reason}; {why}")
        return Approx(res, why)
    return res
