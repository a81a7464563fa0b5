"""Camera conversions: field of view between image axes, and the camera
frame. Canonical fov spans the image x (width) axis; canonical camera
to_world follows Mitsuba (local +z forward, +y up, local +x = image left)."""
from __future__ import annotations

from typing import Any

import numpy as np

from .. import transforms
from . import Approx, converter
from ._common import Number, as_array, invert4_clamped, as_matrix4, out, wrap

AXES = ("x", "y", "diagonal", "smaller", "larger")
# A perspective fov must lie in (0, 180) (tan(fov/2) is 0 or infinite at the ends); values outside
# [FOV_MIN_DEG, FOV_MAX_DEG], given or computed, are clamped into it and reported. The lower end is far below
# any real lens (1e-4 degrees on a 1:1000 image is 1e-7 on its short axis) and keeps tan() well away from 0.
FOV_MIN_DEG = 1e-9
FOV_MAX_DEG = 179.999
_FLIP_X = transforms.scale(-1.0, 1.0, 1.0)


def _axis(axis: str | None) -> str:
    """The axis name, lowercased; None (not given) is Mitsuba's default "x" (Mitsuba 0.6 src/librender/sensor.cpp)."""
    if axis is None:
        return "x"
    if not isinstance(axis, str) or axis.strip().lower() not in AXES:
        raise ValueError(f"fov axis must be one of {', '.join(AXES)}, got {axis!r}")
    return axis.strip().lower()


def _axis_length(axis: str, w: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Image extent along `axis` in the same units as the width (Mitsuba 3 src/render/sensor.cpp parse_fov)."""
    if axis == "x":
        return w
    if axis == "y":
        return h
    if axis == "diagonal":
        return np.hypot(w, h)
    if axis == "smaller":  # y if aspect > 1 else x
        return np.where(w > h, h, w)
    return np.where(w > h, w, h)  # larger: x if aspect > 1 else y


def _size(width: Any, height: Any, notes: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """The image size; a side <= 0 is one pixel (as the film's domain, rules/canonical.domains.yaml), noted."""
    if width is None or height is None:
        raise ValueError("the image width and height are needed to convert this field of view")
    w, _ = as_array(width, "image width")
    h, _ = as_array(height, "image height")
    if np.any(w <= 0) or np.any(h <= 0):
        notes.append(f"image size {width!r} x {height!r} has a side <= 0; taken as 1 pixel")
        w, h = np.where(w <= 0, 1.0, w), np.where(h <= 0, 1.0, h)
    return w, h


def _convert(fov_deg: Number, scale: np.ndarray, notes: list[str] | None = None) -> Number | Approx:
    f, scalar = as_array(fov_deg, "fov")
    bad_in = bool(np.any((f < FOV_MIN_DEG) | (f > FOV_MAX_DEG)))
    f = np.clip(f, FOV_MIN_DEG, FOV_MAX_DEG)
    res = np.degrees(2.0 * np.arctan(np.tan(np.radians(f) / 2.0) * scale))
    bad_out = bool(np.any((res < FOV_MIN_DEG) | (res > FOV_MAX_DEG)))
    res = np.clip(res, FOV_MIN_DEG, FOV_MAX_DEG)
    if bad_in:
        reason = (f"field of view {fov_deg!r} outside [{FOV_MIN_DEG:g}, {FOV_MAX_DEG}] degrees (no perspective "
                  "projection at 0 or 180) clamped into it")
    else:
        reason = f"field of view on the target axis clamped into [{FOV_MIN_DEG:g}, {FOV_MAX_DEG}] degrees"
    reasons = ([reason] if bad_in or bad_out else []) + list(notes or [])
    return wrap(out(res, scalar and np.ndim(res) == 0), bool(reasons), "; ".join(reasons))


def _ratio(axis: str | None, width: Any, height: Any, notes: list[str]) -> np.ndarray:
    """L_axis / width; the image size is needed for every axis but x."""
    ax = _axis(axis)
    if ax == "x" and width is None and height is None:
        return np.float64(1.0)
    w, h = _size(width, height, notes)
    return _axis_length(ax, w, h) / w


@converter("camera.fov_to_x", inverse="camera.fov_from_x")
def fov_to_x(fov_deg: Number, axis: str | None, width: Number | None = None, height: Number | None = None) -> Number | Approx:
    """Fov spanning `axis` to fov spanning image x: tan(fx/2) = tan(f/2)*w/L_axis (Mitsuba 3 src/render/sensor.cpp parse_fov).

    Domain: fov in [1e-9, 179.999] degrees, width and height > 0 (aspect 1:1000 either way included): exact.
    A fov outside it (0, negative, 180 and above), or a result outside it, is clamped into it and reported;
    an image side <= 0 is one pixel, reported; a missing image size raises ValueError. Round trip 1e-9
    relative when no step clamps."""
    notes: list[str] = []
    return _convert(fov_deg, 1.0 / _ratio(axis, width, height, notes), notes)


@converter("camera.fov_from_x", inverse="camera.fov_to_x")
def fov_from_x(fov_x_deg: Number, axis: str | None, width: Number | None = None, height: Number | None = None) -> Number | Approx:
    """Fov spanning image x to fov spanning `axis`: tan(f/2) = tan(fx/2)*L_axis/w (parse_fov; pbrt's fov spans the
    smaller axis: pbrt-v4 src/pbrt/cameras.cpp PerspectiveCamera::Create).

    Domain: as fov_to_x; round trip 1e-9 relative when neither step clamps."""
    notes: list[str] = []
    return _convert(fov_x_deg, _ratio(axis, width, height, notes), notes)


@converter("camera.pbrt_fov_to_x", inverse="camera.x_to_pbrt_fov")
def pbrt_fov_to_x(fov_deg: Number, width: Number, height: Number) -> Number | Approx:
    """pbrt perspective fov (spans the shorter image axis: pbrt-v3 src/cameras/perspective.cpp, pbrt-v4 src/pbrt/cameras.cpp) to fov spanning image x.

    Domain: as fov_to_x (the "smaller" axis); round trip 1e-9 relative when no step clamps."""
    return fov_to_x(fov_deg, "smaller", width, height)


@converter("camera.x_to_pbrt_fov", inverse="camera.pbrt_fov_to_x")
def x_to_pbrt_fov(fov_x_deg: Number, width: Number, height: Number) -> Number | Approx:
    """Fov spanning image x to pbrt's perspective fov, which spans the shorter image axis (pbrt-v4 src/pbrt/cameras.cpp; docs/canonical.md section 4).

    Domain: as fov_to_x (the "smaller" axis); round trip 1e-9 relative when no step clamps."""
    return fov_from_x(fov_x_deg, "smaller", width, height)


@converter("camera.pbrt_to_world", inverse="camera.world_to_pbrt")
def pbrt_to_world(ctm: Any) -> np.ndarray | Approx:
    """pbrt CTM at Camera (world-to-camera) to canonical to_world = inverse(CTM) @ Scale(-1,1,1) (pbrt-v4
    src/pbrt/util/transform.cpp LookAt; checked by rendering: docs/canonical.md section 4).

    Domain: a 4x4 of condition number <= 1e12 (mirrors, translations of 1e8 and scales of 1e-8 included):
    exact to 1e-13 x condition number, round trip the same. A singular or worse-conditioned CTM (a camera
    scaled to 0 on an axis) is clamped to condition 1e12 (_common.invert4_clamped) and reported."""
    inv, reason = invert4_clamped(ctm, "camera transform")
    return wrap(inv @ _FLIP_X, reason is not None, reason or "")


@converter("camera.world_to_pbrt", inverse="camera.pbrt_to_world")
def world_to_pbrt(to_world: Any) -> np.ndarray | Approx:
    """Canonical camera to_world to the pbrt CTM at Camera = Scale(-1,1,1) @ inverse(to_world) (checked by rendering: docs/canonical.md section 4).

    Domain: as pbrt_to_world (a singular to_world is clamped to condition 1e12 and reported)."""
    inv, reason = invert4_clamped(to_world, "camera to_world")
    return wrap(_FLIP_X @ inv, reason is not None, reason or "")


def lookat_of(to_world: Any, tol: float = 1e-6) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(eye, target, up) of a look-at that rebuilds `to_world` (transforms.look_at_to_world),
    with target = eye + forward. Raises ValueError when no look-at can: the 3x3
    part must be a rotation (orthonormal, det +1); write the matrix instead."""
    m = as_matrix4(to_world, "to_world")
    if not np.array_equal(m[3], [0.0, 0.0, 0.0, 1.0]):
        raise ValueError("to_world is projective; a look-at cannot express it")
    r = m[:3, :3]
    if not np.allclose(r @ r.T, np.eye(3), atol=tol) or transforms.det(r) <= 0:
        raise ValueError("to_world is not a rotation plus translation; a look-at cannot express it")
    eye = m[:3, 3].copy()
    forward = r[:, 2] / np.linalg.norm(r[:, 2])
    up = r[:, 1] / np.linalg.norm(r[:, 1])
    return eye, eye + forward, up


# -- pbrt-v4 shutter ------------------------------------------------------------------------------
# pbrt-v4 refuses a camera whose shutter does not open: src/pbrt/scene.cpp BasicScene::SetOptions computes
# exposureTime = shutterclose - shutteropen from the raw parameters (defaults 1 and 0) and exits when it is <= 0,
# before src/pbrt/cameras.cpp CameraBaseParameters would swap reversed times. The canonical tree has no motion
# (animated transforms keep their first keyframe), so the written interval only matters for the exposure, which
# film.scale_to_pbrt4_iso computes over the same interval (pbrt4_shutter_interval).

def _shutter_times(shutter_open: Any, shutter_close: Any) -> tuple[float, float]:
    """The canonical shutter times as floats, pbrt-v4's defaults (0, 1) for absent ones; non-finite ones raise."""
    o = 0.0 if shutter_open is None else float(np.asarray(shutter_open, dtype=np.float64).reshape(-1)[0])
    c = 1.0 if shutter_close is None else float(np.asarray(shutter_close, dtype=np.float64).reshape(-1)[0])
    if not (np.isfinite(o) and np.isfinite(c)):
        raise ValueError("shutter times must be finite")
    return o, c


def pbrt4_shutter_interval(shutter_open: Any, shutter_close: Any) -> tuple[float, float] | None:
    """The (open, close) pbrt-v4 is given for canonical shutter times: ordered, or None when they do not open
    (pbrt-v4's default interval 0..1 is then written, by leaving both parameters out)."""
    o, c = _shutter_times(shutter_open, shutter_close)
    if o == c:
        return None
    return (min(o, c), max(o, c))


def _degenerate(o: float) -> Approx | None:
    """What an instant shutter at time `o` becomes in pbrt-v4: no parameter (pbrt-v4's 0..1); reported when o != 0."""
    if o == 0.0:
        return None
    return Approx(None, f"pbrt-v4 refuses a shutter that does not open (src/pbrt/scene.cpp BasicScene::SetOptions: "
                        f"shutterclose - shutteropen <= 0); the instant t = {o:g} is written as pbrt-v4's default "
                        "interval 0..1, the same image for a scene without motion")


@converter("camera.pbrt4_shutter_open", inverse="camera.shutter_open_to_pbrt4")
def pbrt4_shutter_open(value: Any) -> float:
    """pbrt-v4 `shutteropen` to the canonical shutter_open (the same time).

    Domain: a finite number: exact; a non-finite one raises ValueError."""
    return _shutter_times(value, None)[0]


@converter("camera.shutter_open_to_pbrt4", inverse="camera.pbrt4_shutter_open")
def shutter_open_to_pbrt4(shutter_open: Any, shutter_close: Any = None) -> float | Approx | None:
    """Canonical shutter_open to pbrt-v4 `shutteropen`: the earlier of the two times, or nothing when the shutter
    does not open (src/pbrt/scene.cpp refuses close <= open; pbrt-v4's default 0..1 stands in).

    Domain: finite times (absent: pbrt-v4's 0 and 1): close > open exact; reversed times are written ordered, exact
    (cameras.cpp CameraBaseParameters swaps them, but scene.cpp refuses them first); equal times give None, exact
    at t = 0 (Mitsuba 3's default) and Approx otherwise. A non-finite time raises ValueError."""
    o, c = _shutter_times(shutter_open, shutter_close)
    ordered = pbrt4_shutter_interval(o, c)
    return _degenerate(o) if ordered is None else ordered[0]


@converter("camera.pbrt4_shutter_close", inverse="camera.shutter_close_to_pbrt4")
def pbrt4_shutter_close(value: Any) -> float:
    """pbrt-v4 `shutterclose` to the canonical shutter_close (the same time).

    Domain: a finite number: exact; a non-finite one raises ValueError."""
    return _shutter_times(None, value)[1]


@converter("camera.shutter_close_to_pbrt4", inverse="camera.pbrt4_shutter_close")
def shutter_close_to_pbrt4(shutter_close: Any, shutter_open: Any = None) -> float | Approx | None:
    """Canonical shutter_close to pbrt-v4 `shutterclose`: the later of the two times, or nothing when the shutter
    does not open (as shutter_open_to_pbrt4).

    Domain: as shutter_open_to_pbrt4 (equal times: None, Approx unless both are 0)."""
    o, c = _shutter_times(shutter_open, shutter_close)
    ordered = pbrt4_shutter_interval(o, c)
    return _degenerate(o) if ordered is None else ordered[1]
