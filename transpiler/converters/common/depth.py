"""Path depth conversions. Canonical `max_bounces` counts scattering events as
pbrt's `maxdepth` does: 0 = emission only, 1 = direct lighting, -1 = unlimited."""
from __future__ import annotations

from typing import Any

from .. import Approx, converter
from .numbers import as_int


UNLIMITED = -1


# What pbrt gets for an unlimited depth: deep enough that Russian roulette ends paths first.
PBRT_UNLIMITED_STANDIN = 100


# A depth below -1 is out of the domain, not malformed: Mitsuba 3 refuses it ("max_depth must be set to -1
# (infinite) or a value >= 0", src/render/integrator.cpp), while the renderers that accept it render it
# unlimited: Mitsuba 0.6's particle tracer (`m_maxDepth < 0`, src/librender/particleproc.cpp) and pbrt-v4's
# path, simplepath and lightpath integrators, whose `if (depth++ == maxDepth) break;` never matches a negative
# maxDepth (src/pbrt/cpu/integrators.cpp). It is clamped to -1, unlimited.
_BELOW_UNLIMITED = ("{what} {d} is below -1; clamped to -1 (unlimited), as pbrt-v4's path integrator renders a "
                    "negative maxdepth (src/pbrt/cpu/integrators.cpp: `depth++ == maxDepth` never matches); "
                    "Mitsuba 3 refuses it")


def _below(what: str, d: int) -> str:
    return _BELOW_UNLIMITED.format(what=what, d=d)


@converter(inverse="common.depth.bounces_to_mitsuba")
def mitsuba_to_bounces(m: Any) -> int | Approx:
    """Mitsuba max_depth to bounces: max_depth - 1, -1 unlimited, 0 renders black (Mitsuba 0.6 src/integrators/path/path.cpp, Mitsuba 3 src/integrators/path.cpp).

    Domain: integers >= -1, exact (round trip with bounces_to_mitsuba exact); 0 gives 0 bounces, reported;
    below -1 clamped to -1 (unlimited) and reported; a non-integer raises ValueError."""
    d = as_int(m, "max_depth")
    if d == UNLIMITED:
        return UNLIMITED
    if d < UNLIMITED:
        return Approx(UNLIMITED, _below("Mitsuba max_depth", d))
    if d == 0:
        return Approx(0, "Mitsuba max_depth 0 renders black; nearest is emission only (0 bounces)")
    return d - 1


@converter(inverse=mitsuba_to_bounces)
def bounces_to_mitsuba(b: Any) -> int | Approx:
    """Bounces to Mitsuba max_depth = bounces + 1, -1 unlimited (Mitsuba 3 src/integrators/path.cpp: `depth + 1 < max_depth`).

    Domain: integers >= -1, exact (round trip exact); below -1 clamped to -1 (unlimited) and reported;
    a non-integer raises ValueError."""
    d = as_int(b, "max_bounces")
    if d == UNLIMITED:
        return UNLIMITED
    if d < UNLIMITED:
        return Approx(UNLIMITED, _below("max_bounces", d))
    return d + 1


@converter(inverse="common.depth.bounces_to_pbrt")
def pbrt_to_bounces(d: Any) -> int:
    """pbrt-v3 maxdepth to bounces: identity; a negative maxdepth renders like 0 (pbrt-v3
    src/integrators/path.cpp breaks at `bounces >= maxDepth` after the first hit's emission).

    Domain: any integer (exact; round trip with bounces_to_pbrt exact for maxdepth >= 0); a non-integer
    raises ValueError."""
    n = as_int(d, "maxdepth")
    return max(n, 0)


@converter(inverse=pbrt_to_bounces)
def bounces_to_pbrt(b: Any) -> int | Approx:
    """Bounces to pbrt maxdepth: identity; unlimited (-1) becomes 100 since pbrt has no unlimited depth (pbrt-v3 src/integrators/path.cpp, pbrt-v4 src/pbrt/cpu/integrators.cpp).

    Domain: integers >= 0, exact (round trip exact); -1 gives 100, reported; below -1 is clamped to -1
    (unlimited), so 100, reported; a non-integer raises ValueError."""
    d = as_int(b, "max_bounces")
    if d == UNLIMITED:
        return Approx(PBRT_UNLIMITED_STANDIN, "pbrt has no unlimited depth")
    if d < UNLIMITED:
        return Approx(PBRT_UNLIMITED_STANDIN, _below("max_bounces", d) + "; pbrt has no unlimited depth")
    return d
