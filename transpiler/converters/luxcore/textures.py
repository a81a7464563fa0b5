"""LuxCore band textures and 3D texture mappings: the converters that move their parameters in and out of the
canonical tree (common/texture.py evaluates the bands)."""
from __future__ import annotations

from typing import Any

import numpy as np

from .. import Approx, converter
from ..common.numbers import MAX_CONDITION, as_matrix4, invert4_clamped, matrix_inverse
from ..common.texture import rgb_list


@converter(inverse="luxcore.textures.band_out")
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
        c = rgb_list(1.0 if val is None else val)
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


@converter(inverse=band_in)
def band_out(interpolation: Any, offsets: Any = None, values: Any = None, *_: Any) -> dict:
    """Canonical band -> LuxCore's `interpolation`, `offsetN`, `valueN` keys (several native parameters).

    Domain: canonical interpolation, offsets and values (3 numbers each): LuxCore offsetN/valueN keys, exact (pairs
    beyond the shorter list are not written)."""
    out: dict[str, Any] = {"interpolation": str(interpolation or "linear")}
    for i, (o, v) in enumerate(zip(offsets or [], values or [])):
        out[f"offset{i}"] = float(o)
        out[f"value{i}"] = {"rgb": [float(x) for x in v]}
    return {"native_params": out}


def _invert(m: Any, what: str) -> tuple[np.ndarray, str | None]:
    """_common.invert4_clamped, with a slack of 1e-3 on MAX_CONDITION: the inverse of a matrix of condition 1e12
    (which world_to_texture writes without a clamp) computes a condition up to ~cond x eps = 2e-4 relative above
    1e12, and reading it back must not report a clamp."""
    a = as_matrix4(m, what)
    affine = np.array_equal(a[3], [0.0, 0.0, 0.0, 1.0])
    with np.errstate(all="ignore"):
        cond = float(np.linalg.cond(a[:3, :3] if affine else a))
    if np.isfinite(cond) and cond <= MAX_CONDITION * (1 + 1e-3):
        return matrix_inverse(a, affine, what), None
    return invert4_clamped(a, what)


@converter(inverse="luxcore.textures.world_to_texture")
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


@converter(inverse=texture_to_world)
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


@converter(inverse="luxcore.textures.mapping3d_out")
def mapping3d(v: Any) -> str:
    """LuxCore 3D mapping.type -> canonical 3D mapping name (uv, global, local, ...).

    Domain: the LuxCore names uvmapping3d, globalmapping3d, localmapping3d, localrandommapping3d, uvmapping2d -> uv,
    global, local, localrandom, uv2d, exact; any other name passes unchanged."""
    s = str(v)
    return _MAPPINGS.get(s, s)


@converter(inverse=mapping3d)
def mapping3d_out(v: Any, *_: Any) -> str:
    """Canonical 3D mapping name -> LuxCore mapping.type.

    Domain: the canonical names uv, global, local, localrandom, uv2d -> the LuxCore names, exact; any other name is
    written globalmapping3d (not reported)."""
    inv = {b: a for a, b in _MAPPINGS.items()}
    return inv.get(str(v), "globalmapping3d")
