"""Colour conversions. Canonical rgb is linear sRGB (Rec.709 primaries, D65 white)."""
from __future__ import annotations

from typing import Any

import numpy as np

from . import Approx, converter
from ._common import Number, as_array, as_bool, out, wrap

# IEC 61966-2-1 sRGB transfer function. The standard's linear-side threshold
# 0.0031308 is 0.04045/12.92 rounded; using the unrounded value makes the two
# directions exact inverses (the pieces differ by ~3e-8 in between).
_ENC_THRESHOLD = 0.04045
_LIN_THRESHOLD = _ENC_THRESHOLD / 12.92


@converter("color.srgb_to_linear", inverse="color.linear_to_srgb")
def srgb_to_linear(c: Number) -> Number | Approx:
    """sRGB-encoded to linear, IEC 61966-2-1 piecewise curve (as Mitsuba 0.6 <srgb>, mitsuba.md 1.3); negatives clamp to 0."""
    a, scalar = as_array(c, "sRGB value")
    neg = bool(np.any(a < 0))
    a = np.maximum(a, 0.0)
    with np.errstate(over="ignore"):
        res = np.where(a <= _ENC_THRESHOLD, a / 12.92, ((a + 0.055) / 1.055) ** 2.4)
    return wrap(out(res, scalar), neg, "negative sRGB component clamped to 0")


@converter("color.linear_to_srgb", inverse="color.srgb_to_linear")
def linear_to_srgb(c: Number) -> Number | Approx:
    """Linear to sRGB-encoded, IEC 61966-2-1 piecewise curve (inverse of Mitsuba 0.6 <srgb> decoding, mitsuba.md 1.3); negatives clamp to 0."""
    a, scalar = as_array(c, "linear value")
    neg = bool(np.any(a < 0))
    a = np.maximum(a, 0.0)
    with np.errstate(over="ignore"):
        res = np.where(a <= _LIN_THRESHOLD, a * 12.92, 1.055 * a ** (1.0 / 2.4) - 0.055)
    return wrap(out(res, scalar), neg, "negative linear component clamped to 0")


# Rec.709 luminance weights (the Y row of the RGB->XYZ matrix; pbrt.md 9.3 uses y()).
LUMA = np.array([0.2126, 0.7152, 0.0722])


@converter("color.rgb_luminance")
def rgb_luminance(rgb: Any) -> Number:
    """Luminance Y = 0.2126 R + 0.7152 G + 0.0722 B of linear Rec.709 rgb (last axis of length 3)."""
    a, _ = as_array(rgb, "rgb")
    if a.ndim == 0:
        return float(a)  # a grey value is its own luminance
    if a.shape[-1] != 3:
        raise ValueError(f"rgb must have 3 components on its last axis, got shape {a.shape}")
    y = a @ LUMA
    return out(np.asarray(y), np.ndim(y) == 0)


# XYZ -> linear Rec.709 RGB, the matrix pbrt-v3 (src/core/spectrum.h XYZToRGB)
# and Mitsuba 0.6 (src/libcore/spectrum.cpp fromXYZ) both use.
XYZ_TO_RGB = np.array(
    [[3.240479, -1.537150, -0.498535],
     [-0.969256, 1.875991, 0.041556],
     [0.055648, -0.204043, 1.057311]]
)
# Bradford cone response matrix (Lam 1985), for chromatic adaptation.
_BRADFORD = np.array(
    [[0.8951, 0.2664, -0.1614],
     [-0.7502, 1.7135, 0.0367],
     [0.0389, -0.0685, 1.0296]]
)
# D65 white of the matrix above (XYZ_TO_RGB^-1 applied to rgb (1, 1, 1)), Y = 1.
_WHITE_D65 = np.linalg.solve(XYZ_TO_RGB, np.ones(3))
_WHITE_D65 = _WHITE_D65 / _WHITE_D65[1]


def _adaptation(src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    gain = (_BRADFORD @ dst) / (_BRADFORD @ src)
    return np.linalg.solve(_BRADFORD, np.diag(gain) @ _BRADFORD)



# CIE 1931 2-degree colour matching functions, multi-lobe piecewise Gaussian fit
# of Wyman, Sloan & Shirley 2013, "Simple Analytic Approximations to the CIE XYZ
# Color Matching Functions", JCGT 2(2), eqs. 2-4: (weight, mean nm, sigma below, sigma above).
_WSS_X = ((1.056, 599.8, 37.9, 31.0), (0.362, 442.0, 16.0, 26.7), (-0.065, 501.1, 20.4, 26.2))
_WSS_Y = ((0.821, 568.8, 46.9, 40.5), (0.286, 530.9, 16.3, 31.1))
_WSS_Z = ((1.217, 437.0, 11.8, 36.0), (0.681, 459.0, 26.0, 13.8))

LAMBDA_MIN, LAMBDA_MAX = 360.0, 830.0
LAMBDAS = np.arange(LAMBDA_MIN, LAMBDA_MAX + 0.5, 1.0)  # 1 nm steps, 471 samples


def _lobes(lam: np.ndarray, lobes: tuple) -> np.ndarray:
    res = np.zeros_like(lam)
    for w, mu, s1, s2 in lobes:
        t = (lam - mu) / np.where(lam < mu, s1, s2)
        res += w * np.exp(-0.5 * t * t)
    return res


def cie_xyz(lam_nm: Any) -> np.ndarray:
    """CIE 1931 x-bar, y-bar, z-bar at `lam_nm` (Wyman-Sloan-Shirley 2013 fit); shape (..., 3)."""
    lam = np.asarray(lam_nm, dtype=np.float64)
    return np.stack([_lobes(lam, _WSS_X), _lobes(lam, _WSS_Y), _lobes(lam, _WSS_Z)], axis=-1)


CMF = cie_xyz(LAMBDAS)
_Y_SUM = float(CMF[:, 1].sum())
# Equal-energy white as the fit sees it (XYZ of a flat spectrum of 1), adapted
# to D65 for reflectances so that flat 1 maps to rgb (1, 1, 1).
_WHITE_E_FIT = CMF.sum(axis=0) / _Y_SUM
E_TO_D65 = _adaptation(_WHITE_E_FIT, _WHITE_D65)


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


def sample_on_grid(lam: np.ndarray, val: np.ndarray, extrapolate: bool = False) -> np.ndarray:
    """Piecewise-linear values on the 1 nm grid; zero outside the samples (Mitsuba) or held
    at the end values when `extrapolate` (pbrt-v3 InterpolateSpectrumSamples, src/core/spectrum.cpp)."""
    if extrapolate:
        return np.interp(LAMBDAS, lam, val)
    return np.interp(LAMBDAS, lam, val, left=0.0, right=0.0)


def spectrum_to_xyz(samples: Any, extrapolate: bool = False) -> np.ndarray:
    """XYZ = sum(S * cmf) / sum(y-bar) over 360..830 nm at 1 nm: a flat spectrum of 1 has Y = 1 (equal-energy)."""
    lam, val = parse_samples(samples)
    s = sample_on_grid(lam, val, extrapolate)
    return (s @ CMF) / _Y_SUM


REASON = "spectrum reduced to RGB (CIE 1931 fit, 1 nm)"


@converter("color.spectrum_to_rgb")
def spectrum_to_rgb(samples: Any, illuminant: bool = False, extrapolate: bool = False) -> Approx:
    """Sampled spectrum (N,2 nm/value) to linear sRGB via CIE 1931 (Wyman-Sloan-Shirley fit, 1 nm, 360-830), XYZ normalised by sum(y-bar) so flat 1 has Y = 1.

    Normalisation: XYZ = sum(S x-bar, S y-bar, S z-bar) / sum(y-bar) over the
    1 nm grid, so a flat spectrum of 1 (equal-energy white) has Y = 1.
    - illuminant=True (emission): XYZ goes straight through the XYZ->sRGB
      matrix, so flat 1 gives about (1.2048, 0.9483, 0.9089): Mitsuba 3's
      emitter and conductor convention (mitsuba.md 10), and what pbrt-v3
      (src/core/spectrum.h RGBSpectrum::FromSampled) and Mitsuba 0.6 RGB builds
      do with every spectrum. A rule reproducing those exactly passes True.
    - illuminant=False (reflectance): XYZ is first adapted from white E to
      D65 (Bradford), so a flat reflectance stays neutral (flat 1 -> rgb 1), an
      approximation of Mitsuba 3's D65-weighted reduction (mitsuba.md 10).
    Samples are interpolated piecewise linearly, zero outside their range
    (`extrapolate` holds the end values, as pbrt-v3 does). Negative rgb
    components (outside the sRGB gamut) are clamped to 0.
    """
    xyz = spectrum_to_xyz(samples, as_bool(extrapolate, False))
    if not as_bool(illuminant, False):
        xyz = E_TO_D65 @ xyz
    rgb = XYZ_TO_RGB @ xyz
    if np.any(rgb < 0):
        return Approx(np.maximum(rgb, 0.0), REASON + "; negative components clamped to 0")
    return Approx(rgb, REASON)
