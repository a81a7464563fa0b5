"""The statistical verdict of a verification: are two sets of renders the same picture? (issue 6, item 4)

`compare(source, converted)` takes K >= 2 independent renders per side (different seeds), float arrays shaped
(K, H, W, 3) of linear RGB radiance, and answers ``pass``, ``fail`` or ``inconclusive`` with the figures.
Every statistic works on four *quantities* per pixel: luminance Y (Rec. 709 / sRGB weights 0.2126, 0.7152,
0.0722, ITU-R BT.709-6 item 3.2) and the three channels R, G, B. Luminance alone misses a colour swap: a
camera mirrored left-right in a Cornell box swaps the red and green walls, and two walls of equal luminance
leave Y unchanged.

Non-finite samples
    A sample (one pixel of one render) with a NaN or infinite channel is *masked*, never propagated: the
    per-pixel statistics use the finite renders of that pixel, and the per-render tile means replace a masked
    sample by the mean of the pixel's finite renders on its side. A pixel with no finite render on either side
    is left out of everything; one with fewer than two finite renders on a side is left out of the pixel test.
    The counts are reported (`nonfinite_source`, `nonfinite_converted`) and named in `reason`. More than
    `max_significant_fraction` of a side's samples non-finite blocks a pass: a converted side that broken is a
    ``fail``, a source side that broken is ``inconclusive``.

Input checks
    ValueError for arrays not shaped (K, H, W, 3), K < 2, different H x W between the sides (K may differ),
    and for a side whose K renders are all identical and not black: the seeds were not varied, and zero
    spread would pass for zero noise.

Per-pixel test (Welch, Holm)
    For each pixel and quantity, the K renders of each side are two independent samples, compared by Welch's
    unequal-variance t statistic, its degrees of freedom by the Welch-Satterthwaite equation and its p-value
    from the Student t distribution (Welch 1947, Biometrika 34:28; Satterthwaite 1946, Biometrics Bull. 2:110).
    The null hypothesis is "the means agree within the tolerance", |mu_c - mu_s| <= tol (mu_s + f), with
    f = 1% of the image mean of that quantity so that black pixels get a small absolute margin. It is the union
    of two one-sided hypotheses, each linear in the means, so each has an exact Welch statistic:
    ``t_hi = (c - (1+tol) s - tol f) / sqrt(v_c/n_c + (1+tol)^2 v_s/n_s)`` and the mirror ``t_lo`` with
    1 - tol; the pixel's p-value is ``min(1, 2 min(p_hi, p_lo))``. With ``tol = 0`` this is exactly the
    two-sided Welch test of equal means. Why a margin and not plain equality: two different renderers never
    have bit-equal expectations (a light's RGB radiance through another spectral upsampling differs in the 6th
    digit), and where both sides have zero variance -- an emitter or a constant background seen directly --
    plain equality would call every such pixel significant. Zero variance on both sides: within the margin
    -> p = 1, beyond it -> p = 0 (the rule "equal -> not significant, different -> significant" with the
    tolerance as what "equal" means). A renderer's estimate is continuous, so equal nonzero values in every
    render happen only where radiance is deterministic; synthetic integer (Poisson) counts at a few photons
    per pixel would break that assumption.
    The 4 x (testable pixels) p-values are corrected together by Holm's step-down procedure at level `alpha`
    (Holm 1979, Scand. J. Statist. 6:65), which controls the family-wise error rate under any dependence
    between the tests, so the four quantities of a pixel need no independence. `significant_pixels` counts
    the pixels with at least one quantity rejected.

relMSE
    ``mean over pixels of (Y_c - Y_s)^2 / (Y_s^2 + eps)``, eps = 1e-2 (`RELMSE_EPS`), on the per-pixel means
    of luminance over the renders (Rousselle et al. 2011, "Adaptive sampling and reconstruction using greedy
    error minimization"). eps is absolute, so it assumes radiance of order 1; it includes the residual noise of
    both means, var_c/K_c + var_s/K_s, and is reported, not judged.

Tiles (confidence intervals)
    The image is cut into ``tiles[0]`` rows x ``tiles[1]`` columns, edges at ``i * H // rows`` (sizes may
    differ by one pixel). For each render, tile and quantity the mean over the tile's pixels; since the renders
    are independent, the spread of these K means across seeds estimates the noise of their average. The
    relative difference is ``C/S - 1`` (C, S the averages of the converted and source tile means); a quantity
    whose source mean is below its floor is measured against the floor instead, ``(C - S) / floor``, so black
    tiles do not explode: the floor is 10% of the image mean (`TILE_DARK_FRACTION`), and for a colour channel
    also the tile's luminance, so a channel that carries little of what is seen (the blue of a red wall) is
    judged by what its change does to the tile, while a red/green swap still differs by far more than that. The noise of C and S is Welch's: the
    sample variances of the per-render tile means over K_c and K_s, degrees of freedom by Welch-Satterthwaite
    (on v_C and r^2 v_S for a ratio, r = C/S). The interval of a difference against the image mean is Welch's,
    ``rel +- t se``; that of a ratio is Fieller's (Fieller 1954, JRSS B 16:175): the rho with
    ``(C - rho S)^2 <= t^2 (v_C + rho^2 v_S)``, which, unlike a linearised ratio, stays honest when S itself is
    noisy -- one firefly dominating a source tile in one render makes S no longer significantly above zero and
    the interval unbounded (inconclusive) instead of a narrow interval around -100%. Two intervals are formed:

    - the equivalence interval at level 1 - 2 x equivalence_alpha (`ci_low`, `ci_high`, `channel_ci_*`; 90% at
      the default 0.05), with t = t(1 - equivalence_alpha, df);
    - the simultaneous interval at level 1 - alpha over all m = 4 x tiles intervals, by Bonferroni
      (`sim_ci_low`, `sim_ci_high`, `channel_sim_ci_*`), with t = t(1 - alpha/(2m), df).

Verdict (equivalence testing)
    A tile PASSES when, for all four quantities, its equivalence interval lies strictly inside
    [-tolerance, +tolerance]: two one-sided tests (Schuirmann 1987, J. Pharmacokin. Biopharm. 15:657), each at
    level equivalence_alpha (0.05, the convention of equivalence testing, i.e. the 90% interval). The
    image-wide pass is an intersection-union test -- every tile must pass -- which is a level-equivalence_alpha
    test without any multiplicity correction (Berger 1982, Technometrics 24:295; Berger & Hsu 1996,
    Stat. Sci. 11:283), so pass needs no more samples as tiles are added.
    A tile FAILS when, for some quantity, its *simultaneous* interval lies entirely outside the tolerance band.
    "Some tile differs" is a union over the tiles and needs the family-wise correction: with plain 1 - alpha
    intervals a correct conversion rendered noisily would fail with probability up to 1 - (1 - alpha)^m (about
    half at 16 tiles x 4 quantities). Otherwise the tile is inconclusive.
    The image:

    - ``fail`` if any tile fails, or if more than `max_significant_fraction` (default 1%) of the testable pixels
      are significant in the pixel test, or if the converted side is too often non-finite;
    - ``pass`` if every tile passes and neither of those holds;
    - ``inconclusive`` otherwise: too noisy, render with more spp or seeds.

    The 1% pixel threshold: under a correct conversion Holm already keeps the chance of even one significant
    pixel below alpha, and fireflies cannot produce one (a single outlier among K renders gives Welch's t = 1
    whatever its size, since it raises the mean and the standard error alike). What the allowance absorbs are
    disagreements between two renderers that are no conversion error and sit on a thin set of pixels: pixel
    reconstruction filters and anti-aliasing along edges, texture filtering, a sub-pixel camera offset. A
    defect the tiles cannot see (a small object lost, a pattern mirrored inside a tile) covers more than 1%
    of a 64 x 64 verification render as soon as it spans about 6 x 6 pixels.

`worst_tile` is the tile where the difference is largest: among the failing tiles if any fail, else among
all, the one with the largest |relative difference| over its quantities (`quantity` names which); when the
pixel test alone fails the image, the tile holding most significant pixels. `reason` names it with its row, column, pixel bounds, difference and interval. `scipy` (the `verify` extra) supplies
the Student t distribution and is imported when `compare` runs.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

#: Rec. 709 luminance weights of linear R, G, B.
LUMA = (0.2126, 0.7152, 0.0722)
#: The four quantities every statistic is computed on, in this order.
QUANTITIES = ("luminance", "red", "green", "blue")
#: The eps of relMSE: (c - s)^2 / (s^2 + eps), in the images' radiance units.
RELMSE_EPS = 1e-2
#: A tile (or pixel) whose source mean is below this fraction of the image mean is measured against the image
#: mean; it is also the absolute part of the pixel test's margin.
DARK_FRACTION = 0.01
#: A tile quantity darker than this fraction of the image mean is judged against that fraction of the image
#: mean: a 5% error in a tile a tenth as bright as the image is half a percent of the image's light, and such
#: tiles are the noisiest (a dark corner would otherwise stay inconclusive at any affordable sample count).
TILE_DARK_FRACTION = 0.1
#: Level of each one-sided test of a tile's equivalence (pass); fails and pixels use `alpha` (0.01).
EQUIVALENCE_ALPHA = 0.05
#: Default largest fraction of significant pixels (and of non-finite samples) that does not fail a conversion.
MAX_SIGNIFICANT_FRACTION = 0.01


@dataclass(frozen=True)
class Tile:
    """One tile of the comparison; relative differences are signed, converted vs source (+0.1: 10% brighter)."""

    row: int
    col: int
    y0: int
    y1: int
    x0: int
    x1: int
    source_mean: list[float]  # RGB, mean over the tile and the renders
    converted_mean: list[float]
    rel_diff: float  # of luminance
    ci_low: float  # its equivalence interval, level 1 - 2 equivalence_alpha
    ci_high: float
    verdict: str  # 'pass' | 'fail' | 'inconclusive'
    sim_ci_low: float = math.nan  # simultaneous interval (Bonferroni over all tiles and quantities)
    sim_ci_high: float = math.nan
    channel_rel_diff: list[float] = field(default_factory=list)  # R, G, B
    channel_ci_low: list[float] = field(default_factory=list)
    channel_ci_high: list[float] = field(default_factory=list)
    channel_sim_ci_low: list[float] = field(default_factory=list)
    channel_sim_ci_high: list[float] = field(default_factory=list)
    quantity: str = "luminance"  # the quantity with the largest |difference| (among failing ones if it fails)
    pixels: int = 0  # pixels used (all but those with no finite render on a side)
    significant_pixels: int = 0  # of them, significant in the pixel test

    def diff(self, q: str) -> tuple[float, float, float, float, float]:
        """(rel diff, ci low, ci high, sim low, sim high) of quantity `q` ('luminance', 'red', ...)."""
        if q == "luminance":
            return self.rel_diff, self.ci_low, self.ci_high, self.sim_ci_low, self.sim_ci_high
        i = QUANTITIES.index(q) - 1
        return (self.channel_rel_diff[i], self.channel_ci_low[i], self.channel_ci_high[i],
                self.channel_sim_ci_low[i], self.channel_sim_ci_high[i])

    @property
    def largest(self) -> float:
        """|relative difference| of `quantity`, the ranking of `worst_tile`; NaN when untestable."""
        return abs(self.diff(self.quantity)[0])

    def describe(self) -> str:
        """'tile (row 1, col 2) y 16:32 x 32:48: red -12.0% (CI -14.1% .. -9.9%, simultaneous ...)'."""
        d, lo, hi, slo, shi = self.diff(self.quantity)
        where = f"tile (row {self.row}, col {self.col}) y {self.y0}:{self.y1} x {self.x0}:{self.x1}"
        if not math.isfinite(d):
            return f"{where}: untestable (no finite pixels)"
        def span(a: float, b: float) -> str:
            return f"{a:+.1%} .. {b:+.1%}" if math.isfinite(a) and math.isfinite(b) else "unbounded"

        return f"{where}: {self.quantity} {d:+.1%} (CI {span(lo, hi)}, simultaneous {span(slo, shi)})"


@dataclass(frozen=True)
class Comparison:
    """The verdict and its figures; `to_dict()` for the JSON report."""

    verdict: str  # 'pass' | 'fail' | 'inconclusive'
    reason: str  # one line
    relmse: float
    mean_source: list[float]  # RGB image means
    mean_converted: list[float]
    pixels: int  # pixels in the pixel test
    significant_pixels: int
    pixel_alpha: float  # family-wise level of the Holm-corrected pixel test
    tolerance: float
    tiles: list[Tile]
    worst_tile: Tile
    seeds: int  # renders per side (the smaller side when they differ)
    seeds_source: int = 0
    seeds_converted: int = 0
    max_significant_fraction: float = MAX_SIGNIFICANT_FRACTION
    nonfinite_source: int = 0  # masked samples (pixel x render)
    nonfinite_converted: int = 0
    channel_tolerance: float = math.nan  # the band of R, G, B (luminance: `tolerance`)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: plain lists and numbers, NaN and infinities as None."""
        return _clean(asdict(self))


def _clean(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(v) else None
    return v


def holm_reject(pvalues: np.ndarray, alpha: float) -> np.ndarray:
    """Holm's step-down procedure: which hypotheses are rejected at family-wise level `alpha` (same shape).

    Sorted ascending, p_(i) is rejected while p_(j) <= alpha / (m - j + 1) for every j <= i. NaN counts as 1.
    """
    p = np.nan_to_num(np.asarray(pvalues, dtype=np.float64), nan=1.0).ravel()
    m = p.size
    reject = np.zeros(m, dtype=bool)
    if m == 0:
        return reject.reshape(np.shape(pvalues))
    order = np.argsort(p, kind="stable")
    ok = p[order] <= alpha / (m - np.arange(m))
    k = m if ok.all() else int(np.argmin(ok))
    reject[order[:k]] = True
    return reject.reshape(np.shape(pvalues))


def _welch_df(a: np.ndarray, b: np.ndarray, dfa: np.ndarray, dfb: np.ndarray) -> np.ndarray:
    """Welch-Satterthwaite degrees of freedom of a + b, variance terms with dfa and dfb degrees of freedom."""
    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    dfa, dfb = np.maximum(dfa, 1), np.maximum(dfb, 1)
    den = a * a / dfa + b * b / dfb
    with np.errstate(divide="ignore", invalid="ignore"):
        df = (a + b) ** 2 / np.where(den > 0, den, 1.0)
    return np.where(den > 0, df, np.inf)


def _upper_p(num: np.ndarray, a: np.ndarray, b: np.ndarray, dfa: np.ndarray, dfb: np.ndarray) -> np.ndarray:
    """One-sided p-value of "num > 0" where num has variance a + b (Welch). Zero variance: 0 if num > 0, else 1."""
    from scipy.stats import t as student

    se2 = a + b
    df = _welch_df(a, b, dfa, dfb)
    with np.errstate(divide="ignore", invalid="ignore"):
        tstat = np.where(se2 > 0, num / np.sqrt(np.where(se2 > 0, se2, 1.0)), 0.0)
    p = student.sf(tstat, df)
    return np.where(se2 > 0, p, np.where(num > 0, 0.0, 1.0))


def margin_pvalues(mean_s: np.ndarray, var_s: np.ndarray, n_s: np.ndarray, mean_c: np.ndarray,
                   var_c: np.ndarray, n_c: np.ndarray, tolerance: float, floor: np.ndarray | float) -> np.ndarray:
    """p-values of "|mu_c - mu_s| <= tolerance (mu_s + floor)" from sample means, variances (ddof 1) and counts.

    With tolerance = 0 and floor = 0 this is the two-sided Welch test of equal means.
    """
    a = var_c / n_c
    dfa, dfb = n_c - 1, n_s - 1
    k_hi, k_lo = 1.0 + tolerance, 1.0 - tolerance
    p_hi = _upper_p(mean_c - k_hi * mean_s - tolerance * floor, a, k_hi * k_hi * var_s / n_s, dfa, dfb)
    p_lo = _upper_p(k_lo * mean_s - mean_c - tolerance * floor, a, k_lo * k_lo * var_s / n_s, dfa, dfb)
    return np.minimum(1.0, 2.0 * np.minimum(p_hi, p_lo))


def _check(a: np.ndarray, name: str) -> np.ndarray:
    a = np.asarray(a)
    if a.ndim != 4 or a.shape[-1] != 3:
        raise ValueError(f"{name}: expected renders shaped (K, H, W, 3), got {a.shape}")
    if a.shape[0] < 2:
        raise ValueError(f"{name}: {a.shape[0]} render; the noise estimate needs K >= 2 renders with different seeds")
    if a.shape[1] == 0 or a.shape[2] == 0:
        raise ValueError(f"{name}: empty image {a.shape[1]} x {a.shape[2]}")
    if not np.issubdtype(a.dtype, np.number) or np.issubdtype(a.dtype, np.complexfloating):
        raise ValueError(f"{name}: expected real numbers, got {a.dtype}")
    return a.astype(np.float64, copy=False)


@dataclass
class _Side:
    """Per-pixel statistics of one side, quantities (Y, R, G, B) on the last axis."""

    k: int
    n: np.ndarray  # (H, W) finite renders per pixel
    mean: np.ndarray  # (H, W, 4)
    var: np.ndarray  # (H, W, 4), ddof 1, 0 where n < 2
    filled: np.ndarray  # (K, H, W, 4), masked samples replaced by the pixel mean
    nonfinite: int


def _side(x: np.ndarray, name: str) -> _Side:
    finite = np.isfinite(x).all(axis=-1)
    q = np.where(finite[..., None], x, 0.0)
    q = np.concatenate([q @ np.asarray(LUMA)[:, None], q], axis=-1)
    w = finite[..., None].astype(np.float64)
    n = finite.sum(axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        mean = np.where(n[..., None] > 0, (q * w).sum(axis=0) / np.maximum(n, 1)[..., None], 0.0)
        var = np.where(n[..., None] > 1, (w * (q - mean) ** 2).sum(axis=0) / np.maximum(n - 1, 1)[..., None], 0.0)
    filled = np.where(finite[..., None], q, mean[None])
    if n.all() and np.array_equal(x.min(axis=0), x.max(axis=0)) and np.any(x[0] != 0):
        raise ValueError(f"{name}: all {x.shape[0]} renders are identical, so their spread cannot estimate the noise; "
                         "were the seeds varied?")
    return _Side(x.shape[0], n, mean, var, filled, int((~finite).sum()))


def _edges(n: int, parts: int) -> list[int]:
    return [i * n // parts for i in range(parts + 1)]


@dataclass
class _TileStats:
    """Per-quantity statistics of one tile from its per-render means (arrays of 4: Y, R, G, B)."""

    s: np.ndarray  # average of the source tile means
    c: np.ndarray
    vs: np.ndarray  # variance of that average: sample variance (ddof 1) / K
    vc: np.ndarray
    ratio: np.ndarray  # True: relative to the tile's source mean; False: to the image mean `denom`
    denom: np.ndarray
    df: np.ndarray

    @property
    def rel(self) -> np.ndarray:
        return np.where(self.ratio, self.c / self.denom - 1.0, (self.c - self.s) / self.denom)

    def interval(self, tq: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of the relative difference for t quantiles `tq`: Fieller's for a ratio, Welch's for a fixed
        denominator. Unbounded (-inf, +inf) when the source mean is not itself significantly above zero."""
        half = tq * np.sqrt(self.vc + self.vs) / self.denom
        fixed = (self.rel - half, self.rel + half)
        a = self.s**2 - tq**2 * self.vs
        disc = np.maximum(self.c**2 * self.vs + self.s**2 * self.vc - tq**2 * self.vc * self.vs, 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            lo = np.where(a > 0, (self.c * self.s - tq * np.sqrt(disc)) / a - 1.0, -np.inf)
            hi = np.where(a > 0, (self.c * self.s + tq * np.sqrt(disc)) / a - 1.0, np.inf)
        return np.where(self.ratio, lo, fixed[0]), np.where(self.ratio, hi, fixed[1])


def _tile_stats(s: np.ndarray, c: np.ndarray, ref: np.ndarray) -> _TileStats:
    """Statistics from the per-render tile means s (K_s, 4) and c (K_c, 4); `ref` the image means."""
    ks, kc = s.shape[0], c.shape[0]
    sm, cm = s.mean(axis=0), c.mean(axis=0)
    vs, vc = s.var(axis=0, ddof=1) / ks, c.var(axis=0, ddof=1) / kc
    # The scale a difference is judged on: the quantity's own mean, but no less than the tile's luminance
    # for a colour channel (a 3% change of a channel holding a seventh of the tile's luminance is a 0.4%
    # change of what is seen) and no less than TILE_DARK_FRACTION of the image mean for any quantity.
    scale = np.maximum(np.array([0.0, sm[0], sm[0], sm[0]]), TILE_DARK_FRACTION * ref)
    ratio = sm >= scale
    denom = np.where(ratio, sm, scale)
    r = np.where(ratio, cm / denom, 1.0)
    df = _welch_df(vc, r * r * vs, np.full(4, kc - 1), np.full(4, ks - 1))
    return _TileStats(sm, cm, vs, vc, ratio, denom, df)


def _verdict_of(lo: np.ndarray, hi: np.ndarray, slo: np.ndarray, shi: np.ndarray,
                tol: float | np.ndarray) -> tuple[str, np.ndarray]:
    fails = (slo > tol) | (shi < -tol)
    if fails.any():
        return "fail", fails
    if ((lo > -tol) & (hi < tol)).all():
        return "pass", fails
    return "inconclusive", fails


def compare(source: np.ndarray, converted: np.ndarray, *, tiles: tuple[int, int] = (4, 4), tolerance: float = 0.05,
            alpha: float = 0.01, equivalence_alpha: float = EQUIVALENCE_ALPHA,
            max_significant_fraction: float = MAX_SIGNIFICANT_FRACTION,
            channel_tolerance: float | None = None) -> Comparison:
    """Compare K_s source renders with K_c converted renders, each (K, H, W, 3) linear RGB (module docstring).

    `channel_tolerance` (default `tolerance`) is the band of the R, G, B quantities; luminance keeps
    `tolerance`."""
    from scipy.stats import t as student

    src, conv = _check(source, "source"), _check(converted, "converted")
    if src.shape[1:3] != conv.shape[1:3]:
        raise ValueError(f"source renders are {src.shape[2]} x {src.shape[1]} pixels, converted renders "
                         f"{conv.shape[2]} x {conv.shape[1]}: render both sides at the same size")
    rows, cols = (int(v) for v in tiles)
    h, w = src.shape[1:3]
    if not (1 <= rows <= h and 1 <= cols <= w):
        raise ValueError(f"tiles {rows} x {cols} do not fit a {w} x {h} image")
    if not (0.0 < alpha < 1.0) or not (0.0 < equivalence_alpha < 0.5) or not (tolerance >= 0.0) \
            or not (0.0 <= max_significant_fraction <= 1.0):
        raise ValueError(f"need 0 < alpha < 1, tolerance >= 0, 0 <= max_significant_fraction <= 1; got alpha={alpha},"
                         f" tolerance={tolerance}, max_significant_fraction={max_significant_fraction}")
    ctol = tolerance if channel_tolerance is None else float(channel_tolerance)
    if not ctol >= 0.0:
        raise ValueError(f"need channel_tolerance >= 0, got {channel_tolerance}")
    tol_q = np.array([tolerance, ctol, ctol, ctol])
    s, c = _side(src, "source"), _side(conv, "converted")
    usable = (s.n > 0) & (c.n > 0)
    if not usable.any():
        raise ValueError("no pixel has a finite render on both sides")

    # Image means of each quantity over the usable pixels; the reference scale of dark tiles and pixels.
    mean_s = s.filled[:, usable].mean(axis=(0, 1))
    mean_c = c.filled[:, usable].mean(axis=(0, 1))
    ref = np.where(mean_s > 0, mean_s, np.where(mean_c > 0, mean_c, 1.0))
    floor = DARK_FRACTION * ref

    # Pixel test.
    testable = (s.n > 1) & (c.n > 1)
    # A colour channel dimmer than the pixel's luminance is judged against that luminance (as in the tiles):
    # its margin tol (mu + f) takes f up to the luminance, so the blue of a red wall is judged by what it adds
    # to the pixel, not by its own few percent.
    pixel_floor = np.broadcast_to(floor, s.mean.shape).copy()
    pixel_floor[..., 1:] = np.maximum(pixel_floor[..., 1:], s.mean[..., :1] - s.mean[..., 1:])
    p = margin_pvalues(s.mean, s.var, np.maximum(s.n, 1)[..., None], c.mean, c.var, np.maximum(c.n, 1)[..., None],
                       tol_q, pixel_floor)
    rejected = np.zeros(p.shape, dtype=bool)
    rejected[testable] = holm_reject(p[testable], alpha)
    sig_map = rejected.any(axis=-1)
    significant = int(sig_map.sum())
    pixels = int(testable.sum())
    ys, yc = s.mean[..., 0][usable], c.mean[..., 0][usable]
    relmse = float(np.mean((yc - ys) ** 2 / (ys**2 + RELMSE_EPS)))

    # Tiles.
    ye, xe = _edges(h, rows), _edges(w, cols)
    raw = []
    for i in range(rows):
        for j in range(cols):
            sel = usable[ye[i]:ye[i + 1], xe[j]:xe[j + 1]]
            npx = int(sel.sum())
            if npx:
                ts = s.filled[:, ye[i]:ye[i + 1], xe[j]:xe[j + 1]][:, sel].mean(axis=1)
                tc = c.filled[:, ye[i]:ye[i + 1], xe[j]:xe[j + 1]][:, sel].mean(axis=1)
                st: _TileStats | None = _tile_stats(ts, tc, ref)
                sm, cm = ts.mean(axis=0)[1:], tc.mean(axis=0)[1:]
            else:
                st, sm, cm = None, np.full(3, np.nan), np.full(3, np.nan)
            raw.append((i, j, npx, st, sm, cm))
    m = 4 * max(1, sum(1 for r in raw if r[3] is not None))
    out: list[Tile] = []
    for i, j, npx, st, sm, cm in raw:
        if st is not None:
            rel = st.rel
            lo, hi = st.interval(student.ppf(1 - equivalence_alpha, st.df))
            slo, shi = st.interval(student.ppf(1 - alpha / (2 * m), st.df))
            verdict, fails = _verdict_of(lo, hi, slo, shi, tol_q)
            pick = np.where(fails, np.abs(rel), -1.0) if fails.any() else np.abs(rel)
            quantity = QUANTITIES[int(np.argmax(pick))]
        else:
            rel = lo = hi = slo = shi = np.full(4, np.nan)
            verdict, quantity = "inconclusive", "luminance"
        out.append(Tile(
            row=i, col=j, y0=ye[i], y1=ye[i + 1], x0=xe[j], x1=xe[j + 1],
            source_mean=[float(v) for v in sm], converted_mean=[float(v) for v in cm],
            rel_diff=float(rel[0]), ci_low=float(lo[0]), ci_high=float(hi[0]), verdict=verdict,
            sim_ci_low=float(slo[0]), sim_ci_high=float(shi[0]),
            channel_rel_diff=[float(v) for v in rel[1:]], channel_ci_low=[float(v) for v in lo[1:]],
            channel_ci_high=[float(v) for v in hi[1:]], channel_sim_ci_low=[float(v) for v in slo[1:]],
            channel_sim_ci_high=[float(v) for v in shi[1:]], quantity=quantity, pixels=npx,
            significant_pixels=int(sig_map[ye[i]:ye[i + 1], xe[j]:xe[j + 1]].sum())))

    failing = [t for t in out if t.verdict == "fail"]
    ranked = failing or [t for t in out if math.isfinite(t.largest)] or out
    worst = max(ranked, key=lambda t: t.largest if math.isfinite(t.largest) else -1.0)
    n_px = h * w
    frac_s, frac_c = s.nonfinite / (s.k * n_px), c.nonfinite / (c.k * n_px)
    sig_frac = significant / pixels if pixels else 0.0
    if not failing and sig_frac > max_significant_fraction:  # the pixels fail it: where most of them are
        worst = max(out, key=lambda t: (t.significant_pixels, t.largest if math.isfinite(t.largest) else -1.0))

    # Image verdict.
    pix = f"{significant}/{pixels} pixels significant (Holm, alpha {alpha:g})"
    band = f"+-{tolerance:g}" if ctol == tolerance else f"+-{tolerance:g} (colour channels +-{ctol:g})"
    notes = []
    if s.nonfinite or c.nonfinite:
        notes.append(f"non-finite samples masked: {s.nonfinite} source, {c.nonfinite} converted")
    passing = sum(t.verdict == "pass" for t in out)
    if frac_c > max_significant_fraction:
        verdict = "fail"
        head = f"fail: {frac_c:.1%} of the converted samples are NaN or infinite; worst {worst.describe()}"
    elif failing:
        verdict = "fail"
        head = (f"fail: {len(failing)} of {len(out)} tiles differ beyond {band}; worst {worst.describe()}; "
                f"{pix}")
    elif sig_frac > max_significant_fraction:
        verdict = "fail"
        head = (f"fail: {pix}, more than {max_significant_fraction:.0%} of the pixels differ beyond {band}; "
                f"most of them ({worst.significant_pixels}) in {worst.describe()}")
    elif passing == len(out) and frac_s <= max_significant_fraction:
        verdict = "pass"
        head = f"pass: all {len(out)} tiles within {band}; largest {worst.describe()}; {pix}"
    else:
        verdict = "inconclusive"
        why = (f"{frac_s:.1%} of the source samples are NaN or infinite" if frac_s > max_significant_fraction
               else f"{len(out) - passing} of {len(out)} tiles neither pass nor fail {band}")
        head = (f"inconclusive: too noisy to decide ({why}); render with more spp or seeds; largest "
                f"{worst.describe()}; {pix}")
    return Comparison(
        verdict=verdict, reason="; ".join([head, *notes]), relmse=relmse,
        mean_source=[float(v) for v in mean_s[1:]], mean_converted=[float(v) for v in mean_c[1:]],
        pixels=pixels, significant_pixels=significant, pixel_alpha=float(alpha), tolerance=float(tolerance),
        tiles=out, worst_tile=worst, seeds=min(s.k, c.k), seeds_source=s.k, seeds_converted=c.k,
        max_significant_fraction=float(max_significant_fraction), nonfinite_source=s.nonfinite,
        nonfinite_converted=c.nonfinite, channel_tolerance=ctol)
