"""Canonical-to-canonical fallbacks: how an element whose type a target lacks
becomes the nearest type it has. Rule tables name them in `fallbacks`, with the
reason, and the report records each use as approximated.

Each takes (element, scene) and returns the replacement element; it may add
helper elements (inner materials) to the scene. A fallback that needs a new file (a mesh as PLY or OBJ) asks
for it with a generated.MeshFile request in the file's value; it writes none (transpiler/generated.py).
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .. import meshes
from ..generated import MeshFile
from . import Approx, converter, plastic_fit


def _spec_scale(v, s: float):
    """A constant spectrum times a number (textures and files are kept unscaled)."""
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return v * s
    if isinstance(v, dict) and "rgb" in v:
        return {"rgb": [c * s for c in v["rgb"]]}
    return v


def _f0(int_ior: float, ext_ior: float) -> float:
    eta = float(int_ior) / float(ext_ior) if ext_ior else float(int_ior)
    return ((eta - 1.0) / (eta + 1.0)) ** 2


def _number(v, default: float) -> float:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else default


def _mean_alpha(p: dict, default: float = 0.1):
    """One isotropic alpha for u/v alphas: their geometric mean; a shared texture is kept."""
    au, av = p.get("alpha_u", default), p.get("alpha_v", default)
    if isinstance(au, dict) or isinstance(av, dict):
        return au if au == av else (au if isinstance(au, dict) else av)
    return math.sqrt(float(au) * float(av))


def _plastic(e: dict, diffuse, specular, alpha, int_ior: float = 1.5, ext_ior: float = 1.0,
             distribution: str = "ggx") -> dict:
    """Turn e into a canonical layered plastic."""
    e["type"] = "plastic"
    e["params"] = {"diffuse_reflectance": diffuse, "specular_reflectance": _clamp1(specular),
                   "int_ior": int_ior, "ext_ior": ext_ior, "alpha": alpha, "distribution": distribution,
                   "nonlinear": False}
    return e


def _channels(v) -> np.ndarray | None:
    """A constant reflectance as an array (a number gives one channel); None for textures and spectra."""
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return np.array([float(v)])
    if isinstance(v, dict) and "rgb" in v and len(v) == 1:
        return np.asarray(v["rgb"], dtype=float)
    return None


def _constant(a: np.ndarray, like) -> Any:
    """Channels back as the kind of value `like` was (a number stays a number)."""
    vals = [float(x) for x in a]
    if isinstance(like, dict) or len(vals) > 1:
        return {"rgb": vals if len(vals) > 1 else vals * 3}
    return vals[0]


def _scaled_texture(v: dict, factor: np.ndarray, scene: dict, eid: str | None, slot: str) -> dict:
    """A canonical `scale` texture holding texture reference v times factor; returns its reference."""
    textures = scene.setdefault("textures", {})
    base = f"_{eid or 'material'}.{slot}"
    tid, n = base, 1
    while tid in textures:
        n += 1
        tid = f"{base}{n}"
    s = float(factor[0]) if np.ptp(factor) < 1e-12 else {"rgb": [float(x) for x in np.broadcast_to(factor, 3)]}
    textures[tid] = {"class": "texture", "type": "scale", "id": tid, "params": {"value": v, "scale": s}}
    return {"texture": tid}


def _fit_scale(v, factor: np.ndarray, scene: dict, eid: str | None, slot: str, lo: float = 0.0,
               hi: float = 1.0) -> tuple[Any, str]:
    """v x factor (per channel) clamped to [lo, hi]: a constant is scaled, a texture wrapped in `scale`
    (its texels are not clamped here: the targets clamp Kd/Ks at 1), another value kept. Returns (value, note)."""
    c = _channels(v)
    if c is not None:
        out = c * factor
        clipped = np.clip(out, lo, hi)
        note = f"; clamped from {np.round(out, 4).tolist()}" if np.any(np.abs(clipped - out) > 1e-12) else ""
        return _constant(clipped, v), note
    if isinstance(v, dict) and "texture" in v:
        if np.allclose(factor, 1.0, atol=1e-12):
            return v, ""
        return _scaled_texture(v, factor, scene, eid, slot), f"; the {slot} texture wrapped in a scale texture"
    return v, f"; the {slot} value (not a constant or texture) kept unfitted"


def _plastic_eta(p: dict) -> float:
    return _number(p.get("int_ior"), 1.49) / (_number(p.get("ext_ior"), 1.000277) or 1.0)


def _plastic_to_fresnelblend(e: dict, scene: dict, model: str) -> tuple[dict, str]:
    """Layered plastic -> a FresnelBlend-family substrate of the `model` (plastic_fit.lobe_factor):
    Ks = F0(eta) x specular (Bitterli's mapping), alpha kept, and Kd chosen so that the diffuse lobe's
    cosine-weighted hemispherical-hemispherical albedo equals the plastic's:
        Kd = A_plastic(rho, eta, alpha, distribution, nonlinear) / (c (1 - Ks)),  clamped to [0, 1],
    A_plastic = rho Tbar^2 / (eta^2 (1 - F_int [x rho if nonlinear])) and c = 23/28 (pbrt-v3 FresnelBlend) or
    1 - Q = 0.99632 (LuxCore glossy2 / Lux glossy) (converters/plastic_fit.py). Only the mean matches: against
    the plastic's directional albedo, glossy2's is 5% lower at normal incidence and 20% higher at 75 degrees,
    FresnelBlend's 12% higher and 26% lower; the specular part is not fitted (docs/canonical.md 6.4)."""
    p = e["params"]
    eta = _plastic_eta(p)
    f0 = _f0(eta, 1.0)
    alpha = p.get("alpha", 0.0)
    dist = p.get("distribution") or "beckmann"
    nonlinear = bool(p.get("nonlinear", False))
    notes = []
    if isinstance(alpha, (int, float)) and not isinstance(alpha, bool):
        a = float(alpha)
    else:
        a = 0.0
        notes.append("a textured alpha: Kd fitted for a smooth coat")
    spec = p.get("specular_reflectance", 1.0)
    ks, ks_note = _fit_scale(spec, np.array([f0]), scene, e.get("id"), "ks")
    ks_c = _channels(ks)
    if ks_c is None:
        ks_c = np.array([f0])
        notes.append(f"Ks not constant: Kd fitted for Ks = F0 = {f0:.4f}")
    rho = p.get("diffuse_reflectance", 0.5)
    c = plastic_fit.lobe_factor(model)
    rho_c = _channels(rho)
    one_minus_ks = np.maximum(1.0 - ks_c, 1e-12)
    if rho_c is not None:
        factor = plastic_fit.plastic_albedo(rho_c, eta, a, dist, nonlinear) / (c * one_minus_ks)
        factor = np.where(rho_c > 0.0, factor / np.where(rho_c > 0.0, rho_c, 1.0), 0.0)
    else:
        at = 0.5 if nonlinear else 1.0
        factor = plastic_fit.plastic_albedo(at, eta, a, dist, nonlinear) / (at * c * one_minus_ks)
        if nonlinear:
            notes.append("nonlinear plastic over a texture: Kd scaled by the factor at rho 0.5")
    kd, kd_note = _fit_scale(rho, np.atleast_1d(factor), scene, e.get("id"), "kd")
    e["type"] = "substrate"
    e["params"] = {"diffuse_reflectance": kd, "specular_reflectance": ks,
                   "alpha_u": p.get("alpha_u", alpha), "alpha_v": p.get("alpha_v", alpha)}  # u/v of an anisotropic coat
    formula = "FresnelBlend 23/28" if model == "fresnelblend" else "Schlick coat 1-Q"
    f = np.atleast_1d(factor)
    shown = f"{f[0]:.4f}" if np.ptp(f) < 1e-12 else str(np.round(f, 4).tolist())
    detail = (f"Kd = A_plastic(rho, eta {eta:.4g}, alpha, nonlinear)/(c (1-Ks)), c = {c:.5f} ({formula}): "
              f"diffuse albedo matched, Kd = rho x {shown}{kd_note}{ks_note}")
    return e, "; ".join([detail] + notes)


def _fresnelblend_to_plastic(e: dict, scene: dict, model: str) -> tuple[dict, str]:
    """The inverse of _plastic_to_fresnelblend for a plastic of IOR 1.5, GGX, linear: specular = Ks / F0(1.5),
    rho = plastic_rho(c (1 - Ks) Kd, 1.5, alpha), alpha = the mean alpha."""
    p = e["params"]
    f0 = _f0(1.5, 1.0)
    alpha = _mean_alpha(p)
    a = float(alpha) if isinstance(alpha, (int, float)) and not isinstance(alpha, bool) else 0.0
    ks = p.get("specular_reflectance", 0.5)
    ks_c = _channels(ks)
    c = plastic_fit.lobe_factor(model)
    one_minus_ks = 1.0 - (np.clip(ks_c, 0.0, 1.0) if ks_c is not None else f0)
    factor = c * one_minus_ks * plastic_fit.plastic_rho(1.0, 1.5, a, "ggx", False)
    kd, note = _fit_scale(p.get("diffuse_reflectance", 0.5), np.atleast_1d(factor), scene, e.get("id"), "kd")
    if ks_c is None:
        spec, snote = ks, "; a Ks texture kept unscaled as the specular reflectance, Kd fitted for Ks = F0(1.5)"
    else:
        spec, snote = _fit_scale(ks, np.array([1.0 / f0]), scene, e.get("id"), "ks")
    out = _plastic(e, kd, spec, alpha)
    return out, f"rho = plastic_rho(c (1-Ks) Kd, 1.5, alpha), c = {c:.5f}: diffuse albedo matched{note}{snote}"


def schlick_to_fresnelblend() -> float:
    """K = (1 - Q) / (23/28): a Schlick-coat (glossy2) Kd is a canonical FresnelBlend Kd of K times it with the
    same diffuse albedo for the same Ks (docs/canonical.md 6.4)."""
    return plastic_fit.lobe_factor("schlick") / plastic_fit.lobe_factor("fresnelblend")


def _scale_kd(kd: Any, factor: float, what: str) -> Any:
    """A constant Kd times `factor`, clamped to [0, 1] (reported); a texture kept, reported (a converter makes
    no textures)."""
    c = _channels(kd)
    if c is None:
        if isinstance(kd, dict) and "texture" in kd:
            return Approx(kd, f"a textured Kd is kept as it is: {what} (x {factor:.5f}) is not applied to it")
        return kd
    out = c * factor
    clipped = np.clip(out, 0.0, None)
    if np.any(clipped != out):
        return Approx(_constant(clipped, kd), f"{what}: negative Kd clamped to 0")
    return _constant(clipped, kd)


@converter("value.schlick_kd", inverse="value.kd_to_schlick")
def schlick_kd(kd: Any, *_: Any) -> Any:
    """LuxCore glossy2 / Lux glossy Kd -> the canonical substrate's FresnelBlend Kd with the same diffuse albedo:
    x K = (1 - Q)/(23/28) = 1.21290 (glossy2's diffuse Kd/pi (1 - Schlick(Ks, wi.h)), albedo (1 - Q) Kd (1 - Ks);
    FresnelBlend's 23/28 Kd (1 - Ks): slg/materials/glossy2.cpp, pbrt-v3 src/core/reflection.cpp).

    Domain: a number or RGB >= 0: exact (the albedo; the angular shape of the lobe differs, which the rule's
    approximate entry says); negative parts clamped to 0, reported; a texture kept, reported; spectra pass.
    Round trip with kd_to_schlick 1e-12 relative."""
    return _scale_kd(kd, schlick_to_fresnelblend(), "glossy2's diffuse albedo is 1.21290 x FresnelBlend's")


@converter("value.kd_to_schlick", inverse="value.schlick_kd")
def kd_to_schlick(kd: Any, *_: Any) -> Any:
    """The canonical substrate's FresnelBlend Kd -> a glossy2 / Lux glossy Kd with the same diffuse albedo:
    x 1/K = 0.82447, clamped to 1 (reported).

    Domain: a number or RGB: exact inside [0, K]; above, clamped to 1 (glossy2 refuses nothing but a Kd above 1
    reflects more than it receives), reported; a texture kept, reported. Round trip with schlick_kd 1e-12."""
    out = _scale_kd(kd, 1.0 / schlick_to_fresnelblend(), "glossy2's diffuse albedo is 1.21290 x FresnelBlend's")
    value, reason = (out.value, out.reason) if isinstance(out, Approx) else (out, "")
    c = _channels(value)
    if c is not None and np.any(c > 1.0 + 1e-12):
        return Approx(_constant(np.minimum(c, 1.0), value), "; ".join(
            r for r in (reason, f"Kd {np.round(c, 4).tolist()} clamped to 1") if r))
    return out


@converter("fallback.plastic_to_substrate")
def plastic_to_substrate(e: dict, scene: dict) -> tuple[dict, str]:
    """Layered plastic -> pbrt-v3 substrate (FresnelBlend): Ks = F0(eta) x specular, alpha kept,
    Kd = A_plastic / ((23/28)(1 - Ks)) so that the diffuse albedo matches (`_plastic_to_fresnelblend`).

    Domain: a canonical layered plastic (diffuse_reflectance, specular_reflectance, int_ior/ext_ior, alpha,
    distribution, nonlinear; constants or textures): becomes substrate (Kd, Ks, alpha_u = alpha_v = alpha), Kd and Ks
    clamped to [0, 1] (stated in the detail), textures wrapped in scale textures; the specular lobe's shape is not
    fitted; other parameters dropped."""
    return _plastic_to_fresnelblend(e, scene, "fresnelblend")


@converter("fallback.plastic_to_glossy2")
def plastic_to_glossy2(e: dict, scene: dict) -> tuple[dict, str]:
    """Layered plastic -> LuxCore glossy2 / Lux glossy (Kd/pi (1 - Schlick(Ks, wi.h)) diffuse): Ks = F0(eta) x
    specular, alpha kept, Kd = A_plastic / ((1 - Q)(1 - Ks)) (`_plastic_to_fresnelblend`).

    Domain: a canonical layered plastic, as fallback.plastic_to_substrate with the Schlick coat's c = 1 - Q: becomes
    substrate (Kd, Ks, alpha_u/v), Kd and Ks clamped to [0, 1] in glossy2's terms; other parameters dropped.
    The canonical substrate's Kd is FresnelBlend's, so the fitted glossy2 Kd is stored x K (`schlick_kd`) and
    the glossy2 rule writes it back x 1/K."""
    out, why = _plastic_to_fresnelblend(e, scene, "schlick")
    kd = out["params"]["diffuse_reflectance"]
    if isinstance(kd, dict) and "texture" in kd:
        tex = scene.get("textures", {}).get(kd["texture"], {})
        if tex.get("type") == "scale" and isinstance(tex.get("params", {}).get("scale"), (int, float, dict)):
            sc = tex["params"]["scale"]
            k = schlick_to_fresnelblend()
            tex["params"]["scale"] = sc * k if isinstance(sc, (int, float)) else {"rgb": [x * k for x in sc["rgb"]]}
    else:
        out["params"]["diffuse_reflectance"] = schlick_kd(kd)
    return out, why


@converter("fallback.substrate_to_plastic")
def substrate_to_plastic(e: dict, scene: dict) -> tuple[dict, str]:
    """A substrate -> layered plastic with IOR 1.5, the mean alpha and the diffuse albedo kept: the inverse of
    plastic_to_substrate (a LuxCore or Lux glossy is read into the canonical FresnelBlend Kd, `schlick_kd`).

    Domain: a canonical substrate (diffuse_reflectance, specular_reflectance, alpha_u/alpha_v, constants or textures):
    becomes plastic of IOR 1.5, GGX, linear, the geometric-mean alpha (anisotropy lost), Kd and the specular factor
    clamped to [0, 1]; other parameters dropped."""
    return _fresnelblend_to_plastic(e, scene, "fresnelblend")


def _clamp1(v):
    if isinstance(v, (int, float)):
        return min(float(v), 1.0)
    if isinstance(v, dict) and "rgb" in v:
        return {"rgb": [min(c, 1.0) for c in v["rgb"]]}
    return v


@converter("fallback.plastic_additive_to_plastic")
def plastic_additive_to_plastic(e: dict, scene: dict) -> dict:
    """pbrt-v3 plastic (Lambert + microfacet lobe, Fresnel 1.5) -> layered plastic, IOR 1.5.

    Domain: a pbrt-v3 plastic_additive (diffuse_reflectance, specular_reflectance, alpha): becomes layered plastic
    with IOR 1.5/1, GGX, linear, the specular factor clamped to <= 1; other parameters dropped."""
    p = e["params"]
    return _plastic(e, p.get("diffuse_reflectance", 0.25), p.get("specular_reflectance", 0.25), p.get("alpha", 0.0))


@converter("fallback.plastic_to_plastic_additive")
def plastic_to_plastic_additive(e: dict, scene: dict) -> dict:
    """Layered plastic -> pbrt-v3 plastic: same reflectances and alpha, no layer coupling.

    Domain: a layered plastic: keeps diffuse_reflectance, specular_reflectance and alpha as pbrt-v3's additive
    plastic; IOR, distribution, nonlinear and the layer coupling are dropped."""
    p = e["params"]
    e["type"] = "plastic_additive"
    e["params"] = {"diffuse_reflectance": p.get("diffuse_reflectance", 0.5),
                   "specular_reflectance": p.get("specular_reflectance", 1.0), "alpha": p.get("alpha", 0.0)}
    return e


@converter("fallback.thin_to_dielectric")
def thin_to_dielectric(e: dict, scene: dict) -> dict:
    """Thin dielectric sheet -> solid dielectric with the same IOR (refraction now bends rays).

    Domain: a thin dielectric: becomes dielectric with every parameter kept and alpha_u/alpha_v 0, distribution ggx
    added when absent (a solid sheet now refracts)."""
    e["type"] = "dielectric"
    e["params"].setdefault("alpha_u", 0.0)
    e["params"].setdefault("alpha_v", 0.0)
    e["params"].setdefault("distribution", "ggx")
    return e


@converter("fallback.coating_to_base")
def coating_to_base(e: dict, scene: dict) -> dict:
    """A dielectric coating over a base: a diffuse base becomes plastic; any other base is kept uncoated.

    Domain: a coating (bsdf ref, int_ior, ext_ior, alpha, distribution, specular_reflectance): over a diffuse base a
    plastic of that reflectance and coat; over any other base the base itself under the coating's id; a missing base
    gives gray diffuse 0.5. sigma_a and thickness are dropped."""
    p = e["params"]
    base = scene["materials"].get((p.get("bsdf") or {}).get("ref", ""))
    if base is not None and base["type"] == "diffuse":
        return _plastic(e, base["params"].get("reflectance", 0.5), p.get("specular_reflectance", 1.0),
                        p.get("alpha", 0.0), _number(p.get("int_ior"), 1.5046), _number(p.get("ext_ior"), 1.000277),
                        p.get("distribution", "beckmann"))
    return base_in_place(e, base)


def base_in_place(e: dict, base: dict | None) -> dict:
    """A wrapper's base material under the wrapper's id (grey diffuse when the base is missing): for the
    wrappers a target cannot express (a coating, an opacity mask, a normal map)."""
    if base is None:
        return {"class": "material", "type": "diffuse", "params": {"reflectance": 0.5}, "id": e.get("id"),
                "loc": e.get("loc")}
    out = dict(base)
    out["id"] = e.get("id")
    return out


@converter("fallback.phong_to_plastic")
def phong_to_plastic(e: dict, scene: dict) -> dict:
    """Mitsuba 0.6 phong -> rough plastic with alpha = sqrt(2/(n+2)) (Mitsuba 0.6 src/bsdfs/microfacet.h; Mitsuba 3 has no phong).

    Domain: a Mitsuba 0.6 phong (exponent n, default 30; diffuse/specular_reflectance): plastic with alpha =
    sqrt(2/(n+2)), Beckmann, IOR 1.5; the specular factor clamped to <= 1; other parameters dropped."""
    p = e["params"]
    n = _number(p.get("exponent"), 30.0)
    return _plastic(e, p.get("diffuse_reflectance", 0.5), p.get("specular_reflectance", 0.2),
                    math.sqrt(2.0 / (n + 2.0)), distribution="beckmann")


@converter("fallback.ward_to_plastic")
def ward_to_plastic(e: dict, scene: dict) -> dict:
    """Mitsuba 0.6 ward -> rough plastic with the geometric-mean alpha (anisotropy lost).

    Domain: a Mitsuba 0.6 ward (alpha_u, alpha_v, diffuse/specular_reflectance): plastic with the geometric-mean alpha
    (anisotropy lost), Beckmann, IOR 1.5; other parameters (variant) dropped."""
    p = e["params"]
    return _plastic(e, p.get("diffuse_reflectance", 0.5), p.get("specular_reflectance", 0.2), _mean_alpha(p),
                    distribution="beckmann")


@converter("fallback.difftrans_to_translucent")
def difftrans_to_translucent(e: dict, scene: dict) -> dict:
    """Diffuse transmitter -> pbrt translucent with Kd = transmittance, reflect 0, transmit 1, Ks 0.

    Domain: a diffuse transmitter (transmittance, default 0.5): translucent with Kd = transmittance, Ks 0, reflect 0,
    transmit 1; other parameters dropped."""
    e["type"] = "translucent"
    e["params"] = {"diffuse": e["params"].get("transmittance", 0.5), "specular": 0.0, "reflect": 0.0,
                   "transmit": 1.0, "alpha": 0.0}
    return e


@converter("fallback.translucent_to_difftrans")
def translucent_to_difftrans(e: dict, scene: dict) -> dict:
    """pbrt translucent -> diffuse transmitter of transmit x Kd (its reflection lobes are lost).

    Domain: a pbrt translucent (diffuse, transmit; a textured transmit counts as 0.5): difftrans with transmittance
    transmit x Kd; reflect, specular and roughness dropped."""
    p = e["params"]
    t = p.get("transmit", 0.5)
    t = float(t) if isinstance(t, (int, float)) else 0.5
    e["type"] = "difftrans"
    e["params"] = {"transmittance": _spec_scale(p.get("diffuse", 0.25), t)}
    return e


@converter("fallback.uber_to_plastic")
def uber_to_plastic(e: dict, scene: dict) -> dict:
    """pbrt uber -> layered plastic with Kd, Ks, eta and the mean alpha (Kr, Kt and opacity lost).

    Domain: a pbrt uber (diffuse/specular_reflectance, alpha_u/v, eta): plastic with the mean alpha and IOR eta; Kr,
    Kt, opacity and anisotropy dropped."""
    p = e["params"]
    return _plastic(e, p.get("diffuse_reflectance", 0.25), p.get("specular_reflectance", 0.25), _mean_alpha(p),
                    int_ior=_number(p.get("eta"), 1.5))


@converter("fallback.mixture_to_blend")
def mixture_to_blend(e: dict, scene: dict) -> dict:
    """N-way mixture (weights w_i) -> nested two-way blends: blend_k mixes the first k with weight w_k / sum(w_1..k).

    Domain: a mixture with bsdf_* refs and as many weights: nested two-way blends with the same weights (exact);
    weights summing below 1 keep the absorbed rest as _absorbed; a count mismatch or no refs gives gray diffuse 0.5."""
    p = e["params"]
    refs = [p[k] for k in sorted(p) if k.startswith("bsdf_")]
    weights = [float(w) for w in p.get("weights", [])]
    if len(weights) != len(refs) or not refs:
        return {"class": "material", "type": "diffuse", "params": {"reflectance": 0.5}, "id": e.get("id")}
    total = sum(weights)
    current, acc = refs[0], weights[0]
    for k in range(1, len(refs)):
        acc_new = acc + weights[k]
        w = weights[k] / acc_new if acc_new > 0 else 0.0
        bid = f"_{e.get('id', 'mixture')}.blend{k}"
        node = {"class": "material", "type": "blend", "id": bid,
                "params": {"weight": w, "bsdf_a": current, "bsdf_b": refs[k]}}
        if k < len(refs) - 1:
            scene["materials"][bid] = node
            current = {"ref": bid}
        acc = acc_new
    node["id"] = e.get("id")
    if total < 1.0 - 1e-9:
        node["params"]["_absorbed"] = 1.0 - total
    return node


@converter("fallback.rectangle_to_mesh")
def rectangle_to_mesh(e: dict, scene: dict) -> dict:
    """Mitsuba rectangle -> the same two triangles as an inline mesh (exact).

    Domain: a Mitsuba rectangle: the same two triangles, exact; every other parameter (to_world, flip_normals,
    emitters) kept."""
    e["type"] = "trianglemesh"
    e["params"].update(meshes.rectangle())
    return e


@converter("fallback.cube_to_mesh")
def cube_to_mesh(e: dict, scene: dict) -> dict:
    """Mitsuba cube -> its 12 triangles with per-face normals and uv (exact).

    Domain: a Mitsuba cube: its 12 triangles with normals and uv, exact; every other parameter kept."""
    e["type"] = "trianglemesh"
    e["params"].update(meshes.cube())
    return e


@converter("fallback.loopsubdiv_to_mesh")
def loopsubdiv_to_mesh(e: dict, scene: dict) -> dict:
    """Loop subdivision surface -> its control mesh (subdivision is not applied).

    Domain: a loop subdivision surface (positions, indices): its control mesh as a trianglemesh, `levels` dropped
    (subdivision not applied, the smooth limit surface lost)."""
    e["type"] = "trianglemesh"
    e["params"].pop("levels", None)
    return e


def _inline_mesh(p: dict):
    from ..meshio import Mesh

    pos = np.asarray(p["positions"], dtype=np.float64).reshape(-1, 3)
    idx = p.get("indices")
    idx = np.arange(3).reshape(1, 3) if idx is None and len(pos) == 3 else np.asarray(idx).reshape(-1, 3)

    def opt(name: str, k: int):
        a = p.get(name)
        return None if a is None or np.size(a) != len(pos) * k else np.asarray(a, dtype=np.float64).reshape(-1, k)

    return Mesh(pos, idx.astype(np.int64), opt("normals", 3), opt("uvs", 2))


_FILE_KEYS = ("positions", "indices", "normals", "uvs", "tangents", "face_indices")


def _to_ply(e: dict, mesh, origin_now: str, origin: str) -> tuple:
    """Point e at a generated PLY of `mesh` (a generated.MeshFile request), with uvs in the `origin` convention;
    non-finite normals are recomputed (meshes.repair_normals; said in the detail), so no NaN reaches the target."""
    if origin != origin_now:
        mesh = meshes.flip_v(mesh)
    repaired = ""
    if mesh.normals is not None and not np.isfinite(mesh.normals).all():
        from dataclasses import replace

        fixed, count, fallback = meshes.repair_normals(mesh.positions, mesh.indices, mesh.normals)
        mesh = replace(mesh, normals=fixed)
        repaired = (f"; {count} non-finite vertex normals recomputed from the faces around them"
                    + (f" ({fallback} touched by no face: (1, 0, 0))" if fallback else ""))
    stem = e.get("id") or Path(str(e["params"].get("filename", {}).get("file", "mesh"))).stem
    params = {k: v for k, v in e["params"].items() if k not in _FILE_KEYS}
    params["filename"] = {"file": MeshFile(mesh, stem)}  # written by the exporter (generated.fulfil)
    params["uv_origin"] = origin
    e["type"] = "plymesh"
    e["params"] = params
    if repaired:  # no longer exact: the fallback is reported approximated (exporter: a third element)
        return e, f"{mesh.n_triangles} triangles{repaired}", False
    return e, f"{mesh.n_triangles} triangles"


def _read(e: dict):
    from ..errors import MissingAsset

    f = e["params"]["filename"]["file"]
    if not Path(f).is_file():
        raise MissingAsset(f"referenced mesh file not found: {f}")
    from ..meshio import obj, ply, serialized, wo3
    try:
        if e["type"] == "wo3mesh":
            return wo3.read_wo3(f)
        if e["type"] == "objmesh":
            return meshes.merge(obj.read_obj(f))
        if e["type"] == "serialized":
            return serialized.read_serialized(f, int(e["params"].get("shape_index", 0)))
        return ply.read_ply(f)
    except ValueError as exc:  # a malformed mesh file, or one beyond --max-input-size: located at its shape
        from ..engine.exporter import _loc
        from ..errors import ConversionError

        raise ConversionError(str(exc), _loc(e)) from None


def _inline_to_ply(origin: str) -> Callable[[dict, dict], tuple]:
    """The fallback that writes an inline triangle mesh as a binary PLY with uvs at the image `origin`."""
    def inline(e: dict, scene: dict) -> tuple:
        # Canonical inline uvs use the bottom-left image origin.
        return _to_ply(e, _inline_mesh(e["params"]), "bottom", origin)

    inline.__name__ = inline.__qualname__ = f"mesh_to_ply_{origin}"
    inline.__doc__ = (f"Inline triangle mesh -> a binary PLY next to the scene, uvs with v = 0 at the image {origin} "
                      "(exact).\n\nDomain: a trianglemesh (positions, indices; normals and uvs kept when one per "
                      "vertex, else dropped): a plymesh, exact; other parameters kept.")
    return inline


def _file_to_ply(origin: str) -> Callable[[dict, dict], tuple]:
    """The fallback that rewrites a mesh file as a binary PLY with uvs at the image `origin`."""
    def from_file(e: dict, scene: dict) -> tuple:
        return _to_ply(e, _read(e), e["params"].get("uv_origin", "bottom"), origin)

    from_file.__name__ = from_file.__qualname__ = f"file_to_ply_{origin}"
    from_file.__doc__ = (f"A mesh file (OBJ, serialized, PLY) -> a binary PLY, uvs with v = 0 at the image {origin} "
                         "(exact).\n\nDomain: objmesh, serialized (shape_index) or plymesh elements whose file "
                         "exists: a plymesh, exact; other parameters kept; a missing file raises MissingAsset.")
    return from_file


mesh_to_ply_bottom = converter("fallback.mesh_to_ply_bottom")(_inline_to_ply("bottom"))

mesh_to_ply_top = converter("fallback.mesh_to_ply_top")(_inline_to_ply("top"))

file_to_ply_bottom = converter("fallback.file_to_ply_bottom")(_file_to_ply("bottom"))

file_to_ply_top = converter("fallback.file_to_ply_top")(_file_to_ply("top"))


def _to_obj(e: dict, mesh) -> tuple:
    """Point e at a generated OBJ of `mesh` (a generated.MeshFile request; uvs with v = 0 at the image bottom, as
    OBJ keeps them)."""
    params = {k: v for k, v in e["params"].items() if k not in _FILE_KEYS}
    params["filename"] = {"file": MeshFile(mesh, e.get("id") or "mesh", "obj")}
    params["uv_origin"] = "bottom"
    e["type"] = "objmesh"
    e["params"] = params
    return e, f"{mesh.n_triangles} triangles"


@converter("fallback.mesh_to_obj")
def mesh_to_obj(e: dict, scene: dict) -> tuple:
    """Inline triangle mesh -> an OBJ file next to the scene (exact), for a renderer that reads OBJ meshes only.

    Domain: a trianglemesh (positions, indices; normals and uvs kept when one per vertex): an objmesh, exact;
    other parameters kept."""
    return _to_obj(e, _inline_mesh(e["params"]))


@converter("fallback.file_to_obj")
def file_to_obj(e: dict, scene: dict) -> tuple:
    """A mesh file (PLY, serialized) -> an OBJ file (exact; uvs moved to v = 0 at the image bottom).

    Domain: plymesh or serialized elements whose file exists: an objmesh, exact; other parameters kept; a
    missing file raises MissingAsset."""
    mesh = _read(e)
    if e["params"].get("uv_origin", "bottom") != "bottom":
        mesh = meshes.flip_v(mesh)
    return _to_obj(e, mesh)


@converter("fallback.sky_to_constant")
def sky_to_constant(e: dict, scene: dict) -> dict:
    """A physical sky -> a constant environment of its scale (the sky's gradient and colour are lost).

    Domain: a sky light (scale a number, else 1): a constant environment of radiance scale; every other parameter
    (turbidity, sun position, albedo) dropped."""
    s = e["params"].get("scale", 1.0)
    return {"class": "light", "type": "constant", "params": {"radiance": float(s) if isinstance(s, (int, float)) else 1.0},
            "loc": e.get("loc")}


@converter("fallback.sun_to_directional")
def sun_to_directional(e: dict, scene: dict) -> dict:
    """A sun -> a directional light along its direction (the sun's spectrum and disk are lost).

    Domain: a sun light (sun_direction, default +y, zero-length read as +y; scale a number, else 1): directional light
    along -sun_direction with irradiance scale; turbidity, radius and spectrum dropped."""
    d = e["params"].get("sun_direction")
    d = np.asarray(d if d is not None else [0.0, 1.0, 0.0], dtype=np.float64)
    n = float(np.linalg.norm(d))
    d = d / n if n > 0 and np.isfinite(n) else np.array([0.0, 1.0, 0.0])  # a zero direction: the default, +y
    s = e["params"].get("scale", 1.0)
    return {"class": "light", "type": "directional",
            "params": {"direction": (-d).tolist(), "irradiance": float(s) if isinstance(s, (int, float)) else 1.0},
            "loc": e.get("loc")}


SAMPLER_KEEP = ("sample_count",)
INTEGRATOR_KEEP = ("max_bounces", "rr_depth", "hide_emitters")


def _retype(name: str, new_type: str, keep: tuple[str, ...]) -> Callable[[dict, dict], dict]:
    """The fallback `name` that turns an element into `new_type`, keeping the parameters `keep`."""
    def fn(e: dict, scene: dict) -> dict:
        e["type"] = new_type
        e["params"] = {k: v for k, v in e["params"].items() if k in keep}
        return e
    fn.__name__ = fn.__qualname__ = name
    fn.__doc__ = (f"An element of a type the target lacks -> `{new_type}`, keeping {', '.join(keep)}.\n\n"
                  f"Domain: any {'sampler' if keep == SAMPLER_KEEP else 'integrator'} element: becomes {new_type} "
                  f"with {', '.join(keep)} kept as they are; every other parameter is dropped.")
    return fn


sampler_to_halton = converter("fallback.sampler_to_halton")(_retype("sampler_to_halton", "halton", SAMPLER_KEEP))

sampler_to_lowdiscrepancy = converter("fallback.sampler_to_lowdiscrepancy")(_retype("sampler_to_lowdiscrepancy", "lowdiscrepancy", SAMPLER_KEEP))

sampler_to_independent = converter("fallback.sampler_to_independent")(_retype("sampler_to_independent", "independent", SAMPLER_KEEP))

integrator_to_path = converter("fallback.integrator_to_path")(_retype("integrator_to_path", "path", INTEGRATOR_KEEP))

integrator_to_volpath = converter("fallback.integrator_to_volpath")(_retype("integrator_to_volpath", "volpath", INTEGRATOR_KEEP))

integrator_to_direct = converter("fallback.integrator_to_direct")(_retype("integrator_to_direct", "direct", ("hide_emitters",)))

integrator_to_mlt = converter("fallback.integrator_to_mlt")(_retype("integrator_to_mlt", "mlt", ("max_bounces",)))

integrator_to_sppm = converter("fallback.integrator_to_sppm")(_retype("integrator_to_sppm", "sppm", ("max_bounces",)))

integrator_to_bdpt = converter("fallback.integrator_to_bdpt")(_retype("integrator_to_bdpt", "bdpt", ("max_bounces", "rr_depth")))


@converter("fallback.mask_to_uber")
def mask_to_uber(e: dict, scene: dict) -> dict:
    """An opacity mask: over a (two-sided) diffuse base it becomes pbrt's uber with Kd and opacity
    (the mapping Bitterli's pbrt exports use); over any other base the base is kept and opacity lost.

    Domain: a mask (bsdf ref, opacity): over a diffuse (or twosided diffuse) base a pbrt uber of its Kd and the
    opacity (twosided kept); over another base that base, opacity dropped; no base: gray diffuse 0.5."""
    p = e["params"]
    ref = (p.get("bsdf") or {}).get("ref")
    base, sided = scene["materials"].get(ref), False
    if base is not None and base["type"] == "twosided":
        sided = True
        base = scene["materials"].get((base["params"].get("bsdf") or {}).get("ref", ""))
    if base is None:
        return {"class": "material", "type": "diffuse", "params": {"reflectance": 0.5}, "id": e.get("id")}
    if base["type"] != "diffuse":
        out = dict(base)
        out["id"] = e.get("id")
        return out
    uber_id = f"_{e.get('id') or 'mask'}.uber"
    scene["materials"][uber_id] = {
        "class": "material", "type": "uber", "id": uber_id, "loc": e.get("loc"),
        "params": {"diffuse_reflectance": base["params"].get("reflectance", 0.5), "specular_reflectance": 0.0,
                   "mirror_reflectance": 0.0, "transmittance": 0.0, "alpha_u": 0.0, "alpha_v": 0.0,
                   "eta": 1.5, "opacity": p.get("opacity", 0.5)}}
    if sided:
        return {"class": "material", "type": "twosided", "id": e.get("id"), "loc": e.get("loc"),
                "params": {"bsdf": {"ref": uber_id}}}
    return dict(scene["materials"][uber_id], id=e.get("id"))


_ANALYTIC = ("radius", "z_min", "z_max", "phi_max", "inner_radius", "height", "p1", "p2")


@converter("fallback.tessellate")
def tessellate_shape(e: dict, scene: dict):
    """An analytic shape the target lacks -> a triangle mesh (resolution from --tessellation, default 64 segments
    around a full circle), with the maximum distance from the exact surface stated in the report.

    Domain: an analytic shape of tessellate.SHAPES (sphere, cylinder, disk, cone, paraboloid, hyperboloid, rectangle,
    cube; parameters radius, z_min, z_max, phi_max, inner_radius, height, p1, p2): a trianglemesh, the max deviation
    reported; other parameters (material, to_world, emitters) kept. Another type raises ValueError."""
    from ..tessellate import tessellate

    resolution = (scene.get("options") or {}).get("tessellation")
    mesh, deviation = tessellate(e["type"], e["params"], resolution=resolution)
    size = max(float(np.abs(mesh.positions).max()), 1e-30)
    params = {k: v for k, v in e["params"].items() if k not in _ANALYTIC}
    params.update(positions=mesh.positions, indices=mesh.indices, normals=mesh.normals, uvs=mesh.uvs)
    e["type"] = "trianglemesh"
    e["params"] = params
    return e, (f"{mesh.n_triangles} triangles, max deviation {deviation:.3g} "
               f"({deviation / size:.2%} of its size), {resolution or 64} segments per circle")


@converter("fallback.blend_null_operand")
def blend_null_operand(e: dict, scene: dict) -> tuple[dict, str]:
    """A blend with a null (interface) operand -> what pbrt's mix can hold: pbrt-v4 refuses an "interface" element
    (src/pbrt/materials.cpp MixMaterial::Create) and pbrt-v3 crashes on one (its "none" material is a null pointer,
    src/core/api.cpp MakeMaterial, that src/materials/mixmat.cpp MixMaterial::ComputeScatteringFunctions calls). Two
    nulls are a null; one null becomes a smooth dielectric of eta 1 (no reflection, full transmission, the ray goes
    on unbent: pbrt-v4 bxdfs.h DielectricBxDF, pbrt-v3 FresnelSpecular), which the integrators count as a specular
    bounce toward maxdepth.

    Domain: a blend whose bsdf_a or bsdf_b names a null material: the null, or the blend with the dielectric helper
    `_<id>.passthrough` added to the scene's materials."""
    p = e["params"]
    mats = scene["materials"]

    def is_null(v: Any) -> bool:
        return isinstance(v, dict) and mats.get(v.get("ref", ""), {}).get("type") == "null"

    nulls = [k for k in ("bsdf_a", "bsdf_b") if is_null(p.get(k))]
    if len(nulls) == 2:
        out = {"class": "material", "type": "null", "params": {}, "id": e.get("id")}
        if e.get("loc"):
            out["loc"] = e["loc"]
        w = p.get("weight", 0.5)
        shown = f"{w:g}" if isinstance(w, (int, float)) else ("a texture" if isinstance(w, dict) and "texture" in w
                                                              else "a colour")
        return out, f"a mix of two interfaces is an interface (weight {shown} dropped)"
    helper_id = f"_{str(e.get('id') or 'mix').lstrip('_')}.passthrough"
    mats[helper_id] = {"class": "material", "type": "dielectric", "id": helper_id,
                       "params": {"int_ior": 1.0, "ext_ior": 1.0, "alpha_u": 0.0, "alpha_v": 0.0}}
    if e.get("loc"):
        mats[helper_id]["loc"] = e["loc"]
    out = dict(e, params=dict(p))
    for k in nulls:
        out["params"][k] = {"ref": helper_id}
    return out, ("the interface operand became a smooth dielectric of eta 1 (light passes unbent; it counts as a "
                 "specular bounce toward maxdepth)")
