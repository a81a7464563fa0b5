"""LuxRender 1.x value conversions (LuxRender/Lux sources named per function).

The ones with physics in them: the area light's power normalisation
(Le = L * gain * P * efficacy / (pi * A * Y(L)) unless power or efficacy is 0,
Lux `lights/area.cpp`), the point and spot light's (`lights/pointlight.cpp`,
`lights/spot.cpp`), the field of view with an explicit screen window
(`cameras/perspective.cpp`), metal presets, the `index`-scaled glossy Ks and the
(gain * texel)^gamma of image maps (`core/mipmap.h`).
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from ... import meshes, transforms
from .. import Approx, converter
from ..common.camera import (FOV_MAX_DEG, FOV_MIN_DEG, fov_from_x as _cam_fov_from_x, fov_to_x as _cam_fov_to_x,
    image_size as _cam_size)
from ..common.color import LAMBDAS, rgb_luminance, spectrum_to_rgb, spectrum_to_xyz
from ..common.numbers import (as_array as _as_array, as_float as _as_float, as_matrix4, as_vec3, condition_clamped,
    invert4_clamped)
from ..common.spectrum import clamp_finite, clamp_temperature, planck


# Lux 1.x area light defaults (lights/area.cpp): 100 W at 17 lm/W.
AREA_POWER_DEFAULT = 100.0


AREA_EFFICACY_DEFAULT = 17.0


def _num(v: Any, default: float) -> float:
    if v is None:
        return default
    if isinstance(v, dict) and "rgb" in v:
        return float(np.mean(v["rgb"]))
    if isinstance(v, (list, tuple, np.ndarray)):
        return float(np.mean(np.asarray(v, dtype=np.float64)))
    return float(v)


def _luminance(L: Any) -> float | None:
    """Y of an emission value: Rec.709 weights for rgb (a grey value is its own Y); None if unknown."""
    if isinstance(L, dict):
        if "rgb" in L:
            return float(rgb_luminance(L["rgb"]))
        return None
    if isinstance(L, (int, float)):
        return float(L)
    if isinstance(L, (list, tuple, np.ndarray)) and np.size(L) == 3:
        return float(rgb_luminance(list(np.asarray(L, dtype=np.float64))))
    return None


def _times(L: Any, s: float) -> Any:
    if isinstance(L, dict) and "rgb" in L:
        return {"rgb": [float(x) * s for x in L["rgb"]]}
    if isinstance(L, dict) and "blackbody" in L:
        return {"blackbody": L["blackbody"], "scale": float(L.get("scale", 1.0)) * s}
    if isinstance(L, dict) and "spectrum" in L:
        return {"spectrum": [[w, v * s] for w, v in L["spectrum"]]}
    if isinstance(L, (int, float)):
        return float(L) * s
    return L


def _divided(L: Any, y: float) -> Any:
    """L / y component by component (not L x (1/y), whose 1/y overflows for a luminance near the smallest float)."""
    if isinstance(L, dict) and "rgb" in L:
        return {"rgb": [float(x) / y for x in L["rgb"]]}
    if isinstance(L, dict) and "blackbody" in L:
        return {"blackbody": L["blackbody"], "scale": float(L.get("scale", 1.0)) / y}
    if isinstance(L, dict) and "spectrum" in L:
        return {"spectrum": [[w, v / y] for w, v in L["spectrum"]]}
    if isinstance(L, (int, float)):
        return float(L) / y
    return L


def _finite_times(L: Any, s: float) -> tuple[Any, str | None]:
    """L x s with every component that overflows clamped to the largest float (spectrum.clamp_finite), and the
    reason (None when none did)."""
    with np.errstate(over="ignore", invalid="ignore"):
        value = _times(L, s)
    what = "the normalised radiance"
    if isinstance(value, dict) and "rgb" in value:
        rgb, why = clamp_finite(value["rgb"], what)
        return ({"rgb": [float(x) for x in np.reshape(rgb, -1)]} if why else value), why
    if isinstance(value, dict) and "scale" in value:
        sc, why = clamp_finite(value["scale"], what)
        return ({**value, "scale": sc} if why else value), why
    if isinstance(value, dict) and "spectrum" in value:
        vals, why = clamp_finite([v for _, v in value["spectrum"]], what)
        return ({"spectrum": [[w, float(v)] for (w, _), v in zip(value["spectrum"], np.reshape(vals, -1))]}
                if why else value), why
    if isinstance(value, float):
        return clamp_finite(value, what)
    return value, None


def _similarity_scale(m: np.ndarray) -> tuple[float, bool]:
    """The linear scale of a 4x4 transform and whether it is a similarity (uniform scale)."""
    r = np.asarray(m, dtype=np.float64)[:3, :3]
    s = np.linalg.svd(r, compute_uv=False)
    return float(np.cbrt(abs(transforms.det(r)))), bool(np.allclose(s, s[0], rtol=1e-6))


def lux_mesh_triangles(tri: Any, quads: Any) -> np.ndarray:
    """Triangles of a Lux mesh: triindices plus each quad (a, b, c, d) as (a, b, c), (a, c, d)."""
    parts = []
    if tri is not None and np.size(tri):
        parts.append(np.asarray(tri, dtype=np.int64).reshape(-1, 3))
    if quads is not None and np.size(quads):
        q = np.asarray(quads, dtype=np.int64).reshape(-1, 4)
        parts.append(np.concatenate([q[:, [0, 1, 2]], q[:, [0, 2, 3]]]))
    return np.concatenate(parts) if parts else np.empty((0, 3), dtype=np.int64)


def shape_area(shape: Any) -> tuple[float | None, str | None]:
    """World-space area of the native Lux shape node an area light is attached to (Lux uses the area of
    the whole Shape, prim->Area()); (area, None) when exact, (area, reason) when approximated,
    (None, reason) when it cannot be computed."""
    if shape is None or not hasattr(shape, "params"):
        return None, "the shape of the area light is unknown"
    m = np.asarray(shape.transform if shape.transform is not None else np.eye(4), dtype=np.float64)
    p = {k: v.value for k, v in shape.params.items()}
    t = shape.type
    s, similar = _similarity_scale(m)
    note = None if similar else "the shape's transform scales unevenly; its area is approximated with the mean scale"
    phimax = float(p.get("phimax", 360.0)) / 360.0
    if t in ("trianglemesh", "mesh", "waldtrianglemesh", "barytrianglemesh", "loopsubdiv"):
        pos = np.asarray(p.get("P"), dtype=np.float64).reshape(-1, 3)
        tri = p.get("triindices", p.get("indices"))
        return meshes.world_area(pos, lux_mesh_triangles(tri, p.get("quadindices")), m), None
    if t == "plymesh":
        fname = p.get("filename")
        path = Path(str(fname))
        if not path.is_absolute() and shape.loc is not None:
            path = Path(shape.loc.file).parent / path
        try:
            return meshes.mesh_file_area(path, m), None
        except (OSError, ValueError):
            return None, f"the PLY file {fname!r} of the area light could not be read for its area"
    if t == "sphere":
        r = float(p.get("radius", 1.0))
        zmin, zmax = float(p.get("zmin", -r)), float(p.get("zmax", r))
        zmin, zmax = max(-r, min(zmin, zmax)), min(r, max(zmin, zmax))
        return 2 * math.pi * r * (zmax - zmin) * phimax * s * s, note
    if t == "disk":
        r, ri = float(p.get("radius", 1.0)), float(p.get("innerradius", 0.0))
        return math.pi * (r * r - ri * ri) * phimax * s * s, note
    if t == "cylinder":
        r = float(p.get("radius", 1.0))
        return 2 * math.pi * r * abs(float(p.get("zmax", 1.0)) - float(p.get("zmin", -1.0))) * phimax * s * s, note
    if t == "cone":
        r, h = float(p.get("radius", 1.0)), float(p.get("height", 1.0))
        return math.pi * r * math.hypot(r, h) * phimax * s * s, note
    return None, f"the area of a {t} shape is not computed"


@converter(inverse="luxrender.values.radiance_to_area_L")
def area_radiance(L: Any, gain: Any = 1.0, power: Any = AREA_POWER_DEFAULT, efficacy: Any = AREA_EFFICACY_DEFAULT,
                  shape: Any = None, textures: Any = None) -> Any:
    """Lux area light L -> canonical radiance Le = L * gain * P * efficacy / (pi * A * Y(L)) (Lux
    lights/area.cpp), Le = L * gain when P * efficacy is 0. A = world area of the whole shape, Y = Rec.709
    luminance of L. A blackbody texture L (textures/blackbody.cpp) becomes a canonical blackbody whose
    luminance is the normalised one.

    Domain: L a number, an rgb, blackbody or spectrum value, or a blackbody texture; any finite gain, power,
    efficacy. Exact when P x efficacy <= 0 (Le = L x gain) or when the shape's area is exact (meshes, PLY files,
    spheres, disks, cylinders, cones under a uniform scale). Approximated and reported: an unevenly scaled quadric's
    area (mean scale); an unknown area or luminance (L x gain, normalisation not applied); a textured L (kept); a
    blackbody texture (luminance 1 assumed; T <= 0 black, T clamped into [1, 1e7] K, below ~30 K raised to 100 K).
    Round trip with radiance_to_area_L (power 0): 1e-12 relative."""
    g = _num(gain, 1.0)
    tex = (textures or {}).get("L") if isinstance(textures, dict) else None
    pe = _num(power, AREA_POWER_DEFAULT) * _num(efficacy, AREA_EFFICACY_DEFAULT)
    normalised = pe > 0 and math.isfinite(pe)
    area, area_note = shape_area(shape) if normalised else (None, None)
    if isinstance(L, dict) and "texture" in L:
        if tex is not None and tex.type == "blackbody":
            T, unit, t_note = _texture_temperature(tex)
            if not normalised:
                # Lux's blackbody texture is normalised to luminance 1 (textures/blackbody.cpp, assumed).
                sc, over = _finite(g * unit)
                return Approx({"blackbody": T, "scale": sc}, _join(
                    "Lux's blackbody colour is taken at luminance 1 (its normalisation is assumed)", t_note, over))
            if area is None:
                sc, over = _finite(g * unit)
                return Approx({"blackbody": T, "scale": sc},
                              _join(f"power normalisation not applied: {area_note}", t_note, over))
            sc, over = _finite(g * pe / (math.pi * area) * unit)
            why = _join(area_note, t_note, over)
            return Approx({"blackbody": T, "scale": sc}, why) if why else {"blackbody": T, "scale": sc}
        return Approx(L, "a textured L is kept without Lux's gain and power normalisation")
    y = _luminance(L)
    if not normalised:
        return _times(L, g)
    if area is None or y is None or not area > 0 or not y > 0:
        if y is None or not y > 0:
            why = "the luminance of L is unknown" if y is None else "L has no luminance to normalise by"
        else:
            why = area_note or "the shape has no area"
        return Approx(_times(L, g), f"power normalisation (P = {_num(power, AREA_POWER_DEFAULT)} W) not applied: "
                      + why)
    # Le = (L / Y) x gain x P x efficacy / (pi A): L / Y first, bounded for any colour, so a luminance near the
    # smallest float does not overflow 1 / (pi A Y) (Lux lights/area.cpp: gain *= P efficacy / (pi A Y) when P
    # efficacy > 0)
    with np.errstate(over="ignore"):
        s_ = g * (pe / (math.pi * area)) if math.pi * area > 0 else float("inf")
    value, over = _finite_times(_divided(L, y), s_ if math.isfinite(s_) else float(np.finfo(np.float64).max))
    if not math.isfinite(s_):
        over = "the normalisation P x efficacy / (pi A) overflows; clamped to the largest float"
    why = _join(area_note, over)
    return Approx(value, why) if why else value


def _texture_value(L: Any, textures: Any) -> tuple[Any, str | None]:
    """A light's L that names a blackbody texture -> a canonical blackbody of luminance 1 (Lux's blackbody
    colour is taken as luminance-normalised, textures/blackbody.cpp); other values unchanged."""
    if not (isinstance(L, dict) and "texture" in L):
        return L, None
    tex = (textures or {}).get("L") if isinstance(textures, dict) else None
    if tex is not None and getattr(tex, "type", None) == "blackbody":
        T, unit, t_note = _texture_temperature(tex)
        return ({"blackbody": T, "scale": unit},
                _join("Lux's blackbody colour is taken at luminance 1 (its normalisation is assumed)", t_note))
    return Approx(1.0, "a textured light colour is not converted; white instead").value, \
        "a textured light colour is not converted; white instead"


# Below about 30 K the luminance of Planck's law underflows (exp(-hc / (lambda k T)) < 1e-308 in the visible), so
# a luminance-1 blackbody cannot be scaled: such temperatures are raised to this one (issue 7's 100 K edge).
_T_LUMINOUS = 100.0


def _join(*reasons: str | None) -> str | None:
    return "; ".join(r for r in reasons if r) or None


def _finite(x: float) -> tuple[float, str | None]:
    """(x, None), or the largest finite float and the reason for an overflowing blackbody scale."""
    if math.isfinite(x):
        return x, None
    return float(np.finfo(np.float64).max), "the blackbody's scale overflows; clamped to the largest float"


def _texture_temperature(tex: Any) -> tuple[float, float, str | None]:
    """A Lux blackbody texture's temperature (default 6500 K), 1 / its Planck luminance (the scale of a luminance-1
    blackbody), and the reason for any clamp: T <= 0 is black (scale 0), T outside [1, 1e7] K clamped into it
    (spectrum.clamp_temperature), T whose luminance underflows raised to 100 K."""
    p = tex.params.get("temperature")
    T = float(np.asarray(p.value, dtype=np.float64).reshape(-1)[0]) if p is not None else 6500.0
    t, black, why = clamp_temperature(T)
    if black:
        return t, 0.0, why
    y = _planck_luminance(t)
    if not (y > 0 and math.isfinite(1.0 / y)):
        why = _join(why, f"blackbody temperature {t:g} K has no representable luminance; raised to {_T_LUMINOUS:g} K")
        t, y = _T_LUMINOUS, _planck_luminance(_T_LUMINOUS)
    return t, 1.0 / y, why


def _planck_luminance(T: float) -> float:
    """Y of the absolute Planck radiance B(lambda, T) on the canonical colour grid."""
    lam = np.asarray(LAMBDAS, dtype=np.float64)
    b = np.asarray(planck(lam, T), dtype=np.float64)
    return float(spectrum_to_xyz(np.stack([lam, b], axis=1))[1])


@converter(inverse=area_radiance)
def radiance_to_area_L(radiance: Any, gain: Any = 1.0, power: Any = 0.0, efficacy: Any = AREA_EFFICACY_DEFAULT,
                       *_: Any) -> Any:
    """Canonical radiance -> Lux L for a light written with `power` 0 (no normalisation): L = Le / gain.

    Domain: any canonical radiance value and finite gain: L = Le / gain, exact (gain 0 is taken as 1). The rule
    tables call it with power 0; a power x efficacy > 0 raises ValueError (a normalised Lux area light needs its
    shape's area, which the export does not write)."""
    if _num(power, 0.0) * _num(efficacy, AREA_EFFICACY_DEFAULT) > 0:
        raise ValueError("export writes area lights with power 0; a normalised power needs the shape's area")
    return _times(radiance, 1.0 / (_num(gain, 1.0) or 1.0))


def _power_terms(L: Any, gain: Any, power: Any, efficacy: Any) -> tuple[float, float, float | None]:
    """A Lux light's gain, power x efficacy, and the luminance of L (None when unknown or not positive)."""
    pe = _num(power, 0.0) * _num(efficacy, 0.0)
    y = _luminance(L) if pe > 0 else None
    return _num(gain, 1.0), pe, (y if y is not None and y > 0 else None)


@converter(inverse="luxrender.values.intensity_to_point_L")
def point_intensity(L: Any, gain: Any = 1.0, power: Any = 0.0, efficacy: Any = 0.0, textures: Any = None) -> Any:
    """Lux point light: I = L * gain, times P * efficacy / (4 pi Y(L)) when that product is > 0
    (Lux lights/pointlight.cpp). A blackbody texture L becomes a blackbody value of luminance 1.

    Domain: L a number or colour (or a blackbody texture: luminance 1, reported), any finite gain, power, efficacy:
    exact. With P x efficacy > 0 but L of unknown or non-positive luminance the normalisation is not applied (L x
    gain), reported. Round trip with intensity_to_point_L (gain 1, power 0): exact."""
    L, note = _texture_value(L, textures)
    if note:
        out = point_intensity(L, gain, power, efficacy)
        return Approx(out.value if isinstance(out, Approx) else out, note)
    g, pe, y = _power_terms(L, gain, power, efficacy)
    if pe > 0:
        if y is None:
            return Approx(_times(L, g), "power normalisation not applied: the luminance of L is unknown")
        g *= pe / (4 * math.pi * y)
    return _times(L, g)


@converter(inverse=point_intensity)
def intensity_to_point_L(intensity: Any, gain: Any = 1.0, power: Any = 0.0, efficacy: Any = 0.0, *_: Any) -> Any:
    """Canonical intensity -> Lux point/spot L written with gain 1 and power 0.

    Domain: any canonical intensity and finite gain: L = I / gain, exact (gain 0 taken as 1); written with power 0."""
    return _times(intensity, 1.0 / (_num(gain, 1.0) or 1.0))


@converter(inverse=intensity_to_point_L)
def spot_intensity(L: Any, gain: Any = 1.0, power: Any = 0.0, efficacy: Any = 0.0,
                   cone: Any = 30.0, delta: Any = 5.0, textures: Any = None) -> Any:
    """Lux spot light: I = L * gain, times P * efficacy / (2 pi Y (1 - (cos start + cos cone) / 2)) when
    P * efficacy > 0 (Lux lights/spot.cpp).

    Domain: cone and delta in [0, 180] degrees. A cone of zero solid angle (cone 0) emits nothing in Lux
    (its normalisation divides by 0): the power is not applied and that is reported."""
    L, note = _texture_value(L, textures)
    if note:
        out = spot_intensity(L, gain, power, efficacy, cone, delta)
        return Approx(out.value if isinstance(out, Approx) else out, note)
    g, pe, y = _power_terms(L, gain, power, efficacy)
    if pe > 0:
        if y is None:
            return Approx(_times(L, g), "power normalisation not applied: the luminance of L is unknown")
        c, d = math.radians(_num(cone, 30.0)), math.radians(_num(delta, 5.0))
        solid = 2 * math.pi * (1 - 0.5 * (math.cos(c - d) + math.cos(c)))
        if not solid > 0:
            return Approx(_times(L, g), "a spot light of zero cone emits nothing; its power normalisation is not applied")
        g *= pe / (y * solid)
    return _times(L, g)


@converter(inverse="luxrender.values.ungain")
def gain(L: Any, g: Any = 1.0) -> Any:
    """L * gain (Lux lights/distant.cpp, infinite.cpp, sky.cpp).

    Domain: any canonical emission value (number, rgb, blackbody, spectrum; a texture reference passes unchanged)
    and finite gain: exact product (a negative gain is kept, as Lux multiplies by it). Round trip with ungain: exact
    for gain 1 (as exported), 1e-15 relative otherwise."""
    return _times(L, _num(g, 1.0))


@converter(inverse=gain)
def ungain(value: Any, g: Any = 1.0) -> Any:
    """Canonical value -> Lux L written with the given gain (1 on export).

    Domain: any canonical value and finite gain: value / gain, exact to rounding (gain 0 taken as 1, i.e. written
    unscaled)."""
    return _times(value, 1.0 / (_num(g, 1.0) or 1.0))


@converter(inverse="luxrender.values.x_to_fov")
def fov_to_x(fov: Any, screenwindow: Any = None, width: Any = None, height: Any = None) -> Any:
    """Lux perspective fov -> canonical fov spanning image x. The screen extent +-1 maps to tan(fov/2), so
    tan(fx/2) = tan(fov/2) * |sw[1] - sw[0]| / 2; the default window puts +-1 on the shorter side, as pbrt
    (Lux cameras/perspective.cpp, core/camera.cpp).

    Domain: fov in [1e-9, 179.999] degrees, any 4-number screen window, image sizes > 0; exact for the default or
    a centred window of the image's aspect (round trip with x_to_fov 1e-9 relative). Outside: fov and the result
    clamped into [1e-9, 179.999]; an inverted window (x1 < x0 or y1 < y0), which Lux renders mirrored (core/
    camera.cpp RasterToScreen scales by x1 - x0, y0 - y1), keeps its fov, not the mirror; a window of zero extent
    gives the smallest fov; an off-centre or other-aspect window is kept only as its x extent; an image side <= 0
    is one pixel; all reported. A screenwindow of other than 4 numbers raises ValueError."""
    w = 1280 if width is None else width
    h = 720 if height is None else height
    if screenwindow is None:
        return _cam_fov_to_x(fov, "smaller", w, h)
    sw = np.asarray(screenwindow, dtype=np.float64).reshape(-1)
    if sw.size != 4:
        raise ValueError(f"screenwindow takes 4 numbers, got {sw.size}")
    if not np.all(np.isfinite(sw)):
        raise ValueError(f"screenwindow must be finite, got {list(sw)}")
    notes: list[str] = []
    wf, hf = (float(x) for x in _cam_size(w, h, notes))
    f = float(_as_array(fov, "fov")[0])
    if not FOV_MIN_DEG <= f <= FOV_MAX_DEG:
        notes.append(f"field of view {f:g} clamped into [{FOV_MIN_DEG:g}, {FOV_MAX_DEG}] degrees")
        f = min(max(f, FOV_MIN_DEG), FOV_MAX_DEG)
    dx, dy = float(sw[1] - sw[0]), float(sw[3] - sw[2])
    if dx < 0 or dy < 0:
        what = " and ".join(x for x, d in (("left-right (x1 < x0)", dx), ("upside down (y1 < y0)", dy)) if d < 0)
        notes.append(f"an inverted screen window renders Lux's image mirrored {what} (core/camera.cpp "
                     "RasterToScreen); the field of view of its extent is kept, the mirror is not")
    half_x, half_y = abs(dx) / 2.0, abs(dy) / 2.0
    if half_x == 0:
        notes.append(f"a screen window of zero width (Lux sends every pixel column along one ray) gives the smallest "
                     f"field of view, {FOV_MIN_DEG:g} degrees")
    if half_y == 0:
        notes.append("a screen window of zero height (Lux sends every pixel row along one ray): its aspect is not kept")
    with np.errstate(under="ignore"):
        res = float(np.degrees(2 * np.arctan(np.tan(np.radians(f) / 2) * half_x)))
    if abs(sw[0] + sw[1]) > 1e-9 * max(abs(dx), 1.0) or abs(sw[2] + sw[3]) > 1e-9 * max(abs(dy), 1.0):
        notes.append("an off-centre screen window (lens shift) is not kept")
    if half_x and half_y and abs(half_x * hf - half_y * wf) > 1e-6 * half_y * wf:
        notes.append("the screen window's aspect differs from the image's (non-square pixels)")
    if not FOV_MIN_DEG <= res <= FOV_MAX_DEG:
        if half_x:
            notes.append(f"the x field of view {res:.6g} clamped into [{FOV_MIN_DEG:g}, {FOV_MAX_DEG}] degrees")
        res = min(max(res, FOV_MIN_DEG), FOV_MAX_DEG)
    return Approx(res, "; ".join(notes)) if notes else res


@converter(inverse=fov_to_x)
def x_to_fov(fov_x: Any, screenwindow: Any = None, width: Any = None, height: Any = None) -> Any:
    """Canonical fov (image x) -> Lux fov for the default screen window (shorter side), written without a
    screenwindow.

    Domain: canonical x fov and image size > 0 (default 1280 x 720): the Lux fov of the shorter side
    (common.camera.fov_from_x, axis smaller), exact; a fov or result outside [1e-9, 179.999] degrees is clamped into it and
    reported; a size <= 0 raises ValueError. Round trip with fov_to_x: 1e-9 relative."""
    return _cam_fov_from_x(fov_x, "smaller", 1280 if width is None else width, 720 if height is None else height)


_METAL_PRESETS = {"aluminium": "Al", "aluminum": "Al", "silver": "Ag", "gold": "Au", "copper": "Cu"}


# LuxCore's reduction of the amorphous carbon preset to RGB (src/slg/textures/fresnel/fresnelpreset.cpp, as
# pyluxcore 2.11.2 prints it).
_CARBON = ([2.4502, 2.3509, 2.1683], [0.7292, 0.8435, 0.8963])


def _metal(name: Any, which: int) -> Any:
    key = str(name or "aluminium").strip().lower()
    if key in _METAL_PRESETS:
        return {"named": f"metal-{_METAL_PRESETS[key]}-{'eta' if which == 0 else 'k'}"}
    if key == "amorphous carbon":
        return Approx({"rgb": _CARBON[which]}, "amorphous carbon as LuxCore's RGB reduction of the preset (fresnelpreset.cpp)")
    return Approx({"named": f"metal-Al-{'eta' if which == 0 else 'k'}"},
                  f"metal data {name!r} (an .nk file or unknown preset) is not read; aluminium, Lux's default, instead")


@converter(inverse="luxrender.values.eta_to_metal")
def metal_eta(name: Any) -> Any:
    """Lux metal `name` preset (amorphous carbon, silver, gold, copper, aluminium; default aluminium) -> eta
    (Lux materials/metal.cpp).

    Domain: the preset names aluminium/aluminum, silver, gold, copper (exact: named spectra metal-Al/Ag/Au/Cu-eta)
    and amorphous carbon (LuxCore's RGB reduction, reported); any other name (an .nk file) is aluminium, Lux's
    default, reported."""
    return _metal(name, 0)


@converter(inverse="luxrender.values.eta_to_metal")
def metal_k(_unused: Any, name: Any = None) -> Any:
    """Lux metal `name` preset -> k (the name comes as the argument).

    Domain: as metal_eta, for k: the five preset names exact or as LuxCore's RGB (amorphous carbon), anything else
    aluminium (reported)."""
    return _metal(name, 1)


@converter(inverse=metal_eta)
def eta_to_metal(eta: Any, *_: Any) -> Any:
    """A canonical named conductor eta -> the Lux metal preset name.

    Domain: a canonical named conductor metal-Al/Ag/Au/Cu-eta -> aluminium, silver, gold, copper: exact; any other
    eta (rgb, spectra, other metals) raises ValueError, so that the rule's fallback (luxrender.fresnel.nk_to_lux) writes it."""
    if isinstance(eta, dict) and "named" in eta:
        sym = str(eta["named"]).split("-")[1] if str(eta["named"]).count("-") >= 2 else ""
        for k, v in _METAL_PRESETS.items():
            if v == sym and k != "aluminum":
                return k
    raise ValueError(f"no Lux metal preset for {eta!r}")


def _f0(index: float) -> float:
    return ((index - 1.0) / (index + 1.0)) ** 2


@converter(inverse="luxrender.values.ks_unscaled")
def glossy_ks(Ks: Any, index: Any = 0.0) -> Any:
    """Lux glossy Ks: when `index` > 0 the specular colour is Ks * ((index - 1) / (index + 1))^2
    (Lux materials/glossy2.cpp).

    Domain: Ks a number or colour, any finite index: index <= 0 keeps Ks, index > 0 multiplies it by ((index - 1) /
    (index + 1))^2 (exact; a negative Ks is kept). A textured Ks with index > 0 is kept without the factor,
    reported."""
    n = _num(index, 0.0)
    if isinstance(Ks, dict) and "texture" in Ks:
        return Ks if n <= 0 else Approx(Ks, "a textured Ks with an index is kept without the Fresnel factor")
    return Ks if n <= 0 else _times(Ks, _f0(n))


@converter(inverse=glossy_ks)
def ks_unscaled(Ks: Any, index: Any = 0.0) -> Any:
    """Canonical specular reflectance -> Lux glossy Ks written with index 0.

    Domain: any canonical specular value, passed unchanged (exact; Lux is written with index 0)."""
    return Ks


@converter(inverse="luxrender.values.ior_to_index")
def coating_ior(index: Any, Ks: Any = 1.0) -> Any:
    """Lux glossycoating (index, Ks) -> a coat IOR: `index` when > 0 (with Ks 1 that is exact at normal
    incidence), else the IOR whose F0 is the mean of Ks: n = (1 + sqrt F0) / (1 - sqrt F0).

    Domain: index > 0: that IOR, exact when Ks is 1 (else reported: Ks is not kept). index <= 0: the IOR whose
    normal reflectance is the mean of Ks, F0 clamped to [1e-6, 0.999] (IOR in [1.002, 4.0e3]), always approximated;
    a textured Ks gives 1.5 (reported). Round trip with ior_to_index: exact."""
    n = _num(index, 0.0)
    if n > 0:
        ks = _num(Ks, 1.0) if not (isinstance(Ks, dict) and "texture" in Ks) else None
        return n if ks is not None and abs(ks - 1.0) < 1e-9 else Approx(n, "the coat's Ks factor is not kept")
    if isinstance(Ks, dict) and "texture" in Ks:
        return Approx(1.5, "a textured coat Ks is not converted; IOR 1.5")
    f0 = min(max(_num(Ks, 1.0), 1e-6), 0.999)
    r = math.sqrt(f0)
    return Approx((1 + r) / (1 - r), "the coat's specular colour becomes the IOR of equal normal reflectance")


@converter(inverse=coating_ior)
def ior_to_index(ior: Any, *_: Any) -> Any:
    """Canonical coat IOR -> Lux glossycoating `index` (written with Ks 1).

    Domain: any canonical coat IOR (a number; None gives 1.5): passed as the index, exact."""
    return _num(ior, 1.5)


@converter(inverse="luxrender.values.unsupported")
def approx_eta(Ks: Any) -> Any:
    """shinymetal's colour -> an eta of that normal reflectance with the k below (LuxCore fresnelapproxn,
    src/slg/textures/fresnel/fresneltexture.cpp ApproxN: n = (1 + sqrt R) / (1 - sqrt R)).

    Domain: shinymetal's Ks, a number or colour: R clamped to [0, 0.999] as LuxCore does, eta = (1 + sqrt R) / (1 -
    sqrt R) in [1, 4.0e3]; always approximated (a textured Ks gives 0.2); finite for any finite input."""
    return _approx_nk(Ks, 0)


@converter(inverse="luxrender.values.unsupported")
def approx_k(Ks: Any) -> Any:
    """shinymetal's colour -> k = 2 sqrt(R / (1 - R)) (LuxCore src/slg/textures/fresnel/fresneltexture.cpp ApproxK).

    Domain: as approx_eta: k = 2 sqrt(R / (1 - R)) in [0, 63.2] of R clamped to [0, 0.999]; always approximated (a
    textured Ks gives 3)."""
    return _approx_nk(Ks, 1)


def _approx_nk(Ks: Any, which: int) -> Any:
    if isinstance(Ks, dict) and "texture" in Ks:
        return Approx({"rgb": [0.2, 0.2, 0.2] if which == 0 else [3.0, 3.0, 3.0]}, "a textured colour is not converted")
    if isinstance(Ks, dict) and "rgb" in Ks:
        R = np.asarray(Ks["rgb"], dtype=np.float64)
    else:
        R = np.full(3, _num(Ks, 1.0))
    R = np.clip(R, 0.0, 0.999)
    v = (1 + np.sqrt(R)) / (1 - np.sqrt(R)) if which == 0 else 2 * np.sqrt(R / (1 - R))
    return Approx({"rgb": [float(x) for x in v]}, "shinymetal's colours become an approximate complex IOR")


@converter
def unsupported(*_: Any) -> Any:
    """No inverse: the target writes another material.

    Domain: none: it has no inverse and always raises ValueError (the export writes another material)."""
    raise ValueError("this Lux parameter is not written on export")


@converter(inverse="luxrender.values.gamma_out")
def gamma(g: Any) -> float:
    """imagemap gamma -> canonical gamma: Lux 1.x decodes every texel by the pure power law (gain * texel)^gamma
    (core/mipmap.h), default 1.

    Domain: any number (exact, a float); a non-number raises ValueError. Round trip with gamma_out exact."""
    return _as_float(g, "imagemap gamma")


@converter(inverse=gamma)
def gamma_out(g: Any, *_: Any) -> Any:
    """Canonical gamma -> Lux 1.x's power law: a named curve ("srgb", Mitsuba's and pbrt's 8-bit decoding) is
    written as gamma 2.2, which the sRGB curve approximates (Lux has no sRGB curve: core/mipmap.h).

    Domain: a number (exact) or a named curve (gamma 2.2, reported); round trip with gamma exact for numbers."""
    if isinstance(g, str):
        return Approx(2.2, f"Lux 1.x decodes image maps by a pure power law; the {g} curve is written as gamma 2.2")
    return _as_float(g, "image gamma")


@converter(inverse="luxrender.values.scale_to_gain")
def gain_to_scale(g: Any, gamma: Any = 1.0) -> Any:
    """Lux imagemap value = (gain * texel)^gamma (core/mipmap.h), so canonical scale = gain^gamma.

    Domain: gain >= 0, gamma >= 0 (exact). A negative gain (a negative power of it is not real) is clamped
    to 0 and a negative gamma to 0 (Lux's gamma 0 makes every texel 1), both reported."""
    gm, gv = _num(gamma, 1.0), _num(g, 1.0)
    reasons = []
    if gv < 0:
        gv = 0.0
        reasons.append("a negative image gain clamped to 0")
    if gm < 0:
        gm = 0.0
        reasons.append("a negative image gamma clamped to 0")
    with np.errstate(over="ignore"):
        res = float(np.float64(gv) ** gm)  # 0^0 = 1, as Lux's pow() gives it
    if not math.isfinite(res):
        res = 1.0e300
        reasons.append("the image scale gain^gamma overflows; clamped to 1e300")
    return Approx(res, "; ".join(reasons)) if reasons else res


@converter(inverse=gain_to_scale)
def scale_to_gain(scale: Any, gamma: Any = 1.0) -> Any:
    """Canonical scale -> Lux gain = scale^(1/gamma).

    Domain: scale >= 0, gamma > 0: exact (round trip with gain_to_scale 1e-9 relative for gamma >= 0.05,
    tests/properties/test_properties.py). A negative scale, which no gain gives (Lux computes (gain * texel)^gamma), is
    clamped to 0 (gain 0: black); a gamma of 0 or less has no inverse and the scale is written as the gain (for
    gamma 1); a gain above 1e300 is clamped to 1e300; all reported."""
    gm = _num(gamma, 1.0)
    s = _num(scale, 1.0)
    neg = None
    if s < 0:
        s, neg = 0.0, f"a negative image scale ({s:g}) has no Lux gain ((gain x texel)^gamma is never negative); gain 0"
    if not gm > 0:
        why = f"an image gamma of {gm:g} has no inverse; the gain is written for gamma 1"
        return Approx(s, f"{neg}; {why}" if neg else why)
    with np.errstate(over="ignore"):
        g = float(np.float64(s) ** (1.0 / gm))
    if not math.isfinite(g):
        why = "the Lux gain scale^(1/gamma) overflows; clamped to 1e300"
        return Approx(1.0e300, f"{neg}; {why}" if neg else why)
    return Approx(g, neg) if neg else g


_FILTERS = {"bilinear": "bilinear", "mipmap_trilinear": "trilinear", "mipmap_ewa": "ewa", "nearest": "nearest"}


@converter(inverse="luxrender.values.filter_to_type")
def filtertype(v: Any) -> Any:
    """Lux imagemap filtertype -> canonical filter (Lux textures/imagemap.cpp).

    Domain: the names bilinear (default), mipmap_trilinear, mipmap_ewa, nearest, exact; any other name is bilinear,
    reported."""
    key = str(v or "bilinear")
    if key in _FILTERS:
        return _FILTERS[key]
    return Approx("bilinear", f"filter type {key!r} unknown; bilinear")


@converter(inverse=filtertype)
def filter_to_type(v: Any) -> Any:
    """Canonical filter -> Lux filtertype.

    Domain: the canonical names bilinear, trilinear, ewa, nearest (exact); any other is written bilinear (not
    reported)."""
    inv = {b: a for a, b in _FILTERS.items()}
    return inv.get(str(v), "bilinear")


@converter(inverse="luxrender.values.wrap_to_lux")
def wrap(v: Any) -> Any:
    """Lux imagemap wrap (repeat black white clamp) -> canonical wrap; white becomes `one`.

    Domain: the names repeat (default), black, white (canonical one), clamp, exact; any other name is repeat,
    reported."""
    key = str(v or "repeat")
    return {"repeat": "repeat", "black": "black", "white": "one", "clamp": "clamp"}.get(
        key, Approx("repeat", f"wrap {key!r} unknown; repeat"))


@converter(inverse=wrap)
def wrap_to_lux(v: Any) -> Any:
    """Canonical wrap -> Lux wrap (mirror is not in Lux: repeat, approximated).

    Domain: the canonical names repeat, black, one, clamp, exact; any other (mirror) is repeat, reported."""
    key = str(v or "repeat")
    m = {"repeat": "repeat", "black": "black", "one": "white", "clamp": "clamp"}
    return m[key] if key in m else Approx("repeat", f"Lux image maps have no {key!r} wrap; repeat")


@converter(inverse="luxrender.values.uv_flip")
def uv_flip(uv: Any) -> Any:
    """Lux inline uvs (t = 0 at the image's top row, Lux textures/imagemap.cpp) <-> canonical uvs (v = 0 at the bottom):
    (u, v) -> (u, 1 - v), as N x 2 rows.

    Domain: any even count of finite numbers (N x 2 rows): (u, v) -> (u, 1 - v), exact to rounding (round trip with
    uv_unflip 1e-9 absolute at |v| <= 1e6); an odd count raises ValueError."""
    a = np.asarray(uv, dtype=np.float64)
    a = a.reshape(-1, 2).copy()
    a[:, 1] = 1.0 - a[:, 1]
    return a


@converter(inverse=uv_flip)
def uv_unflip(uv: Any) -> Any:
    """Canonical uvs -> Lux's flat uv list with v -> 1 - v.

    Domain: canonical N x 2 uvs: (u, 1 - v) flattened, as uv_flip (round trip 1e-9 absolute at |v| <= 1e6)."""
    return uv_flip(uv).reshape(-1)


@converter(inverse="common.values.flat")
def mesh_indices(tri: Any, indices: Any = None, quads: Any = None) -> np.ndarray:
    """Lux mesh `triindices` (or `indices`) plus `quadindices` split in two -> canonical F x 3 indices
    (Lux shapes/mesh.cpp).

    Domain: integer triindices/indices (a multiple of 3) and quadindices (a multiple of 4, each split into two
    triangles): exact; a mesh with no indices at all, or a count not a multiple, raises ValueError."""
    t = tri if tri is not None and np.size(tri) else indices
    faces = lux_mesh_triangles(t, quads)
    if not len(faces):
        raise ValueError("a Lux mesh needs triindices, indices or quadindices")
    return faces


@converter(inverse="luxrender.values.gray_color")
def mean(v: Any) -> Any:
    """A Lux colour given where the canonical value is a number (the medium's g) -> its mean.

    Domain: a number (exact) or an rgb colour (its mean, exact to rounding: 1e-12 relative); a textured value
    becomes 0, reported."""
    if isinstance(v, dict) and "rgb" in v:
        return float(np.mean(v["rgb"]))
    if isinstance(v, dict):
        return Approx(0.0, "a textured value is not converted")
    return _num(v, 0.0)


@converter(inverse=mean)
def gray_color(v: Any) -> Any:
    """A canonical number -> a Lux grey colour.

    Domain: a finite number -> an rgb grey of it, exact."""
    return {"rgb": [float(v)] * 3}


@converter(inverse="luxrender.values.sigma_scaled")
def sigma(v: Any) -> Any:
    """Lux volume coefficients are canonical as they are (per scene unit).

    Domain: any canonical coefficient value, unchanged (exact): Lux volume coefficients are per scene unit."""
    return v


@converter(inverse=sigma)
def sigma_scaled(v: Any, scale: Any = 1.0) -> Any:
    """Canonical sigma times the medium's scale: Lux volumes have no scale parameter.

    Domain: any coefficient value (number, rgb, spectrum) and finite scale: the product, exact (round trip 1e-12
    relative, tests/properties/test_properties.py)."""
    return _times(v, _num(scale, 1.0))


@converter(inverse="luxrender.values.world_to_sky")
def sky_to_world(ctm: Any) -> np.ndarray:
    """Lux sky lights have local +Z as zenith (Lux lights/sky.cpp); the canonical sky frame is Mitsuba 0.6's, +Y up:
    to_world = CTM @ Rx(90) (y -> z).

    Domain: any 4x4 matrix: CTM x Rx(90), exact to rounding; mirrors and singular CTMs pass through unchanged in
    kind (round trip with world_to_sky 1e-15 relative)."""
    return np.asarray(ctm, dtype=np.float64) @ transforms.rotate(90.0, (1.0, 0.0, 0.0))


@converter(inverse=sky_to_world)
def world_to_sky(to_world: Any) -> np.ndarray:
    """Canonical sky to_world -> the Lux CTM at the LightSource.

    Domain: any 4x4 matrix: to_world x Rx(-90), exact to rounding (round trip 1e-15 relative)."""
    return np.asarray(to_world, dtype=np.float64) @ transforms.rotate(-90.0, (1.0, 0.0, 0.0))


# Lux 1.x sky and sky2 default sundir (lights/sky.cpp, sky2.cpp CreateLight: FindOneVector("sundir",
# Vector(0,0,1))); the sun light's own default is (0, 0, -1) (lights/sun.cpp), which the rule table gives as
# its default. A zero sundir has no direction: Lux normalises it to NaN (sun.cpp Normalize(LightToWorld *
# lightDir); sky.cpp discards Normalize's result and keeps the zero vector), so the sky's default stands in.
SUNDIR_DEFAULT = (0.0, 0.0, 1.0)


_ZERO_SUNDIR = ("a zero sundir has no direction (Lux makes it NaN: lights/sun.cpp, sky.cpp); Lux's sky default "
                "sundir (0, 0, 1) instead")


def _unit(v: np.ndarray) -> np.ndarray | None:
    """v / |v| computed without overflow or underflow; None for a zero vector."""
    big = float(np.max(np.abs(v)))
    if not big > 0:
        return None
    w = v / big
    return w / np.linalg.norm(w)


@converter(inverse="luxrender.values.direction_to_sundir")
def sun_direction(sundir: Any, ctm: Any = None) -> list | Approx:
    """Lux `sundir` (towards the sun, light space) -> canonical world `sun_direction` = normalize(CTM sundir).

    Domain: any finite 3-vector and 4x4 CTM: exact (unit length to 1e-12). A zero sundir is Lux's sky default
    (0, 0, 1) (reported); a sundir the CTM maps to zero (in a singular CTM's null space) goes through the CTM
    with its smallest singular values raised to 1e-12 of the largest (_common.condition_clamped), reported.
    Not 3 numbers, a CTM not 16, or non-finite raises ValueError."""
    d = as_vec3(sundir, "sundir")
    m = np.eye(4) if ctm is None else as_matrix4(ctm, "sun light transform")
    reasons = []
    if _unit(d) is None:
        d = np.asarray(SUNDIR_DEFAULT)
        reasons.append(_ZERO_SUNDIR)
    lin = m[:3, :3]
    scale = float(np.max(np.abs(lin)))
    w = _unit((lin / scale) @ _unit(d)) if scale > 0 else None
    if w is None:
        fixed, cond = condition_clamped(lin / scale if scale > 0 else lin)
        w = _unit(fixed @ _unit(d))
        reasons.append(f"the sun light transform (condition {cond:.3g}) maps sundir to zero; its smallest singular "
                       "values were raised to 1e-12 of the largest")
    res = [float(x) for x in w]
    return Approx(res, "; ".join(reasons)) if reasons else res


@converter(inverse=sun_direction)
def direction_to_sundir(direction: Any, ctm: Any = None) -> list | Approx:
    """Canonical world sun direction -> Lux `sundir` in the space of the LightSource's CTM.

    Domain: any finite 3-vector and 4x4 CTM; exact (unit length) for a CTM of condition number <= 1e12. A singular
    or ill-conditioned CTM is inverted through _common.invert4_clamped, a zero direction is written as Lux's sky
    default sundir (0, 0, 1), both reported; not 3 numbers or a CTM not 16 raises ValueError. Round trip with
    sun_direction: 1e-9 x condition number (tests/properties/test_properties_frames.py)."""
    d = as_vec3(direction, "sun direction")
    if _unit(d) is None:
        return Approx(list(SUNDIR_DEFAULT), _ZERO_SUNDIR)
    why = None
    if ctm is not None:
        inv, why = invert4_clamped(ctm, "sun light transform")
        lin = inv[:3, :3]
        d = (lin / float(np.max(np.abs(lin)))) @ _unit(d)
    u = _unit(d)  # an invertible linear part maps a nonzero vector to a nonzero one
    res = [float(x) for x in u]
    return Approx(res, why) if why else res


@converter(inverse="luxrender.values.format_to_exr")
def exr_to_format(write_exr: Any) -> str:
    """fleximage writes a PNG by default and an EXR with `write_exr` true (Lux film/fleximage.cpp).

    Domain: write_exr true (a bool or the string true, any case) gives exr; anything else png. Exact."""
    return "exr" if write_exr is True or str(write_exr).lower() == "true" else "png"


@converter(inverse=exr_to_format)
def format_to_exr(fmt: Any) -> Any:
    """Canonical file format -> fleximage `write_exr` (a PNG is written anyway).

    Domain: the canonical formats png and exr, exact; hdr and pfm are written as EXR, any other as PNG, both
    reported."""
    f = str(fmt or "png")
    if f in ("exr", "png"):
        return f == "exr"
    return Approx(f in ("hdr", "pfm"), f"fleximage writes PNG, TGA or EXR, not {f}")


@converter(inverse="luxrender.values.count_to_pixelsamples")
def sample_count(pixelsamples: Any, haltspp: Any = None) -> Any:
    """Lux renders progressively; the film's `haltspp` (when > 0) is the samples per pixel, else the
    sampler's pixelsamples per pass stands for it (approximated).

    Domain: haltspp > 0 (rounded down, at least 1): exact; otherwise pixelsamples (default 4; below 1 raised to 1)
    taken as the count, always reported (Lux renders until stopped)."""
    h = _num(haltspp, -1.0)
    if h > 0:
        return max(int(h), 1)
    n = int(_num(pixelsamples, 4))
    why = "Lux renders until stopped; pixelsamples per pass taken as the count"
    if n < 1:
        n, why = 1, f"{why}; pixelsamples {n} raised to 1"
    return Approx(n, why)


@converter(inverse=sample_count)
def count_to_pixelsamples(count: Any, *_: Any) -> Any:
    """Canonical samples per pixel -> the sampler's pixelsamples (the film's haltspp stops the render there).

    Domain: a sample count >= 1: exact (rounded down); a count below 1 is written as 1, reported."""
    n = int(_num(count, 4))
    if n < 1:
        return Approx(1, f"a sample count of {n} written as pixelsamples 1 (a sampler pass takes at least one)")
    return n


@converter(inverse="luxrender.values.haltspp")
def haltspp(count: Any = None, *_: Any) -> Any:
    """The film's haltspp on export: the canonical sample count, so Lux stops where the source would.

    Domain: a sample count (rounded down) or None (-1: no halt): exact."""
    return int(_num(count, -1)) if count is not None else -1


@converter(inverse=unsupported)
def shinymetal_nk(Ks: Any) -> Any:
    """shinymetal's glossy colour Ks -> (eta, k) of a conductor with that normal reflectance (the
    approximation LuxCore's fresnelapproxn/k make, src/slg/textures/fresnel/fresneltexture.cpp).

    Domain: as approx_eta and approx_k together: (eta, k) of R = Ks clamped to [0, 0.999]; always approximated;
    finite for any finite Ks."""
    eta, k = _approx_nk(Ks, 0), _approx_nk(Ks, 1)
    return Approx((eta.value, k.value), eta.reason)


@converter(inverse="luxrender.values.ior_over_ext")
def index(v: Any) -> Any:
    """Lux glass `index` -> canonical int_ior (exterior vacuum); a textured index (a constant texture in
    many exports) is not followed: 1.5, Lux's default, approximated.

    Domain: a finite number, exact; a textured index is 1.5 (Lux's default), reported. Round trip with ior_over_ext
    (exterior 1): exact."""
    if isinstance(v, dict):
        return Approx(1.5, "a textured glass index is not converted; 1.5 (Lux's default)")
    return float(v)


@converter(inverse=index)
def ior_over_ext(int_ior: Any, ext_ior: Any = 1.0, *_: Any) -> Any:
    """Canonical int_ior / ext_ior -> Lux glass `index` (Lux glass sits in vacuum).

    Domain: finite int_ior and ext_ior > 0: int_ior / ext_ior, exact to rounding (1e-12 relative); an ext_ior <= 0
    is taken as vacuum (the index is int_ior) and an overflowing quotient is clamped to the largest float, both
    reported."""
    e = _num(ext_ior, 1.0)
    n = _num(int_ior, 1.5)
    if not e > 0:
        return Approx(n, f"an exterior IOR of {e:g} is no medium; vacuum (1) outside instead")
    r = n / e
    if not math.isfinite(r):
        return Approx(math.copysign(float(np.finfo(np.float64).max), n),
                      "the relative IOR overflows; clamped to the largest float")
    return r


@converter(inverse="luxrender.values.blackbody_to_color")
def color_to_blackbody(v: Any) -> Any:
    """Never used on import (Lux has no blackbody type); the inverse writes blackbodies as colours.

    Domain: never used on import: passes its value unchanged (exact)."""
    return v


@converter(inverse=color_to_blackbody)
def blackbody_to_color(v: Any) -> Any:
    """A canonical blackbody (scale x Planck radiance) -> a Lux colour (linear sRGB of the emission,
    CIE 1931 fit): Lux 1.x has no blackbody parameter type, only a blackbody texture (Lux core/paramset.cpp,
    textures/blackbody.cpp).

    Domain: a canonical blackbody {blackbody: T, scale: s}, any finite T and s: the linear sRGB of s x Planck(T)
    (CIE 1931 fit), always approximated. T <= 0 or s = 0 is black; T clamped into [1, 1e7] K
    (spectrum.clamp_temperature); below ~30 K Planck's law underflows to black; an overflowing colour is clamped to
    the largest float; all reported."""
    t, black, why = clamp_temperature(v["blackbody"])
    reason = _join(f"blackbody {v['blackbody']} K written as an RGB colour", why)
    scale = float(v.get("scale", 1.0))
    if black or scale == 0:
        return Approx([0.0, 0.0, 0.0], reason)
    lam = np.asarray(LAMBDAS, dtype=np.float64)
    b = np.asarray(planck(lam, t), dtype=np.float64)
    peak = float(np.max(b))
    if not peak > 0:  # below ~30 K Planck's law underflows in the visible: black
        return Approx([0.0, 0.0, 0.0], reason)
    # the colour of B / peak, times scale x peak: no overflow inside the reduction, only (maybe) in the product
    red = spectrum_to_rgb(np.stack([lam, b / peak], axis=1), illuminant=True)
    rgb = np.asarray(red.value, dtype=np.float64)
    if "negative" in str(getattr(red, "reason", "")):
        reason = _join(reason, "negative components clamped to 0")
    with np.errstate(over="ignore"):
        res = rgb * (scale * peak)
    if not np.all(np.isfinite(res)):
        big = float(np.finfo(np.float64).max)
        res = np.clip(np.nan_to_num(res, nan=0.0, posinf=big, neginf=-big), -big, big)
        reason = _join(reason, "the colour overflows; clamped to the largest float")
    return Approx([float(x) for x in res], reason)


@converter(inverse="luxrender.values.spectrum_to_color")
def color_to_spectrum(v: Any) -> Any:
    """Never used on import (Lux has no spectrum type); the inverse writes sampled spectra as colours.

    Domain: never used on import: passes its value unchanged (exact)."""
    return v


@converter(inverse=color_to_spectrum)
def spectrum_to_color(v: Any) -> Any:
    """A canonical sampled spectrum -> a Lux colour (reflectance-style reduction, CIE 1931 fit).

    Domain: a canonical sampled spectrum [[nm, value], ...]: its RGB (reflectance-style reduction,
    common.color.spectrum_to_rgb), always approximated; an unreadable spectrum raises ValueError there."""
    rgb = spectrum_to_rgb(v["spectrum"])
    return Approx([float(x) for x in rgb.value], rgb.reason)
