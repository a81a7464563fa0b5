"""Canonical-to-canonical fallbacks for pbrt-v4 export: the canonical material
and medium types pbrt-v4 lacks (pbrt-v3's plastic, substrate, uber,
translucent; Mitsuba's coating and mask) become the nearest types it has,
following transpiler/converters/fallbacks.py. rules/pbrt-v4.materials.yaml
and rules/pbrt-v4.media.yaml name them in `fallbacks`, with the reason; each
returns (element, detail) where the detail states in figures what was lost,
and the report records the use as approximated.

Unlike pbrt-v4's own `--upgrade` (src/pbrt/parser.cpp upgradeMaterial), the
canonical values already carry pbrt-v3's defaults made explicit and its roughness as an alpha, so Kd 0.25 and alpha(0.1) = 0.462 survive.
"""
from __future__ import annotations

import math
from typing import Any

from . import converter, get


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


def _mean_alpha(p: dict, default: float = 0.0) -> Any:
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
    params["alpha"] = _mean_alpha(p)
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


@converter("fallback_v4.plastic_additive_to_coateddiffuse")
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


@converter("fallback_v4.substrate_to_coateddiffuse")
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
        eta = get("ior.f0_to_eta").func(min(max(f0, 1e-6), 0.999)) if 0.0 < f0 < 1.0 else 1.5
        eta = float(eta.value if hasattr(eta, "value") else eta)
        clamped = min(max(eta, 1.01), 4.0)
        note = f"Ks {f0:g} as the coat's F0: IOR {clamped:.4g}" + (" (clamped)" if clamped != eta else "")
        eta = clamped
    return _coated_diffuse(e, kd, p, eta), note


@converter("fallback_v4.uber_to_coateddiffuse")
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


@converter("fallback_v4.translucent_to_difftrans")
def translucent_to_difftrans(e: dict, scene: dict) -> tuple[dict, str]:
    """pbrt-v3 translucent -> pbrt-v4 diffusetransmission with reflectance = reflect x Kd and
    transmittance = transmit x Kd (its Lambertian lobes exactly); the Ks microfacet lobes are lost.

    Domain: a pbrt translucent (diffuse, reflect, transmit, specular): difftrans with reflectance reflect x Kd and
    transmittance transmit x Kd (a texture factor not applied); the Ks lobes dropped."""
    p = e["params"]
    kd = p.get("diffuse", 0.25)
    scaled = get("emission.scaled").func
    from . import unwrap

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


@converter("fallback_v4.coating_to_coated")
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


@converter("fallback_v4.mask_to_base")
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


@converter("fallback_v4.coatedconductor_to_conductor")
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


@converter("fallback_v4.measured_to_diffuse")
def measured_to_diffuse(e: dict, scene: dict) -> tuple[dict, str]:
    """A measured (RGL .bsdf) material -> gray diffuse, for targets that cannot read the file.

    Domain: a measured material (filename): gray diffuse 0.5; every parameter dropped."""
    f = e["params"].get("filename")
    return _diffuse(e, 0.5), f"measured BSDF {f.get('file') if isinstance(f, dict) else f} not readable by the target"


@converter("fallback_v4.coatedconductor_to_coating")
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
    alpha = alpha_u if alpha_u == alpha_v else _mean_alpha({"alpha_u": alpha_u, "alpha_v": alpha_v})
    out = {"class": "material", "type": "coating", "id": e.get("id"), "loc": e.get("loc"),
           "params": {"bsdf": {"ref": base_id}, "int_ior": _num(p.get("interface_eta", 1.5)) or 1.5, "ext_ior": 1.0,
                      "alpha": alpha, "distribution": "ggx", "specular_reflectance": 1.0}}
    lost = [k for k in ("thickness", "albedo", "g") if k in p and not (k != "thickness" and _is_zero(p[k]))]
    return out, ("layer " + ", ".join(lost) + " not carried over") if lost else "coating over the conductor"


@converter("fallback_v4.float_texture_as_spectrum")
def float_texture_as_spectrum(e: dict, scene: dict) -> tuple[dict, str]:
    """A float-only pbrt-v4 texture (fbm, wrinkled, windy: src/pbrt/textures.cpp has no spectrum version, "fbm:
    spectrum texture type unknown") used as a spectrum -> a spectrum `scale` of white by the float texture itself,
    which the exporter writes as float under the texture's name (the spectrum wrapper is `<name>-spectrum`).

    Domain: any canonical texture with an id: exact (a gray spectrum equal to the float value at every point)."""
    tid = e.get("id")
    out = {"class": "texture", "type": "scale", "params": {"value": 1.0, "scale": {"texture": tid}}, "id": tid}
    if e.get("loc"):
        out["loc"] = e["loc"]
    return out, f"a gray spectrum of the float {e['type']} texture"

