"""Converters for what Mitsuba 3 reads differently from 0.6 (mitsuba-renderer/mitsuba3 src/core/parser.cpp
upgrade_from_v1 and the plugins under src/, files named per function).

Each pair is named in rules/mitsuba-3*.yaml: the forward one runs on import (Mitsuba 3 ->
canonical), its inverse on export. Mitsuba 3 refuses what it does not understand (an RGB
reflectance above 1, a png film, an ewa filter), so the export side clamps or substitutes
and says so in an Approx.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from . import Approx, converter

# -- film ------------------------------------------------------------------------------

_HDR_FORMATS = {"exr": "openexr", "hdr": "rgbe", "pfm": "pfm"}
_FROM_3 = {"openexr": "exr", "exr": "exr", "rgbe": "hdr", "pfm": "pfm"}


@converter("film.mitsuba3_format", inverse="film.format_to_mitsuba3")
def mitsuba3_format(v: Any) -> str:
    """Mitsuba 3 hdrfilm `file_format` (openexr/exr, rgbe, pfm) as a canonical file format.

    Domain: any name, lowercased: openexr or exr -> exr, rgbe -> hdr, pfm -> pfm; any other name passes through
    lowercased. Exact; round trip with format_to_mitsuba3 exact for exr, hdr, pfm."""
    return _FROM_3.get(str(v).lower(), str(v).lower())


@converter("film.format_to_mitsuba3", inverse="film.mitsuba3_format")
def format_to_mitsuba3(v: Any) -> Any:
    """A canonical file format as hdrfilm's: Mitsuba 3 writes only OpenEXR, RGBE and PFM
    (src/films/hdrfilm.cpp), so an 8-bit format becomes OpenEXR.

    Domain: the canonical formats exr, hdr, pfm (exact: openexr, rgbe, pfm); any other (png, jpeg, tga...) becomes
    openexr, reported."""
    fmt = str(v).lower()
    if fmt in _HDR_FORMATS:
        return _HDR_FORMATS[fmt]
    return Approx("openexr", f"Mitsuba 3's hdrfilm writes only OpenEXR, RGBE and PFM; {fmt} becomes OpenEXR "
                             "(tone-map the result to get a {fmt} image)".replace("{fmt}", fmt))


# -- bounded colours ------------------------------------------------------------------------

def _clamp01(v: Any) -> Any:
    """v with every RGB component (or a plain number) clamped to [0, 1]; other values unchanged."""
    if isinstance(v, bool):
        return v
    if isinstance(v, (int, float, np.integer, np.floating)):
        return min(max(float(v), 0.0), 1.0)
    if isinstance(v, dict) and "rgb" in v:
        return {"rgb": [min(max(float(c), 0.0), 1.0) for c in v["rgb"]]}
    if isinstance(v, (list, tuple, np.ndarray)) and np.size(v) in (1, 3):
        return [min(max(float(c), 0.0), 1.0) for c in np.asarray(v, dtype=np.float64).reshape(-1)]
    return v


@converter("value.mitsuba3_reflectance", inverse="value.to_mitsuba3_reflectance")
def mitsuba3_reflectance(v: Any) -> Any:
    """A Mitsuba 3 reflectance-like value (bounded to [0, 1] by Mitsuba 3 itself) unchanged.

    Domain: any value, unchanged (exact): Mitsuba 3 itself bounds reflectances to [0, 1]."""
    return v


@converter("value.to_mitsuba3_reflectance", inverse="value.mitsuba3_reflectance")
def to_mitsuba3_reflectance(v: Any, *_: Any) -> Any:
    """A reflectance for Mitsuba 3, which refuses RGB values outside [0, 1] for non-emitters
    ("Invalid RGB reflectance value", src/spectra/srgb.cpp): clamped.

    Domain: a number, an rgb value or a list of 1 or 3 numbers: components clamped to [0, 1] (Mitsuba 3 refuses
    others), reported when a component changed; textures and spectra pass unchanged. Round trip exact inside [0, 1]."""
    out = _clamp01(v)
    if out is not v and out != v:
        return Approx(out, "Mitsuba 3 refuses reflectances outside [0, 1]; clamped")
    return out


# -- texture filtering ------------------------------------------------------------------------

@converter("texture.mitsuba3_filter", inverse="texture.filter_to_mitsuba3")
def mitsuba3_filter(v: Any) -> str:
    """Mitsuba 3 bitmap `filter_type` (bilinear, nearest) as the canonical filter name.

    Domain: any name, lowercased (bilinear, nearest): exact."""
    return str(v).lower()


@converter("texture.filter_to_mitsuba3", inverse="texture.mitsuba3_filter")
def filter_to_mitsuba3(v: Any) -> Any:
    """A canonical texture filter as Mitsuba 3's: only bilinear and nearest exist
    (src/textures/bitmap.cpp); MIP-mapped filters (ewa, trilinear) become bilinear.

    Domain: bilinear and nearest, exact; any other filter (ewa, trilinear, ...) becomes bilinear, reported."""
    name = str(v).lower()
    if name in ("bilinear", "nearest"):
        return name
    return Approx("bilinear", f"Mitsuba 3 bitmaps filter bilinearly or not at all; {name} becomes bilinear")


# -- homogeneous media: sigma_t and albedo, with RGB limits --------------------------------------

def _rgb(v: Any) -> np.ndarray | None:
    """A constant medium coefficient as an RGB triple (None for textures or spectra)."""
    if v is None:
        return np.zeros(3)
    if isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool):
        return np.full(3, float(v))
    if isinstance(v, dict) and "rgb" in v:
        return np.asarray(v["rgb"], dtype=np.float64).reshape(3)
    if isinstance(v, (list, tuple, np.ndarray)) and np.size(v) in (1, 3):
        return np.resize(np.asarray(v, dtype=np.float64).reshape(-1), 3)
    return None


def _colour(a: np.ndarray) -> Any:
    """An RGB triple as a canonical value: a plain number when gray."""
    a = np.asarray(a, dtype=np.float64)
    return float(a[0]) if np.all(a == a[0]) else {"rgb": [float(c) for c in a]}


def _sigma_t(sigma_a: Any, sigma_s: Any) -> tuple[np.ndarray, np.ndarray]:
    a, s = _rgb(sigma_a), _rgb(sigma_s)
    if a is None or s is None:
        raise ValueError("a spectral or textured extinction cannot be written as Mitsuba 3 sigma_t/albedo")
    return a + s, s


@converter("medium.mitsuba3_sigma", inverse="medium.to_mitsuba3_sigma_t")
def mitsuba3_sigma(sigma_t: Any, albedo: Any = None, scale: Any = None) -> tuple:
    """Mitsuba 3 homogeneous sigma_t, albedo, scale -> canonical (sigma_a, sigma_s, scale):
    sigma_s = albedo * sigma_t, sigma_a = sigma_t - sigma_s (src/media/homogeneous.cpp).

    Domain: sigma_t and albedo as numbers, rgb values or 1/3-number lists (albedo default 0.75, scale default 1),
    any finite values: sigma_s = albedo x sigma_t, sigma_a = sigma_t - sigma_s, exact to rounding (an albedo outside
    [0, 1] is kept: Mitsuba 3 computes the same). A textured or spectral coefficient raises ValueError. Round trip
    with the to_mitsuba3 side: sigma x scale to 1e-9 of the largest coefficient (tests/properties/test_properties_values.py)."""
    t = _rgb(sigma_t)
    al = _rgb(0.75 if albedo is None else albedo)
    sc = 1.0 if scale is None else float(scale)
    if t is None or al is None:
        raise ValueError("textured or spectral homogeneous coefficients are not converted")
    return _colour(t * (1.0 - al)), _colour(t * al), sc


def _normaliser(t: np.ndarray) -> float:
    """The factor Mitsuba 3's `scale` must carry so that sigma_t fits the [0, 1] RGB range."""
    m = float(np.max(t))
    return m if m > 1.0 else 1.0


@converter("medium.to_mitsuba3_sigma_t", inverse="medium.mitsuba3_sigma")
def to_mitsuba3_sigma_t(sigma_a: Any, sigma_s: Any = None, scale: Any = None, *_: Any) -> Any:
    """Canonical sigma_a + sigma_s as Mitsuba 3 sigma_t, divided by its largest component when
    that is above 1 (Mitsuba 3 refuses RGB sigma_t above 1: src/spectra/srgb.cpp); `scale` takes
    the factor (medium.to_mitsuba3_scale).

    Domain: sigma_a and sigma_s as numbers, rgb values or 1/3-number lists (None is 0): sigma_t = sigma_a + sigma_s,
    divided by its largest component when that is above 1 (Mitsuba 3 refuses RGB above 1; to_mitsuba3_scale takes
    the factor), exact to rounding. A textured or spectral coefficient raises ValueError."""
    t, _ = _sigma_t(sigma_a, sigma_s)
    return _colour(t / _normaliser(t))


@converter("medium.mitsuba3_albedo", inverse="medium.to_mitsuba3_albedo")
def mitsuba3_albedo(v: Any) -> Any:
    """Import side of the albedo: handled by medium.mitsuba3_sigma.

    Domain: any value, unchanged (exact): mitsuba3_sigma does the work."""
    return v


@converter("medium.to_mitsuba3_albedo", inverse="medium.mitsuba3_albedo")
def to_mitsuba3_albedo(sigma_a: Any, sigma_s: Any = None, *_: Any) -> Any:
    """Single-scattering albedo sigma_s / sigma_t (0 where the medium does not extinguish).

    Domain: as to_mitsuba3_sigma_t: sigma_s / sigma_t where sigma_t > 0, 0 elsewhere (a medium that does not
    extinguish); an albedo outside [0, 1] (a negative coefficient) is clamped into it, reported. Textured or
    spectral raises ValueError."""
    t, s = _sigma_t(sigma_a, sigma_s)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        al = np.where(t > 0, s / np.where(t > 0, t, 1.0), 0.0)
    clipped = np.clip(al, 0.0, 1.0)
    if np.any(clipped != al):
        return Approx(_colour(clipped), "an albedo outside [0, 1] (a negative sigma_a or sigma_s) clamped into it")
    return _colour(clipped)


@converter("medium.mitsuba3_scale", inverse="medium.to_mitsuba3_scale")
def mitsuba3_scale(v: Any) -> float:
    """Import side of the scale: handled by medium.mitsuba3_sigma.

    Domain: a finite number, exact (mitsuba3_sigma does the work)."""
    return float(v)


@converter("medium.to_mitsuba3_scale", inverse="medium.mitsuba3_scale")
def to_mitsuba3_scale(sigma_a: Any, sigma_s: Any = None, scale: Any = None, *_: Any) -> float:
    """The canonical density scale times the factor taken out of sigma_t.

    Domain: as to_mitsuba3_sigma_t: the canonical scale (default 1) times the factor taken out of sigma_t, exact to
    rounding."""
    t, _ = _sigma_t(sigma_a, sigma_s)
    return (1.0 if scale is None else float(scale)) * _normaliser(t)


# -- sun and sky frames ------------------------------------------------------------------------

# Mitsuba 3's sunsky is Z-up with X towards north and puts the sun at sph_to_dir(theta, az - pi)
# (src/emitters/sunsky.cpp, include/mitsuba/render/sunsky.h sun_coordinates); 0.6's sky, sun and
# sunsky are Y-up and put it at (sin az sin t, cos t, -cos az sin t) (src/emitters/sunsky/sunmodel.h
# toSphere). Both compute az and t with the same Blanco-Muriel algorithm, so the 3 local frame maps
# onto the 0.6 (canonical) one by this matrix, a reflection (det -1): 0.6 x = -3 y, y = 3 z, z = 3 x.
_SKY_3_TO_06 = np.array([[0.0, -1.0, 0.0, 0.0],
                         [0.0, 0.0, 1.0, 0.0],
                         [1.0, 0.0, 0.0, 0.0],
                         [0.0, 0.0, 0.0, 1.0]])


@converter("light.mitsuba3_sky_to_world", inverse="light.sky_to_world_mitsuba3")
def mitsuba3_sky_to_world(m: Any) -> np.ndarray:
    """Mitsuba 3 sunsky to_world -> canonical sky to_world (0.6's Y-up frame, docs/canonical.md).

    Domain: any 4x4 matrix: to_world x a fixed signed permutation (det -1), exact (no rounding); round trip with
    sky_to_world_mitsuba3 exact."""
    return np.asarray(m, dtype=np.float64).reshape(4, 4) @ np.linalg.inv(_SKY_3_TO_06)


@converter("light.sky_to_world_mitsuba3", inverse="light.mitsuba3_sky_to_world")
def sky_to_world_mitsuba3(m: Any, *_: Any) -> np.ndarray:
    """Canonical sky to_world -> Mitsuba 3's, whose local frame is Z-up with X towards north.

    Domain: any 4x4 matrix: to_world x the signed permutation, exact; round trip exact."""
    return np.asarray(m, dtype=np.float64).reshape(4, 4) @ _SKY_3_TO_06


# -- blackbody ------------------------------------------------------------------------------------

_BB_NM = np.arange(360.0, 830.0 + 1e-9, 5.0)  # Mitsuba 3's blackbody range (wavelength_min/max)


@converter("value.mitsuba3_blackbody", inverse="value.blackbody_to_mitsuba3")
def mitsuba3_blackbody(v: Any) -> dict:
    """Mitsuba 3 `<spectrum type="blackbody">` temperature: absolute Planck radiance in
    W m^-2 sr^-1 nm^-1, no scale (src/spectra/blackbody.cpp): canonical as is.

    Domain: a temperature in [1, 1e7] K (a number, or the first of several): {blackbody: T, scale: 1}, exact.
    Mitsuba 3 does not check T (src/spectra/blackbody.cpp): T <= 0 renders black or negative, so it becomes
    {blackbody: 1, scale: 0}, and T outside [1, 1e7] K is clamped into it (spectrum.clamp_temperature), reported;
    a non-number raises ValueError."""
    from .spectrum import clamp_temperature

    a = np.asarray(v, dtype=np.float64).reshape(-1)
    t, black, why = clamp_temperature(a[:1])
    value = {"blackbody": t, "scale": 0.0 if black else 1.0}
    return Approx(value, why) if why else value


@converter("value.blackbody_to_mitsuba3", inverse="value.mitsuba3_blackbody")
def blackbody_to_mitsuba3(v: dict) -> dict:
    """A canonical blackbody for Mitsuba 3: the blackbody spectrum plugin when unscaled; it has
    no scale, so a scaled one becomes scale x Planck sampled every 5 nm over 360-830 nm
    (the plugin's own range; Mitsuba interpolates linearly between the samples).

    Domain: a canonical blackbody: scale 1 gives the blackbody plugin, exact for any T. Another scale is sampled (s
    x Planck every 5 nm over 360-830 nm, exact at the samples; Mitsuba interpolates linearly between them): T <= 0
    is black, T clamped into [1, 1e7] K (spectrum.clamp_temperature), an overflowing product clamped to the largest
    float, each reported. Round trip with mitsuba3_blackbody exact for scale 1."""
    from .spectrum import clamp_temperature, planck

    scale = float(v.get("scale", 1.0))
    if scale == 1.0:
        return {"blackbody": float(v["blackbody"]), "scale": 1.0}
    t, black, why = clamp_temperature(v["blackbody"])
    with np.errstate(over="ignore"):
        values = np.zeros_like(_BB_NM) if black else np.asarray(planck(_BB_NM, t), dtype=np.float64) * scale
    if not np.all(np.isfinite(values)):
        big = float(np.finfo(np.float64).max)
        values = np.clip(np.nan_to_num(values, nan=0.0, posinf=big, neginf=-big), -big, big)
        why = "; ".join(w for w in (why, "the scaled blackbody overflows; clamped to the largest float") if w)
    res = {"spectrum": np.stack([_BB_NM, values], axis=1).tolist()}
    return Approx(res, why) if why else res


# -- PLY faces --------------------------------------------------------------------------------------

@converter("mesh.mitsuba3_ply", inverse="mesh.to_mitsuba3_ply")
def mitsuba3_ply(v: Any) -> Any:
    """A PLY file Mitsuba 3 reads: unchanged (it holds triangles only).

    Domain: any mesh file value, unchanged (exact)."""
    return v


@converter("mesh.to_mitsuba3_ply", inverse="mesh.mitsuba3_ply")
def to_mitsuba3_ply(v: Any, *_: Any) -> Any:
    """A PLY file for Mitsuba 3, whose loader takes triangles only (src/shapes/ply.cpp): a file
    with quads or polygons (pbrt, Lux and LuxCore read them) is rewritten as triangle fans, exactly
    (same vertices; `transpiler.meshio.ply`), asked for as a generated.MeshFile; a triangle file is kept.

    Domain: a {file: path} value: a readable PLY with quads or polygons is rewritten as triangle fans (same
    vertices, exact) into the generated folder; a triangle PLY, another file type, a missing or unreadable file is
    kept unchanged (Mitsuba 3 gives its own error)."""
    from pathlib import Path

    from ..generated import MeshFile
    from ..meshes import is_generated_triangles
    from ..meshio.ply import ply_header, read_ply

    path = Path(v["file"]) if isinstance(v, dict) and "file" in v else None
    if path is None or path.suffix.lower() != ".ply" or is_generated_triangles(path) or not path.is_file():
        return v  # a file write_generated wrote holds triangles only: nothing to rewrite, no need to read it
    try:
        faces = next((e["count"] for e in ply_header(path)["elements"] if e["name"] == "face"), 0)
        mesh = read_ply(path)
    except ValueError:
        return v  # an unreadable file stays as it is: Mitsuba 3 gives its own error
    if mesh.n_triangles == faces:
        return v
    return {"file": MeshFile(mesh, path.stem)}  # written by the exporter (generated.fulfil)
