"""LuxCore and LuxRender 1.x band and procedural textures, and Lux 1.x `layered` materials: the converters that
move their parameters in and out of the canonical tree, and the export fallbacks for targets without them.

Band (LuxCore src/slg/textures/band.cpp, parsetextures.cpp; Lux textures/band.h): a colour ramp over a float
`amount` clamped to [0, 1]: below the first offset the first value, above the last the last value, between them
linear (LuxCore also `cubic` and `none` = step). LuxCore writes it as `offsetN`/`valueN` keys (N from 0), Lux 1.x as
`float offsets [...]` and textures `tex1`..`texN` (band.h CreateSWCSpectrumTexture: the
loop reads tex1..texN, not tex0). Canonical `band`: `amount`, `offsets` (list), `values` (list of [r, g, b]),
`interpolation`. A target without it gets a constant: the band's mean over amount uniform in [0, 1].

Procedurals (fbm, wrinkled, windy, marble, dots, brick; src/slg/textures/<name>.cpp, Lux textures/<name>.cpp)
keep their parameters under canonical names (docs/canonical.md 7); a target without them gets a constant, the
representative value stated by `representative()`.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from . import Approx, converter
from ._common import MAX_CONDITION, _inverse, as_matrix4, invert4_clamped

MAX_BAND = 16  # offsetN/valueN pairs the rule tables list (rules/luxcore.shapes.yaml)

# LuxCore's marble spline colours (src/slg/textures/marble.cpp), scaled by 1.5 there.
_MARBLE = [(.58, .58, .6), (.58, .58, .6), (.58, .58, .6), (.5, .5, .5), (.6, .59, .58), (.58, .58, .6),
           (.58, .58, .6), (.2, .2, .33), (.58, .58, .6)]


def _color(v: Any) -> list[float] | None:
    if isinstance(v, dict) and "rgb" in v:
        return [float(x) for x in v["rgb"]]
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return [float(v)] * 3
    if isinstance(v, (list, tuple, np.ndarray)) and np.size(v) in (1, 3):
        a = np.asarray(v, dtype=np.float64).reshape(-1)
        return [float(x) for x in (np.repeat(a, 3) if a.size == 1 else a)]
    return None


@converter("luxtex.band_in", inverse="luxtex.band_out")
def band_in(interpolation: Any, *pairs: Any) -> Any:
    """LuxCore band `interpolation` with offset0, value0, offset1, value1, ... (up to 16 pairs) ->
    (interpolation, offsets, values); a pair stops at the first missing offset (parsetextures.cpp).

    Domain: interpolation linear, cubic or none (default linear) and up to 16 (offset, value) pairs: offsets any
    finite numbers, values numbers or colours of 1 or 3 numbers (a missing value is 1), exact; a texture value
    becomes grey 0.5, reported; pairs stop at the first missing offset. No pair at all (LuxCore refuses it) or an
    unknown interpolation raises ValueError. Round trip with band_out: exact."""
    offsets, values, notes = [], [], []
    for i in range(0, len(pairs), 2):
        off, val = pairs[i], pairs[i + 1] if i + 1 < len(pairs) else None
        if off is None:
            break
        c = _color(1.0 if val is None else val)
        if c is None:
            notes.append(f"value{i // 2} is a texture, which a band value cannot be in LuxCore; 0.5")
            c = [0.5] * 3
        offsets.append(float(off))
        values.append(c)
    if not offsets:
        raise ValueError("an empty band texture (LuxCore refuses it: parsetextures.cpp)")
    interp = str(interpolation or "linear")
    if interp not in ("linear", "cubic", "none"):
        raise ValueError(f"unknown band interpolation {interp!r} (linear, cubic or none)")
    out = (interp, offsets, values)
    return Approx(out, "; ".join(notes)) if notes else out


@converter("luxtex.band_out", inverse="luxtex.band_in")
def band_out(interpolation: Any, offsets: Any = None, values: Any = None, *_: Any) -> dict:
    """Canonical band -> LuxCore's `interpolation`, `offsetN`, `valueN` keys (several native parameters).

    Domain: canonical interpolation, offsets and values (3 numbers each): LuxCore offsetN/valueN keys, exact (pairs
    beyond the shorter list are not written)."""
    out: dict[str, Any] = {"interpolation": str(interpolation or "linear")}
    for i, (o, v) in enumerate(zip(offsets or [], values or [])):
        out[f"offset{i}"] = float(o)
        out[f"value{i}"] = {"rgb": [float(x) for x in v]}
    return {"native_params": out}


@converter("luxtex.lux_band_in", inverse="luxtex.lux_band_out")
def lux_band_in(offsets: Any, *tex: Any) -> Any:
    """Lux 1.x band `offsets` with tex1..texN -> (offsets, values); Lux interpolates linearly (band.h).

    Domain: Lux 1.x offsets (numbers, kept as given) with tex1..texN numbers or colours: exact; a missing tex is 0
    (Lux's default), a textured one grey 0.5, fewer tex values than offsets reported. Round trip with lux_band_out:
    exact."""
    offs = [float(x) for x in np.asarray(offsets, dtype=np.float64).reshape(-1)]
    values, notes = [], []
    for i in range(len(offs)):
        v = tex[i] if i < len(tex) else None
        c = _color(0.0 if v is None else v)  # Lux's default tex value is 0 (band.h)
        if c is None:
            notes.append(f"tex{i + 1} is a texture, which is not evaluated; 0.5")
            c = [0.5] * 3
        values.append(c)
    if len(tex) < len(offs):
        notes.append(f"only {len(tex)} band entries are read")
    out = (offs, values)
    return Approx(out, "; ".join(notes)) if notes else out


@converter("luxtex.lux_band_out", inverse="luxtex.lux_band_in")
def lux_band_out(offsets: Any, values: Any = None, *_: Any) -> dict:
    """Canonical band -> Lux 1.x `offsets` and `tex1`..`texN` colours.

    Domain: canonical offsets and values (3 numbers each): Lux offsets and tex1..texN colours, exact."""
    out: dict[str, Any] = {"offsets": [float(x) for x in offsets or []]}
    for i, v in enumerate(values or []):
        out[f"tex{i + 1}"] = {"rgb": [float(x) for x in v]}
    return {"native_params": out}


@converter("luxtex.linear_only", inverse="luxtex.linear_only_out")
def linear_only(_: Any) -> str:
    """Lux 1.x bands interpolate linearly (band.h): canonical interpolation `linear`.

    Domain: any value: interpolation linear (Lux 1.x bands interpolate linearly), exact."""
    return "linear"


@converter("luxtex.linear_only_out", inverse="luxtex.linear_only")
def linear_only_out(interpolation: Any, *_: Any) -> Any:
    """Canonical interpolation -> nothing to write; Lux interpolates linearly, others are approximated.

    Domain: the names linear (exact, nothing written), cubic and none (written as Lux's linear, reported); any other
    name is reported the same way."""
    s = str(interpolation or "linear")
    return None if s == "linear" else Approx(None, f"Lux 1.x bands interpolate linearly, not {s}")


def _invert(m: Any, what: str) -> tuple[np.ndarray, str | None]:
    """_common.invert4_clamped, with a slack of 1e-3 on MAX_CONDITION: the inverse of a matrix of condition 1e12
    (which world_to_texture writes without a clamp) computes a condition up to ~cond x eps = 2e-4 relative above
    1e12, and reading it back must not report a clamp."""
    a = as_matrix4(m, what)
    affine = np.array_equal(a[3], [0.0, 0.0, 0.0, 1.0])
    with np.errstate(all="ignore"):
        cond = float(np.linalg.cond(a[:3, :3] if affine else a))
    if np.isfinite(cond) and cond <= MAX_CONDITION * (1 + 1e-3):
        return _inverse(a, affine, what), None
    return invert4_clamped(a, what)


@converter("luxtex.texture_to_world", inverse="luxtex.world_to_texture")
def texture_to_world(v: Any) -> np.ndarray | Approx:
    """LuxCore 3D mapping.transformation (16 numbers, column-major: src/luxrays/utils/properties.cpp
    Property::Get<Matrix4x4>) is world to texture space
    (src/slg/textures/mapping/mapping.cpp GlobalMapping3D::Map: worldToLocal * p) -> canonical to_world, its
    inverse (texture space to world, as pbrt-v4's texture CTM).

    Domain: any 16 finite numbers; exact (an inverse) for condition number <= 1e12 (+0.1% for rounding). A
    singular or ill-conditioned one is inverted through _common.invert4_clamped (smallest singular values raised
    to 1e-12 of the largest), reported; not 16 numbers or non-finite raises ValueError. Round trip with
    world_to_texture: 1e-13 x condition number (tests/properties/test_properties_frames.py)."""
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.size != 16:
        raise ValueError(f"a transformation is 16 numbers, got {a.size}")
    inv, why = _invert(a.reshape(4, 4).T, "texture mapping transformation")
    return Approx(inv, why) if why else inv


@converter("luxtex.world_to_texture", inverse="luxtex.texture_to_world")
def world_to_texture(m: Any, *_: Any) -> list | Approx:
    """Canonical to_world -> LuxCore's 16 column-major numbers of its inverse.

    Domain: a finite 4x4 matrix; exact for condition number <= 1e12 (+0.1% for rounding), else inverted
    through _common.invert4_clamped and reported; not 16 values or non-finite raises ValueError. Round trip with
    texture_to_world: 1e-13 x condition number."""
    inv, why = _invert(m, "texture to_world")
    res = [float(x) for x in inv.T.reshape(-1)]
    return Approx(res, why) if why else res


_MAPPINGS = {"uvmapping3d": "uv", "globalmapping3d": "global", "localmapping3d": "local",
             "localrandommapping3d": "localrandom", "uvmapping2d": "uv2d"}


@converter("luxtex.mapping3d", inverse="luxtex.mapping3d_out")
def mapping3d(v: Any) -> str:
    """LuxCore 3D mapping.type -> canonical 3D mapping name (uv, global, local, ...).

    Domain: the LuxCore names uvmapping3d, globalmapping3d, localmapping3d, localrandommapping3d, uvmapping2d -> uv,
    global, local, localrandom, uv2d, exact; any other name passes unchanged."""
    s = str(v)
    return _MAPPINGS.get(s, s)


@converter("luxtex.mapping3d_out", inverse="luxtex.mapping3d")
def mapping3d_out(v: Any, *_: Any) -> str:
    """Canonical 3D mapping name -> LuxCore mapping.type.

    Domain: the canonical names uv, global, local, localrandom, uv2d -> the LuxCore names, exact; any other name is
    written globalmapping3d (not reported)."""
    inv = {b: a for a, b in _MAPPINGS.items()}
    return inv.get(str(v), "globalmapping3d")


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
                return _color(inner["params"].get("value"))
            return None
        return _color(v)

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
    from ..images import read_image
    from .color import srgb_to_linear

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
    scale = _color(p.get("scale", 1.0)) or [1.0] * 3
    mean = px.reshape(-1, 3).mean(axis=0) * np.asarray(scale)
    return [float(x) for x in mean], "the mean of its decoded texels"


def texture_mean(value: Any, textures: dict, depth: int = 0) -> tuple[list[float] | None, str]:
    """The mean colour a canonical value stands for, for a slot that cannot take a texture: a number or rgb as it is;
    a texture reference by its type (constant: its value; scale: the product of its factors' means; mix: the
    mix of its colours' means at the mean amount; checkerboard: the mean of its two colours; bitmap: the mean of
    its decoded texels; band and procedurals: `representative`; other types 0.5), with what it is. A spectrum or
    named value gives None (the caller reduces it)."""
    if not (isinstance(value, dict) and "texture" in value):
        return _color(value), "its value"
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
        return (_color(got) or [0.5] * 3), what
    return [0.5] * 3, f"a {t} texture is not evaluated: 0.5"


@converter("fallback.texture_to_constant")
def texture_to_constant(e: dict, scene: dict) -> tuple[dict, str]:
    """A band or procedural texture the target lacks -> a constant of its representative value.

    Domain: element fallback for a band texture or a procedural one (fbm, windy, wrinkled, marble, dots, brick; any
    other type gives 0.5): a constant texture of representative()'s value (the band's mean over amount in [0, 1],
    the procedural's stated value), always an approximation, stated in the note."""
    value, what = representative(e, scene)
    if isinstance(value, list):
        value = value[0] if max(value) - min(value) < 1e-12 else {"rgb": value}
    return {"class": "texture", "type": "constant", "id": e.get("id"), "loc": e.get("loc"),
            "params": {"value": value}}, f"a constant: {what}"


# -- Lux 1.x layered --------------------------------------------------------------------------
def _number(v: Any) -> float | None:
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return float(v)
    if isinstance(v, dict) and "rgb" in v and max(v["rgb"]) - min(v["rgb"]) < 1e-12:
        return float(v["rgb"][0])
    return None


@converter("fallback.layered_to_blend")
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
