"""LuxCore sky2 and sun frames: LuxCore's sky is Z-up in its light space, the canonical sky Y-up.

LuxCore evaluates sky2 and sun in light space with +Z up, after its `transformation` (light to world;
slg/lights/sky2light.cpp Preprocess: absoluteSunDir = lightToWorld * localSunDir, and the sky model is
evaluated against the local +Z). The canonical sky is Mitsuba 0.6's, +Y up (docs/canonical.md section 9).
So canonical to_world = T_lux @ R, with R the rotation taking canonical local +Y (up) to LuxCore local +Z:
R = Rx(+90 deg), columns (1,0,0), (0,0,1), (0,-1,0). The sky models depend on the sun's elevation and the
angle to it only, so the azimuth reference of this frame change does not show.
"""
from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from .. import Approx, converter
from ..common.numbers import as_float, as_matrix4, as_vec3, invert4_clamped, wrap
from .values import DEFAULT_DIRECTION, mean, unit_direction


R = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])


def _m4(m: Any) -> np.ndarray:
    """A light transformation as a 4x4 float matrix (identity for None); non-finite or not 16 values raises."""
    return as_matrix4(m if m is not None else np.eye(4), "light transformation")


@converter(inverse="luxcore.sky.world_to_sky_frame")
def sky_frame_to_world(transformation: Any) -> np.ndarray:
    """LuxCore sky/sun `transformation` (Z-up light space) -> canonical to_world (Y-up): T @ Rx(+90).

    Domain: any finite 4x4 matrix (mirrored, singular, translated or scaled any amount): exact, since Rx(+90)
    only permutes columns and flips one sign; the round trip with world_to_sky_frame is bitwise exact. Not 16
    finite values raises ValueError."""
    return _m4(transformation) @ R


@converter(inverse=sky_frame_to_world)
def world_to_sky_frame(to_world: Any, *_: Any) -> np.ndarray:
    """Canonical sky to_world -> LuxCore `transformation`: to_world @ Rx(-90).

    Domain: any finite 4x4 matrix: exact (a column permutation and one sign); round trip bitwise exact. Not 16
    finite values raises ValueError."""
    return _m4(to_world) @ R.T


@converter(inverse="luxcore.sky.sky_dir_out")
def sky_dir_in(direction: Any, transformation: Any = None) -> Any:
    """LuxCore sky2/sun `dir` (light space, towards the sun) -> the world direction to the sun: the
    transformation's 3x3 part applied, normalised (slg/lights/sky2light.cpp Preprocess).

    Domain: any finite 3-vector and finite 4x4 transformation: a unit vector, exact to round-off. A zero-length
    dir is LuxCore's default (0, 0, 1) (parselights.cpp), and a dir a singular transformation sends to zero
    goes through the nearest matrix of condition 1e12, both reported; round trip with sky_dir_out within
    1e-15 x the transformation's condition number. A wrong count of values raises ValueError."""
    d, reason = unit_direction(direction, _m4(transformation)[:3, :3], "sun dir")
    return wrap(d, reason is not None, reason or "")


@converter(inverse=sky_dir_in)
def sky_dir_out(world_dir: Any, *args: Any) -> Any:
    """World direction to the sun -> LuxCore `dir` in the light space of the transformation written for the
    sky's to_world (the last argument): inverse(to_world @ Rx(-90)) applied to the direction, normalised.

    Domain: any finite 3-vector and finite to_world: a unit vector; round trip with sky_dir_in within 1e-15 x
    the condition number of to_world's 3x3 part. A zero-length direction is written as LuxCore's default dir
    (0, 0, 1); a singular or ill-conditioned to_world (condition above 1e12) is inverted through
    _common.invert4_clamped; both reported. A wrong count of values raises ValueError."""
    to_world = args[-1] if args else None
    w = as_vec3(world_dir, "sun_direction")
    if not np.any(w):
        return Approx(list(DEFAULT_DIRECTION), "a zero-length sun direction is written as LuxCore's default dir "
                                               "(0, 0, 1) (src/slg/scene/parselights.cpp)")
    linear = np.eye(4)
    linear[:3, :3] = world_to_sky_frame(to_world)[:3, :3]
    inv, why = invert4_clamped(linear, "the sky's to_world")
    d, reason = unit_direction(w, inv[:3, :3], "sun direction")
    reason = "; ".join(r for r in (why, reason) if r) or None
    return wrap(d, reason is not None, reason or "")


#: LuxCore sky2 radiance over Mitsuba 3 sunsky radiance (sky only) for the same sun and turbidity, measured by
#: rendering both (tests/formats/luxcore/test_luxcore_sky.py re-measures it): 48,600 to 65,800 over sun elevations 15, 45 and
#: 75 degrees and views to the zenith, away from the sun and to the side (turbidity 2.2). Both are the
#: Hosek-Wilkie model; LuxCore evaluates its RGB dataset unscaled. The median is used: within +-15%.
SKY2_PER_SUNSKY = 55000.0


_MAX_GAIN = sys.float_info.max / SKY2_PER_SUNSKY


@converter(inverse="luxcore.sky.sky2_scale")
def sky2_gain(gain: Any, *_: Any) -> Any:
    """LuxCore sky2 `gain` -> the canonical sky scale (Mitsuba's units): mean gain x SKY2_PER_SUNSKY.

    Domain: a finite number or RGB (reduced to its mean), negative kept: always approximated (the calibration is
    +-15%); |mean gain| above 1.8e308 / SKY2_PER_SUNSKY (3.3e303) is clamped to it (the scale would overflow),
    reported. Round trip with sky2_scale: the gain back to 1 ulp (2.3e-16 relative) for |gain| >= 1e-300 or 0.
    A texture raises ValueError."""
    m = mean(gain if gain is not None else 1.0)
    g = as_float(m.value if isinstance(m, Approx) else m, "sky2 gain", "a number or an RGB")
    reason = (f"LuxCore's sky2 is {SKY2_PER_SUNSKY:.0f} times as bright as Mitsuba's sky model for the same sun "
              "(measured by rendering, +-15% over sun elevations and views)")
    if abs(g) > _MAX_GAIN:
        reason += f"; a sky2 gain of {g:.3g} is clamped to {math.copysign(_MAX_GAIN, g):.3g} (the scale would overflow)"
        g = math.copysign(_MAX_GAIN, g)
    return Approx(g * SKY2_PER_SUNSKY, reason)


@converter(inverse=sky2_gain)
def sky2_scale(scale: Any, *_: Any) -> Any:
    """The canonical sky scale -> LuxCore sky2 `gain` (RGB): scale / SKY2_PER_SUNSKY.

    Domain: a finite number or RGB (its mean), negative kept: always approximated (the calibration, +-15%);
    round trip with sky2_gain: the scale back to 1 ulp (2.3e-16 relative) for |scale| >= 1.3e-303 (a smaller one
    gives a subnormal gain that keeps fewer digits). A texture raises ValueError."""
    m = mean(scale)
    s = as_float(m.value if isinstance(m, Approx) else m, "sky scale", "a number or an RGB")
    return Approx({"rgb": [s / SKY2_PER_SUNSKY] * 3},
                  f"Mitsuba's sky model is 1/{SKY2_PER_SUNSKY:.0f} as bright as LuxCore's sky2 (measured, +-15%)")
