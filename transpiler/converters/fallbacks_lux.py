"""Export fallbacks for LuxRender 1.x: canonical types (or values) Lux 1.x cannot express, turned into
ones it can (rules/luxrender.materials.yaml `fallbacks`). Each returns (element, detail) for the report."""
from __future__ import annotations

from typing import Any

import numpy as np

from . import converter
from .spectrum import conductor_rgb

# Lux 1.x metal presets (LuxRender/Lux materials/metal.cpp) and the canonical named spectra they are.
_PRESETS = {"Al": "aluminium", "Ag": "silver", "Au": "gold", "Cu": "copper"}


def _rgb(v: Any, default: float) -> np.ndarray | None:
    if v is None:
        return np.full(3, default)
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return np.full(3, float(v))
    if isinstance(v, dict) and "rgb" in v:
        return np.asarray(v["rgb"], dtype=np.float64)
    if isinstance(v, dict) and "named" in v:
        try:
            eta, k = conductor_rgb(v["named"]).value
        except ValueError:
            return None
        return np.asarray(eta if str(v["named"]).endswith("-eta") else k, dtype=np.float64)
    return None


def normal_reflectance(eta: Any, k: Any) -> np.ndarray | None:
    """R0 = ((n - 1)^2 + k^2) / ((n + 1)^2 + k^2) per RGB channel (conductor Fresnel at normal incidence)."""
    n, kk = _rgb(eta, 0.0), _rgb(k, 1.0)
    if n is None or kk is None:
        return None
    return ((n - 1) ** 2 + kk ** 2) / ((n + 1) ** 2 + kk ** 2)


@converter("lux_fallback.conductor_to_preset")
def conductor_to_preset(e: dict, scene: dict) -> tuple[dict, str]:
    """A conductor whose eta/k are not a Lux preset -> the Lux metal preset (aluminium, silver, gold, copper)
    whose normal-incidence reflectance is closest (RGB distance); roughness kept.

    Domain: a conductor (eta, k as numbers, rgb or named conductor spectra; alpha_u, alpha_v, specular_reflectance):
    the Lux preset (aluminium, silver, gold, copper) of nearest normal-incidence reflectance, alphas kept; a textured
    eta or k counts as the mean colour of its texture (lux_textures.texture_mean, stated); sampled spectra give
    aluminium; the specular factor and other parameters dropped."""
    from .lux_textures import texture_mean

    p = e["params"]
    eta, k, notes = p.get("eta"), p.get("k"), []
    for name, v in (("eta", eta), ("k", k)):
        if isinstance(v, dict) and "texture" in v:
            mean, what = texture_mean(v, scene.get("textures", {}))
            notes.append(f"{name} is the texture {v['texture']!r}, taken as {what}")
            eta, k = ({"rgb": mean}, k) if name == "eta" else (eta, {"rgb": mean})
    target = normal_reflectance(eta, k)
    if target is None:
        best, why = "Al", "eta/k are spectra Lux metal cannot take; aluminium"
    else:
        dist = {}
        for sym in _PRESETS:
            r = normal_reflectance({"named": f"metal-{sym}-eta"}, {"named": f"metal-{sym}-k"})
            dist[sym] = float(np.linalg.norm(r - target))
        best = min(dist, key=dist.get)
        why = f"nearest preset {_PRESETS[best]} (normal reflectance off by {dist[best]:.3f})"
    if notes:
        why = "; ".join(notes + [why])
    spec = p.get("specular_reflectance", 1.0)
    e["params"] = {"eta": {"named": f"metal-{best}-eta"}, "k": {"named": f"metal-{best}-k"},
                   "alpha_u": p.get("alpha_u", 0.0), "alpha_v": p.get("alpha_v", p.get("alpha_u", 0.0)),
                   "distribution": "ggx", "ext_ior": 1.0}
    if spec not in (1, 1.0):
        why += "; the specular reflectance factor is lost"
    return e, why


@converter("lux_fallback.mask_to_base")
def mask_to_base(e: dict, scene: dict) -> tuple[dict, str]:
    """A mask (opacity) wrapper -> the material it wraps (Lux 1.x would need null + mix; the cut-out is lost).

    Domain: a mask wrapper (bsdf ref, opacity): the wrapped material under the mask's id, opacity dropped; a missing
    base gives gray diffuse 0.5."""
    ref = e["params"].get("bsdf")
    inner = scene["materials"].get(ref["ref"]) if isinstance(ref, dict) and "ref" in ref else None
    if inner is None:
        return to_diffuse(e, scene)
    out = dict(inner, id=e.get("id"), loc=e.get("loc") or inner.get("loc"))
    return out, "opacity dropped"


@converter("lux_fallback.to_diffuse")
def to_diffuse(e: dict, scene: dict) -> tuple[dict, str]:
    """Any material Lux 1.x cannot express -> a gray diffuse (0.5).

    Domain: any material element: gray diffuse 0.5; every parameter dropped."""
    e["type"] = "diffuse"
    e["params"] = {"reflectance": 0.5}
    return e, "gray diffuse 0.5"


@converter("lux_fallback.unwrap_bsdf")
def unwrap_bsdf(e: dict, scene: dict) -> tuple[dict, str]:
    """A wrapper (normal map) -> the material it wraps; the wrapper's own data is lost.

    Domain: a wrapper (normal map, bump; bsdf ref): the wrapped material under the wrapper's id, the wrapper's own
    parameters dropped; a missing base gives gray diffuse 0.5."""
    return mask_to_base(e, scene)[0], "the normal map is lost"
