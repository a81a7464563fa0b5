"""Converters for what Mitsuba 3 reads differently from 0.6 (mitsuba-renderer/mitsuba3 src/core/parser.cpp
upgrade_from_v1 and the plugins under src/, files named per function).

Each pair is named in rules/mitsuba-3*.yaml: the forward one runs on import (Mitsuba 3 ->
canonical), its inverse on export. Mitsuba 3 refuses what it does not understand (an RGB
reflectance above 1, a png film, an ewa filter), so the export side clamps or substitutes
and says so in an Approx.
"""
from __future__ import annotations

from pathlib import Path, PurePosixPath
from typing import Any

import numpy as np

from ..generated import MeshFile
from ..meshes import is_generated_triangles
from ..meshio.ply import ply_header, read_ply, triangles_only
from . import Approx, converter
from .common.medium import coefficient_rgb, gray_or_rgb
from .common.spectrum import clamp_temperature, planck
from .common.values import SRGB_EXT


@converter(inverse="mitsuba_3.gamma_to_mitsuba3_raw")
def mitsuba3_raw_to_gamma(raw: Any, filename: Any = None) -> Any:
    """Mitsuba 3 bitmap `raw`: true reads values as stored (linear); false decodes sRGB for 8-bit formats
    and reads EXR/HDR as linear (Mitsuba 3 src/textures/bitmap.cpp).

    Domain: Mitsuba 3's raw bool: true is 1.0, false the file's default decoding ("srgb" for 8-bit formats, else
    1.0); exact."""
    if raw:
        return 1.0
    return texture_gamma_default(filename)


def texture_gamma_default(filename: Any) -> Any:
    ext = PurePosixPath(str(filename.get("file", "") if isinstance(filename, dict) else filename or "")).suffix.lower()
    return "srgb" if ext in SRGB_EXT else 1.0


@converter(inverse=mitsuba3_raw_to_gamma)
def gamma_to_mitsuba3_raw(gamma: Any, filename: Any = None) -> Any:
    """Canonical gamma as Mitsuba 3's raw flag: raw when the file's default decoding is not what is wanted.

    Domain: canonical gamma: the file's default decoding gives raw false, 1 or "linear" raw true, exact; any other
    gamma is approximated by sRGB (raw false), reported."""
    if gamma == texture_gamma_default(filename):
        return False
    if gamma == 1.0 or gamma == "linear":
        return True
    return Approx(False, f"Mitsuba 3 bitmaps decode sRGB or nothing; gamma {gamma} approximated by sRGB")


@converter(inverse="mitsuba_3.params_to_uv")
def to_uv_params(m: Any) -> tuple:
    """Mitsuba 3 `to_uv` (uv' = M (u, v, 1)) as (uscale, vscale, uoffset, voffset) when it has no rotation.

    Domain: a 4x4 to_uv (16 values): (uscale, vscale, uoffset, voffset), exact (round trip with mitsuba_3.params_to_uv
    exact); a rotation or shear (off-diagonal above 1e-12) is dropped, reported; a wrong count raises ValueError."""
    a = np.asarray(m, dtype=np.float64).reshape(4, 4)
    # A 3x3 to_uv read into a 4x4 keeps its translation in column 2, a translate element in column 3.
    out = (float(a[0, 0]), float(a[1, 1]), float(a[0, 2] + a[0, 3]), float(a[1, 2] + a[1, 3]))
    if abs(a[0, 1]) > 1e-12 or abs(a[1, 0]) > 1e-12:
        return Approx(out, "a rotated or sheared uv transform became its scale and offset")
    return out


@converter(inverse=to_uv_params)
def params_to_uv(us: Any, vs: Any, uo: Any, vo: Any, *_: Any) -> np.ndarray:
    """(uscale, vscale, uoffset, voffset) as a Mitsuba 3 to_uv matrix: uv * s + o (not Mitsuba's own upgrade,
    which computes (uv + o) * s: src/core/parser.cpp upgrade_from_v1).

    Domain: finite uscale, vscale (None: 1), uoffset, voffset (None: 0): a to_uv matrix, exact; round trip exact."""
    m = np.eye(4)
    m[0, 0], m[1, 1] = float(us if us is not None else 1), float(vs if vs is not None else 1)
    m[0, 3], m[1, 3] = float(uo or 0.0), float(vo or 0.0)
    return m


_HDR_FORMATS = {"exr": "openexr", "hdr": "rgbe", "pfm": "pfm"}


_FROM_3 = {"openexr": "exr", "exr": "exr", "rgbe": "hdr", "pfm": "pfm"}


@converter(inverse="mitsuba_3.format_to_mitsuba3")
def mitsuba3_format(v: Any) -> str:
    """Mitsuba 3 hdrfilm `file_format` (openexr/exr, rgbe, pfm) as a canonical file format.

    Domain: any name, lowercased: openexr or exr -> exr, rgbe -> hdr, pfm -> pfm; any other name passes through
    lowercased. Exact; round trip with format_to_mitsuba3 exact for exr, hdr, pfm."""
    return _FROM_3.get(str(v).lower(), str(v).lower())


@converter(inverse=mitsuba3_format)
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


@converter(inverse="mitsuba_3.to_mitsuba3_reflectance")
def mitsuba3_reflectance(v: Any) -> Any:
    """A Mitsuba 3 reflectance-like value (bounded to [0, 1] by Mitsuba 3 itself) unchanged.

    Domain: any value, unchanged (exact): Mitsuba 3 itself bounds reflectances to [0, 1]."""
    return v


@converter(inverse=mitsuba3_reflectance)
def to_mitsuba3_reflectance(v: Any, *_: Any) -> Any:
    """A reflectance for Mitsuba 3, which refuses RGB values outside [0, 1] for non-emitters
    ("Invalid RGB reflectance value", src/spectra/srgb.cpp): clamped.

    Domain: a number, an rgb value or a list of 1 or 3 numbers: components clamped to [0, 1] (Mitsuba 3 refuses
    others), reported when a component changed; textures and spectra pass unchanged. Round trip exact inside [0, 1]."""
    out = _clamp01(v)
    if out is not v and out != v:
        return Approx(out, "Mitsuba 3 refuses reflectances outside [0, 1]; clamped")
    return out


@converter(inverse="mitsuba_3.filter_to_mitsuba3")
def mitsuba3_filter(v: Any) -> str:
    """Mitsuba 3 bitmap `filter_type` (bilinear, nearest) as the canonical filter name.

    Domain: any name, lowercased (bilinear, nearest): exact."""
    return str(v).lower()


@converter(inverse=mitsuba3_filter)
def filter_to_mitsuba3(v: Any) -> Any:
    """A canonical texture filter as Mitsuba 3's: only bilinear and nearest exist
    (src/textures/bitmap.cpp); MIP-mapped filters (ewa, trilinear) become bilinear.

    Domain: bilinear and nearest, exact; any other filter (ewa, trilinear, ...) becomes bilinear, reported."""
    name = str(v).lower()
    if name in ("bilinear", "nearest"):
        return name
    return Approx("bilinear", f"Mitsuba 3 bitmaps filter bilinearly or not at all; {name} becomes bilinear")


def _sigma_t(sigma_a: Any, sigma_s: Any) -> tuple[np.ndarray, np.ndarray]:
    a, s = coefficient_rgb(sigma_a), coefficient_rgb(sigma_s)
    if a is None or s is None:
        raise ValueError("a spectral or textured extinction cannot be written as Mitsuba 3 sigma_t/albedo")
    return a + s, s


@converter(inverse="mitsuba_3.to_mitsuba3_sigma_t")
def mitsuba3_sigma(sigma_t: Any, albedo: Any = None, scale: Any = None) -> tuple:
    """Mitsuba 3 homogeneous sigma_t, albedo, scale -> canonical (sigma_a, sigma_s, scale):
    sigma_s = albedo * sigma_t, sigma_a = sigma_t - sigma_s (src/media/homogeneous.cpp).

    Domain: sigma_t and albedo as numbers, rgb values or 1/3-number lists (albedo default 0.75, scale default 1),
    any finite values: sigma_s = albedo x sigma_t, sigma_a = sigma_t - sigma_s, exact to rounding (an albedo outside
    [0, 1] is kept: Mitsuba 3 computes the same). A textured or spectral coefficient raises ValueError. Round trip
    with the to_mitsuba3 side: sigma x scale to 1e-9 of the largest coefficient (tests/properties/test_properties_values.py)."""
    t = coefficient_rgb(sigma_t)
    al = coefficient_rgb(0.75 if albedo is None else albedo)
    sc = 1.0 if scale is None else float(scale)
    if t is None or al is None:
        raise ValueError("textured or spectral homogeneous coefficients are not converted")
    return gray_or_rgb(t * (1.0 - al)), gray_or_rgb(t * al), sc


def _normaliser(t: np.ndarray) -> float:
    """The factor Mitsuba 3's `scale` must carry so that sigma_t fits the [0, 1] RGB range."""
    m = float(np.max(t))
    return m if m > 1.0 else 1.0


@converter(inverse=mitsuba3_sigma)
def to_mitsuba3_sigma_t(sigma_a: Any, sigma_s: Any = None, scale: Any = None, *_: Any) -> Any:
    """Canonical sigma_a + sigma_s as Mitsuba 3 sigma_t, divided by its largest component when
    that is above 1 (Mitsuba 3 refuses RGB sigma_t above 1: src/spectra/srgb.cpp); `scale` takes
    the factor (mitsuba_3.to_mitsuba3_scale).

    Domain: sigma_a and sigma_s as numbers, rgb values or 1/3-number lists (None is 0): sigma_t = sigma_a + sigma_s,
    divided by its largest component when that is above 1 (Mitsuba 3 refuses RGB above 1; to_mitsuba3_scale takes
    the factor), exact to rounding. A textured or spectral coefficient raises ValueError."""
    t, _ = _sigma_t(sigma_a, sigma_s)
    return gray_or_rgb(t / _normaliser(t))


@converter(inverse="mitsuba_3.to_mitsuba3_albedo")
def mitsuba3_albedo(v: Any) -> Any:
    """Import side of the albedo: handled by mitsuba_3.mitsuba3_sigma.

    Domain: any value, unchanged (exact): mitsuba3_sigma does the work."""
    return v


@converter(inverse=mitsuba3_albedo)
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
        return Approx(gray_or_rgb(clipped), "an albedo outside [0, 1] (a negative sigma_a or sigma_s) clamped into it")
    return gray_or_rgb(clipped)


@converter(inverse="mitsuba_3.to_mitsuba3_scale")
def mitsuba3_scale(v: Any) -> float:
    """Import side of the scale: handled by mitsuba_3.mitsuba3_sigma.

    Domain: a finite number, exact (mitsuba3_sigma does the work)."""
    return float(v)


@converter(inverse=mitsuba3_scale)
def to_mitsuba3_scale(sigma_a: Any, sigma_s: Any = None, scale: Any = None, *_: Any) -> float:
    """The canonical density scale times the factor taken out of sigma_t.

    Domain: as to_mitsuba3_sigma_t: the canonical scale (default 1) times the factor taken out of sigma_t, exact to
    rounding."""
    t, _ = _sigma_t(sigma_a, sigma_s)
    return (1.0 if scale is None else float(scale)) * _normaliser(t)


# Mitsuba 3's sunsky is Z-up with X towards north and puts the sun at sph_to_dir(theta, az - pi)
# (src/emitters/sunsky.cpp, include/mitsuba/render/sunsky.h sun_coordinates); 0.6's sky, sun and
# sunsky are Y-up and put it at (sin az sin t, cos t, -cos az sin t) (src/emitters/sunsky/sunmodel.h
# toSphere). Both compute az and t with the same Blanco-Muriel algorithm, so the 3 local frame maps
# onto the 0.6 (canonical) one by this matrix, a reflection (det -1): 0.6 x = -3 y, y = 3 z, z = 3 x.
_SKY_3_TO_06 = np.array([[0.0, -1.0, 0.0, 0.0],
                         [0.0, 0.0, 1.0, 0.0],
                         [1.0, 0.0, 0.0, 0.0],
                         [0.0, 0.0, 0.0, 1.0]])


@converter(inverse="mitsuba_3.sky_to_world_mitsuba3")
def mitsuba3_sky_to_world(m: Any) -> np.ndarray:
    """Mitsuba 3 sunsky to_world -> canonical sky to_world (0.6's Y-up frame, docs/canonical.md).

    Domain: any 4x4 matrix: to_world x a fixed signed permutation (det -1), exact (no rounding); round trip with
    sky_to_world_mitsuba3 exact."""
    return np.asarray(m, dtype=np.float64).reshape(4, 4) @ np.linalg.inv(_SKY_3_TO_06)


@converter(inverse=mitsuba3_sky_to_world)
def sky_to_world_mitsuba3(m: Any, *_: Any) -> np.ndarray:
    """Canonical sky to_world -> Mitsuba 3's, whose local frame is Z-up with X towards north.

    Domain: any 4x4 matrix: to_world x the signed permutation, exact; round trip exact."""
    return np.asarray(m, dtype=np.float64).reshape(4, 4) @ _SKY_3_TO_06


_BB_NM = np.arange(360.0, 830.0 + 1e-9, 5.0)  # Mitsuba 3's blackbody range (wavelength_min/max)


@converter(inverse="mitsuba_3.blackbody_to_mitsuba3")
def mitsuba3_blackbody(v: Any) -> dict:
    """Mitsuba 3 `<spectrum type="blackbody">` temperature: absolute Planck radiance in
    W m^-2 sr^-1 nm^-1, no scale (src/spectra/blackbody.cpp): canonical as is.

    Domain: a temperature in [1, 1e7] K (a number, or the first of several): {blackbody: T, scale: 1}, exact.
    Mitsuba 3 does not check T (src/spectra/blackbody.cpp): T <= 0 renders black or negative, so it becomes
    {blackbody: 1, scale: 0}, and T outside [1, 1e7] K is clamped into it (spectrum.clamp_temperature), reported;
    a non-number raises ValueError."""
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    t, black, why = clamp_temperature(a[:1])
    value = {"blackbody": t, "scale": 0.0 if black else 1.0}
    return Approx(value, why) if why else value


@converter(inverse=mitsuba3_blackbody)
def blackbody_to_mitsuba3(v: dict) -> dict:
    """A canonical blackbody for Mitsuba 3: the blackbody spectrum plugin when unscaled; it has
    no scale, so a scaled one becomes scale x Planck sampled every 5 nm over 360-830 nm
    (the plugin's own range; Mitsuba interpolates linearly between the samples).

    Domain: a canonical blackbody: scale 1 gives the blackbody plugin, exact for any T. Another scale is sampled (s
    x Planck every 5 nm over 360-830 nm, exact at the samples; Mitsuba interpolates linearly between them): T <= 0
    is black, T clamped into [1, 1e7] K (spectrum.clamp_temperature), an overflowing product clamped to the largest
    float, each reported. Round trip with mitsuba3_blackbody exact for scale 1."""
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


@converter(inverse="mitsuba_3.to_mitsuba3_ply")
def mitsuba3_ply(v: Any) -> Any:
    """A PLY file Mitsuba 3 reads: unchanged (it holds triangles only).

    Domain: any mesh file value, unchanged (exact)."""
    return v


@converter(inverse=mitsuba3_ply)
def to_mitsuba3_ply(v: Any, *_: Any) -> Any:
    """A PLY file for Mitsuba 3, whose loader takes triangles only (src/shapes/ply.cpp): a file
    with quads or polygons (pbrt, Lux and LuxCore read them) is rewritten as triangle fans, exactly
    (same vertices; `transpiler.meshio.ply`), asked for as a generated.MeshFile; a triangle file is kept.

    Domain: a {file: path} value: a readable PLY with quads or polygons is rewritten as triangle fans (same
    vertices, exact) into the generated folder; a triangle PLY, another file type, a missing or unreadable file is
    kept unchanged (Mitsuba 3 gives its own error)."""
    path = Path(v["file"]) if isinstance(v, dict) and "file" in v else None
    if path is None or path.suffix.lower() != ".ply" or is_generated_triangles(path) or not path.is_file():
        return v  # a file write_generated wrote holds triangles only: nothing to rewrite, no need to read it
    try:
        if triangles_only(path):
            return v  # told by the face counts alone, without reading the mesh
        faces = next((e["count"] for e in ply_header(path)["elements"] if e["name"] == "face"), 0)
        mesh = read_ply(path)
    except ValueError:
        return v  # an unreadable file stays as it is: Mitsuba 3 gives its own error
    if mesh.n_triangles == faces:
        return v
    return {"file": MeshFile(mesh, path.stem)}  # written by the exporter (generated.fulfil)
