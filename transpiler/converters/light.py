"""Point, spot and distant light placement from pbrt's `from`/`to` and CTM.

Facts from pbrt-v3 src/lights/{point,spot,distant}.cpp (pbrt.md 7.1):
- point: light-to-world = Translate(from) * CTM, so `from` is a world-space offset.
- spot: light-to-world = CTM * Translate(from) * Inverse(dirToZ), dirToZ the
  frame whose rows are (du, dv, dir), dir = normalize(to - from) and du, dv
  from pbrt's CoordinateSystem(dir) (src/core/geometry.h); light +z = dir.
- distant: the direction towards the light is CTM applied to (from - to)
  (a vector: the 3x3 part), normalised; the light travels the opposite way.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from .. import transforms
from . import converter
from ._common import as_matrix4, as_vec3, invert4


def _apply_point(m: np.ndarray, p: np.ndarray) -> np.ndarray:
    h = m @ np.append(p, 1.0)
    if h[3] == 0.0 or not np.all(np.isfinite(h)):
        raise ValueError("light transform maps the point to infinity")
    return h[:3] / h[3]


def _unit(v: np.ndarray, what: str) -> np.ndarray:
    n = np.linalg.norm(v)
    if not np.isfinite(n) or n == 0.0:
        raise ValueError(f"{what} has zero length")
    return v / n


def _coordinate_system(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """pbrt-v3 CoordinateSystem(v1): two unit vectors completing a right-handed frame (src/core/geometry.h)."""
    if abs(d[0]) > abs(d[1]):
        du = np.array([-d[2], 0.0, d[0]]) / np.sqrt(d[0] * d[0] + d[2] * d[2])
    else:
        du = np.array([0.0, d[2], -d[1]]) / np.sqrt(d[1] * d[1] + d[2] * d[2])
    return du, np.cross(d, du)


@converter("light.pbrt3_point_position", inverse="light.position_to_pbrt3")
def pbrt3_point_position(from_xyz: Any, ctm: Any = None) -> np.ndarray:
    """pbrt-v3 point light world position = CTM(origin) + from, light-to-world Translate(from)*CTM (pbrt-v3 src/lights/point.cpp, pbrt.md 7.1).

    Domain: finite `from` and an affine CTM (mirrors, 1e8 translations, 1e-8 scales); round trip 1e-13 of the magnitudes."""
    f = as_vec3(from_xyz, "from")
    m = np.eye(4) if ctm is None else as_matrix4(ctm, "light transform")
    return _apply_point(m, np.zeros(3)) + f


@converter("light.position_to_pbrt3", inverse="light.pbrt3_point_position")
def position_to_pbrt3(position: Any, ctm: Any = None) -> np.ndarray:
    """World position to pbrt-v3 point light `from` = position - CTM(origin); with no CTM (identity written) from = position (pbrt.md 7.1).

    Domain: as pbrt3_point_position."""
    p = as_vec3(position, "position")
    if ctm is None:
        return p.copy()
    return p - _apply_point(as_matrix4(ctm, "light transform"), np.zeros(3))


@converter("light.pbrt_spot_to_world", inverse="light.spot_to_world_to_pbrt")
def pbrt_spot_to_world(from_xyz: Any, to_xyz: Any, ctm: Any = None) -> np.ndarray:
    """pbrt spot from/to/CTM to a 4x4 to_world whose +z is the spot direction: CTM*Translate(from)*Inverse(dirToZ) (pbrt-v3 src/lights/spot.cpp).

    Domain: from != to, any affine CTM; from == to has no direction and raises ValueError."""
    f = as_vec3(from_xyz, "from")
    t = as_vec3(to_xyz, "to")
    m = np.eye(4) if ctm is None else as_matrix4(ctm, "light transform")
    d = _unit(t - f, "spot direction (to - from)")
    du, dv = _coordinate_system(d)
    frame = np.eye(4)  # Inverse(dirToZ): dirToZ is orthonormal, so its transpose
    frame[:3, 0], frame[:3, 1], frame[:3, 2] = du, dv, d
    res = m @ transforms.translate(*f) @ frame
    if not np.all(np.isfinite(res)):
        raise ValueError("spot light transform is not finite")
    return res


@converter("light.spot_to_world_to_pbrt", inverse="light.pbrt_spot_to_world")
def spot_to_world_to_pbrt(to_world: Any, to_xyz: Any = None, ctm: Any = None) -> tuple[np.ndarray, np.ndarray]:
    """Spot to_world to pbrt (from, to) = (origin, origin + local +z) in the frame of `ctm` (identity if None) (pbrt-v3 src/lights/spot.cpp); roll about +z is not kept.

    `to_xyz` is the slot of the forward converter's `to` argument, which the
    engine passes again on export; it is not used. Domain: a to_world with a nonzero +z column; a CTM of
    condition number <= 1e12 (else ValueError, _common.invert4)."""
    m = as_matrix4(to_world, "spot to_world")
    if ctm is not None:
        m = invert4(ctm, "light transform") @ m
    origin = _apply_point(m, np.zeros(3))
    d = _unit(m[:3, :3] @ np.array([0.0, 0.0, 1.0]), "spot direction")
    return origin, origin + d


@converter("light.pbrt_distant_direction", inverse="light.direction_to_pbrt_distant")
def pbrt_distant_direction(from_xyz: Any, to_xyz: Any, ctm: Any = None) -> np.ndarray:
    """pbrt distant light from/to/CTM to the world direction the light travels, normalize(CTM * (to - from)) (pbrt-v3 src/lights/distant.cpp, pbrt.md 7.1).

    Domain: CTM * (to - from) nonzero (else ValueError)."""
    f = as_vec3(from_xyz, "from")
    t = as_vec3(to_xyz, "to")
    m = np.eye(4) if ctm is None else as_matrix4(ctm, "light transform")
    return _unit(m[:3, :3] @ (t - f), "distant light direction (CTM * (to - from))")


@converter("light.direction_to_pbrt_distant", inverse="light.pbrt_distant_direction")
def direction_to_pbrt_distant(direction: Any, to_xyz: Any = None, ctm: Any = None) -> tuple[np.ndarray, np.ndarray]:
    """Travel direction to pbrt distant (from, to) = ((0,0,0), CTM^-1 direction), CTM identity if None (pbrt-v3 src/lights/distant.cpp).

    `to_xyz` is the slot of the forward converter's `to` argument, which the
    engine passes again on export; it is not used. Domain: a nonzero direction; a CTM of condition number
    <= 1e12 (else ValueError); round trip to 1e-9 x condition number."""
    d = _unit(as_vec3(direction, "direction"), "direction")
    if ctm is not None:
        d = _unit(invert4(ctm, "light transform")[:3, :3] @ d, "direction in light space")
    return np.zeros(3), d
