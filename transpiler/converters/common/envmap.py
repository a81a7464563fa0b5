"""Environment map frames. The canonical envmap frame is Mitsuba's lat-long
convention: local d = (sin(phi) sin(theta), cos(theta), -cos(phi) sin(theta)),
(u, v) = (phi/2pi, theta/pi), +Y at the top row (Mitsuba 3 src/emitters/envmap.cpp). pbrt-v3's
lat-long is w = (sin(theta) cos(phi), sin(theta) sin(phi), cos(theta)) with +Z
at the top row (pbrt-v3 src/lights/infinite.cpp InfiniteAreaLight::Le). The same image matches when
d_pbrt = R d_mi with R rows (0,0,-1), (1,0,0), (0,1,0), det -1 (checked by rendering: docs/canonical.md
section 9)."""
from __future__ import annotations

from typing import Any

import numpy as np

from ... import images
from .. import Approx, converter
from .numbers import as_matrix4


R_PBRT_FROM_MITSUBA = np.array(
    [[0.0, 0.0, -1.0, 0.0],
     [1.0, 0.0, 0.0, 0.0],
     [0.0, 1.0, 0.0, 0.0],
     [0.0, 0.0, 0.0, 1.0]]
)


R_MITSUBA_FROM_PBRT = R_PBRT_FROM_MITSUBA.T.copy()  # orthogonal: inverse = transpose


@converter(inverse="common.envmap.canonical_to_pbrt")
def pbrt_to_canonical(light_to_world: Any) -> np.ndarray:
    """pbrt lat-long infinite light-to-world to canonical envmap to_world = L @ R, R rows (0,0,-1),(1,0,0),(0,1,0) (docs/canonical.md section 9).

    Domain: any finite 4x4 (16 values) light-to-world: L @ R, a signed permutation, so exact (mirrors, 1e8
    translations and singular matrices included); round trip with canonical_to_pbrt exact; a wrong count or non-
    finite value raises ValueError."""
    return as_matrix4(light_to_world, "environment light transform") @ R_PBRT_FROM_MITSUBA


@converter(inverse=pbrt_to_canonical)
def canonical_to_pbrt(to_world: Any) -> np.ndarray:
    """Canonical envmap to_world to pbrt lat-long light-to-world = T @ R^-1 (docs/canonical.md section 9).

    Domain: as common.envmap.pbrt_to_canonical (T @ R^-1, exact both ways)."""
    return as_matrix4(to_world, "environment to_world") @ R_MITSUBA_FROM_PBRT


def _is_float_image(f: Any) -> bool:
    name = f.get("file", "") if isinstance(f, dict) else str(f)
    try:
        return images.image_format(name) in images.FLOAT_FORMATS
    except images.ImageError:
        return False


@converter(inverse="common.envmap.file_gamma_out")
def file_gamma_in(f: Any, gamma: Any = None) -> tuple:
    """An environment map's file and its power-law gamma -> (filename, canonical gamma); the gamma is
    None (no canonical value) for a float image at gamma 1, which every renderer reads the same.

    Domain: a file and a finite gamma >= 0 (None, a texture or a string: no canonical gamma): exact, gamma 1 on a
    float image gives None; a gamma < 0 is clamped to 0 (LuxCore's texel^0 = 1), reported; a non-finite gamma raises
    ValueError."""
    if gamma is None or isinstance(gamma, (dict, str)):
        return f, None
    g = float(np.asarray(gamma, dtype=float).reshape(-1)[0])
    if not np.isfinite(g):
        raise ValueError(f"an environment map gamma must be a finite number, not {gamma!r}")
    if g < 0:
        return Approx((f, 0.0), f"environment map gamma {g:g} < 0 clamped to 0: LuxCore raises every texel to "
                                "the gamma unchecked (powf(texel, gamma), src/slg/imagemap/imagemap.h), which a "
                                "negative gamma makes infinite at black texels; at 0 it reads a uniform map of 1")
    return f, (None if abs(g - 1.0) < 1e-9 and _is_float_image(f) else g)


@converter(inverse=file_gamma_in)
def file_gamma_out(f: Any, *_: Any) -> Any:
    """The environment map file as it is (its gamma is written by common.envmap.gamma_of_file).

    Domain: any file value, returned unchanged (exact)."""
    return f


@converter(inverse="common.envmap.gamma_of_file")
def gamma_consumed(g: Any, *_: Any) -> Any:
    """Import side of a native gamma that common.envmap.file_gamma_in reads with the file.

    Domain: any value, returned unchanged (exact; common.envmap.file_gamma_in reads the gamma)."""
    return g


@converter(inverse=gamma_consumed)
def gamma_of_file(f: Any, *rest: Any) -> Any:
    """The power-law gamma to write for an environment map: the canonical `gamma` (the last argument)
    when set, else what reads the file as the canonical map does: 1 for a float image, 2.2 for an
    8-bit one (approximated: the canonical reading of an 8-bit map is the sRGB curve).

    Domain: the canonical gamma (last argument, a number >= 0) is written exactly; absent, 1 for a float image
    (exact) and 2.2 for an 8-bit one (the sRGB curve as a power law, reported)."""
    g = rest[-1] if rest else None
    if g is not None:
        return float(g)
    if _is_float_image(f):
        return 1.0
    return Approx(2.2, "the sRGB curve of an 8-bit environment map is written as gamma 2.2 (a pure power law)")
