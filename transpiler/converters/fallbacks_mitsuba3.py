"""Export fallbacks for the plugins Mitsuba 3 removed (no longer in mitsuba-renderer/mitsuba3 src/): canonical -> canonical,
named in rules/mitsuba-3*.yaml `fallbacks:`. Each returns the replacement element, or
(element, detail) where the detail gives the figures the report should carry."""
from __future__ import annotations

from typing import Any

import numpy as np

from . import converter


def _count(v: Any, default: int = 4) -> int:
    try:
        return max(1, int(v))
    except (TypeError, ValueError, OverflowError):
        return default


def _power_of_four(n: int) -> bool:
    return n >= 4 and n & (n - 1) == 0 and (n.bit_length() - 1) % 2 == 0


@converter("fallback.sampler_to_mitsuba3")
def sampler_to_mitsuba3(e: dict, scene: dict) -> tuple[dict, str]:
    """A quasi-random sampler Mitsuba 3 lacks (halton, hammersley, sobol, ...) -> its ldsampler
    when the sample count is a power of four, which ldsampler keeps (it rounds any other count
    up to one: 8 -> 16; src/samplers/ldsampler.cpp); else the independent sampler,
    which keeps the count.

    Domain: any sampler element (sample_count; a non-number read as 4, a fraction truncated, below 1 raised to
    1): ldsampler when the count is a power of four, else independent, the count kept; every other parameter dropped."""
    n = _count(e["params"].get("sample_count"))
    kind = "lowdiscrepancy" if _power_of_four(n) else "independent"
    e = {"class": "sampler", "type": kind, "params": {"sample_count": n}, "loc": e.get("loc")}
    return e, f"{n} samples per pixel kept"


@converter("fallback.integrator_to_mitsuba3")
def integrator_to_mitsuba3(e: dict, scene: dict) -> tuple[dict, str]:
    """An integrator Mitsuba 3 lacks (bdpt, mlt, pssmlt, erpt, sppm, photon mapping, ...) -> the
    unidirectional path tracer, `volpath` when the scene has participating media (only volpath
    renders them; src/integrators/volpath.cpp), with the same depth. Converged images agree; noise does not.

    Domain: any integrator element: path (volpath when the scene has media) with max_bounces, rr_depth, hide_emitters
    kept; every other parameter dropped."""
    p = e["params"]
    keep = {k: p[k] for k in ("max_bounces", "rr_depth", "hide_emitters") if k in p}
    kind = "volpath" if scene.get("media") else "path"
    return {"class": "integrator", "type": kind, "params": keep, "loc": e.get("loc")}, \
        "media present" if kind == "volpath" else "no media"


def _number(v: Any, default: float) -> float:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else default


def _to_sunsky(e: dict, sun_scale: float, sky_scale: float) -> dict:
    p = dict(e["params"])
    for k in ("scale", "stretch", "resolution", "sun_radius_scale", "_merged"):
        p.pop(k, None)
    p["sun_scale"], p["sky_scale"] = sun_scale, sky_scale
    p.setdefault("to_world", np.eye(4))  # written even when identity: Mitsuba 3's sky frame differs
    return {"class": "light", "type": "sunsky", "params": p, "loc": e.get("loc")}


_SHARED = ("turbidity", "year", "month", "day", "hour", "minute", "second", "latitude", "longitude", "timezone",
           "sun_direction", "to_world")


def _same_sky(a: dict, b: dict) -> bool:
    """Whether a sky and a sun describe the same sun position and atmosphere."""
    from ..engine.values import equal

    pa, pb = a["params"], b["params"]
    return all((k in pa) == (k in pb) and (k not in pa or equal(pa[k], pb[k], 1e-6)) for k in _SHARED)


def _merge_partner(e: dict, scene: dict, other: str) -> tuple[dict | None, bool]:
    """The first unmerged light of type `other`, marked as merged, and whether it has e's sun and
    atmosphere: Mitsuba 3 allows one environment emitter, so a sky and a sun become one sunsky
    (one with the same sun position if there is one, else the first; LuxCore's sky2 and sun may
    disagree on where the sun is)."""
    candidates = [light for light in scene.get("lights", [])
                  if light.get("type") == other and not light["params"].get("_merged")]
    for light in sorted(candidates, key=lambda light: not _same_sky(e, light)):
        light["params"]["_merged"] = True
        return light, _same_sky(e, light)
    return None, True


def _strength(light: dict | None, kind: str) -> float:
    """The radiance scale a 0.6 sky or sun contributes to a sunsky (0 when there is none)."""
    if light is None:
        return 0.0
    return _number(light["params"].get("scale"), 1.0) * _number(light["params"].get(f"{kind}_scale"), 1.0)


def _sky_or_sun(e: dict, scene: dict, kind: str) -> tuple[dict | None, str]:
    """A 0.6 `sky` or `sun` (kind) as one Mitsuba 3 `sunsky`, the partner of the other kind with the
    same sun position merged in; the partner itself then vanishes (None: merged)."""
    other = "sun" if kind == "sky" else "sky"
    if e["params"].get("_merged"):
        return None, f"into the sunsky made from the {other} with the same sun position"
    partner, same = _merge_partner(e, scene, other)
    scales = {kind: _strength(e, kind), other: _strength(partner, other)}
    merged = "" if partner is None else f", the {other} at {partner.get('loc', '?')} merged in"
    out = _to_sunsky(e, scales["sun"], scales["sky"])
    if not same:  # one sun position for both: the sun's own
        sun = e if kind == "sun" else partner
        for k in _SHARED:
            out["params"].pop(k, None)
            if k in sun["params"]:
                out["params"][k] = sun["params"][k]
        out["params"].setdefault("to_world", np.eye(4))
        merged += " (their sun positions differ: the sun's is used for both)"
    return out, f"{kind}_scale {scales[kind]:g}, {other}_scale {scales[other]:g}{merged}"


@converter("fallback.sky_to_sunsky")
def sky_to_sunsky(e: dict, scene: dict) -> tuple[dict | None, str]:
    """0.6 `sky` -> Mitsuba 3 `sunsky` with the sky's scale as sky_scale (src/emitters/sunsky.cpp),
    and the sun of a 0.6 `sun` with the same position and turbidity merged in (Mitsuba 3 takes one
    environment emitter), else switched off (sun_scale 0). Both are Hosek-Wilkie skies; the
    stretch below the horizon and the resolution have no counterpart.

    Domain: a Mitsuba 0.6 sky (scale, sky_scale, turbidity, date/time/place, sun_direction, to_world): one sunsky with
    sky_scale = scale x sky_scale and a merged sun's sun_scale (else 0); stretch, resolution and sun_radius_scale
    dropped; a sky already merged into a sun returns None."""
    return _sky_or_sun(e, scene, "sky")


@converter("fallback.sun_to_sunsky")
def sun_to_sunsky(e: dict, scene: dict) -> tuple[dict | None, str]:
    """0.6 `sun` -> Mitsuba 3 `sunsky` with the sun's scale as sun_scale and, unless a sky with the
    same sun position is merged in, the sky off (sky_scale 0) (src/emitters/sunsky.cpp); the sun radius
    scale has no counterpart.

    Domain: a Mitsuba 0.6 sun (scale, sun_scale, turbidity, date/time/place, sun_direction, to_world): one sunsky with
    sun_scale = scale x sun_scale and a merged sky's sky_scale (else 0); sun_radius_scale, stretch and resolution
    dropped; a sun already merged returns None."""
    return _sky_or_sun(e, scene, "sun")


def _sigma_a_from_reflectance(c: Any, beta_n: float) -> Any:
    """pbrt-v4's HairBxDF::SigmaAFromReflectance (src/pbrt/bxdfs.cpp): the absorption that gives
    hair of azimuthal roughness beta_n the colour c (per channel, c in (0, 1])."""
    from .mitsuba3 import _colour, _rgb

    rgb = _rgb(c)
    if rgb is None:
        return None
    rgb = np.clip(rgb, 1e-4, 1.0)
    b = float(beta_n)
    denom = 5.969 - 0.215 * b + 2.532 * b**2 - 10.73 * b**3 + 5.574 * b**4 + 0.245 * b**5
    return _colour((np.log(rgb) / denom) ** 2)


@converter("fallback.hair_to_mitsuba3")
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
    elif refl is not None and _sigma_a_from_reflectance(refl, _number(p.get("beta_n"), 0.3)) is not None:
        p.pop("eumelanin", None)
        p.pop("pheomelanin", None)
        p["sigma_a"] = _sigma_a_from_reflectance(refl, _number(p.get("beta_n"), 0.3))
        how = "reflectance turned into sigma_a"
    else:
        p["eumelanin"] = _number(p.get("eumelanin"), 1.3 if "pheomelanin" not in p else 0.0)
        p["pheomelanin"] = _number(p.get("pheomelanin"), 0.0)
        how = f"eumelanin {p['eumelanin']:g}, pheomelanin {p['pheomelanin']:g}"
    return {**e, "params": p}, how


@converter("fallback.subsurface_to_diffuse")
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


@converter("fallback.hair_to_diffuse")
def hair_to_diffuse(e: dict, scene: dict) -> tuple[dict, str]:
    """A hair BSDF -> a diffuse surface of its reflectance (else a brown 0.3, 0.2, 0.1), for targets
    without a hair model (Mitsuba 0.6): the fibre's specular and transmitted lobes are lost.

    Domain: a hair material: diffuse of its reflectance (else rgb 0.3 0.2 0.1); sigma_a, melanin and roughness
    dropped."""
    refl = e["params"].get("reflectance", {"rgb": [0.3, 0.2, 0.1]})
    return {"class": "material", "type": "diffuse", "id": e.get("id"), "loc": e.get("loc"),
            "params": {"reflectance": refl}}, "reflectance kept" if "reflectance" in e["params"] else "brown"


@converter("fallback.scale_texture_to_inner")
def scale_texture_to_inner(e: dict, scene: dict) -> tuple[dict, str]:
    """A `scale` texture (value x scale, either of them a texture) -> the texture operand, with the
    other operand, when it is a number, folded into that texture's own `scale` (a bitmap's value
    multiplier), for targets without a scale texture (Mitsuba 3: none in src/textures). Whether the
    target applies that multiplier is its rule's to say; a product of two textures keeps the first.

    Domain: a scale texture (value, scale: numbers, gray rgb or texture refs): two numbers give a constant texture of
    their product; one texture gets the number folded into its own scale; a second texture or a coloured factor is
    dropped (stated in the detail)."""
    p = e["params"]
    textures = scene.get("textures", {})

    def gray(v: Any) -> Any:  # a gray colour is its number (docs/canonical.md 3)
        if isinstance(v, dict) and "rgb" in v and len(set(float(c) for c in v["rgb"])) == 1:
            return float(v["rgb"][0])
        return v
    operands = [gray(p.get("value", 1.0)), gray(p.get("scale", 1.0))]
    tex = [textures.get(v["texture"]) for v in operands if isinstance(v, dict) and "texture" in v]
    tex = [t for t in tex if t is not None]
    numbers = [float(v) for v in operands if isinstance(v, (int, float)) and not isinstance(v, bool)]
    if not tex:
        value = numbers[0] * numbers[1] if len(numbers) == 2 else (numbers[0] if numbers else 1.0)
        return {"class": "texture", "type": "constant", "id": e.get("id"), "loc": e.get("loc"),
                "params": {"value": value}}, f"a constant {value:g}"
    inner = tex[0]
    factor = numbers[0] if numbers else 1.0
    out = {**inner, "id": e.get("id"), "loc": e.get("loc"), "params": dict(inner["params"])}
    s = out["params"].get("scale", 1.0)
    out["params"]["scale"] = (float(s) if isinstance(s, (int, float)) else 1.0) * factor
    lost = "; the second texture of the product is lost" if len(tex) > 1 else ""
    others = [v for v in operands if not (isinstance(v, dict) and "texture" in v)
              and not (isinstance(v, (int, float)) and not isinstance(v, bool))]
    if others:
        lost += f"; the colour factor {others[0]} is lost"
    return out, f"the {inner['type']} texture with its scale x {factor:g}{lost}"
