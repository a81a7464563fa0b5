"""Environment map frames. The canonical envmap frame is Mitsuba's lat-long
convention: local d = (sin(phi) sin(theta), cos(theta), -cos(phi) sin(theta)),
(u, v) = (phi/2pi, theta/pi), +Y at the top row (mitsuba.md 6). pbrt-v3's
lat-long is w = (sin(theta) cos(phi), sin(theta) sin(phi), cos(theta)) with +Z
at the top row (pbrt.md 7.4). The same image matches when d_pbrt = R d_mi
with R rows (0,0,-1), (1,0,0), (0,1,0), det -1 (VERIFIED.md)."""
from __future__ import annotations

from typing import Any

import numpy as np

from . import converter
from ._common import as_matrix4

R_PBRT_FROM_MITSUBA = np.array(
    [[0.0, 0.0, -1.0, 0.0],
     [1.0, 0.0, 0.0, 0.0],
     [0.0, 1.0, 0.0, 0.0],
     [0.0, 0.0, 0.0, 1.0]]
)
R_MITSUBA_FROM_PBRT = R_PBRT_FROM_MITSUBA.T.copy()  # orthogonal: inverse = transpose


@converter("envmap.pbrt_to_canonical", inverse="envmap.canonical_to_pbrt")
def pbrt_to_canonical(light_to_world: Any) -> np.ndarray:
    """pbrt lat-long infinite light-to-world to canonical envmap to_world = L @ R, R rows (0,0,-1),(1,0,0),(0,1,0) (pbrt.md 7.4, mitsuba.md 6, VERIFIED.md)."""
    return as_matrix4(light_to_world, "environment light transform") @ R_PBRT_FROM_MITSUBA


@converter("envmap.canonical_to_pbrt", inverse="envmap.pbrt_to_canonical")
def canonical_to_pbrt(to_world: Any) -> np.ndarray:
    """Canonical envmap to_world to pbrt lat-long light-to-world = T @ R^-1 (pbrt.md 7.4, mitsuba.md 6, VERIFIED.md)."""
    return as_matrix4(to_world, "environment to_world") @ R_MITSUBA_FROM_PBRT
