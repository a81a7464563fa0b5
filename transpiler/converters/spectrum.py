"""Spectral values: blackbody emitters and named conductors.

Canonical blackbody: {"blackbody": T_kelvin, "scale": s}, meaning s times the
absolute Planck spectral radiance in W m^-2 sr^-1 nm^-1 (Mitsuba's units,
mitsuba.md 10, Mitsuba 0.6 src/libcore/spectrum.cpp, Mitsuba 3
src/spectra/blackbody.cpp)."""
from __future__ import annotations

from typing import Any

import numpy as np

from . import Approx, converter
from ._common import Number, as_array, out

# Constants of Mitsuba's blackbody (mitsuba.md 10). pbrt-v3 (src/core/spectrum.cpp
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


def planck(lambda_nm: Any, T: Any) -> Number:
    """Planck spectral radiance B(lambda, T) in W m^-2 sr^-1 nm^-1: 2hc^2/lambda^5/(exp(hc/(lambda k T)) - 1) * 1e-9 (mitsuba.md 10).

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


def _peak(t: np.ndarray) -> np.ndarray:
    """B at Wien's peak wavelength lambda_max = 2.8977721e-3 / T m (pbrt-v3 BlackbodyNormalized)."""
    lam_max_nm = WIEN_B / t * 1e9
    return np.asarray(planck(lam_max_nm, t), dtype=np.float64)


def _pairs(values: Any) -> np.ndarray:
    a, _ = as_array(values, "blackbody values")
    a = a.reshape(-1)
    if a.size == 0 or a.size % 2:
        raise ValueError("pbrt-v3 blackbody takes (temperature, scale) pairs")
    return a.reshape(-1, 2)


@converter("spectrum.pbrt3_blackbody_to_planck", inverse="spectrum.planck_to_pbrt3_blackbody")
def pbrt3_blackbody_to_planck(values: Any) -> dict | Approx:
    """pbrt-v3 "blackbody [T s]" (Planck normalised to 1 at Wien's peak, times s) to canonical {"blackbody": T, "scale": s / B_nm(lambda_max, T)} (pbrt.md 1.2, pbrt-v3 src/core/spectrum.cpp BlackbodyNormalized)."""
    p = _pairs(values)
    t, _ = _temperature(p[:, 0])
    scale = p[:, 1] / _peak(t)
    if not np.all(np.isfinite(scale)):
        raise ValueError("blackbody scale overflows at this temperature")
    res = {"blackbody": float(t[0]), "scale": float(scale[0])}
    if len(p) > 1:
        return Approx(res, "only the first (temperature, scale) pair is kept, as pbrt-v3 lights and materials read one spectrum")
    return res


def _canonical_pair(v: Any) -> tuple[float, float]:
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


@converter("spectrum.planck_to_pbrt3_blackbody", inverse="spectrum.pbrt3_blackbody_to_planck")
def planck_to_pbrt3_blackbody(value: Any) -> list[float]:
    """Canonical {"blackbody": T, "scale": s} to pbrt-v3 "blackbody [T s*B_nm(lambda_max, T)]" (pbrt-v3 src/core/spectrum.cpp BlackbodyNormalized)."""
    T, s = _canonical_pair(value)
    t, _ = _temperature(T)
    sv = s * float(_peak(t))
    if not np.isfinite(sv):
        raise ValueError("blackbody scale overflows at this temperature")
    return [float(T), sv]


# Named conductors, (eta, k) reduced to linear sRGB. Data: tunabrain/tungsten
# src/core/bsdfs/ComplexIorData.hpp (RGB reductions of the Mitsuba spectral files
# mitsuba-renderer/mitsuba data/ior/<name>.{eta,k}.spd, CIE without white
# weighting, the convention of Mitsuba RGB variants for conductors, mitsuba.md 10).
# Cross-checked: reducing those .spd files with color.spectrum_to_rgb(illuminant=True)
# agrees within 1.5%. Tiny negative k values in the source (MgO, TiO2) are set to 0.
# Keys are the element names used in canonical {"named": "metal-<X>-eta"}.
_CONDUCTORS: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] = {
    "Ag": ((0.1552646489, 0.1167232965, 0.1383806959), (4.8283433224, 3.1222459278, 2.1469504455)),
    "Al": ((1.6574599595, 0.8803689579, 0.5212287346), (9.2238691996, 6.2695232477, 4.8370012281)),
    "Au": ((0.1431189557, 0.3749570432, 1.4424785571), (3.9831604247, 2.3857207478, 1.6032152899)),
    "Be": ((4.1850592788, 3.1850604423, 2.7840913457), (3.8354398268, 3.0101260162, 2.8690088743)),
    "Cr": ((4.3696828663, 2.9167024892, 1.6547005413), (5.2064337956, 4.2313645277, 3.7549467933)),
    "Cu": ((0.2004376970, 0.9240334304, 1.1022119527), (3.9129485033, 2.4528477015, 2.1421879552)),
    "Hg": ((2.3989314904, 1.4400254917, 0.9095512090), (6.3276269444, 4.3719414152, 3.4217899270)),
    "Ir": ((3.0864098394, 2.0821938440, 1.6178866805), (5.5921510077, 4.0671757150, 3.2672611269)),
    "K": ((0.0640493070, 0.0464100621, 0.0381842017), (2.1042155920, 1.3489364357, 0.9132113889)),
    "Li": ((0.2657871942, 0.1956102432, 0.2209198538), (3.5401743407, 2.3111306542, 1.6685930000)),
    "MgO": ((2.0895885542, 1.6507224525, 1.5948759692), (0.0, 0.0, 0.0)),
    "Mo": ((4.4837010280, 3.5254578255, 2.7760769438), (4.1111307988, 3.4208716252, 3.1506031404)),
    "Na": ((0.0602665320, 0.0561412435, 0.0619909494), (3.1792906496, 2.1124800781, 1.5790940266)),
    "Nb": ((3.4201353595, 2.7901921379, 2.3955856658), (3.4413817900, 2.7376437930, 2.5799132708)),
    "Ni": ((2.3672753521, 1.6633583302, 1.4670554172), (4.4988329911, 3.0501643957, 2.3454274399)),
    "Rh": ((2.5857954933, 1.8601866068, 1.5544279524), (6.7822927110, 4.7029501026, 3.9760892461)),
    "Ta": ((2.0625846607, 2.3930915569, 2.6280684948), (2.4080467973, 1.7413705864, 1.9470377016)),
    "TiN": ((1.6484691607, 1.1504482522, 1.3797795097), (3.3684596226, 1.9434888540, 1.1020123347)),
    "TiO2": ((3.4566203131, 2.8017076558, 2.9051485020), (0.0001026662, 0.0, 0.0006356902)),
    "V": ((4.2775126218, 3.5131538236, 2.7611257461), (3.4911844504, 2.8893580874, 3.1116965117)),
    "W": ((4.3707029924, 3.3002972445, 2.9982666528), (3.5006778591, 2.6048652781, 2.2731930614)),
}
# Mitsuba `material` preset holding each conductor (mitsuba.md 5.2); Na, Ni, V exist only as *_palik.
MITSUBA_MATERIAL = {name: name for name in _CONDUCTORS}
MITSUBA_MATERIAL.update({"Na": "Na_palik", "Ni": "Ni_palik", "V": "V_palik"})
CONDUCTOR_NAMES = tuple(sorted(_CONDUCTORS))


def conductor_key(name: str) -> str:
    """Element key of a conductor name: "Cu", "metal-Cu-eta", "metal-Cu-k", "Cu_palik" (case-insensitive)."""
    if not isinstance(name, str):
        raise ValueError(f"conductor name must be a string, got {name!r}")
    s = name.strip()
    low = s.lower()
    if low.startswith("metal-"):
        s = s[6:]
        low = low[6:]
        for suffix in ("-eta", "-k"):
            if low.endswith(suffix):
                s = s[: -len(suffix)]
                low = low[: -len(suffix)]
                break
    if low.endswith("_palik"):
        s, low = s[:-6], low[:-6]
    for key in _CONDUCTORS:
        if key.lower() == low:
            return key
    raise ValueError(f"unknown conductor {name!r} (known: {', '.join(CONDUCTOR_NAMES)})")


@converter("spectrum.conductor_rgb")
def conductor_rgb(name: str) -> Approx:
    """Named conductor ("Cu", "metal-Cu-eta") to (eta_rgb, k_rgb), Mitsuba data/ior spectra reduced to RGB (tunabrain/tungsten ComplexIorData.hpp)."""
    key = conductor_key(name)
    eta, k = _CONDUCTORS[key]
    return Approx((np.array(eta), np.array(k)), f"conductor {key} spectrum reduced to RGB")
