"""Reconstruction filter parameters."""
from __future__ import annotations

import numpy as np

from . import converter
from ._common import Number, as_array, out


@converter("filter.pbrt3_gaussian_alpha_to_stddev", inverse="filter.stddev_to_pbrt3_gaussian_alpha")
def pbrt3_gaussian_alpha_to_stddev(alpha: Number) -> Number:
    """pbrt-v3 gaussian `alpha` (falloff exp(-alpha x^2)) to standard deviation 1/sqrt(2 alpha), as pbrt-v4 --upgrade does (pbrt.md 4.3).

    Domain: alpha > 0 (round trip 1e-12 relative); alpha <= 0 has no Gaussian and raises ValueError."""
    a, scalar = as_array(alpha, "gaussian alpha")
    if np.any(a <= 0):
        raise ValueError(f"gaussian alpha must be positive, got {alpha!r}")
    with np.errstate(over="ignore", divide="ignore"):
        res = 1.0 / np.sqrt(2.0 * a)
    return out(res, scalar)


@converter("filter.stddev_to_pbrt3_gaussian_alpha", inverse="filter.pbrt3_gaussian_alpha_to_stddev")
def stddev_to_pbrt3_gaussian_alpha(stddev: Number) -> Number:
    """Gaussian standard deviation (pbrt-v4 sigma, Mitsuba stddev) to pbrt-v3 alpha = 1/(2 sigma^2) (pbrt.md 4.3, mitsuba.md 3).

    Domain: stddev > 0; stddev <= 0 raises ValueError."""
    s, scalar = as_array(stddev, "gaussian stddev")
    if np.any(s <= 0):
        raise ValueError(f"gaussian stddev must be positive, got {stddev!r}")
    with np.errstate(over="ignore", divide="ignore"):
        res = 1.0 / (2.0 * s * s)
    return out(res, scalar)
