"""Index of refraction: Mitsuba's named IORs and Fresnel reflectance at normal incidence."""
from __future__ import annotations

from typing import Any

import numpy as np

from .. import Approx, converter
from .numbers import Number, as_array, out, wrap


# Mitsuba 0.6 src/bsdfs/ior.h and Mitsuba 3 include/mitsuba/render/ior.h;
# the lookup lowercases the name.
NAMED_IOR: dict[str, float] = {
    "vacuum": 1.0,
    "helium": 1.000036,
    "hydrogen": 1.000132,
    "air": 1.000277,
    "carbon dioxide": 1.00045,
    "water": 1.3330,
    "acetone": 1.36,
    "ethanol": 1.361,
    "carbon tetrachloride": 1.461,
    "glycerol": 1.4729,
    "benzene": 1.501,
    "silicone oil": 1.52045,
    "bromine": 1.661,
    "water ice": 1.31,
    "fused quartz": 1.458,
    "pyrex": 1.470,
    "acrylic glass": 1.49,
    "polypropylene": 1.49,
    "bk7": 1.5046,
    "sodium chloride": 1.544,
    "amber": 1.55,
    "pet": 1.5750,
    "diamond": 2.419,
}


@converter
def named(name: Any) -> float | Approx:
    """Mitsuba IOR name (case-insensitive, e.g. "bk7" 1.5046, "diamond" 2.419) or a number to a float IOR (Mitsuba 3 include/mitsuba/render/ior.h).

    Domain: the names of NAMED_IOR and positive finite numbers (as numbers or strings): exact. An IOR <= 0
    is taken as 1 (no interface; pbrt-v4 does the same with a zero eta, materials.h DielectricMaterial),
    reported; an unknown name or a list raises ValueError."""
    if isinstance(name, str):
        key = " ".join(name.strip().lower().split())
        if key in NAMED_IOR:
            return NAMED_IOR[key]
        try:
            value = float(key)
        except ValueError:
            raise ValueError(f"unknown IOR name {name!r}") from None
    else:
        a, scalar = as_array(name, "IOR")
        if not scalar:
            raise ValueError(f"IOR must be a name or one number, got {name!r}")
        value = float(a)
    if not np.isfinite(value):
        raise ValueError(f"IOR must be a finite number, got {name!r}")
    if value <= 0:
        return Approx(1.0, f"IOR {name!r} <= 0 has no meaning; taken as 1 (no interface)")
    return value


@converter(inverse="common.ior.f0_to_eta")
def fresnel_f0(eta: Number) -> Number | Approx:
    """Normal-incidence Fresnel reflectance of a dielectric, F0 = ((eta-1)/(eta+1))^2 (eta 1 gives 0; Schlick 1994).

    Domain: eta > 0 (1 and 1 + 1e-9 included: F0 0 and 2.5e-19): exact; round trip with f0_to_eta 1e-9
    relative for eta >= 1 (eta < 1 comes back as 1/eta, the same F0). eta <= 0 is taken as 1 (F0 0, as
    pbrt-v4 treats a zero eta), reported."""
    a, scalar = as_array(eta, "IOR")
    bad = a <= 0
    a = np.where(bad, 1.0, a)
    return wrap(out(((a - 1.0) / (a + 1.0)) ** 2, scalar), bool(np.any(bad)),
                f"IOR {eta!r} <= 0 has no meaning; taken as 1 (no interface, F0 0)")


_F0_MAX = 1.0 - 1e-12


@converter(inverse=fresnel_f0)
def f0_to_eta(f0: Number) -> Number | Approx:
    """Normal-incidence reflectance to the IOR >= 1 that gives it, eta = (1+sqrt(F0))/(1-sqrt(F0)) (inverse of F0 = ((eta-1)/(eta+1))^2).

    Domain: F0 in [0, 1 - 1e-12] (eta up to 4e12); outside, clamped into it and reported."""
    a, scalar = as_array(f0, "F0")
    clamped = bool(np.any((a < 0) | (a > _F0_MAX)))
    a = np.clip(a, 0.0, _F0_MAX)
    s = np.sqrt(a)
    return wrap(out((1.0 + s) / (1.0 - s), scalar), clamped, "F0 outside [0, 1) clamped")
