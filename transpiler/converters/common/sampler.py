"""Sampler parameters: pbrt's stratified sampler's x and y sample counts as one canonical sample count
(pbrt-v3 src/samplers/stratified.cpp, pbrt-v4 src/pbrt/samplers.cpp StratifiedSampler::Create)."""
from __future__ import annotations

import math
from typing import Any

from .. import Approx, converter


@converter(inverse="common.sampler.count_to_xsamples")
def stratified_count(xs: Any, ys: Any = 4) -> int:
    """pbrt stratified xsamples x ysamples -> samples per pixel (pbrt-v3 src/samplers/stratified.cpp CreateStratifiedSampler).

    Domain: xsamples, ysamples (None: 4) truncated to integers >= 1: their product, exact; a count below 1 is
    clamped to 1, reported (pbrt would allocate a negative sample array); text that is not a number raises
    ValueError."""
    x, y = int(xs), int(ys if ys is not None else 4)
    if x < 1 or y < 1:
        return Approx(max(x, 1) * max(y, 1), f"stratified xsamples {x} x ysamples {y}: counts below 1 clamped to 1")
    return x * y


@converter(inverse=stratified_count)
def count_to_xsamples(n: Any, *_: Any) -> Any:
    """Samples per pixel -> the side of the square stratified grid (rounded up).

    Domain: samples per pixel (truncated to an integer): a square n gives sqrt(n), exact; any other the side
    ceil(sqrt(n)) of the next square, and n <= 0 the side 1, both reported; text that is not a number raises
    ValueError."""
    side = max(1, math.isqrt(max(int(n) - 1, 0)) + 1) if int(n) > 1 else 1
    if side * side != int(n):
        return Approx(side, f"{n} samples is not a square; the grid holds {side * side}")
    return side


@converter
def count_to_ysamples(n: Any) -> int:
    """Samples per pixel -> ysamples of the square grid.

    Domain: integer samples per pixel: the same side as common.sampler.count_to_xsamples (ceil(sqrt(n)), at least 1), which
    reports the rounding; exact."""
    return max(1, math.isqrt(max(int(n) - 1, 0)) + 1) if int(n) > 1 else 1
