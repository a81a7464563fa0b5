"""Colour conversions. Canonical rgb is linear sRGB (Rec.709 primaries, D65 white)."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .. import Approx, converter
from .numbers import Number, as_array, as_bool, out, wrap


# IEC 61966-2-1 sRGB transfer function. The standard's linear-side threshold
# 0.0031308 is 0.04045/12.92 rounded; using the unrounded value makes the two
# directions exact inverses (the pieces differ by ~3e-8 in between).
_ENC_THRESHOLD = 0.04045


_LIN_THRESHOLD = _ENC_THRESHOLD / 12.92


# Largest encoded value decoded: ((1e128 + 0.055) / 1.055)^2.4 ~ 8.8e306; the 2.4th power of much more overflows.
_ENC_MAX = 1e128


@converter(inverse="common.color.linear_to_srgb")
def srgb_to_linear(c: Number) -> Number | Approx:
    """sRGB-encoded to linear, IEC 61966-2-1 piecewise curve (as Mitsuba 0.6 <srgb>, src/librender/scenehandler.cpp); negatives clamp to 0.

    Domain: finite values in [0, 1e128] (scalars or arrays): the IEC 61966-2-1 curve, exact; round trip with
    linear_to_srgb 1e-12 relative (1e-15 absolute); negatives clamped to 0 and values above 1e128 (whose decoded
    value would overflow) to 1e128, reported; non-finite or non-numeric input raises ValueError."""
    a, scalar = as_array(c, "sRGB value")
    neg = bool(np.any(a < 0))
    big = bool(np.any(a > _ENC_MAX))
    a = np.clip(a, 0.0, _ENC_MAX)
    res = np.where(a <= _ENC_THRESHOLD, a / 12.92, ((a + 0.055) / 1.055) ** 2.4)
    reasons = (["negative sRGB component clamped to 0"] if neg else []) + (
        [f"sRGB component above {_ENC_MAX:g} clamped to it (its decoded value would overflow a double)"] if big else [])
    return wrap(out(res, scalar), bool(reasons), "; ".join(reasons))


@converter(inverse=srgb_to_linear)
def linear_to_srgb(c: Number) -> Number | Approx:
    """Linear to sRGB-encoded, IEC 61966-2-1 piecewise curve (inverse of Mitsuba 0.6 <srgb> decoding); negatives clamp to 0.

    Domain: finite values >= 0 (scalars or arrays): the IEC 61966-2-1 curve, exact; round trip 1e-12 relative (1e-15
    absolute); negatives clamped to 0, reported; non-finite or non-numeric input raises ValueError."""
    a, scalar = as_array(c, "linear value")
    neg = bool(np.any(a < 0))
    a = np.maximum(a, 0.0)
    with np.errstate(over="ignore"):
        res = np.where(a <= _LIN_THRESHOLD, a * 12.92, 1.055 * a ** (1.0 / 2.4) - 0.055)
    return wrap(out(res, scalar), neg, "negative linear component clamped to 0")


# Rec.709 luminance weights (the Y row of the RGB->XYZ matrix; pbrt-v3 src/core/spectrum.h RGBSpectrum::y).
LUMA = np.array([0.2126, 0.7152, 0.0722])


@converter
def rgb_luminance(rgb: Any) -> Number:
    """Luminance Y = 0.2126 R + 0.7152 G + 0.0722 B of linear Rec.709 rgb (last axis of length 3).

    Domain: a number (its own luminance) or finite values whose last axis has 3 components: the Rec.709 weighted
    sum, exact to rounding; a sum that overflows is clamped to +-1.797e308, reported; another last-axis length or
    non-finite input raises ValueError."""
    a, _ = as_array(rgb, "rgb")
    if a.ndim == 0:
        return float(a)  # a grey value is its own luminance
    if a.shape[-1] != 3:
        raise ValueError(f"rgb must have 3 components on its last axis, got shape {a.shape}")
    with np.errstate(over="ignore", invalid="ignore"):
        y = np.asarray(a @ LUMA)
        if not np.all(np.isfinite(y)):
            # Components near the largest double: the weighted sum rounded past it. Half of it cannot.
            big = np.finfo(np.float64).max
            y = np.clip(np.asarray((a * 0.5) @ LUMA) * 2.0, -big, big)
            return Approx(out(y, np.ndim(y) == 0), f"a luminance beyond +-{big:.4g} clamped to it")
    return out(y, np.ndim(y) == 0)


# XYZ -> linear Rec.709 RGB, the matrix pbrt-v3 (src/core/spectrum.h XYZToRGB)
# and Mitsuba 0.6 (src/libcore/spectrum.cpp fromXYZ) both use.
XYZ_TO_RGB = np.array(
    [[3.240479, -1.537150, -0.498535],
     [-0.969256, 1.875991, 0.041556],
     [0.055648, -0.204043, 1.057311]]
)


DATA_DIR = Path(__file__).resolve().parent.parent / "data"  # transpiler/converters/data


def _csv(name: str) -> np.ndarray:
    """The numeric rows of a data/ CSV file (comment lines start with #, then one header line)."""
    rows = [line.split(",") for line in (DATA_DIR / name).read_text(encoding="ascii").splitlines()
            if line[:1].isdigit()]
    return np.array(rows, dtype=np.float64)


_CIE = _csv("cie1931_2deg_1nm.csv")


_D65 = _csv("cie_d65_5nm.csv")


LAMBDA_MIN, LAMBDA_MAX = 360.0, 830.0


LAMBDAS = _CIE[:, 0].copy()  # 1 nm steps, 471 samples


CMF = _CIE[:, 1:4].copy()  # the CIE 1931 table itself, (471, 3)


STEP_NM = 1.0  # default integration step (nm); see spectrum.py for the error-vs-step figures


STEP_MIN, STEP_MAX = 0.01, 50.0


def cie_xyz(lam_nm: Any) -> np.ndarray:
    """CIE 1931 x-bar, y-bar, z-bar at `lam_nm` (the 1 nm table, linear between samples, 0 outside 360-830); shape (..., 3)."""
    lam = np.asarray(lam_nm, dtype=np.float64)
    return np.stack([np.interp(lam, LAMBDAS, CMF[:, i], left=0.0, right=0.0) for i in range(3)], axis=-1)


def d65(lam_nm: Any) -> np.ndarray:
    """CIE D65 relative spectral power at `lam_nm` (the 5 nm table, linear between samples, 100 at 560 nm)."""
    return np.interp(np.asarray(lam_nm, dtype=np.float64), _D65[:, 0], _D65[:, 1], left=0.0, right=0.0)


def grid(step_nm: float = STEP_NM) -> tuple[np.ndarray, np.ndarray]:
    """(wavelengths, trapezoid weights) over 360-830 nm with steps of at most `step_nm` (the range is split
    into ceil(470 / step_nm) equal steps)."""
    h = float(step_nm)
    if not np.isfinite(h) or not STEP_MIN <= h <= STEP_MAX:
        raise ValueError(f"step_nm must lie in [{STEP_MIN:g}, {STEP_MAX:g}] nm, got {step_nm!r}")
    n = int(np.ceil((LAMBDA_MAX - LAMBDA_MIN) / h - 1e-9))
    lam = np.linspace(LAMBDA_MIN, LAMBDA_MAX, n + 1)
    w = np.full(n + 1, (LAMBDA_MAX - LAMBDA_MIN) / n)
    w[0] *= 0.5
    w[-1] *= 0.5
    return lam, w


def cmf_weights(step_nm: float, illuminant: bool) -> tuple[np.ndarray, np.ndarray]:
    """(wavelengths, (N, 3) weights) such that XYZ = values @ weights, normalised as described above."""
    lam, w = grid(step_nm)
    cmf = cie_xyz(lam) * w[:, None]
    if not illuminant:
        cmf = cmf * d65(lam)[:, None]
    return lam, cmf / cmf[:, 1].sum()


def parse_samples(samples: Any) -> tuple[np.ndarray, np.ndarray]:
    """(wavelengths nm, values) from an (N, 2) array or a flat [l1 v1 l2 v2 ...] list, sorted by wavelength."""
    a, _ = as_array(samples, "spectrum samples")
    if a.ndim == 1:
        if a.size % 2:
            raise ValueError("spectrum samples must come in (wavelength, value) pairs")
        a = a.reshape(-1, 2)
    if a.ndim != 2 or a.shape[1] != 2 or a.shape[0] == 0:
        raise ValueError(f"spectrum samples must be an (N, 2) array, got shape {a.shape}")
    order = np.argsort(a[:, 0], kind="stable")
    lam, val = a[order, 0], a[order, 1]
    if np.any(np.diff(lam) <= 0):
        raise ValueError("spectrum wavelengths must be distinct")
    if np.any(lam <= 0):
        raise ValueError("spectrum wavelengths must be positive (nm)")
    return lam, val


def sample_on_grid(lam: np.ndarray, val: np.ndarray, extrapolate: bool = False, at: np.ndarray | None = None) -> np.ndarray:
    """Piecewise-linear values at `at` (default the 1 nm grid); zero outside the samples (Mitsuba 3
    spectrum_list_to_srgb, pbrt-v4 PiecewiseLinearSpectrum) or held at the end values when `extrapolate`
    (pbrt-v3 InterpolateSpectrumSamples, src/core/spectrum.cpp)."""
    x = LAMBDAS if at is None else at
    if extrapolate:
        return np.interp(x, lam, val)
    return np.interp(x, lam, val, left=0.0, right=0.0)


def spectrum_to_xyz(samples: Any, extrapolate: bool = False, illuminant: bool = True,
                    step_nm: float = STEP_NM) -> np.ndarray:
    """XYZ of a sampled spectrum over 360-830 nm (trapezoid, `step_nm`): emission normalisation by default
    (int(S cmf) / int(y-bar), flat 1 has Y = 1); `illuminant=False` weights by D65 (flat 1 is D65's white, Y = 1)."""
    lam, val = parse_samples(samples)
    x, wts = cmf_weights(step_nm, illuminant)
    return sample_on_grid(lam, val, extrapolate, x) @ wts


def xyz_to_rgb(xyz: Any, illuminant: bool = True, step_nm: float = STEP_NM) -> np.ndarray:
    """Linear sRGB of an XYZ from spectrum_to_xyz (reflectances white-balanced so flat 1 is exactly (1, 1, 1))."""
    rgb = XYZ_TO_RGB @ np.asarray(xyz, dtype=np.float64)
    if not illuminant:
        rgb = rgb / _white_rgb(float(step_nm))
    return rgb


_WHITE_CACHE: dict[float, np.ndarray] = {}


def _white_rgb(step_nm: float) -> np.ndarray:
    """RGB of a flat reflectance of 1 under D65 before white balancing (within 3e-4 of (1, 1, 1))."""
    if step_nm not in _WHITE_CACHE:
        _, wts = cmf_weights(step_nm, False)
        _WHITE_CACHE[step_nm] = XYZ_TO_RGB @ wts.sum(axis=0)
    return _WHITE_CACHE[step_nm]


def reduce_rgb(samples: Any, illuminant: bool = False, extrapolate: bool = False,
               step_nm: float = STEP_NM) -> np.ndarray:
    """Linear sRGB of a sampled spectrum, unclamped (out-of-gamut components may be negative)."""
    return xyz_to_rgb(spectrum_to_xyz(samples, extrapolate, illuminant, step_nm), illuminant, step_nm)


REASON = "spectrum reduced to RGB (CIE 1931 table, {step:g} nm)"


@converter
def spectrum_to_rgb(samples: Any, illuminant: bool = False, extrapolate: bool = False,
                    step_nm: float = STEP_NM) -> Approx:
    """Sampled spectrum (N,2 nm/value) to linear sRGB through the CIE 1931 table (360-830 nm, trapezoid of `step_nm`).

    - illuminant=True (emission): XYZ = int(S cmf) / int(y-bar), straight through the XYZ->sRGB
      matrix, so flat 1 gives (1.2048, 0.9483, 0.9089): Mitsuba 3's emitter and conductor convention
      (src/core/properties.cpp, include/mitsuba/render/ior.h), and what pbrt-v3
      (RGBSpectrum::FromSampled) and Mitsuba 0.6 RGB builds do with every spectrum.
    - illuminant=False (reflectance): weighted by D65 and normalised so flat 1 gives rgb (1, 1, 1)
      (Mitsuba 3's d65 reduction of non-emitter spectra).
    Samples are interpolated piecewise linearly, zero outside their range (`extrapolate` holds the
    end values, as pbrt-v3 does). Negative components (outside the sRGB gamut) are clamped to 0.

    Domain: (N, 2) samples or a flat (wavelength nm, value) list with distinct positive wavelengths and finite
    values, step_nm in [0.01, 50]: always approximated (reduced to RGB; error vs a 0.1 nm reference in spectrum.py),
    negative components clamped to 0; a wrong shape, repeated or non-positive wavelength, non-finite value or step
    outside raises ValueError.
    """
    rgb = reduce_rgb(samples, as_bool(illuminant, False), as_bool(extrapolate, False), step_nm)
    reason = REASON.format(step=float(step_nm))
    if np.any(rgb < 0):
        return Approx(np.maximum(rgb, 0.0), reason + "; negative components clamped to 0")
    return Approx(rgb, reason)
