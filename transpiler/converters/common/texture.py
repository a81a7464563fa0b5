"""Texture helpers and converters more than one format uses: pbrt's 2D mapping (pbrt-v3 and pbrt-v4), and the
LuxCore and LuxRender 1.x band and procedural textures' evaluation.

Band (LuxCore src/slg/textures/band.cpp, parsetextures.cpp; Lux textures/band.h): a colour ramp over a float
`amount` clamped to [0, 1]: below the first offset the first value, above the last the last value, between them
linear (LuxCore also `cubic` and `none` = step). LuxCore writes it as `offsetN`/`valueN` keys (N from 0), Lux 1.x as
`float offsets [...]` and textures `tex1`..`texN` (band.h CreateSWCSpectrumTexture: the
loop reads tex1..texN, not tex0). Canonical `band`: `amount`, `offsets` (list), `values` (list of [r, g, b]),
`interpolation`. A target without it gets a constant: the band's mean over amount uniform in [0, 1].

Procedurals (fbm, wrinkled, windy, marble, dots, brick; src/slg/textures/<name>.cpp, Lux textures/<name>.cpp)
keep their parameters under canonical names (docs/canonical.md 7); a target without them gets a constant, the
representative value stated by `representative()`."""
from __future__ import annotations

from typing import Any

import numpy as np

from ...images import read_image
from .. import Approx, converter
from .color import srgb_to_linear


# The 2D texture mappings pbrt reads: pbrt-v3 src/textures/imagemap.cpp (and checkerboard.cpp, dots.cpp, ...)
# TextureMapping2D from "mapping"; pbrt-v4 src/pbrt/textures.cpp TextureMapping2D::Create. Both know these four, and
# both answer any other name with `Error: 2D texture mapping "x" unknown` and a plain uv mapping.
PBRT_MAPPINGS_2D = ("uv", "spherical", "cylindrical", "planar")


@converter(inverse="common.texture.mapping2d_to_pbrt")
def pbrt_mapping2d(v: Any) -> str:
    """A pbrt 2D texture mapping name is canonical as it is.

    Domain: pbrt's mapping names uv, spherical, cylindrical, planar (passed as text; exact)."""
    return str(v)


@converter(inverse=pbrt_mapping2d)
def mapping2d_to_pbrt(v: Any) -> Any:
    """A canonical 2D mapping as pbrt's: one pbrt lacks (LuxCore's uvrandommapping2d) becomes plain uv.

    Domain: uv, spherical, cylindrical, planar exact; any other name uv, reported (its random offsets, rotations and
    scales are not converted; uscale, vscale, udelta, vdelta are written as uv's)."""
    v = str(v)
    if v in PBRT_MAPPINGS_2D:
        return v
    return Approx("uv", f"pbrt has no {v!r} 2D texture mapping (pbrt-v4 textures.cpp TextureMapping2D::Create, pbrt-v3 "
                        "src/textures: \"2D texture mapping unknown\"); a plain uv mapping")


MAX_BAND = 16  # offsetN/valueN pairs the rule tables list (rules/luxcore.shapes.yaml)


# LuxCore's marble spline colours (src/slg/textures/marble.cpp), scaled by 1.5 there.
_MARBLE = [(.58, .58, .6), (.58, .58, .6), (.58, .58, .6), (.5, .5, .5), (.6, .59, .58), (.58, .58, .6),
           (.58, .58, .6), (.2, .2, .33), (.58, .58, .6)]


def rgb_list(v: Any) -> list[float] | None:
    if isinstance(v, dict) and "rgb" in v:
        return [float(x) for x in v["rgb"]]
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return [float(v)] * 3
    if isinstance(v, (list, tuple, np.ndarray)) and np.size(v) in (1, 3):
        a = np.asarray(v, dtype=np.float64).reshape(-1)
        return [float(x) for x in (np.repeat(a, 3) if a.size == 1 else a)]
    return None


# -- representative constants ------------------------------------------------------------------
def band_mean(offsets: list, values: list, interpolation: str = "linear") -> list[float]:
    """Mean of the band over amount uniform in [0, 1] (band.cpp GetSpectrumValue): the first value below the
    first offset, the last above the last offset, trapezoids between (linear and, approximately, cubic) or
    steps (none)."""
    o = np.clip(np.asarray(offsets, dtype=np.float64), 0.0, 1.0)
    v = np.asarray(values, dtype=np.float64).reshape(len(o), 3)
    total = o[0] * v[0] + (1.0 - o[-1]) * v[-1]
    for i in range(len(o) - 1):
        w = o[i + 1] - o[i]
        total = total + (w * v[i] if interpolation == "none" else 0.5 * w * (v[i] + v[i + 1]))
    return [float(x) for x in total]


def representative(e: dict, scene: dict) -> tuple[Any, str]:
    """(value, what it is) of a constant standing in for a band or procedural texture."""
    p, t = e["params"], e["type"]
    textures = scene.get("textures", {})

    def const(v: Any, default: float) -> list[float] | None:
        if v is None:
            return [default] * 3
        if isinstance(v, dict) and "texture" in v:
            inner = textures.get(v["texture"])
            if inner is not None and inner["type"] == "constant":
                return rgb_list(inner["params"].get("value"))
            return None
        return rgb_list(v)

    if t == "band":
        return band_mean(p["offsets"], p["values"], p.get("interpolation", "linear")), \
            "the band's mean value over amount in [0, 1]"
    if t in ("fbm", "windy"):
        return 0.0, "0, the mean of its signed Perlin noise"
    if t == "wrinkled":
        return 0.5, "0.5, a middle value of its (positive) turbulence"
    if t == "marble":
        m = (1.5 * np.mean(np.asarray(_MARBLE), axis=0)).tolist()
        return m, "the mean of LuxCore's nine marble spline colours times its 1.5 scale"
    if t == "dots":
        a, b = const(p.get("inside"), 1.0), const(p.get("outside"), 0.0)
        if a is None or b is None:
            return 0.5, "0.5: its inside or outside is a texture"
        return [(x + y) / 2 for x, y in zip(a, b)], "the mean of its inside and outside values"
    if t == "brick":
        a, b = const(p.get("brick"), 1.0), const(p.get("mortar"), 0.2)
        if a is None or b is None:
            return 0.5, "0.5: its brick or mortar colour is a texture"
        w, h, m = float(p.get("width", 0.3)), float(p.get("height", 0.1)), float(p.get("mortar_size", 0.01))
        fm = 1.0 - max(0.0, 1.0 - m / w) * max(0.0, 1.0 - m / h) if w > 0 and h > 0 else 0.0
        return [(1 - fm) * x + fm * y for x, y in zip(a, b)], \
            f"the brick and mortar colours weighted by their area on a brick face (mortar {fm:.3f}; modulation ignored)"
    return 0.5, "0.5"


def _image_mean(e: dict) -> tuple[list[float] | None, str]:
    """The mean decoded texel of a canonical bitmap (its gamma, or the file's own decoding, then its scale),
    or None with the reason when the image cannot be read."""
    p = e["params"]
    path = (p.get("filename") or {}).get("file") if isinstance(p.get("filename"), dict) else p.get("filename")
    try:
        image = read_image(path)
    except (ValueError, OSError, TypeError) as exc:
        return None, f"its image could not be read ({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})"
    px = np.asarray(image.pixels, dtype=np.float64)
    px = px[..., :3] if px.shape[-1] >= 3 else np.repeat(px[..., :1], 3, axis=-1)
    gamma = p.get("gamma")
    if gamma == "srgb" or (gamma is None and image.encoding == "srgb"):
        px = np.asarray(srgb_to_linear(np.clip(px, 0.0, 1.0)), dtype=np.float64)
    elif isinstance(gamma, (int, float)) and not isinstance(gamma, bool):
        px = np.maximum(px, 0.0) ** float(gamma)
    scale = rgb_list(p.get("scale", 1.0)) or [1.0] * 3
    mean = px.reshape(-1, 3).mean(axis=0) * np.asarray(scale)
    return [float(x) for x in mean], "the mean of its decoded texels"


def texture_mean(value: Any, textures: dict, depth: int = 0) -> tuple[list[float] | None, str]:
    """The mean colour a canonical value stands for, for a slot that cannot take a texture: a number or rgb as it is;
    a texture reference by its type (constant: its value; scale: the product of its factors' means; mix: the
    mix of its colours' means at the mean amount; checkerboard: the mean of its two colours; bitmap: the mean of
    its decoded texels; band and procedurals: `representative`; other types 0.5), with what it is. A spectrum or
    named value gives None (the caller reduces it)."""
    if not (isinstance(value, dict) and "texture" in value):
        return rgb_list(value), "its value"
    e = textures.get(value["texture"])
    if e is None or depth > 8:
        return [0.5] * 3, f"texture {value['texture']!r} is not in the scene: 0.5"
    p, t = e["params"], e["type"]

    def part(name: str, default: float) -> list[float]:
        got, _ = texture_mean(p.get(name, default), textures, depth + 1)
        return got if got is not None else [0.5] * 3

    if t == "constant":
        return part("value", 1.0), "its constant value"
    if t == "scale":
        return [a * b for a, b in zip(part("value", 1.0), part("scale", 1.0))], "the product of its factors' means"
    if t == "mix":
        a = float(np.mean(part("amount", 0.5)))
        return [(1 - a) * x + a * y for x, y in zip(part("color0", 0.0), part("color1", 1.0))], \
            "its colours mixed at its mean amount"
    if t == "checkerboard":
        return [(x + y) / 2 for x, y in zip(part("color0", 0.4), part("color1", 0.2))], "the mean of its two colours"
    if t == "bitmap":
        got, what = _image_mean(e)
        return (got, what) if got is not None else ([0.5] * 3, f"{what}: 0.5")
    if t in ("band", "fbm", "windy", "wrinkled", "marble", "dots", "brick"):
        got, what = representative(e, {"textures": textures})
        return (rgb_list(got) or [0.5] * 3), what
    return [0.5] * 3, f"a {t} texture is not evaluated: 0.5"
