"""Point, spot and distant light placement from pbrt's `from`/`to` and CTM.

Facts from pbrt-v3 src/lights/{point,spot,distant}.cpp:
- point: light-to-world = Translate(from) * CTM, so `from` is a world-space offset.
- spot: light-to-world = CTM * Translate(from) * Inverse(dirToZ), dirToZ the
  frame whose rows are (du, dv, dir), dir = normalize(to - from) and du, dv
  from pbrt's CoordinateSystem(dir) (src/core/geometry.h); light +z = dir.
- distant: the direction towards the light is CTM applied to (from - to)
  (a vector: the 3x3 part), normalised; the light travels the opposite way.

Also light scales that multiply an emission value (pbrt-v3's `scale`, Mitsuba's and pbrt-v4's float scales)."""
from __future__ import annotations

from typing import Any

import numpy as np

from ... import transforms
from .. import Approx, converter
from .numbers import as_matrix4, as_vec3, invert4_clamped, wrap
from .values import times_scale


# The direction pbrt's own defaults give a spot or distant light (from (0,0,0), to (0,0,1): pbrt-v3
# src/lights/spot.cpp and distant.cpp CreateSpotLight/CreateDistantLight); a light whose from and to coincide
# (or whose CTM flattens its direction to zero) has no direction, and gets this one, reported.
DEFAULT_DIRECTION = np.array([0.0, 0.0, 1.0])


def _apply_point(m: np.ndarray, p: np.ndarray) -> np.ndarray:
    h = m @ np.append(p, 1.0)
    if h[3] == 0.0 or not np.all(np.isfinite(h)):
        raise ValueError("light transform maps the point to infinity")
    return h[:3] / h[3]


def _unit(v: np.ndarray, what: str, notes: list[str] | None = None) -> np.ndarray:
    """v / |v|; a zero (or underflowing) v is DEFAULT_DIRECTION, with a note appended to `notes` (or a
    ValueError when no notes are collected)."""
    n = np.linalg.norm(v)
    if np.isfinite(n) and n > 0.0:
        u = v / n
        if np.all(np.isfinite(u)) and abs(np.linalg.norm(u) - 1.0) < 1e-9:
            return u
    if notes is None:
        raise ValueError(f"{what} has zero length")
    notes.append(f"{what} has zero length: the default direction (0, 0, 1) is used")
    return DEFAULT_DIRECTION.copy()


def _approx(value: Any, notes: list[str]) -> Any:
    return wrap(value, bool(notes), "; ".join(notes))


def _coordinate_system(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """pbrt-v3 CoordinateSystem(v1): two unit vectors completing a right-handed frame (src/core/geometry.h)."""
    if abs(d[0]) > abs(d[1]):
        du = np.array([-d[2], 0.0, d[0]]) / np.sqrt(d[0] * d[0] + d[2] * d[2])
    else:
        du = np.array([0.0, d[2], -d[1]]) / np.sqrt(d[1] * d[1] + d[2] * d[2])
    return du, np.cross(d, du)


@converter(inverse="common.light.position_to_pbrt3")
def pbrt3_point_position(from_xyz: Any, ctm: Any = None) -> np.ndarray:
    """pbrt-v3 point light world position = CTM(origin) + from, light-to-world Translate(from)*CTM (pbrt-v3 src/lights/point.cpp).

    Domain: finite `from` and an affine CTM (mirrors, 1e8 translations, 1e-8 scales); round trip 1e-13 of the magnitudes."""
    f = as_vec3(from_xyz, "from")
    m = np.eye(4) if ctm is None else as_matrix4(ctm, "light transform")
    return _apply_point(m, np.zeros(3)) + f


@converter(inverse=pbrt3_point_position)
def position_to_pbrt3(position: Any, ctm: Any = None) -> np.ndarray:
    """World position to pbrt-v3 point light `from` = position - CTM(origin); with no CTM (identity written) from = position (pbrt-v3 src/lights/point.cpp).

    Domain: as pbrt3_point_position."""
    p = as_vec3(position, "position")
    if ctm is None:
        return p.copy()
    return p - _apply_point(as_matrix4(ctm, "light transform"), np.zeros(3))


@converter(inverse="common.light.spot_to_world_to_pbrt")
def pbrt_spot_to_world(from_xyz: Any, to_xyz: Any, ctm: Any = None) -> np.ndarray | Approx:
    """pbrt spot from/to/CTM to a 4x4 to_world whose +z is the spot direction: CTM*Translate(from)*Inverse(dirToZ) (pbrt-v3 src/lights/spot.cpp).

    Domain: finite from != to, any affine CTM (mirrors, 1e8 translations, 1e-8 scales): exact; round trip of
    the origin and direction 1e-13 x condition number. from == to has no direction: (0, 0, 1), pbrt's default,
    reported."""
    f = as_vec3(from_xyz, "from")
    t = as_vec3(to_xyz, "to")
    m = np.eye(4) if ctm is None else as_matrix4(ctm, "light transform")
    notes: list[str] = []
    d = _unit(t - f, "spot direction (to - from)", notes)
    du, dv = _coordinate_system(d)
    frame = np.eye(4)  # Inverse(dirToZ): dirToZ is orthonormal, so its transpose
    frame[:3, 0], frame[:3, 1], frame[:3, 2] = du, dv, d
    res = m @ transforms.translate(*f) @ frame
    if not np.all(np.isfinite(res)):
        raise ValueError("spot light transform is not finite")
    return _approx(res, notes)


@converter(inverse=pbrt_spot_to_world)
def spot_to_world_to_pbrt(to_world: Any, to_xyz: Any = None, ctm: Any = None) -> tuple[np.ndarray, np.ndarray] | Approx:
    """Spot to_world to pbrt (from, to) = (origin, origin + local +z) in the frame of `ctm` (identity if None) (pbrt-v3 src/lights/spot.cpp); roll about +z is not kept.

    `to_xyz` is the slot of the forward converter's `to` argument, which the
    engine passes again on export; it is not used. Domain: a to_world with a nonzero +z column and a CTM of
    condition number <= 1e12: exact. A singular CTM is clamped to condition 1e12 (_common.invert4_clamped),
    a zero +z column gets the direction (0, 0, 1); both reported."""
    m = as_matrix4(to_world, "spot to_world")
    notes: list[str] = []
    if ctm is not None:
        inv, why = invert4_clamped(ctm, "light transform")
        notes += [why] if why else []
        m = inv @ m
    origin = _apply_point(m, np.zeros(3))
    d = _unit(m[:3, :3] @ np.array([0.0, 0.0, 1.0]), "spot direction", notes)
    return _approx((origin, origin + d), notes)


@converter(inverse="common.light.direction_to_pbrt_distant")
def pbrt_distant_direction(from_xyz: Any, to_xyz: Any, ctm: Any = None) -> np.ndarray | Approx:
    """pbrt distant light from/to/CTM to the world direction the light travels, normalize(CTM * (to - from)) (pbrt-v3 src/lights/distant.cpp).

    Domain: finite from, to and CTM with CTM * (to - from) nonzero: exact (round trip 1e-9 x condition number).
    A zero CTM * (to - from) (from == to, or a CTM that flattens it) gets the direction (0, 0, 1), reported."""
    f = as_vec3(from_xyz, "from")
    t = as_vec3(to_xyz, "to")
    m = np.eye(4) if ctm is None else as_matrix4(ctm, "light transform")
    notes: list[str] = []
    return _approx(_unit(m[:3, :3] @ (t - f), "distant light direction (CTM * (to - from))", notes), notes)


@converter(inverse=pbrt_distant_direction)
def direction_to_pbrt_distant(direction: Any, to_xyz: Any = None, ctm: Any = None) -> tuple[np.ndarray, np.ndarray] | Approx:
    """Travel direction to pbrt distant (from, to) = ((0,0,0), CTM^-1 direction), CTM identity if None (pbrt-v3 src/lights/distant.cpp).

    `to_xyz` is the slot of the forward converter's `to` argument, which the
    engine passes again on export; it is not used. Domain: a nonzero direction and a CTM of condition number
    <= 1e12: exact, round trip to 1e-9 x condition number. A zero direction gets (0, 0, 1) and a singular CTM
    is clamped to condition 1e12 (_common.invert4_clamped), both reported."""
    notes: list[str] = []
    d = _unit(as_vec3(direction, "direction"), "direction", notes)
    if ctm is not None:
        inv, why = invert4_clamped(ctm, "light transform")
        notes += [why] if why else []
        d = _unit(inv[:3, :3] @ d, "direction in light space", notes)
    return _approx((np.zeros(3), d), notes)


@converter(inverse="common.light.unscaled")
def scaled(v: Any, scale: Any = None) -> Any:
    """pbrt light value x its `scale` spectrum (pbrt-v3 src/lights/*.cpp): the canonical emission is the product.

    Domain: an emission (number, {rgb}, {blackbody, scale}, {spectrum}) times a scale (number, {rgb} or list; None
    is 1): the product, exact to rounding (round trip with common.light.unscaled 1e-12 relative); a coloured scale on a
    blackbody or spectrum, or any scale but 1 on a texture, is not applied, reported."""
    return times_scale(v, scale)


@converter(inverse=scaled)
def unscaled(v: Any, scale: Any = None) -> Any:
    """Canonical emission written with the scale the rule writes (normally 1).

    Domain: as common.light.scaled with 1 / scale (1e-12 relative round trip); a scale with a 0 component cannot be
    undone: the emission is written unscaled, reported."""
    if scale is None:
        return v
    if isinstance(scale, dict):
        s = np.asarray(scale["rgb"], dtype=np.float64)
    else:
        s = np.resize(np.asarray(scale, dtype=np.float64).reshape(-1), 3)
    if (s == 0).any():
        return Approx(v, "a light scale of 0 cannot be undone; the emission is written unscaled")
    return times_scale(v, {"rgb": (1.0 / s).tolist()})


@converter(inverse="common.light.identity_scale")
def float_scale(v: Any) -> Any:
    """Mitsuba envmap `scale` (a float) as the canonical scale.

    Domain: a finite number: exact; round trip with common.light.identity_scale exact; a non-number raises."""
    return float(v)


@converter(inverse=float_scale)
def identity_scale(v: Any) -> Any:
    """Canonical envmap scale as Mitsuba's float: a coloured scale becomes its luminance.

    Domain: a number or gray {rgb}: exact; a coloured {rgb} becomes its Rec.709 luminance and a textured scale 1,
    both reported."""
    if isinstance(v, dict) and "rgb" in v:
        r = v["rgb"]
        if max(r) - min(r) > 1e-9:
            return Approx(0.2126 * r[0] + 0.7152 * r[1] + 0.0722 * r[2], "a coloured environment scale became its luminance")
        return float(r[0])
    return float(v) if isinstance(v, (int, float)) else Approx(1.0, "a textured environment scale was dropped")
