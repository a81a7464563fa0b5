"""Spectral values: blackbody emitters, the named conductor and glass spectra, and their reduction to RGB.

Canonical blackbody: {"blackbody": T_kelvin, "scale": s}, meaning s times the
absolute Planck spectral radiance in W m^-2 sr^-1 nm^-1 (Mitsuba's units,
Mitsuba 0.6 src/libcore/spectrum.cpp, Mitsuba 3
src/spectra/blackbody.cpp).

STEP_NM, the accuracy knob: the trapezoid step over 360-830 nm. Error against a 0.1 nm reference, the max over
the three channels of |rgb(h) - rgb(0.1 nm)| / max(rgb(0.1 nm)) (tests/converters/test_spectra.py measures it again):

  step nm        0.5      1        2        5        10       20
  Cu eta         4.6e-06  2.1e-05  2.5e-05  3.0e-04  1.1e-03  5.5e-03
  Cu k           7.0e-07  2.0e-06  1.4e-06  1.4e-05  6.7e-04  3.1e-03
  Au eta         3.0e-06  1.5e-05  3.6e-06  3.6e-05  1.1e-03  5.2e-03
  Au k           6.7e-07  2.8e-06  6.4e-06  1.2e-05  4.2e-04  2.5e-03
  blackbody 2700 3.9e-07  1.6e-06  1.9e-06  1.9e-06  2.2e-04  6.8e-04
  blackbody 6500 5.0e-07  2.1e-06  9.7e-07  3.0e-06  1.1e-03  5.6e-03

Error grows about as h^2 from 5 nm up (the CMF's detail is skipped) and falls to a floor of 1e-6 .. 3e-5 at
1-2 nm, where the CIE table's own 1 nm step is reached and what is left is the trapezoid's error on the products of
linear pieces; going below 1 nm buys nothing a renderer could show. Default 1 nm (a reduction costs about 1 ms).
"""
from __future__ import annotations

import json
from functools import lru_cache
from typing import Any

import numpy as np

from ... import accuracy
from .. import Approx, converter, unwrap
from . import color
from .numbers import Number, as_array, out


# Constants of Mitsuba's blackbody (0.6 src/libcore/spectrum.cpp, 3 src/spectra/blackbody.cpp). pbrt-v3 (src/core/spectrum.cpp
# Blackbody) uses h = 6.62606957e-34, k = 1.3806488e-23; the peak-normalised
# spectra of the two differ by under 1e-6 relative, far below any rendering noise.
H = 6.62607004e-34


C = 2.99792458e8


K = 1.38064852e-23


WIEN_B = 2.8977721e-3  # m K, pbrt-v3 BlackbodyNormalized lambdaMax = 2.8977721e-3 / T


T_MIN, T_MAX = 1.0, 1e7  # accepted temperatures; the tested domain is 100 K .. 1e5 K


def _temperature(T: Any) -> tuple[np.ndarray, bool]:
    t, scalar = as_array(T, "blackbody temperature")
    if np.any(t <= 0):
        raise ValueError(f"blackbody temperature must be positive, got {T!r}")
    if np.any(t < T_MIN) or np.any(t > T_MAX):
        raise ValueError(f"blackbody temperature must lie in [{T_MIN:g}, {T_MAX:g}] K, got {T!r}")
    return t, scalar


_FLOAT_MAX = float(np.finfo(np.float64).max)


def clamp_temperature(T: Any) -> tuple[float, bool, str | None]:
    """One blackbody temperature as the converters take it: (t, black, reason). Inside [T_MIN, T_MAX]: (T, False,
    None). T <= 0: (T_MIN, True, reason): the emission is black (pbrt-v3 and pbrt-v4 Blackbody() return 0 for
    T <= 0, src/core/spectrum.cpp and src/pbrt/util/spectrum.h, and their peak-normalised blackbodies then divide 0
    by a peak of 0), so callers write scale 0. 0 < T < T_MIN and T > T_MAX: clamped to the nearest end. A
    non-number or more than one value raises ValueError."""
    a, _ = as_array(T, "blackbody temperature")
    if a.size != 1:
        raise ValueError(f"a blackbody takes one temperature, got {a.size} values")
    t = float(a.reshape(-1)[0])
    if t <= 0:
        return T_MIN, True, (f"blackbody temperature {t:g} K <= 0 emits nothing (pbrt's Blackbody() is 0 for T <= 0 "
                             f"and its peak-normalised form 0/0): converted black, scale 0 at {T_MIN:g} K")
    if t < T_MIN:
        return T_MIN, False, f"blackbody temperature {t:g} K raised to {T_MIN:g} K, the lowest converted"
    if t > T_MAX:
        return T_MAX, False, f"blackbody temperature {t:g} K lowered to {T_MAX:g} K, the highest converted"
    return t, False, None


def clamp_finite(x: Any, what: str) -> tuple[Any, str | None]:
    """x (a number or array) with +-inf clamped to +-the largest finite float64 (NaN to 0), and the reason (None when
    nothing was clamped): the clamp of a product that overflowed."""
    a = np.asarray(x, dtype=np.float64)
    if np.all(np.isfinite(a)):
        return x, None
    fixed = np.nan_to_num(a, nan=0.0, posinf=_FLOAT_MAX, neginf=-_FLOAT_MAX)
    reason = f"{what} overflows float64; clamped to the largest finite value ({_FLOAT_MAX:.6g})"
    return (float(fixed) if fixed.ndim == 0 else fixed), reason


def join_reasons(*reasons: str | None) -> str | None:
    kept = [r for r in reasons if r]
    return "; ".join(kept) if kept else None


def planck(lambda_nm: Any, T: Any) -> Number:
    """Planck spectral radiance B(lambda, T) in W m^-2 sr^-1 nm^-1: 2hc^2/lambda^5/(exp(hc/(lambda k T)) - 1) * 1e-9 (Mitsuba 3 src/spectra/blackbody.cpp).

    Written as 2hc^2/lambda^5 * exp(-x)/(1 - exp(-x)) with x = hc/(lambda k T),
    which neither overflows for large x (it underflows to 0) nor loses digits
    for small x (expm1)."""
    lam, s1 = as_array(lambda_nm, "wavelength")
    if np.any(lam <= 0):
        raise ValueError("wavelength must be positive (nm)")
    t, s2 = _temperature(T)
    l = lam * 1e-9
    x = (H * C) / (l * K * t)
    with np.errstate(under="ignore"):
        b = (2.0 * H * C * C) / l**5 * np.exp(-x) / (-np.expm1(-x)) * 1e-9
    return out(b, s1 and s2)


def peak_radiance(t: np.ndarray) -> np.ndarray:
    """B at Wien's peak wavelength lambda_max = 2.8977721e-3 / T m (pbrt-v3 BlackbodyNormalized)."""
    lam_max_nm = WIEN_B / t * 1e9
    return np.asarray(planck(lam_max_nm, t), dtype=np.float64)


def canonical_pair(v: Any) -> tuple[float, float]:
    if isinstance(v, dict):
        if "blackbody" not in v:
            raise ValueError(f"not a canonical blackbody: {v!r}")
        return float(v["blackbody"]), float(v.get("scale", 1.0))
    a, _ = as_array(v, "blackbody")
    a = a.reshape(-1)
    if a.size == 1:
        return float(a[0]), 1.0
    if a.size == 2:
        return float(a[0]), float(a[1])
    raise ValueError(f"not a canonical blackbody: {v!r}")


# -- named spectra --------------------------------------------------------------------------------------------
#
# data/named_spectra.json holds the measured tables (wavelength nm, value), each entry naming the file it was read
# from: every conductor preset of Mitsuba (mitsuba-renderer/mitsuba data/ior/<X>.{eta,k}.spd, the same files as
# Mitsuba 3.9.1's resources/data/ior: luxpop.com / Palik 1985-1991 optical constants), pbrt-v4's
# brass (src/pbrt/util/spectrum.cpp CuZn_eta/k; its Ag, Al, Au, Cu, MgO, TiO2 are Mitsuba's values) and pbrt-v4's
# seven glasses (GlassBK7_eta ... GlassSF11_eta, refractiveindex.info, CC0). Canonical names: metal-<X>-eta,
# metal-<X>-k, glass-<G> (pbrt-v4's names; X a Mitsuba file stem, e.g. Cu, Cu_palik, TiO2-e, a-C).
#
# Reduction to RGB (color.py): eta, k and glass IORs are not emission, so they are reduced like reflectances:
# weighted by D65 and white-balanced, so a flat spectrum gives a grey RGB of the same value (color.py). That is the
# relation pbrt-v4 assumes between an RGB eta/k and its spectrum (RGBUnboundedSpectrum: an RGB is upsampled to the
# spectrum that has that RGB under the colour space's D65 illuminant, grey <-> flat; src/pbrt/util/spectrum.h,
# colorspace.cpp) and Mitsuba 3 for every non-emitter spectrum (src/core/properties.cpp, d65 = !emitter). Zero
# outside the samples (Mitsuba 3 spectrum_list_to_srgb, pbrt-v4 PiecewiseLinearSpectrum); glass IORs hold their end
# values (an IOR of 0 below 370 nm is no glass; pbrt-v3 InterpolateSpectrumSamples holds them too). Negatives are
# clamped to 0.
# The other convention, white="E" (no white weighting: Mitsuba 3 RGB variants loading a preset, include/mitsuba/
# render/ior.h ior_from_file -> spectrum_list_to_srgb(d65=false); pbrt-v3 RGBSpectrum::FromSampled; Mitsuba 0.6 RGB;
# the conductor table of docs/canonical.md section 3, which it reproduces to 1e-4), tints a flat spectrum (flat 1.5 -> (1.81,
# 1.42, 1.36)). Measured against the truth, the normal-incidence reflectance R0 = ((n-1)^2+k^2)/((n+1)^2+k^2)
# computed per wavelength and then reduced, the R0 of the RGB eta, k is off by (max over channels):
#   D65: Cu 0.010, Au 0.047, Ag 0.001, Al 0.001, Cr 0.003, CuZn 0.018
#   E:   Cu 0.028, Au 0.055, Ag 0.009, Al 0.015, Cr 0.053, CuZn 0.045
# so D65 is the default, and the reverse pick (below) recognises RGB made either way.
# STEP_NM: the accuracy knob, see the module docstring.
STEP_NM = color.STEP_NM


def _step(step_nm: float | None) -> float:
    """The integration step: the caller's, else the running conversion's `spectrum.step_nm` knob."""
    if step_nm is not None:
        return float(step_nm)

    return float(accuracy.value("spectrum.step_nm"))


_NAMED_FILE = color.DATA_DIR / "named_spectra.json"


_NAMED: dict[str, dict] = json.loads(_NAMED_FILE.read_text(encoding="utf-8"))["spectra"]


NAMED_SPECTRA = tuple(sorted(_NAMED))


GLASS_NAMES = tuple(n for n in NAMED_SPECTRA if n.startswith("glass-"))


# Element keys of the conductors: the Mitsuba presets, and pbrt-v4's brass.
_STEMS = sorted({n[len("metal-"):].rsplit("-", 1)[0] for n in NAMED_SPECTRA if n.startswith("metal-")})


PBRT4_ONLY = ("CuZn",)


# The canonical named conductors (every Mitsuba preset; Na, Ni and V exist only as *_palik and are kept as the
# canonical names they were before).
_ALIASES = {"Na": "Na_palik", "Ni": "Ni_palik", "V": "V_palik"}


CONDUCTOR_NAMES = tuple(sorted([k for k in _STEMS if k not in PBRT4_ONLY] + list(_ALIASES)))


# Mitsuba `material` preset holding each conductor (data/ior/*.spd, src/bsdfs/conductor.cpp).
MITSUBA_MATERIAL = {name: _ALIASES.get(name, name) for name in CONDUCTOR_NAMES}


def named_samples(name: str) -> np.ndarray:
    """The (N, 2) table (nm, value) of a named spectrum ("metal-Cu-eta", "glass-BK7"), as shipped."""
    if name not in _NAMED:
        raise ValueError(f"unknown named spectrum {name!r}")
    e = _NAMED[name]
    return np.stack([np.asarray(e["nm"], dtype=np.float64), np.asarray(e["value"], dtype=np.float64)], axis=1)


def named_source(name: str) -> str:
    """Where a named spectrum's table was read from, and the origin that file states."""
    if name not in _NAMED:
        raise ValueError(f"unknown named spectrum {name!r}")
    return f"{_NAMED[name]['from']} ({_NAMED[name]['origin']})"


def conductor_key(name: str) -> str:
    """Element key of a conductor name: "Cu", "metal-Cu-eta", "metal-Cu-k", "Cu_palik", "CuZn" (case-insensitive)."""
    if not isinstance(name, str):
        raise ValueError(f"conductor name must be a string, got {name!r}")
    s = name.strip()
    low = s.lower()
    if low.startswith("metal-"):
        s, low = s[6:], low[6:]
        for suffix in ("-eta", "-k"):
            if low.endswith(suffix):
                s, low = s[: -len(suffix)], low[: -len(suffix)]
                break
    for key in list(_ALIASES) + _STEMS:
        if key.lower() == low:
            return key
    if low.endswith("_palik"):
        return conductor_key(s[:-6])
    raise ValueError(f"unknown conductor {name!r} (known: {', '.join(CONDUCTOR_NAMES + PBRT4_ONLY)})")


def table_name(key: str, part: str) -> str:
    return f"metal-{_ALIASES.get(key, key)}-{part}"


WHITES = ("D65", "E")


@lru_cache(maxsize=1024)
def _named_rgb(name: str, step_nm: float, white: str) -> tuple[float, float, float]:
    if white not in WHITES:
        raise ValueError(f"white must be one of {WHITES}, got {white!r}")
    table = _conductor_table(step_nm, white) if name.startswith("metal-") else {}
    return table[name] if name in table else _reduce_named(name, step_nm, white)


@lru_cache(maxsize=16)
def _conductor_table(step_nm: float, white: str) -> dict[str, tuple[float, float, float]]:
    """Every conductor table's RGB under one reduction, kept in the disk cache (transpiler/cache.py):
    `nearest_conductor` compares all of them, and reducing them all took 70 ms, a quarter of a small
    conversion. The entry is named by the spectra, the CIE tables and the code that reduces them."""
    from ...cache import cached, source_files

    names = [n for n in NAMED_SPECTRA if n.startswith("metal-")]
    files = [_NAMED_FILE, *sorted(color.DATA_DIR.glob("*.csv")),
             *source_files("converters/common/spectrum.py", "converters/common/color.py")]
    return cached(f"conductor-rgb-{step_nm!r}-{white}", files,
                  lambda: {n: _reduce_named(n, step_nm, white) for n in names})


def _reduce_named(name: str, step_nm: float, white: str) -> tuple[float, float, float]:
    glass = name.startswith("glass-")
    rgb = color.reduce_rgb(named_samples(name), illuminant=white == "E", extrapolate=glass, step_nm=step_nm)
    # 10 significant digits: far below the integration error, and written files stay short
    return tuple(float(f"{x:.10g}") for x in np.maximum(rgb, 0.0))


def named_rgb(name: str, step_nm: float | None = None, white: str = "D65") -> np.ndarray:
    """A named spectrum reduced to linear sRGB (`white` "D65" or "E", above; conductors by any conductor_key spelling)."""
    step_nm = _step(step_nm)
    if name not in _NAMED:
        if name.startswith("metal-"):
            part = "k" if name.lower().endswith("-k") else "eta"
            name = table_name(conductor_key(name), part)
        else:
            raise ValueError(f"unknown named spectrum {name!r}")
    return np.array(_named_rgb(name, float(step_nm), str(white)))


@converter
def conductor_rgb(name: str, step_nm: float | None = None, white: str = "D65") -> Approx:
    """Named conductor ("Cu", "metal-Cu-eta") to (eta_rgb, k_rgb): its measured eta and k spectra reduced to linear sRGB
    through the CIE 1931 table, D65-weighted so flat is grey (`white="E"`: Mitsuba 3 RGB variants' preset loading),
    trapezoid step `step_nm`.

    Domain: a named conductor (CONDUCTOR_NAMES and CuZn, any conductor_key spelling), white "D65" or "E", step_nm > 0:
    always Approx (measured spectra reduced to RGB; error per step in the module table, 2e-5 at 1 nm); negative
    components clamped to 0. An unknown name or white raises ValueError."""
    step_nm = _step(step_nm)
    key = conductor_key(name)
    eta = named_rgb(table_name(key, "eta"), step_nm, white)
    k = named_rgb(table_name(key, "k"), step_nm, white)
    how = "" if white == "D65" else ", no white weighting"
    return Approx((eta, k), f"conductor {key} spectrum reduced to RGB (CIE 1931, {float(step_nm):g} nm{how})")


@converter
def glass_rgb(name: str, step_nm: float | None = None) -> Approx:
    """Named glass ("glass-BK7") IOR spectrum to an RGB IOR (CIE 1931, D65-weighted so flat is grey, ends held).

    Domain: the named glasses GLASS_NAMES (glass-BK7, BAF10, FK51A, LASF9, F5, F10, F11), step_nm > 0: always Approx
    (IOR spectrum reduced to RGB, ends held); an unknown name raises ValueError."""
    step_nm = _step(step_nm)
    if name not in GLASS_NAMES:
        raise ValueError(f"unknown named glass {name!r} (known: {', '.join(GLASS_NAMES)})")
    return Approx(named_rgb(name, step_nm), f"{name} IOR spectrum reduced to RGB (CIE 1931, {float(step_nm):g} nm)")


def glass_ior(name: str, nm: float = 587.56) -> float:
    """A named glass's IOR at one wavelength (default the helium d line, where catalogues quote n_d)."""
    if name not in GLASS_NAMES:
        raise ValueError(f"unknown named glass {name!r}")
    t = named_samples(name)
    return float(np.interp(nm, t[:, 0], t[:, 1]))


@converter
def blackbody_rgb(value: Any, step_nm: float | None = None) -> Approx:
    """Canonical blackbody {"blackbody": T, "scale": s} (or T, or (T, s)) to the linear sRGB of s x B(lambda, T),
    emission convention: XYZ = int(B cmf) / int(y-bar) over 360-830 nm, Planck evaluated on the integration grid
    (trapezoid of `step_nm`), as Mitsuba 3's RGB variants reduce an emitter spectrum (d65=false; Mitsuba 3 src/core/properties.cpp).
    Its Y is then the canonical luminance (blackbody 6500 K, scale 1: Y = 4.21e4).

    Domain: T in [1, 1e7] K, any finite s: always Approx (the spectrum reduced to RGB, error per STEP_NM's table);
    negative (out-of-gamut) components clamped to 0, T <= 0 gives black (0, 0, 0), other T are clamped into the
    range, an overflowing product clamped to the largest finite float, each stated in the reason. A value that is
    not a blackbody raises ValueError."""
    step_nm = _step(step_nm)
    T, s = canonical_pair(value)
    t, black, why = clamp_temperature(T)
    if black:
        return Approx(np.zeros(3), why)
    lam, _w = color.grid(step_nm)
    b = np.asarray(planck(lam, float(t)), dtype=np.float64)
    _, wts = color.cmf_weights(float(step_nm), True)
    unit = color.XYZ_TO_RGB @ (b @ wts)
    with np.errstate(over="ignore"):
        rgb, over = clamp_finite(unit * s, "the blackbody RGB")
    reason = join_reasons(f"blackbody {float(t):g} K reduced to RGB (CIE 1931, {float(step_nm):g} nm)", why, over)
    if np.any(rgb < 0):
        return Approx(np.maximum(rgb, 0.0), reason + "; negative components (outside the sRGB gamut) clamped to 0")
    return Approx(rgb, reason)


def step_error(which: str, step_nm: float, reference_nm: float = 0.1) -> float:
    """max |rgb(step) - rgb(reference)| / max(rgb(reference)) for "metal-Cu-eta", "glass-BK7" or "blackbody-2700"."""
    if which.startswith("blackbody-"):
        T = float(which.split("-", 1)[1])
        a = np.asarray(blackbody_rgb(T, step_nm).value)
        ref = np.asarray(blackbody_rgb(T, reference_nm).value)
    else:
        a, ref = named_rgb(which, step_nm), named_rgb(which, reference_nm)
    return float(np.max(np.abs(a - ref)) / np.max(np.abs(ref)))


# -- RGB back to a named conductor (targets that want spectra) ------------------------------------------------------
#
# A conductor whose eta and k are RGB, written for a target that renders spectra (pbrt-v4; Mitsuba's `material`
# presets): the named conductor whose reduced RGB (above) is nearest is written instead when it lies within
# PICK_TOLERANCE, else the RGB is kept (the target upsamples it to a smooth spectrum, pbrt-v4 RGBUnboundedSpectrum).
# Distance: relative RMS over the six components, ||rgb_named - rgb|| / ||rgb|| of the vectors (eta_r, eta_g, eta_b,
# k_r, k_g, k_b), the smaller of the distances to the D65 and to the E reduction of each named conductor, so the
# RGB tables in circulation (Mitsuba RGB, pbrt-v3, docs/canonical.md section 3: the E reduction) are recognised too. 2% takes back what this module reduced (distance < 1e-4 at any step of 5 nm or less) and other
# reductions of the same tables (the shipped table of docs/canonical.md section 3: 1e-4; the Wyman-Sloan-Shirley CMF fit this module used
# before: under 1.5%). The nearest two metals of pbrt-v4's set (Au, CuZn) lie 12.5% apart; among Mitsuba's presets
# the *_palik tables mostly equal their plain ones in the visible (a tie goes to the plain name), Cu and Cu_palik
# differ by 0.3%, and the next nearest pair (SiC, TiO2-e, both near-dielectrics) by 2.6%.
PICK_TOLERANCE = 0.02


def rgb3(v: Any) -> np.ndarray | None:
    if isinstance(v, bool):
        return None
    if isinstance(v, (int, float)):
        return np.full(3, float(v))
    if isinstance(v, dict) and "rgb" in v:
        a = np.asarray(v["rgb"], dtype=np.float64).reshape(-1)
        return a if a.size == 3 and np.all(np.isfinite(a)) else None
    return None


@lru_cache(maxsize=64)
def _conductor_vectors(keys: tuple[str, ...], step_nm: float,
                       whites: tuple[str, ...]) -> list[tuple[str, list[np.ndarray]]]:
    """Each conductor's RGB (eta, k) as one 6-vector per white, for `nearest_conductor`'s comparisons."""
    return [(key, [np.concatenate(conductor_rgb(key, step_nm, w).value) for w in whites]) for key in keys]


def nearest_conductor(eta: Any, k: Any, names: Any = None, step_nm: float | None = None,
                      whites: tuple[str, ...] = WHITES) -> tuple[str, float]:
    """(key, relative RMS distance) of the named conductor among `names` (default all) whose RGB eta, k (under any
    reduction of `whites`) is nearest."""
    step_nm = _step(step_nm)
    e, kk = rgb3(eta), rgb3(k)
    if e is None or kk is None:
        raise ValueError(f"eta and k must be numbers or rgb to pick a named conductor, got {eta!r}, {k!r}")
    target = np.concatenate([e, kk])
    norm = float(np.linalg.norm(target)) or 1.0
    best, dist = "", float("inf")
    keys = CONDUCTOR_NAMES + PBRT4_ONLY if names is None else tuple(names)
    for key, vectors in _conductor_vectors(keys, step_nm, tuple(whites)):
        d = min(float(np.linalg.norm(v - target)) / norm for v in vectors)
        if d < dist - 1e-12:  # ties (a *_palik table equal to the plain one) keep the first, sorted name
            best, dist = key, d
    return best, dist


def conductor_to_named(eta: Any, k: Any, part: str, names: Any, target: str,
                       tolerance: float = PICK_TOLERANCE) -> Any:
    """The `part` ("eta" or "k") of a conductor for a spectral target: named spectra, sampled spectra, textures and
    grey values pass unchanged (a grey RGB is a flat spectrum); a coloured RGB pair becomes the nearest named
    conductor of `names` within `tolerance` (Approx), or stays RGB (Approx: the target upsamples it)."""
    v = eta if part == "eta" else k
    e, kk = rgb3(eta), rgb3(k)
    if e is None or kk is None or (np.ptp(e) <= 1e-12 and np.ptp(kk) <= 1e-12):
        return v
    key, dist = nearest_conductor(eta, k, names)
    if dist <= tolerance:
        return Approx({"named": table_name(key, part)},
                      f"RGB eta/k nearest the named conductor {key} (relative RMS {dist:.2%} <= {tolerance:.0%}): "
                      f"written as its measured spectrum, which {target} renders spectrally")
    return Approx(v, f"RGB eta/k kept: the nearest named conductor {key} lies {dist:.1%} away (> {tolerance:.0%}); "
                     f"{target} upsamples the RGB to a smooth spectrum")


# Mitsuba's `material` presets are picked only for an RGB that is the canonical (D65) reduction of the preset, to
# MITSUBA_PICK_TOLERANCE: Mitsuba's RGB variants, the common ones, render an RGB eta/k as given, so any other RGB is
# exact as it is, and a preset read back into an RGB format comes back as that same reduction (round trips stay
# exact). What it picks: the RGB this module wrote for a named conductor (e.g. Mitsuba -> LuxCore -> Mitsuba).
MITSUBA_PICK_TOLERANCE = 1e-6


def picks_named(eta: Any, k: Any, names: Any = None, tolerance: float = MITSUBA_PICK_TOLERANCE,
                whites: tuple[str, ...] = ("D65",)) -> bool:
    """Whether a coloured RGB eta/k lies within `tolerance` of a named conductor of `names` (default all)."""
    e, kk = rgb3(eta), rgb3(k)
    if e is None or kk is None or (np.ptp(e) <= 1e-12 and np.ptp(kk) <= 1e-12):
        return False
    return nearest_conductor(eta, k, names, whites=whites)[1] <= tolerance


@converter(inverse="common.spectrum.material_to_mitsuba")
def mitsuba_material(name: Any) -> Any:
    """Mitsuba conductor `material` preset -> canonical (eta, k): named spectra, `none` = (0, 1) (Mitsuba src/bsdfs/conductor.cpp).

    Domain: any preset name: a conductor_key spelling gives its named eta/k spectra exactly, `none` (0, 1); an unknown
    name is kept by name as written. Raises nothing."""
    n = str(name).strip()
    if n.lower() == "none":
        return (0.0, 1.0)
    try:
        key = conductor_key(n)
    except ValueError:
        key = n  # not a preset Mitsuba ships: kept by name, as written
    return ({"named": f"metal-{key}-eta"}, {"named": f"metal-{key}-k"})


@converter(inverse=mitsuba_material)
def material_to_mitsuba(eta: Any, k: Any = None, *_: Any) -> Any:
    """Canonical (eta, k) -> Mitsuba's `material`: the preset of a named conductor (Na, Ni, V: the *_palik files),
    `none` for eta 0 / k 1, and for a coloured RGB pair that is a preset's reduction (MITSUBA_PICK_TOLERANCE) that
    preset (the rule table writes eta/k otherwise).

    Domain: canonical (eta, k): a named conductor with a Mitsuba preset exact; a coloured RGB pair within 1e-6
    relative RMS of a preset's reduction that preset (Approx); anything else `none` (the rule writes eta/k). A named
    conductor Mitsuba lacks (CuZn) raises ValueError."""
    if isinstance(eta, dict) and "named" in eta:
        key = conductor_key(str(eta["named"]))
        if key in MITSUBA_MATERIAL:
            return MITSUBA_MATERIAL[key]
        raise ValueError(f"Mitsuba has no conductor preset for {eta['named']!r}")
    if picks_named(eta, k, CONDUCTOR_NAMES):
        key, dist = nearest_conductor(eta, k, CONDUCTOR_NAMES, whites=("D65",))
        return Approx(MITSUBA_MATERIAL[key],
                      f"RGB eta/k is the reduction of Mitsuba's {MITSUBA_MATERIAL[key]} preset (relative RMS {dist:.1e}):"
                      f" written as the preset, whose measured spectra spectral variants render spectrally")
    return "none"


@converter(inverse="common.spectrum.conductor_to_mitsuba")
def mitsuba_conductor(name: Any) -> tuple:
    """Mitsuba conductor `material` preset -> canonical (eta, k): named spectra, `none` = (0, 1) (Mitsuba src/bsdfs/conductor.cpp).

    Domain: a Mitsuba conductor preset name: `none` is (eta 0, k 1), any other name the named spectra
    metal-<name>-eta/-k (checked where those are reduced); exact."""
    n = str(name)
    if n.lower() == "none":
        return (0.0, 1.0)
    return ({"named": f"metal-{n}-eta"}, {"named": f"metal-{n}-k"})


@converter(inverse=mitsuba_conductor)
def conductor_to_mitsuba(eta: Any, k: Any) -> str:
    """Canonical (eta, k) named spectra -> the Mitsuba `material` name.

    Domain: canonical (eta, k): a named metal-<name>-eta spectrum gives <name>, exact; any other eta gives `none`
    (the rule writes eta and k themselves)."""
    if isinstance(eta, dict) and "named" in eta:
        return str(eta["named"]).removeprefix("metal-").removesuffix("-eta")
    return "none"


@converter(inverse="common.spectrum.conductor_spectrum_rgb")
def named_conductor(v: Any) -> Any:
    """A conductor eta/k value as given (named spectra stay named).

    Domain: any conductor eta/k value, returned unchanged (exact)."""
    return v


@converter(inverse=named_conductor)
def conductor_spectrum_rgb(v: Any) -> Any:
    """A named conductor spectrum reduced to RGB for formats without named spectra.

    Domain: a named metal-<name>-eta/-k spectrum (the metals common.spectrum.conductor_rgb knows; another raises
    ValueError) is reduced to RGB, reported; any other value passes unchanged (exact)."""
    if isinstance(v, dict) and "named" in v:
        name = str(v["named"])
        metal, part = name.removeprefix("metal-").rsplit("-", 1)

        (eta, k), _ = unwrap(conductor_rgb(metal))
        rgb = eta if part == "eta" else k
        return Approx({"rgb": [float(x) for x in np.asarray(rgb).reshape(3)]},
                      f"spectral {name} reduced to RGB")
    return v


@converter(inverse="common.spectrum.spectrum_to_rgb")
def spectrum_in(v: Any) -> Any:
    """LuxCore SDL has no sampled-spectrum values (its values are RGB; src/luxrays/utils/properties.cpp): never read.

    Domain: any value, passed through unchanged (never read: LuxCore SDL values are RGB)."""
    return v


@converter(inverse=spectrum_in)
def spectrum_to_rgb(v: Any) -> Any:
    """A sampled spectrum -> linear sRGB (common.color.spectrum_to_rgb, reflectance convention), approximated.

    Domain: a sampled spectrum (wavelength, value pairs, or {spectrum: ...}) -> linear sRGB
    (common.color.spectrum_to_rgb, reflectance convention), always reported; a malformed spectrum raises ValueError."""
    res = color.spectrum_to_rgb(v["spectrum"] if isinstance(v, dict) else v)
    rgb = res.value if isinstance(res, Approx) else res
    return Approx({"rgb": [float(x) for x in np.asarray(rgb, dtype=float).reshape(-1)[:3]]},
                  "sampled spectrum reduced to RGB")


@converter(inverse="common.spectrum.blackbody_to_rgb")
def blackbody_in(v: Any) -> Any:
    """LuxCore SDL has no blackbody values (a blackbody is a texture): never read.

    Domain: any value, passed through unchanged (never read: LuxCore SDL has no blackbody values)."""
    return v


@converter(inverse=blackbody_in)
def blackbody_to_rgb(v: Any) -> Any:
    """A blackbody (scale x Planck radiance) -> the linear sRGB of that emission (illuminant convention), approximated.

    Domain: {blackbody: T, scale: s}, T in [1, 1e7] K, any finite s: the linear sRGB of s x Planck (illuminant
    convention), always reported; T <= 0 is black and other T clamped into the range, an RGB beyond the largest
    float clamped to it, reported. A value that is not a blackbody raises ValueError."""
    if not isinstance(v, dict) or "blackbody" not in v:
        raise ValueError(f"expected a blackbody value, got {v!r}")
    temp, black, why = clamp_temperature(v["blackbody"])
    if black:
        return Approx({"rgb": [0.0, 0.0, 0.0]}, why)
    lam = np.arange(360.0, 831.0, 5.0)
    res = color.spectrum_to_rgb(np.stack([lam, np.asarray(planck(lam, temp), dtype=float)], axis=1), True)
    rgb = res.value if isinstance(res, Approx) else res
    with np.errstate(over="ignore", invalid="ignore"):  # the reduction is linear: the scale applied after it
        rgb = np.asarray(rgb, dtype=float).reshape(-1)[:3] * float(v.get("scale", 1.0))
    rgb, over = clamp_finite(rgb, "the blackbody's scaled RGB")
    reason = "; ".join(r for r in (f"blackbody {temp:g} K reduced to RGB", why, over) if r)
    return Approx({"rgb": [float(x) for x in rgb]}, reason)
