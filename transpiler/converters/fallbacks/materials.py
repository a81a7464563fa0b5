"""Material fallbacks: plastic, substrate, uber, phong, ward, translucent, coating, mask, mixture, layered,
hair, subsurface and measured materials and pbrt-v4's coated ones, turned into the nearest material a target has
(Mitsuba, pbrt-v3, pbrt-v4, LuxRender 1.x, LuxCore).

For pbrt-v4 export, unlike pbrt-v4's own `--upgrade` (src/pbrt/parser.cpp upgradeMaterial), the canonical values
already carry pbrt-v3's defaults made explicit and its roughness as an alpha, so Kd 0.25 and alpha(0.1) = 0.462
survive."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from .. import converter, unwrap
from ..common import plastic_fit
from ..common.ior import f0_to_eta
from ..common.light import scaled
from ..common.medium import coefficient_rgb, gray_or_rgb
from ..common.numbers import number_or
from ..common.plastic_fit import channels, constant_like, schlick_kd, schlick_to_fresnelblend
from ..common.spectrum import conductor_rgb
from ..common.texture import texture_mean


# -- Lux 1.x layered --------------------------------------------------------------------------
def _number(v: Any) -> float | None:
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return float(v)
    if isinstance(v, dict) and "rgb" in v and max(v["rgb"]) - min(v["rgb"]) < 1e-12:
        return float(v["rgb"][0])
    return None


@converter
def layered_to_blend(e: dict, scene: dict) -> tuple[dict, str]:
    """Lux 1.x layered (bsdf_0 in front ... bsdf_3 at the back, each seen through its opacity; materials/
    layeredmaterial.cpp) -> nested blends, front to back: L_i = blend(L_{i+1}, bsdf_i, weight opacity_i), the last
    layer a mask of its opacity. Each layer thus gets opacity_i x prod_{j<i} (1 - opacity_j) and the rest passes
    through; light a layer transmits to the one behind it and the scattering between layers are not followed.

    Domain: element fallback for a Lux 1.x layered material: bsdf_0..bsdf_3 material references with opacity_i
    (numbers, grey colours or textures; default 1) -> nested blends front to back, the last layer a mask of its
    opacity; a layer of opacity <= 0 is left out, layers behind an opaque one are dropped, no visible layer gives a
    null material, all stated in the note; inter-layer scattering is not followed."""
    p = e["params"]
    layers = [(p[f"bsdf_{i}"], p.get(f"opacity_{i}", 1.0)) for i in range(4) if isinstance(p.get(f"bsdf_{i}"), dict)]
    notes = []
    kept = []
    for i, (ref, op) in enumerate(layers):
        n = _number(op)
        if n is not None and n <= 0:
            notes.append(f"layer {i + 1} has opacity 0 and is left out")
            continue
        kept.append((ref, op, n))
        if n is not None and n >= 1:
            if i + 1 < len(layers):
                notes.append(f"layers behind layer {i + 1} (opacity 1) are hidden")
            break
    base = (e.get("id") or "layered").lstrip("_")
    if not kept:
        return {"class": "material", "type": "null", "id": e.get("id"), "loc": e.get("loc"), "params": {}}, \
            "no visible layer: a null material"
    made: list[dict] = []  # innermost first; the last one made is the outermost
    ref, op, n = kept[-1]
    current = ref
    if n is None or n < 1:
        made.append({"class": "material", "type": "mask", "id": f"_{base}.layer{len(kept)}", "loc": e.get("loc"),
                     "params": {"opacity": op, "bsdf": ref}})
        current = {"ref": made[-1]["id"]}
    for k in range(len(kept) - 2, -1, -1):
        ref_k, op_k, _ = kept[k]
        made.append({"class": "material", "type": "blend", "id": f"_{base}.layer{k + 1}", "loc": e.get("loc"),
                     "params": {"bsdf_a": current, "bsdf_b": ref_k, "weight": op_k}})
        current = {"ref": made[-1]["id"]}
    for m in made[:-1]:
        scene["materials"][m["id"]] = m
    if made:
        node = dict(made[-1], id=e.get("id"), loc=e.get("loc"))
    else:  # one opaque layer: that material itself
        inner = scene["materials"].get(ref.get("ref", ""))
        node = dict(inner, id=e.get("id"), loc=e.get("loc") or inner.get("loc")) if inner is not None else \
            {"class": "material", "type": "null", "id": e.get("id"), "loc": e.get("loc"), "params": {}}
    numbers = [k[2] for k in kept]
    if all(x is not None for x in numbers):
        w, rest = [], 1.0
        for x in numbers:
            w.append(rest * x)
            rest *= 1.0 - x
        notes.insert(0, "layer weights " + ", ".join(f"{x:.4g}" for x in w) + f", {rest:.4g} passes through")
    return node, "; ".join(notes)


# -- LuxCore wrappers -------------------------------------------------------------------------
@converter
def wrapper_to_base(e: dict, scene: dict) -> dict:
    """A wrapper LuxCore does not express (an opacity mask, a normal map) -> its base material, unwrapped.

    Domain: element fallback: a wrapper material LuxCore does not express (opacity mask, normal map) whose bsdf
    references a material of the scene: that base material in its place; the wrapper's own parameters are
    dropped."""
    return base_in_place(e, scene["materials"].get((e["params"].get("bsdf") or {}).get("ref", "")))


# -- plastic, substrate, phong, ward, uber, translucent, coating, mixture, mask ----------------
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
    c = channels(v)
    if c is not None:
        out = c * factor
        clipped = np.clip(out, lo, hi)
        note = f"; clamped from {np.round(out, 4).tolist()}" if np.any(np.abs(clipped - out) > 1e-12) else ""
        return constant_like(clipped, v), note
    if isinstance(v, dict) and "texture" in v:
        if np.allclose(factor, 1.0, atol=1e-12):
            return v, ""
        return _scaled_texture(v, factor, scene, eid, slot), f"; the {slot} texture wrapped in a scale texture"
    return v, f"; the {slot} value (not a constant or texture) kept unfitted"


def _plastic_eta(p: dict) -> float:
    return number_or(p.get("int_ior"), 1.49) / (number_or(p.get("ext_ior"), 1.000277) or 1.0)


def _plastic_to_fresnelblend(e: dict, scene: dict, model: str) -> tuple[dict, str]:
    """Layered plastic -> a FresnelBlend-family substrate of the `model` (plastic_fit.lobe_factor):
    Ks = F0(eta) x specular (Bitterli's mapping), alpha kept, and Kd chosen so that the diffuse lobe's
    cosine-weighted hemispherical-hemispherical albedo equals the plastic's:
        Kd = A_plastic(rho, eta, alpha, distribution, nonlinear) / (c (1 - Ks)),  clamped to [0, 1],
    A_plastic = rho Tbar^2 / (eta^2 (1 - F_int [x rho if nonlinear])) and c = 23/28 (pbrt-v3 FresnelBlend) or
    1 - Q = 0.99632 (LuxCore glossy2 / Lux glossy) (converters/common/plastic_fit.py). Only the mean matches: against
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
    ks_c = channels(ks)
    if ks_c is None:
        ks_c = np.array([f0])
        notes.append(f"Ks not constant: Kd fitted for Ks = F0 = {f0:.4f}")
    rho = p.get("diffuse_reflectance", 0.5)
    rho_c = channels(rho)
    one_minus_ks = np.maximum(1.0 - ks_c, 1e-12)
    tau = 0.0
    if model == "schlick":
        # glossy2's coat absorption as the coat's grazing falloff, as much as a Kd <= 1 allows (plastic_fit.py)
        top = 1.0 if rho_c is None else float(np.max(np.clip(rho_c, 0.0, 1.0)))
        need = float(np.max(plastic_fit.plastic_albedo(top, eta, a, dist, nonlinear) / one_minus_ks))
        tau = min(plastic_fit.plastic_tau(eta, a, dist), plastic_fit.max_tau(need))
    c = plastic_fit.lobe_factor(model, tau)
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
    if model == "schlick":
        e["params"]["coat_absorption"] = tau
    formula = "FresnelBlend 23/28" if model == "fresnelblend" else f"Schlick coat P(tau), coat absorption tau {tau:.4f}"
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
    ks_c = channels(ks)
    c = plastic_fit.lobe_factor(model)
    one_minus_ks = 1.0 - (np.clip(ks_c, 0.0, 1.0) if ks_c is not None else f0)
    factor = c * one_minus_ks * plastic_fit.plastic_rho(1.0, 1.5, a, "ggx", False)
    kd, note = _fit_scale(p.get("diffuse_reflectance", 0.5), np.atleast_1d(factor), scene, e.get("id"), "kd")
    if ks_c is None:
        spec, snote = ks, "; a Ks texture kept unscaled as the specular reflectance, Kd fitted for Ks = F0(1.5)"
    else:
        spec, snote = _fit_scale(ks, np.array([1.0 / f0]), scene, e.get("id"), "ks")
    absorbed = _coat_absorption_note(p)
    out = _plastic(e, kd, spec, alpha)
    return out, f"rho = plastic_rho(c (1-Ks) Kd, 1.5, alpha), c = {c:.5f}: diffuse albedo matched{note}{snote}{absorbed}"


def _coat_absorption_note(p: dict) -> str:
    """What a target without glossy2's coat absorption says of a substrate that has one (its albedo is in Kd)."""
    tau = channels(p.get("coat_absorption"))
    if tau is None and "coat_absorption" in p:
        return "; a coat absorption that is not a constant is not reproduced"
    if tau is None or not np.any(tau > 0.0):
        return ""
    return (f"; the coat absorption exp(-{_fmt(p['coat_absorption'])} (1/mu_i + 1/mu_o)) is not reproduced "
            f"(its albedo is in Kd)")


@converter
def plastic_to_substrate(e: dict, scene: dict) -> tuple[dict, str]:
    """Layered plastic -> pbrt-v3 substrate (FresnelBlend): Ks = F0(eta) x specular, alpha kept,
    Kd = A_plastic / ((23/28)(1 - Ks)) so that the diffuse albedo matches (`_plastic_to_fresnelblend`).

    Domain: a canonical layered plastic (diffuse_reflectance, specular_reflectance, int_ior/ext_ior, alpha,
    distribution, nonlinear; constants or textures): becomes substrate (Kd, Ks, alpha_u = alpha_v = alpha), Kd and Ks
    clamped to [0, 1] (stated in the detail), textures wrapped in scale textures; the specular lobe's shape is not
    fitted; other parameters dropped."""
    return _plastic_to_fresnelblend(e, scene, "fresnelblend")


@converter
def plastic_to_glossy2(e: dict, scene: dict) -> tuple[dict, str]:
    """Layered plastic -> LuxCore glossy2 / Lux glossy (Kd/pi (1 - Schlick(Ks, wi.h)) exp(-tau (1/mu_i + 1/mu_o))
    diffuse): Ks = F0(eta) x specular, alpha kept, the coat absorption tau fitted to the coat's grazing falloff
    T(mu) (`plastic_fit.plastic_tau`, lowered so that Kd stays <= 1), Kd = A_plastic / (P(tau)(1 - Ks))
    (`_plastic_to_fresnelblend`).

    Domain: a canonical layered plastic, as fallbacks.materials.plastic_to_substrate with glossy2's c = P(tau):
    becomes substrate (Kd, Ks, alpha_u/v, coat_absorption tau), Kd and Ks clamped to [0, 1] in glossy2's terms;
    other parameters dropped. The canonical substrate's Kd is FresnelBlend's, so the fitted glossy2 Kd is stored
    x K(tau) (`schlick_kd`) and the glossy2 rule writes it back x 1/K(tau)."""
    out, why = _plastic_to_fresnelblend(e, scene, "schlick")
    kd, tau = out["params"]["diffuse_reflectance"], out["params"]["coat_absorption"]
    if isinstance(kd, dict) and "texture" in kd:
        tex = scene.get("textures", {}).get(kd["texture"], {})
        if tex.get("type") == "scale" and isinstance(tex.get("params", {}).get("scale"), (int, float, dict)):
            sc = tex["params"]["scale"]
            k = schlick_to_fresnelblend(tau)
            tex["params"]["scale"] = sc * k if isinstance(sc, (int, float)) else {"rgb": [x * k for x in sc["rgb"]]}
    else:
        out["params"]["diffuse_reflectance"] = unwrap(schlick_kd(kd, tau, 1.0))[0][0]
    return out, why


@converter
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


@converter
def plastic_additive_to_plastic(e: dict, scene: dict) -> dict:
    """pbrt-v3 plastic (Lambert + microfacet lobe, Fresnel 1.5) -> layered plastic, IOR 1.5.

    Domain: a pbrt-v3 plastic_additive (diffuse_reflectance, specular_reflectance, alpha): becomes layered plastic
    with IOR 1.5/1, GGX, linear, the specular factor clamped to <= 1; other parameters dropped."""
    p = e["params"]
    return _plastic(e, p.get("diffuse_reflectance", 0.25), p.get("specular_reflectance", 0.25), p.get("alpha", 0.0))


@converter
def plastic_to_plastic_additive(e: dict, scene: dict) -> dict:
    """Layered plastic -> pbrt-v3 plastic: same reflectances and alpha, no layer coupling.

    Domain: a layered plastic: keeps diffuse_reflectance, specular_reflectance and alpha as pbrt-v3's additive
    plastic; IOR, distribution, nonlinear and the layer coupling are dropped."""
    p = e["params"]
    e["type"] = "plastic_additive"
    e["params"] = {"diffuse_reflectance": p.get("diffuse_reflectance", 0.5),
                   "specular_reflectance": p.get("specular_reflectance", 1.0), "alpha": p.get("alpha", 0.0)}
    return e


@converter
def thin_to_dielectric(e: dict, scene: dict) -> dict:
    """Thin dielectric sheet -> solid dielectric with the same IOR (refraction now bends rays).

    Domain: a thin dielectric: becomes dielectric with every parameter kept and alpha_u/alpha_v 0, distribution ggx
    added when absent (a solid sheet now refracts)."""
    e["type"] = "dielectric"
    e["params"].setdefault("alpha_u", 0.0)
    e["params"].setdefault("alpha_v", 0.0)
    e["params"].setdefault("distribution", "ggx")
    return e


@converter
def coating_to_base(e: dict, scene: dict) -> dict:
    """A dielectric coating over a base: a diffuse base becomes plastic; any other base is kept uncoated.

    Domain: a coating (bsdf ref, int_ior, ext_ior, alpha, distribution, specular_reflectance): over a diffuse base a
    plastic of that reflectance and coat; over any other base the base itself under the coating's id; a missing base
    gives gray diffuse 0.5. sigma_a and thickness are dropped."""
    p = e["params"]
    base = scene["materials"].get((p.get("bsdf") or {}).get("ref", ""))
    if base is not None and base["type"] == "diffuse":
        return _plastic(e, base["params"].get("reflectance", 0.5), p.get("specular_reflectance", 1.0),
                        p.get("alpha", 0.0), number_or(p.get("int_ior"), 1.5046), number_or(p.get("ext_ior"), 1.000277),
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


@converter
def phong_to_plastic(e: dict, scene: dict) -> dict:
    """Mitsuba 0.6 phong -> rough plastic with alpha = sqrt(2/(n+2)) (Mitsuba 0.6 src/bsdfs/microfacet.h; Mitsuba 3 has no phong).

    Domain: a Mitsuba 0.6 phong (exponent n, default 30; diffuse/specular_reflectance): plastic with alpha =
    sqrt(2/(n+2)), Beckmann, IOR 1.5; the specular factor clamped to <= 1; other parameters dropped."""
    p = e["params"]
    n = number_or(p.get("exponent"), 30.0)
    return _plastic(e, p.get("diffuse_reflectance", 0.5), p.get("specular_reflectance", 0.2),
                    math.sqrt(2.0 / (n + 2.0)), distribution="beckmann")


@converter
def ward_to_plastic(e: dict, scene: dict) -> dict:
    """Mitsuba 0.6 ward -> rough plastic with the geometric-mean alpha (anisotropy lost).

    Domain: a Mitsuba 0.6 ward (alpha_u, alpha_v, diffuse/specular_reflectance): plastic with the geometric-mean alpha
    (anisotropy lost), Beckmann, IOR 1.5; other parameters (variant) dropped."""
    p = e["params"]
    return _plastic(e, p.get("diffuse_reflectance", 0.5), p.get("specular_reflectance", 0.2), _mean_alpha(p),
                    distribution="beckmann")


@converter
def difftrans_to_translucent(e: dict, scene: dict) -> dict:
    """Diffuse transmitter -> pbrt translucent with Kd = transmittance, reflect 0, transmit 1, Ks 0.

    Domain: a diffuse transmitter (transmittance, default 0.5): translucent with Kd = transmittance, Ks 0, reflect 0,
    transmit 1; other parameters dropped."""
    e["type"] = "translucent"
    e["params"] = {"diffuse": e["params"].get("transmittance", 0.5), "specular": 0.0, "reflect": 0.0,
                   "transmit": 1.0, "alpha": 0.0}
    return e


@converter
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


@converter
def uber_to_plastic(e: dict, scene: dict) -> dict:
    """pbrt uber -> layered plastic with Kd, Ks, eta and the mean alpha (Kr, Kt and opacity lost).

    Domain: a pbrt uber (diffuse/specular_reflectance, alpha_u/v, eta): plastic with the mean alpha and IOR eta; Kr,
    Kt, opacity and anisotropy dropped."""
    p = e["params"]
    return _plastic(e, p.get("diffuse_reflectance", 0.25), p.get("specular_reflectance", 0.25), _mean_alpha(p),
                    int_ior=number_or(p.get("eta"), 1.5))


@converter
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


@converter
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


@converter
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


# -- pbrt-v4: to its coated materials and diffusetransmission; its own types (measured, coated) for others --
def _num(v: Any) -> float | None:
    """The gray value of a constant (a number or an rgb with equal parts), else None."""
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return float(v)
    if isinstance(v, dict) and "rgb" in v:
        r = v["rgb"]
        if max(r) - min(r) <= 1e-12:
            return float(r[0])
    return None


def _is_zero(v: Any) -> bool:
    return _num(v) == 0.0


def _mean_alpha_or(p: dict, default: float = 0.0) -> Any:
    """One alpha for u/v alphas (their geometric mean); a texture is kept as it is."""
    au, av = p.get("alpha_u", p.get("alpha", default)), p.get("alpha_v", p.get("alpha", default))
    if isinstance(au, dict) or isinstance(av, dict):
        return au if isinstance(au, dict) else av
    return math.sqrt(max(float(au), 0.0) * max(float(av), 0.0))


def _coated_diffuse(e: dict, reflectance: Any, p: dict, eta: float = 1.5) -> dict:
    """e as a canonical layered plastic in the form pbrt-v4 coateddiffuse writes exactly (IOR eta, GGX,
    specular factor 1, internal scattering simulated: nonlinear)."""
    params = {"diffuse_reflectance": reflectance, "specular_reflectance": 1.0, "int_ior": eta, "ext_ior": 1.0,
              "distribution": "ggx", "nonlinear": True}
    au, av = p.get("alpha_u", p.get("alpha", 0.0)), p.get("alpha_v", p.get("alpha", 0.0))
    params["alpha"] = _mean_alpha_or(p)
    if au != av:
        params["alpha_u"], params["alpha_v"] = au, av
    e["type"] = "plastic"
    e["params"] = params
    return e


def _diffuse(e: dict, reflectance: Any) -> dict:
    e["type"] = "diffuse"
    e["params"] = {"reflectance": reflectance, "sigma": 0.0}
    return e


def _fmt(v: Any) -> str:
    n = _num(v)
    return f"{n:g}" if n is not None else ("a texture" if isinstance(v, dict) and "texture" in v else repr(v))


@converter
def plastic_additive_to_coateddiffuse(e: dict, scene: dict) -> tuple[dict, str]:
    """pbrt-v3 plastic (Lambert Kd + Ks-scaled microfacet lobe, Fresnel 1.5) -> layered plastic = pbrt-v4
    coateddiffuse with reflectance Kd, IOR 1.5 and the same alpha; Ks has no counterpart. Ks = 0 -> diffuse
    (as pbrt-v4 --upgrade does).

    Domain: a pbrt-v3 plastic_additive (diffuse_reflectance, specular_reflectance, alpha or alpha_u/v): Ks 0 gives
    diffuse of Kd; else plastic (coateddiffuse form: IOR 1.5, GGX, nonlinear) of Kd and the mean alpha, Ks dropped."""
    p = e["params"]
    kd, ks = p.get("diffuse_reflectance", 0.25), p.get("specular_reflectance", 0.25)
    if _is_zero(ks):
        return _diffuse(e, kd), "Ks 0: a Lambertian diffuse"
    return _coated_diffuse(e, kd, p), f"Kd {_fmt(kd)} kept, Ks {_fmt(ks)} dropped (the coat's Fresnel of IOR 1.5 sets the highlight)"


@converter
def substrate_to_coateddiffuse(e: dict, scene: dict) -> tuple[dict, str]:
    """pbrt-v3 substrate (FresnelBlend: Ks is the normal-incidence reflectance F0) -> pbrt-v4 coateddiffuse with
    the coat IOR whose F0 equals a constant Ks (eta = (1 + sqrt Ks)/(1 - sqrt Ks), kept in [1.01, 4]), u/v alpha kept.

    Domain: a substrate (diffuse/specular_reflectance, alpha_u/v): coateddiffuse of Kd with eta from a constant gray
    Ks as F0, clamped to [1.01, 4] (a textured or coloured Ks gives 1.5); alphas kept."""
    p = e["params"]
    kd, ks = p.get("diffuse_reflectance", 0.5), p.get("specular_reflectance", 0.5)
    f0 = _num(ks)
    if f0 is None:
        eta, note = 1.5, f"textured or coloured Ks {_fmt(ks)} replaced by IOR 1.5"
    else:
        eta = f0_to_eta(min(max(f0, 1e-6), 0.999)) if 0.0 < f0 < 1.0 else 1.5
        eta = float(eta.value if hasattr(eta, "value") else eta)
        clamped = min(max(eta, 1.01), 4.0)
        note = f"Ks {f0:g} as the coat's F0: IOR {clamped:.4g}" + (" (clamped)" if clamped != eta else "")
        eta = clamped
    note += _coat_absorption_note(p)
    return _coated_diffuse(e, kd, p, eta), note


@converter
def uber_to_coateddiffuse(e: dict, scene: dict) -> tuple[dict, str]:
    """pbrt-v3 uber -> pbrt-v4 coateddiffuse with Kd, eta and u/v alpha (diffuse when Ks = 0); Kr, Kt, Ks and
    opacity have no counterpart in one pbrt-v4 material.

    Domain: a pbrt-v3 uber (Kd, Ks, Kr, Kt, eta, opacity, alpha_u/v): coateddiffuse of Kd, eta (0 or non-constant read
    as 1.5) and the alphas, or diffuse when Ks = 0; Ks, Kr, Kt and opacity dropped (listed)."""
    p = e["params"]
    kd = p.get("diffuse_reflectance", 0.25)
    lost = [f"{k} {_fmt(p[name])}" for k, name in (("Ks", "specular_reflectance"), ("Kr", "mirror_reflectance"),
                                                  ("Kt", "transmittance")) if name in p and not _is_zero(p[name])]
    if "opacity" in p and _num(p["opacity"]) != 1.0:
        lost.append(f"opacity {_fmt(p['opacity'])}")
    eta = _num(p.get("eta", 1.5)) or 1.5
    if _is_zero(p.get("specular_reflectance", 0.25)):
        e = _diffuse(e, kd)
    else:
        e = _coated_diffuse(e, kd, p, eta)
    return e, ("dropped: " + ", ".join(lost)) if lost else "nothing else to drop"


def _is_one(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and float(v) == 1.0


@converter
def translucent_to_pbrt4_difftrans(e: dict, scene: dict) -> tuple[dict, str]:
    """pbrt-v3 translucent -> pbrt-v4 diffusetransmission with reflectance = reflect x Kd and
    transmittance = transmit x Kd (its Lambertian lobes exactly); the Ks microfacet lobes are lost.

    Domain: a pbrt translucent (diffuse, reflect, transmit, specular): difftrans with reflectance reflect x Kd and
    transmittance transmit x Kd (a texture factor not applied); the Ks lobes dropped."""
    p = e["params"]
    kd = p.get("diffuse", 0.25)

    def times(factor: Any) -> tuple[Any, Any]:
        if any(isinstance(v, dict) and "texture" in v for v in (kd, factor)):
            if isinstance(factor, dict) and "texture" in factor:
                return kd, "textured factor"  # a texture times a texture has no value here
            return kd, "textured Kd" if not _is_one(factor) else None
        return unwrap(scaled(kd, factor))
    refl, r1 = times(p.get("reflect", 0.5))
    trans, r2 = times(p.get("transmit", 0.5))
    e["type"] = "difftrans"
    e["params"] = {"reflectance": refl, "transmittance": trans}
    ks = p.get("specular", 0.25)
    detail = "Ks lobes dropped" if not _is_zero(ks) else "no Ks lobe to drop"
    if r1 or r2:
        detail += "; a textured reflect/transmit factor was not applied"
    return e, f"{detail} (Ks {_fmt(ks)})"


def _base(scene: dict, ref: Any) -> tuple[dict | None, bool]:
    """The material a wrapper points at, through one twosided (whether one was passed)."""
    base = scene["materials"].get((ref or {}).get("ref", "")) if isinstance(ref, dict) else None
    if base is not None and base["type"] == "twosided":
        return scene["materials"].get((base["params"].get("bsdf") or {}).get("ref", "")), True
    return base, False


@converter
def coating_to_coated(e: dict, scene: dict) -> tuple[dict, str]:
    """Mitsuba coating over a base -> pbrt-v4's layered materials: over a diffuse base a coateddiffuse (canonical
    plastic), over a conductor a coatedconductor with the coating's IOR, thickness and alpha; any other base is
    kept uncoated.

    Domain: a coating (bsdf ref, int_ior, ext_ior, alpha, sigma_a, thickness, specular_reflectance): over diffuse a
    coateddiffuse, over a conductor a coatedconductor (interface eta = int/ext, alpha); another base kept uncoated, no
    base gray diffuse 0.5; sigma_a, thickness and the specular factor dropped (listed)."""
    p = e["params"]
    base, _ = _base(scene, p.get("bsdf"))
    eta = _num(p.get("int_ior", 1.5046)) or 1.5046
    ext = _num(p.get("ext_ior", 1.0)) or 1.0
    alpha = p.get("alpha", 0.0)
    lost = []
    if not _is_zero(p.get("sigma_a", 0.0)):
        lost.append(f"coating sigma_a {_fmt(p['sigma_a'])}")
    if _num(p.get("specular_reflectance", 1.0)) != 1.0:
        lost.append(f"coating specular reflectance {_fmt(p['specular_reflectance'])}")
    if base is not None and base["type"] == "diffuse":
        out = _coated_diffuse(e, base["params"].get("reflectance", 0.5), {"alpha": alpha}, eta / ext)
        return out, "coating over diffuse: coateddiffuse" + (f"; dropped {', '.join(lost)}" if lost else "")
    if base is not None and base["type"] == "conductor":
        bp = base["params"]
        params = {"interface_eta": eta / ext, "interface_alpha_u": alpha, "interface_alpha_v": alpha,
                  "conductor_eta": bp.get("eta", {"named": "metal-Cu-eta"}), "conductor_k": bp.get("k", {"named": "metal-Cu-k"}),
                  "conductor_alpha_u": bp.get("alpha_u", 0.0), "conductor_alpha_v": bp.get("alpha_v", 0.0)}
        if "thickness" in p and _num(p["thickness"]) is not None:
            lost.append(f"thickness {_fmt(p['thickness'])} (Mitsuba's coating thickness scales sigma_a only)")
        out = {"class": "material", "type": "coatedconductor", "id": e.get("id"), "loc": e.get("loc"), "params": params}
        return out, "coating over conductor: coatedconductor" + (f"; dropped {', '.join(lost)}" if lost else "")
    if base is None:
        return _diffuse(e, 0.5), "coating without a base: gray diffuse"
    out = dict(base, id=e.get("id"))
    return out, f"coating over {base['type']} dropped"


@converter
def mask_to_base(e: dict, scene: dict) -> tuple[dict, str]:
    """An opacity mask -> its base material: pbrt-v4 materials have no opacity (a shape's `alpha` texture is the
    pbrt-v4 way; the shape rules would carry it).

    Domain: a mask (bsdf ref, opacity): the base material under the mask's id, opacity dropped; no base: gray diffuse
    0.5."""
    p = e["params"]
    ref = p.get("bsdf")
    base = scene["materials"].get(ref.get("ref", "")) if isinstance(ref, dict) else None
    if base is None:
        return _diffuse(e, 0.5), "mask without a base: gray diffuse"
    return dict(base, id=e.get("id")), f"opacity {_fmt(p.get('opacity', 0.5))} dropped"


@converter
def coatedconductor_to_conductor(e: dict, scene: dict) -> tuple[dict, str]:
    """pbrt-v4 coatedconductor -> its conductor alone (for targets without a coated conductor; the clear coat is lost).

    Domain: a coatedconductor (conductor_eta/k or reflectance, conductor_alpha_u/v): a conductor of those
    (reflectance: eta 0, k 1 scaled by it), GGX; the interface, thickness, albedo and g dropped."""
    p = e["params"]
    e["type"] = "conductor"
    e["params"] = {"eta": p.get("conductor_eta", {"named": "metal-Cu-eta"}), "k": p.get("conductor_k", {"named": "metal-Cu-k"}),
                   "alpha_u": p.get("conductor_alpha_u", 0.0), "alpha_v": p.get("conductor_alpha_v", 0.0),
                   "distribution": "ggx", "specular_reflectance": 1.0}
    if "reflectance" in p:
        e["params"]["eta"], e["params"]["k"] = 0.0, 1.0
        e["params"]["specular_reflectance"] = p["reflectance"]
    return e, f"interface (IOR {_fmt(p.get('interface_eta', 1.5))}) dropped"


@converter
def measured_to_diffuse(e: dict, scene: dict) -> tuple[dict, str]:
    """A measured (RGL .bsdf) material -> gray diffuse, for targets that cannot read the file.

    Domain: a measured material (filename): gray diffuse 0.5; every parameter dropped."""
    f = e["params"].get("filename")
    return _diffuse(e, 0.5), f"measured BSDF {f.get('file') if isinstance(f, dict) else f} not readable by the target"


@converter
def coatedconductor_to_coating(e: dict, scene: dict) -> tuple[dict, str]:
    """pbrt-v4 coatedconductor -> a canonical coating (Mitsuba's dielectric coating) over its conductor, for targets
    that have a coating wrapper but no coated conductor; the layer's thickness, albedo and g are not carried over.

    Domain: a coatedconductor: a coating (interface_eta, the interface alphas, their mean if anisotropic) over its
    conductor added to the scene; thickness, albedo and g dropped (listed)."""
    p = e["params"]
    base, _ = coatedconductor_to_conductor(dict(e, params=dict(p)), scene)
    base_id = f"_{(e.get('id') or 'coatedconductor').lstrip('_')}.conductor"
    base = dict(base, id=base_id)
    scene["materials"][base_id] = base
    alpha_u, alpha_v = p.get("interface_alpha_u", 0.0), p.get("interface_alpha_v", 0.0)
    alpha = alpha_u if alpha_u == alpha_v else _mean_alpha_or({"alpha_u": alpha_u, "alpha_v": alpha_v})
    out = {"class": "material", "type": "coating", "id": e.get("id"), "loc": e.get("loc"),
           "params": {"bsdf": {"ref": base_id}, "int_ior": _num(p.get("interface_eta", 1.5)) or 1.5, "ext_ior": 1.0,
                      "alpha": alpha, "distribution": "ggx", "specular_reflectance": 1.0}}
    lost = [k for k in ("thickness", "albedo", "g") if k in p and not (k != "thickness" and _is_zero(p[k]))]
    return out, ("layer " + ", ".join(lost) + " not carried over") if lost else "coating over the conductor"


# -- for LuxRender 1.x -----------------------------------------------------------------------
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


@converter
def conductor_to_preset(e: dict, scene: dict) -> tuple[dict, str]:
    """A conductor whose eta/k are not a Lux preset -> the Lux metal preset (aluminium, silver, gold, copper)
    whose normal-incidence reflectance is closest (RGB distance); roughness kept.

    Domain: a conductor (eta, k as numbers, rgb or named conductor spectra; alpha_u, alpha_v, specular_reflectance):
    the Lux preset (aluminium, silver, gold, copper) of nearest normal-incidence reflectance, alphas kept; a textured
    eta or k counts as the mean colour of its texture (common.texture.texture_mean, stated); sampled spectra give
    aluminium; the specular factor and other parameters dropped."""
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


@converter
def mask_to_lux_base(e: dict, scene: dict) -> tuple[dict, str]:
    """A mask (opacity) wrapper -> the material it wraps (Lux 1.x would need null + mix; the cut-out is lost).

    Domain: a mask wrapper (bsdf ref, opacity): the wrapped material under the mask's id, opacity dropped; a missing
    base gives gray diffuse 0.5."""
    ref = e["params"].get("bsdf")
    inner = scene["materials"].get(ref["ref"]) if isinstance(ref, dict) and "ref" in ref else None
    if inner is None:
        return to_diffuse(e, scene)
    out = dict(inner, id=e.get("id"), loc=e.get("loc") or inner.get("loc"))
    return out, "opacity dropped"


@converter
def to_diffuse(e: dict, scene: dict) -> tuple[dict, str]:
    """Any material Lux 1.x cannot express -> a gray diffuse (0.5).

    Domain: any material element: gray diffuse 0.5; every parameter dropped."""
    e["type"] = "diffuse"
    e["params"] = {"reflectance": 0.5}
    return e, "gray diffuse 0.5"


@converter
def unwrap_bsdf(e: dict, scene: dict) -> tuple[dict, str]:
    """A wrapper (normal map) -> the material it wraps; the wrapper's own data is lost.

    Domain: a wrapper (normal map, bump; bsdf ref): the wrapped material under the wrapper's id, the wrapper's own
    parameters dropped; a missing base gives gray diffuse 0.5."""
    return mask_to_lux_base(e, scene)[0], "the normal map is lost"


# -- hair and subsurface, which Mitsuba 3 (and others) lack -----------------------------------
def _sigma_a_from_reflectance(c: Any, beta_n: float) -> Any:
    """pbrt-v4's HairBxDF::SigmaAFromReflectance (src/pbrt/bxdfs.cpp): the absorption that gives
    hair of azimuthal roughness beta_n the colour c (per channel, c in (0, 1])."""
    rgb = coefficient_rgb(c)
    if rgb is None:
        return None
    rgb = np.clip(rgb, 1e-4, 1.0)
    b = float(beta_n)
    denom = 5.969 - 0.215 * b + 2.532 * b**2 - 10.73 * b**3 + 5.574 * b**4 + 0.245 * b**5
    return gray_or_rgb((np.log(rgb) / denom) ** 2)


@converter
def hair_to_mitsuba3(e: dict, scene: dict) -> tuple[dict, str]:
    """A hair BSDF with exactly one absorption description, as Mitsuba 3's hair requires (it refuses
    sigma_a together with melanin, src/bsdfs/hair.cpp), chosen in pbrt-v4's order of precedence
    (src/pbrt/materials.cpp HairMaterial::Create): sigma_a, else the reflectance turned into sigma_a
    by pbrt's own formula, else melanin concentrations with pbrt's defaults written out (eumelanin
    1.3, pheomelanin 0; Mitsuba 3's pheomelanin default is 0.2).

    Domain: a hair material: sigma_a kept (melanin dropped), else a constant reflectance turned into sigma_a (pbrt-v4
    SigmaAFromReflectance, channels clamped to [1e-4, 1]), else eumelanin/pheomelanin (defaults 1.3, 0); other
    parameters kept."""
    p = dict(e["params"])
    refl = p.pop("reflectance", None)
    if "sigma_a" in p:
        p.pop("eumelanin", None)
        p.pop("pheomelanin", None)
        how = "sigma_a kept"
    elif refl is not None and _sigma_a_from_reflectance(refl, number_or(p.get("beta_n"), 0.3)) is not None:
        p.pop("eumelanin", None)
        p.pop("pheomelanin", None)
        p["sigma_a"] = _sigma_a_from_reflectance(refl, number_or(p.get("beta_n"), 0.3))
        how = "reflectance turned into sigma_a"
    else:
        p["eumelanin"] = number_or(p.get("eumelanin"), 1.3 if "pheomelanin" not in p else 0.0)
        p["pheomelanin"] = number_or(p.get("pheomelanin"), 0.0)
        how = f"eumelanin {p['eumelanin']:g}, pheomelanin {p['pheomelanin']:g}"
    return {**e, "params": p}, how


@converter
def subsurface_to_diffuse(e: dict, scene: dict) -> tuple[dict, str]:
    """A subsurface-scattering material (pbrt-v4 `subsurface`) -> a diffuse surface of its
    `reflectance` (the multiple-scattering albedo pbrt inverts to get the medium), else 0.5: for
    targets whose subsurface needs an interior medium on every shape (Mitsuba: a dielectric boundary
    plus a homogeneous medium and volpath). Light no longer travels under the surface.

    Domain: a subsurface material: diffuse of its reflectance (else 0.5); every other parameter (mfp, sigma_a/s, eta,
    roughness) dropped."""
    refl = e["params"].get("reflectance", 0.5)
    return {"class": "material", "type": "diffuse", "id": e.get("id"), "loc": e.get("loc"),
            "params": {"reflectance": refl}}, "reflectance kept" if "reflectance" in e["params"] else "gray 0.5"


@converter
def hair_to_diffuse(e: dict, scene: dict) -> tuple[dict, str]:
    """A hair BSDF -> a diffuse surface of its reflectance (else a brown 0.3, 0.2, 0.1), for targets
    without a hair model (Mitsuba 0.6): the fibre's specular and transmitted lobes are lost.

    Domain: a hair material: diffuse of its reflectance (else rgb 0.3 0.2 0.1); sigma_a, melanin and roughness
    dropped."""
    refl = e["params"].get("reflectance", {"rgb": [0.3, 0.2, 0.1]})
    return {"class": "material", "type": "diffuse", "id": e.get("id"), "loc": e.get("loc"),
            "params": {"reflectance": refl}}, "reflectance kept" if "reflectance" in e["params"] else "brown"
