"""Camera conversions: field of view between image axes, and the camera
frame. Canonical fov spans the image x (width) axis; canonical camera
to_world follows Mitsuba (local +z forward, +y up, local +x = image left).
Also the image-axis forms of the field of view that Mitsuba and pbrt spell (`fovAxis`, pbrt's shorter-axis fov)."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ... import transforms
from .. import Approx, converter
from .numbers import Number, as_array, as_matrix4, invert4_clamped, out, wrap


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


def image_size(width: Any, height: Any, notes: list[str]) -> tuple[np.ndarray, np.ndarray]:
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
    w, h = image_size(width, height, notes)
    return _axis_length(ax, w, h) / w


@converter(inverse="common.camera.fov_from_x")
def fov_to_x(fov_deg: Number, axis: str | None, width: Number | None = None, height: Number | None = None) -> Number | Approx:
    """Fov spanning `axis` to fov spanning image x: tan(fx/2) = tan(f/2)*w/L_axis (Mitsuba 3 src/render/sensor.cpp parse_fov).

    Domain: fov in [1e-9, 179.999] degrees, width and height > 0 (aspect 1:1000 either way included): exact.
    A fov outside it (0, negative, 180 and above), or a result outside it, is clamped into it and reported;
    an image side <= 0 is one pixel, reported; a missing image size raises ValueError. Round trip 1e-9
    relative when no step clamps."""
    notes: list[str] = []
    return _convert(fov_deg, 1.0 / _ratio(axis, width, height, notes), notes)


@converter(inverse=fov_to_x)
def fov_from_x(fov_x_deg: Number, axis: str | None, width: Number | None = None, height: Number | None = None) -> Number | Approx:
    """Fov spanning image x to fov spanning `axis`: tan(f/2) = tan(fx/2)*L_axis/w (parse_fov; pbrt's fov spans the
    smaller axis: pbrt-v4 src/pbrt/cameras.cpp PerspectiveCamera::Create).

    Domain: as fov_to_x; round trip 1e-9 relative when neither step clamps."""
    notes: list[str] = []
    return _convert(fov_x_deg, _ratio(axis, width, height, notes), notes)


@converter(inverse="common.camera.x_to_pbrt_fov")
def pbrt_fov_to_x(fov_deg: Number, width: Number, height: Number) -> Number | Approx:
    """pbrt perspective fov (spans the shorter image axis: pbrt-v3 src/cameras/perspective.cpp, pbrt-v4 src/pbrt/cameras.cpp) to fov spanning image x.

    Domain: as fov_to_x (the "smaller" axis); round trip 1e-9 relative when no step clamps."""
    return fov_to_x(fov_deg, "smaller", width, height)


@converter(inverse=pbrt_fov_to_x)
def x_to_pbrt_fov(fov_x_deg: Number, width: Number, height: Number) -> Number | Approx:
    """Fov spanning image x to pbrt's perspective fov, which spans the shorter image axis (pbrt-v4 src/pbrt/cameras.cpp; docs/canonical.md section 4).

    Domain: as fov_to_x (the "smaller" axis); round trip 1e-9 relative when no step clamps."""
    return fov_from_x(fov_x_deg, "smaller", width, height)


@converter(inverse="common.camera.world_to_pbrt")
def pbrt_to_world(ctm: Any) -> np.ndarray | Approx:
    """pbrt CTM at Camera (world-to-camera) to canonical to_world = inverse(CTM) @ Scale(-1,1,1) (pbrt-v4
    src/pbrt/util/transform.cpp LookAt; checked by rendering: docs/canonical.md section 4).

    Domain: a 4x4 of condition number <= 1e12 (mirrors, translations of 1e8 and scales of 1e-8 included):
    exact to 1e-13 x condition number, round trip the same. A singular or worse-conditioned CTM (a camera
    scaled to 0 on an axis) is clamped to condition 1e12 (_common.invert4_clamped) and reported."""
    inv, reason = invert4_clamped(ctm, "camera transform")
    return wrap(inv @ _FLIP_X, reason is not None, reason or "")


@converter(inverse=pbrt_to_world)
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


@converter(inverse="common.camera.x_fov_to_smaller")
def smaller_fov_to_x(fov: Any, width: Any, height: Any) -> Any:
    """pbrt `fov` spans the shorter image side (pbrt-v3 src/cameras/perspective.cpp); canonical fov spans x.

    Domain: as common.camera.fov_to_x on the "smaller" axis: fov in [1e-9, 179.999] degrees, image sides > 0, clamped into
    it and reported outside; round trip with common.camera.x_fov_to_smaller 1e-9 relative."""
    return fov_to_x(fov, "smaller", width, height)


@converter(inverse=smaller_fov_to_x)
def x_fov_to_smaller(fov_x: Any, width: Any, height: Any) -> Any:
    """Canonical x fov to pbrt's shorter-side fov.

    Domain: as common.camera.fov_from_x on the "smaller" axis; round trip 1e-9 relative when nothing clamps."""
    return fov_from_x(fov_x, "smaller", width, height)


@converter(inverse="common.camera.x_fov_to_mitsuba")
def mitsuba_fov_to_x(fov: Any, axis: Any, width: Any, height: Any) -> Any:
    """Mitsuba `fov` along `fovAxis` (default x) to canonical x fov (Mitsuba 0.6 src/librender/sensor.cpp).

    Domain: as common.camera.fov_to_x on Mitsuba's fovAxis (None is x; x, y, diagonal, smaller, larger), fov clamped into
    [1e-9, 179.999] degrees and reported; an unknown axis raises ValueError; round trip 1e-9 relative."""
    return fov_to_x(fov, str(axis or "x"), width, height)


#: The diagonal of 35 mm film, in mm: Mitsuba's focal lengths are 35 mm equivalents.
FILM_35MM_DIAGONAL = math.sqrt(36.0 * 36.0 + 24.0 * 24.0)


@converter()
def mitsuba_focal_length_to_x(focal: Any, width: Any, height: Any) -> Any:
    """Mitsuba's focal length ("50mm", its default when no fov is given) to canonical x fov: the fov along the
    film's diagonal is 2 atan(43.27 / 2f) for 35 mm film (Mitsuba 0.6 src/sensors/perspective.cpp
    PerspectiveCamera::configure; Mitsuba 3 src/render/sensor.cpp parse_fov: its default renders a square film at
    an x fov of 34.02 degrees, measured with mitsuba 3.x).

    Domain: a positive number of millimetres, with or without the "mm" suffix; the result as fov_to_x on the
    diagonal (exact). Anything else raises ValueError. Import only: export writes `fov`."""
    text = str(focal).strip()
    number = text[:-2] if text.endswith("mm") else text
    try:
        f = float(number)
    except ValueError:
        raise ValueError(f"a focal length is a number of millimetres (\"50mm\"), got {text!r}") from None
    if not math.isfinite(f) or f <= 0:
        raise ValueError(f"a focal length must be positive and finite, got {text!r}")
    diagonal = math.degrees(2.0 * math.atan(FILM_35MM_DIAGONAL / (2.0 * f)))
    return fov_to_x(diagonal, "diagonal", width, height)


@converter(inverse=mitsuba_fov_to_x)
def x_fov_to_mitsuba(fov_x: Any, axis: Any, width: Any, height: Any) -> Any:
    """Canonical x fov along the fovAxis the rule writes.

    Domain: as common.camera.fov_from_x on the fovAxis the rule writes (None is x); round trip 1e-9 relative when nothing
    clamps."""
    return fov_from_x(fov_x, str(axis or "x"), width, height)
