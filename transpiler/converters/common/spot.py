"""Spot light cone conversions. Canonical spot: `cutoff` (half-angle of the
cone edge, degrees) and `beam_width` (half-angle where the falloff starts)."""
from __future__ import annotations

from typing import Any

import numpy as np

from .. import Approx, converter
from .numbers import Number, as_array, out, wrap


def first_given(*values: Any) -> Any:
    """The first value that is not None (None when all are)."""
    for v in values:
        if v is not None:
            return v
    return None


def _cone(value: Number | None, what: str, notes: list[str]) -> tuple[np.ndarray, bool]:
    """The cone half-angle clamped into [0, 180] degrees (a note in `notes` when it was outside); a
    missing one raises ValueError."""
    if value is None:
        raise ValueError(f"the spot {what} is needed for this conversion")
    a, scalar = as_array(value, what)
    if np.any(a < 0) or np.any(a > 180):
        notes.append(f"{what} {value!r} outside [0, 180] degrees clamped into it")
        a = np.clip(a, 0.0, 180.0)
    return a, scalar


@converter(inverse="common.spot.beam_to_pbrt_delta")
def pbrt_delta_to_beam(conedelta: Number, coneangle: Number | None, *more: Number | None) -> Number | Approx:
    """pbrt conedeltaangle to beam_width = coneangle - conedelta, clamped to [0, coneangle] (pbrt-v3 src/lights/spot.cpp).

    Domain: coneangle in [0, 180] (0 and 180 included), conedelta in [0, coneangle]: exact, round trip
    1e-12 absolute. A coneangle outside [0, 180] and a conedelta outside [0, coneangle] are clamped into them
    and reported; a missing coneangle raises ValueError."""
    notes: list[str] = []
    d, s1 = as_array(conedelta, "conedeltaangle")
    c, s2 = _cone(first_given(coneangle, *more), "coneangle", notes)
    beam = c - d
    if np.any((beam < 0) | (beam > c)):
        notes.append("conedeltaangle outside [0, coneangle]; beam width clamped")
    beam = np.clip(beam, 0.0, c)
    return wrap(out(beam, s1 and s2), bool(notes), "; ".join(notes))


@converter(inverse=pbrt_delta_to_beam)
def beam_to_pbrt_delta(beam_width: Number, cutoff: Number | None, *more: Number | None) -> Number | Approx:
    """beam_width to pbrt conedeltaangle = cutoff - beam_width, clamped to [0, cutoff] (pbrt-v3 src/lights/spot.cpp).

    On export the engine passes the rule's native `args` (coneangle, possibly
    not written yet: None) before its `export_args` (cutoff); the first value
    given is the cone angle. Domain: cutoff in [0, 180], beam_width in [0, cutoff]: exact, round trip 1e-12
    absolute; outside, clamped into them and reported."""
    notes: list[str] = []
    b, s1 = as_array(beam_width, "beam_width")
    c, s2 = _cone(first_given(cutoff, *more), "cutoff", notes)
    delta = c - b
    if np.any((delta < 0) | (delta > c)):
        notes.append("beam width outside [0, cutoff]; conedeltaangle clamped")
    delta = np.clip(delta, 0.0, c)
    return wrap(out(delta, s1 and s2), bool(notes), "; ".join(notes))


@converter
def mitsuba_default_beam(cutoff: Number) -> Number | Approx:
    """Mitsuba's default spot beamWidth/beam_width = 0.75 * cutoff angle (Mitsuba src/emitters/spot.cpp).

    Domain: cutoff in [0, 180] degrees (exact); outside, clamped into it and reported."""
    notes: list[str] = []
    c, scalar = _cone(cutoff, "cutoff", notes)
    return wrap(out(0.75 * c, scalar), bool(notes), "; ".join(notes))


@converter(inverse="common.values.identity")
def mitsuba_beam(beam: Any, cutoff: Any) -> float:
    """Mitsuba spot beamWidth; absent, it is 3/4 of cutoffAngle (Mitsuba src/emitters/spot.cpp).

    Domain: beamWidth and cutoffAngle in degrees (None: 3/4 of the cutoff, default cutoff 20): exact, passed
    unchecked (the spot converters clamp the cone)."""
    c = 20.0 if cutoff is None else float(cutoff)
    return 0.75 * c if beam is None else float(beam)
