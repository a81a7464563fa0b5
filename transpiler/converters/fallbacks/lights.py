"""Light fallbacks: skies and suns as constant, directional or Mitsuba 3 sunsky lights, and environment maps
resampled into the parameterisation a target reads (common/envmap_mapping.py)."""
from __future__ import annotations

import numpy as np

from .. import converter
from ..common.envmap_mapping import remap_envmap
from ..common.numbers import number_or
from ..common.values import equal


@converter
def envmap_to_equal_area(e: dict, scene: dict) -> tuple[dict, str, bool]:
    """A lat-long envmap -> pbrt-v4's square equal-area map, resampled (equal_area.py), same light transform;
    a map with a gamma is linearised too.

    Domain: an envmap element whose image file (params.filename.file) exists, in mapping latlong (resampled, the
    total radiance renormalised; not exact) or equal_area with a gamma (texels raised to it: exact); an unknown
    mapping, no file, or an equal-area map without gamma raise ConversionError, an unreadable file MissingAsset;
    non-finite or (before a gamma) negative texels become 0, reported."""
    return remap_envmap(e, scene, "equal_area")


@converter
def envmap_to_latlong(e: dict, scene: dict) -> tuple[dict, str, bool]:
    """An equal-area envmap -> a 2:1 lat-long map, resampled (equal_area.py), same light transform; a map with
    a gamma (a lat-long one too) is linearised into a float EXR (texel^gamma).

    Domain: as fallbacks.lights.envmap_to_equal_area in the other direction: an equal_area map is resampled to 2:1 lat-long
    (not exact), a lat-long one with a gamma is only linearised (exact)."""
    return remap_envmap(e, scene, "latlong")


@converter
def sky_to_constant(e: dict, scene: dict) -> dict:
    """A physical sky -> a constant environment of its scale (the sky's gradient and colour are lost).

    Domain: a sky light (scale a number, else 1): a constant environment of radiance scale; every other parameter
    (turbidity, sun position, albedo) dropped."""
    s = e["params"].get("scale", 1.0)
    return {"class": "light", "type": "constant", "params": {"radiance": float(s) if isinstance(s, (int, float)) else 1.0},
            "loc": e.get("loc")}


@converter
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
    return number_or(light["params"].get("scale"), 1.0) * number_or(light["params"].get(f"{kind}_scale"), 1.0)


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


@converter
def sky_to_sunsky(e: dict, scene: dict) -> tuple[dict | None, str]:
    """0.6 `sky` -> Mitsuba 3 `sunsky` with the sky's scale as sky_scale (src/emitters/sunsky.cpp),
    and the sun of a 0.6 `sun` with the same position and turbidity merged in (Mitsuba 3 takes one
    environment emitter), else switched off (sun_scale 0). Both are Hosek-Wilkie skies; the
    stretch below the horizon and the resolution have no counterpart.

    Domain: a Mitsuba 0.6 sky (scale, sky_scale, turbidity, date/time/place, sun_direction, to_world): one sunsky with
    sky_scale = scale x sky_scale and a merged sun's sun_scale (else 0); stretch, resolution and sun_radius_scale
    dropped; a sky already merged into a sun returns None."""
    return _sky_or_sun(e, scene, "sky")


@converter
def sun_to_sunsky(e: dict, scene: dict) -> tuple[dict | None, str]:
    """0.6 `sun` -> Mitsuba 3 `sunsky` with the sun's scale as sun_scale and, unless a sky with the
    same sun position is merged in, the sky off (sky_scale 0) (src/emitters/sunsky.cpp); the sun radius
    scale has no counterpart.

    Domain: a Mitsuba 0.6 sun (scale, sun_scale, turbidity, date/time/place, sun_direction, to_world): one sunsky with
    sun_scale = scale x sun_scale and a merged sky's sky_scale (else 0); sun_radius_scale, stretch and resolution
    dropped; a sun already merged returns None."""
    return _sky_or_sun(e, scene, "sun")
