"""LuxRender 1.x band textures: the converters that move their parameters in and out of the canonical tree
(common/texture.py evaluates them)."""
from __future__ import annotations

from typing import Any

import numpy as np

from .. import Approx, converter
from ..common.texture import rgb_list


@converter(inverse="luxrender.textures.lux_band_out")
def lux_band_in(offsets: Any, *tex: Any) -> Any:
    """Lux 1.x band `offsets` with tex1..texN -> (offsets, values); Lux interpolates linearly (band.h).

    Domain: Lux 1.x offsets (numbers, kept as given) with tex1..texN numbers or colours: exact; a missing tex is 0
    (Lux's default), a textured one grey 0.5, fewer tex values than offsets reported. Round trip with lux_band_out:
    exact."""
    offs = [float(x) for x in np.asarray(offsets, dtype=np.float64).reshape(-1)]
    values, notes = [], []
    for i in range(len(offs)):
        v = tex[i] if i < len(tex) else None
        c = rgb_list(0.0 if v is None else v)  # Lux's default tex value is 0 (band.h)
        if c is None:
            notes.append(f"tex{i + 1} is a texture, which is not evaluated; 0.5")
            c = [0.5] * 3
        values.append(c)
    if len(tex) < len(offs):
        notes.append(f"only {len(tex)} band entries are read")
    out = (offs, values)
    return Approx(out, "; ".join(notes)) if notes else out


@converter(inverse=lux_band_in)
def lux_band_out(offsets: Any, values: Any = None, *_: Any) -> dict:
    """Canonical band -> Lux 1.x `offsets` and `tex1`..`texN` colours.

    Domain: canonical offsets and values (3 numbers each): Lux offsets and tex1..texN colours, exact."""
    out: dict[str, Any] = {"offsets": [float(x) for x in offsets or []]}
    for i, v in enumerate(values or []):
        out[f"tex{i + 1}"] = {"rgb": [float(x) for x in v]}
    return {"native_params": out}


@converter(inverse="luxrender.textures.linear_only_out")
def linear_only(_: Any) -> str:
    """Lux 1.x bands interpolate linearly (band.h): canonical interpolation `linear`.

    Domain: any value: interpolation linear (Lux 1.x bands interpolate linearly), exact."""
    return "linear"


@converter(inverse=linear_only)
def linear_only_out(interpolation: Any, *_: Any) -> Any:
    """Canonical interpolation -> nothing to write; Lux interpolates linearly, others are approximated.

    Domain: the names linear (exact, nothing written), cubic and none (written as Lux's linear, reported); any other
    name is reported the same way."""
    s = str(interpolation or "linear")
    return None if s == "linear" else Approx(None, f"Lux 1.x bands interpolate linearly, not {s}")
