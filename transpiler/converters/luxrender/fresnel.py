"""LuxRender 1.x `fresnel` textures (metal2's Fresnel term) as a canonical conductor's (eta, k), and back:
the format side of common/fresnel.py, which holds the texture forms, presets and files."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...native import Node, Param
from .. import Approx, converter
from ..common.fresnel import (NEG_ETA_REASON, color_nk, dielectric_nk, eta_clamped, is_number, nk_file, node_value,
    preset_nk, rgb_nk, texture_type)


_PRESET_NAMES = {"Al": "aluminium", "Ag": "silver", "Au": "gold", "Cu": "copper"}


def normal_reflectance(eta: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Conductor Fresnel at normal incidence: ((n - 1)^2 + k^2) / ((n + 1)^2 + k^2)."""
    return ((eta - 1) ** 2 + k ** 2) / ((eta + 1) ** 2 + k ** 2)


def _is_constant(fresnel: Any) -> bool:
    return isinstance(fresnel, Node) and fresnel.type == "constant"


@converter(inverse="luxrender.fresnel.nk_to_lux")
def lux_nk(fresnel: Any) -> Any:
    """Lux 1.x metal2 `fresnel` (a fresnel texture's definition or a number, default 5) -> (eta, k).

    Domain: a number or a constant fresnel texture (dielectric IOR value, k = 0; a negative one clamped to 0,
    reported), fresnelcolor (Kr as for LuxCore, clamped to [0, 0.999]), preset (aluminium, silver, gold, copper
    exact as named spectra; amorphous carbon as RGB; unknown names aluminium, as Lux does; reported),
    sopra/luxpop/fresnelname files (sampled spectra; missing: aluminium, reported); other types aluminium, reported.
    A non-node value or a malformed colour raises ValueError. Round trip with nk_to_lux: the normal reflectance to
    1e-6 (F0 below 0.999)."""
    if is_number(fresnel) or _is_constant(fresnel):
        if is_number(fresnel):
            v = float(fresnel)
        else:
            p = node_value(fresnel, "value")
            v = float(np.asarray(p.value, dtype=np.float64).reshape(-1)[0]) if p is not None else 1.0
        eta, neg = eta_clamped(v)
        return Approx(dielectric_nk(eta), NEG_ETA_REASON) if neg else dielectric_nk(eta)
    t = texture_type(fresnel)
    if t == "fresnelcolor":
        return color_nk(node_value(fresnel, "Kr"))
    if t == "preset":
        p = node_value(fresnel, "name", "filename")
        return preset_nk(p.value if p is not None else "", True)
    if t in ("sopra", "luxpop", "fresnelname"):
        p = node_value(fresnel, "filename", "name") if t != "fresnelname" else node_value(fresnel, "filename", "name")
        return nk_file(fresnel, p.value if p is not None else "", t, True)
    return Approx(({"named": "metal-Al-eta"}, {"named": "metal-Al-k"}),
                  f"the Lux {t} fresnel texture is not converted; aluminium instead")


def _preset_of(eta: Any, k: Any) -> str | None:
    if isinstance(eta, dict) and isinstance(k, dict) and "named" in eta and "named" in k:
        se, sk = str(eta["named"]), str(k["named"])
        for sym, name in _PRESET_NAMES.items():
            if se == f"metal-{sym}-eta" and sk == f"metal-{sym}-k":
                return name
    return None


def _kr_for_f0(f0: float) -> float:
    """The reflection colour R whose Lux approximation (approx_nk) has normal reflectance f0: with s = sqrt R
    that reflectance is 2 s^2 / (1 + s + s^2 - s^3), increasing in s on [0, sqrt 0.999]; solved by bisection."""
    lo, hi = 0.0, math.sqrt(0.999)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if 2 * mid * mid / (1 + mid + mid * mid - mid ** 3) < f0:
            lo = mid
        else:
            hi = mid
    return (0.5 * (lo + hi)) ** 2


@converter(inverse=lux_nk)
def nk_to_lux(eta: Any, k: Any = None, textures: Any = None, *_: Any) -> Any:
    """Canonical (eta, k) -> a Lux 1.x fresnel texture for metal2: `preset` for the named spectra of Lux's
    presets, else `fresnelcolor` with the Kr whose approximate n, k have the conductor's normal-incidence
    reflectance (the angular falloff is Lux's, not the conductor's).

    Domain: finite eta and k as numbers, rgb, named or sampled spectra: the named Al/Ag/Au/Cu pair as Lux's preset
    (its own SOPRA table, reported); k = 0 with one eta > 0 as an exact constant fresnel; else fresnelcolor whose Kr
    gives the conductor's normal reflectance F0 back through Lux's approximation (to 1e-12 for F0 <= 0.999; above,
    Kr saturates at Lux's clamp 0.999), always reported. A negative eta is clamped to 0 (reported); a textured eta
    or k is the mean colour of its texture given the scene's `textures` (reported); without them, or non-finite,
    it raises ValueError."""
    preset = _preset_of(eta, k)
    if preset is not None:
        return Approx(Node("texture", "preset", {"name": Param("string", preset)}),
                      f"named {eta['named']}/{k['named']} written as Lux's {preset} preset (its own SOPRA table)")
    n, kk, nwhy, kwhy = rgb_nk(eta, k, "Lux fresnel texture", textures if isinstance(textures, dict) else None)
    if np.all(kk == 0) and np.ptp(n) < 1e-12 and n[0] > 0 and not nwhy:
        # k = 0 with one IOR: Lux's constant fresnel texture is that dielectric Fresnel (textures/constant.h)
        return Node("texture", "constant", {"value": Param("float", float(n[0]))}, extra={"datatype": "fresnel"})
    f0 = normal_reflectance(n, kk)
    kr = [_kr_for_f0(float(f)) for f in f0]
    node = Node("texture", "fresnelcolor", {"Kr": Param("spectrum", {"rgb": kr})})
    why = ("Lux 1.x has no constant n, k: fresnelcolor Kr = ({:.4g}, {:.4g}, {:.4g}) gives back the normal "
           "reflectance ({:.4g}, {:.4g}, {:.4g}) through Lux's n, k approximation").format(*kr, *f0)
    extra = "; ".join(w for w in (nwhy, kwhy) if w)
    return Approx(node, f"{why}; {extra}" if extra else why)
