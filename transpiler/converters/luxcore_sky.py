"""LuxCore sky2 and sun frames: LuxCore's sky is Z-up in its light space, the canonical sky Y-up.

LuxCore evaluates sky2 and sun in light space with +Z up, after its `transformation` (light to world;
slg/lights/sky2light.cpp Preprocess: absoluteSunDir = lightToWorld * localSunDir, and the sky model is
evaluated against the local +Z). The canonical sky is Mitsuba 0.6's, +Y up (docs/canonical.md section 9).
So canonical to_world = T_lux @ R, with R the rotation taking canonical local +Y (up) to LuxCore local +Z:
R = Rx(+90 deg), columns (1,0,0), (0,0,1), (0,-1,0). The sky models depend on the sun's elevation and the
angle to it only, so the azimuth reference of this frame change does not show.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from . import Approx, converter
from ._common import as_vec3

R = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])


def _m4(m: Any) -> np.ndarray:
    a = np.asarray(m if m is not None else np.eye(4), dtype=np.float64).reshape(4, 4)
    if not np.all(np.isfinite(a)):
        raise ValueError("a light transformation must be finite")
    return a


@converter("luxcore.sky_frame_to_world", inverse="luxcore.world_to_sky_frame")
def sky_frame_to_world(transformation: Any) -> np.ndarray:
    """LuxCore sky/sun `transformation` (Z-up light space) -> canonical to_world (Y-up): T @ Rx(+90)."""
    return _m4(transformation) @ R


@converter("luxcore.world_to_sky_frame", inverse="luxcore.sky_frame_to_world")
def world_to_sky_frame(to_world: Any, *_: Any) -> np.ndarray:
    """Canonical sky to_world -> LuxCore `transformation`: to_world @ Rx(-90)."""
    return _m4(to_world) @ R.T


def _normalised(d: np.ndarray) -> list:
    n = float(np.linalg.norm(d))
    if not np.isfinite(n) or n == 0:
        raise ValueError("a sun direction must be finite and of non-zero length")
    return (d / n).tolist()


@converter("luxcore.sky_dir_in", inverse="luxcore.sky_dir_out")
def sky_dir_in(direction: Any, transformation: Any = None) -> list:
    """LuxCore sky2/sun `dir` (light space, towards the sun) -> the world direction to the sun."""
    d = as_vec3(direction if direction is not None else [0, 0, 1], "dir")
    return _normalised(_m4(transformation)[:3, :3] @ d)


@converter("luxcore.sky_dir_out", inverse="luxcore.sky_dir_in")
def sky_dir_out(world_dir: Any, *args: Any) -> list:
    """World direction to the sun -> LuxCore `dir` in the light space of the transformation written for the
    sky's to_world (the last argument): inverse(to_world @ Rx(-90)) applied to the direction."""
    to_world = args[-1] if args else None
    t = world_to_sky_frame(to_world)
    return _normalised(np.linalg.solve(t[:3, :3], as_vec3(world_dir, "sun_direction")))


#: LuxCore sky2 radiance over Mitsuba 3 sunsky radiance (sky only) for the same sun and turbidity, measured by
#: rendering both (tests/test_luxcore_sky.py re-measures it): 48,600 to 65,800 over sun elevations 15, 45 and
#: 75 degrees and views to the zenith, away from the sun and to the side (turbidity 2.2). Both are the
#: Hosek-Wilkie model; LuxCore evaluates its RGB dataset unscaled. The median is used: within +-15%.
SKY2_PER_SUNSKY = 55000.0


@converter("luxcore.sky2_gain", inverse="luxcore.sky2_scale")
def sky2_gain(gain: Any, *_: Any) -> Any:
    """LuxCore sky2 `gain` -> the canonical sky scale (Mitsuba's units): mean gain x SKY2_PER_SUNSKY."""
    from .luxcore import mean

    m = mean(gain if gain is not None else 1.0)
    value = (m.value if hasattr(m, "value") else m) * SKY2_PER_SUNSKY
    return Approx(value, f"LuxCore's sky2 is {SKY2_PER_SUNSKY:.0f} times as bright as Mitsuba's sky model for the "
                         "same sun (measured by rendering, +-15% over sun elevations and views)")


@converter("luxcore.sky2_scale", inverse="luxcore.sky2_gain")
def sky2_scale(scale: Any, *_: Any) -> Any:
    """The canonical sky scale -> LuxCore sky2 `gain` (RGB): scale / SKY2_PER_SUNSKY."""
    s = float(np.mean(scale["rgb"])) if isinstance(scale, dict) and "rgb" in scale else float(scale)
    return Approx({"rgb": [s / SKY2_PER_SUNSKY] * 3},
                  f"Mitsuba's sky model is 1/{SKY2_PER_SUNSKY:.0f} as bright as LuxCore's sky2 (measured, +-15%)")
