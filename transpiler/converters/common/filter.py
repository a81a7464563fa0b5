"""Reconstruction filter parameters."""
from __future__ import annotations

import numpy as np

from .. import Approx, converter
from .numbers import Number, as_array, out, wrap


# A Gaussian needs alpha > 0 (stddev > 0): with alpha <= 0 pbrt-v3's exp(-alpha x^2) - exp(-alpha r^2) is zero
# or negative everywhere (src/filters/gaussian.h), so there is no filter to convert. Such a value becomes
# the renderers' shared default, pbrt-v3 alpha 2 = pbrt-v4 sigma 0.5 = Mitsuba stddev 0.5 (pbrt-v3
# src/filters/gaussian.cpp, pbrt-v4 src/pbrt/filters.cpp, Mitsuba src/rfilters/gaussian.cpp), reported; a smaller
# clamp (alpha 1e-300) would give a filter millions of pixels wide.
DEFAULT_ALPHA = 2.0


DEFAULT_STDDEV = 0.5


@converter(inverse="common.filter.stddev_to_pbrt3_gaussian_alpha")
def pbrt3_gaussian_alpha_to_stddev(alpha: Number) -> Number | Approx:
    """pbrt-v3 gaussian `alpha` (falloff exp(-alpha x^2)) to standard deviation 1/sqrt(2 alpha), as pbrt-v4 --upgrade does (src/pbrt/parser.cpp).

    Domain: alpha in [1e-300, 1e300] (exact; round trip 1e-12 relative). alpha <= 0 has no Gaussian: the
    default alpha 2 (stddev 0.5) is used, reported."""
    a, scalar = as_array(alpha, "gaussian alpha")
    bad = a <= 0
    a = np.where(bad, DEFAULT_ALPHA, a)
    with np.errstate(over="ignore", divide="ignore"):
        res = 1.0 / np.sqrt(2.0 * a)
    return wrap(out(res, scalar), bool(np.any(bad)),
                f"gaussian alpha {alpha!r} <= 0 describes no filter; the default alpha 2 (stddev 0.5) is used")


@converter(inverse=pbrt3_gaussian_alpha_to_stddev)
def stddev_to_pbrt3_gaussian_alpha(stddev: Number) -> Number | Approx:
    """Gaussian standard deviation (pbrt-v4 sigma, Mitsuba stddev) to pbrt-v3 alpha = 1/(2 sigma^2) (pbrt-v3 src/filters/gaussian.cpp).

    Domain: stddev in [1e-150, 1e150] (exact; round trip 1e-12 relative). stddev <= 0 has no Gaussian: the
    default stddev 0.5 (alpha 2) is used, reported."""
    s, scalar = as_array(stddev, "gaussian stddev")
    bad = s <= 0
    s = np.where(bad, DEFAULT_STDDEV, s)
    with np.errstate(over="ignore", divide="ignore"):
        res = 1.0 / (2.0 * s * s)
    return wrap(out(res, scalar), bool(np.any(bad)),
                f"gaussian stddev {stddev!r} <= 0 describes no filter; the default stddev 0.5 (alpha 2) is used")
