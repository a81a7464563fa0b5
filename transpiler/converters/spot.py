"""Spot light cone conversions. Canonical spot: `cutoff` (half-angle of the
cone edge, degrees) and `beam_width` (half-angle where the falloff starts)."""
from __future__ import annotations

import numpy as np

from . import Approx, converter
from ._common import Number, as_array, first_given, out, wrap


def _cone(value: Number | None, what: str) -> tuple[np.ndarray, bool]:
    if value is None:
        raise ValueError(f"the spot {what} is needed for this conversion")
    a, scalar = as_array(value, what)
    if np.any(a < 0) or np.any(a > 180):
        raise ValueError(f"{what} must lie in [0, 180] degrees, got {value!r}")
    return a, scalar


@converter("spot.pbrt_delta_to_beam", inverse="spot.beam_to_pbrt_delta")
def pbrt_delta_to_beam(conedelta: Number, coneangle: Number | None, *more: Number | None) -> Number | Approx:
    """pbrt conedeltaangle to beam_width = coneangle - conedelta, clamped to [0, coneangle] (pbrt-v3 src/lights/spot.cpp, pbrt.md 7.1).

    Domain: coneangle in [0, 180] (0 and 180 included; outside raises ValueError), conedelta in [0, coneangle];
    a conedelta outside is clamped and reported."""
    d, s1 = as_array(conedelta, "conedeltaangle")
    c, s2 = _cone(first_given(coneangle, *more), "coneangle")
    beam = c - d
    clamped = bool(np.any((beam < 0) | (beam > c)))
    beam = np.clip(beam, 0.0, c)
    return wrap(out(beam, s1 and s2), clamped, "conedeltaangle outside [0, coneangle]; beam width clamped")


@converter("spot.beam_to_pbrt_delta", inverse="spot.pbrt_delta_to_beam")
def beam_to_pbrt_delta(beam_width: Number, cutoff: Number | None, *more: Number | None) -> Number | Approx:
    """beam_width to pbrt conedeltaangle = cutoff - beam_width, clamped to [0, cutoff] (pbrt-v3 src/lights/spot.cpp, pbrt.md 7.1).

    On export the engine passes the rule's native `args` (coneangle, possibly
    not written yet: None) before its `export_args` (cutoff); the first value
    given is the cone angle. Domain: cutoff in [0, 180], beam_width in [0, cutoff] (outside, clamped and reported)."""
    b, s1 = as_array(beam_width, "beam_width")
    c, s2 = _cone(first_given(cutoff, *more), "cutoff")
    delta = c - b
    clamped = bool(np.any((delta < 0) | (delta > c)))
    delta = np.clip(delta, 0.0, c)
    return wrap(out(delta, s1 and s2), clamped, "beam width outside [0, cutoff]; conedeltaangle clamped")


@converter("spot.mitsuba_default_beam")
def mitsuba_default_beam(cutoff: Number) -> Number:
    """Mitsuba's default spot beamWidth/beam_width = 0.75 * cutoff angle (mitsuba.md 6)."""
    c, scalar = _cone(cutoff, "cutoff")
    return out(0.75 * c, scalar)
