"""Accuracy against time of every approximate conversion step (issue 7, item 2).

    python -m transpiler.bench accuracy [--quick] [--out DIR]      (or: python benchmarks/accuracy.py ...)

For each step with an accuracy knob (transpiler/accuracy.py), at several settings: the error against a
high-resolution reference, with the metric stated, and the time the step took (time.perf_counter, best of 3
when a run takes under a second). Writes the table to stdout and OUTDIR/accuracy.md, and a log-log plot of
error against time (one curve per step, points labelled by setting, the fast/default/high points of
accuracy.KNOBS marked) to OUTDIR/accuracy.png when matplotlib is installed (`pip install '.[bench]'`).
OUTDIR defaults to benchmarks/; `--quick` (a smoke run, fewer and cheaper settings) writes files only with --out.

Steps and metrics
- tessellation (tessellate.py; tessellation.segments): sphere, cylinder, cone, disk (with a hole), paraboloid
  and a twisted hyperboloid, each of size 1 (size = max(largest distance from the z axis, half the z extent),
  as tessellate.py defines it). Error: the largest distance, over points sampled on every triangle (a
  barycentric lattice of 28 points each, vertices, edges and interior), to the exact surface (closed form in
  each shape's meridian plane: all six are full surfaces of revolution), relative to the size, worst shape;
  of a mesh over 200k triangles, 200k drawn at random (every column of cells of these surfaces of revolution
  is the same, so the sample finds the same maximum).
  That is the mesh -> surface distance, measured here independently; the module's own figure is its proven
  bound on the surface -> mesh distance, reported beside it. Time: the six tessellate() calls.
- envmap resampling (equal_area.py, converters/common/envmap_mapping.py; envmap.supersample, envmap.resolution) of
  an analytic environment: a smooth sky gradient plus a sun disc of 2 degrees radius, ~400x brighter than the
  sky. A source map is that environment's exact mean over each source texel (stratified, 16 x 16 points per
  texel, uniform in solid angle: uniform in phi and cos theta for lat-long, uniform in the square for
  equal-area, whose texels all subtend 4 pi / R^2). Supersampling is measured both ways at the default
  resolution (256 x 128 lat-long -> 182^2 equal-area, the same texel count, and 182^2 -> 256 x 128). Error:
  relative RMS over output texels and channels, sqrt(sum (texel - ref)^2 / sum ref^2), ref the same
  resampling at a much higher supersample (s = 32): the sampling error the knob controls. Beside it (the
  dashed curves), the same RMS against the environment's exact mean over each output texel's solid angle:
  what the map differs from the truth, sampling plus the resampler's bilinear filter plus the source's own
  texels; supersampling cannot lower that floor. Resolution (lat-long -> equal-area at the default
  supersample): relative radiance error per solid angle of the map as pbrt-v4 reads it (nearest texel)
  against the environment itself, int |map - L| dw / int L dw (L1 over the sphere, channels summed), at the
  1024^2 texel centres of an equal-area grid (equal solid angles).
- spectrum integration (converters/common/color.py, spectrum.py; a `step_nm` argument, when it exists): every named
  spectrum shipped (conductor eta and k, glass IOR) and blackbodies of 1000, 2700, 6500 and 20000 K reduced to
  RGB; error: the largest over spectra of max_channel |rgb - ref| / max(max |ref|, 0.01), ref at 0.05 nm (the
  floor keeps a k of 1e-11 from dominating; a k or IOR error of 0.01 is optically nil). Time: the set.
- the plastic albedo fit (converters/common/plastic_fit.py; fit.quadrature, the multiplier of its Gauss-Legendre node
  counts, 64 x 96 x 48 at 1) of the plastic fallbacks (plastic -> LuxCore glossy2, Lux glossy, pbrt substrate):
  coats of IOR 1.33, 1.5 and 2, smooth and of alpha 0.02 to 1, GGX and Beckmann, linear and nonlinear, rho 0.5.
  Error: the largest relative error of the diffuse lobe's albedo (what the fit matches) against the same fit at
  q = 2 (the node count grows as q^3: q = 4 would take ~10 minutes). Time: the whole set, the per-coat cache cleared.
This is a measurement, not a test: it asserts nothing.
"""
from __future__ import annotations

import argparse
import inspect
import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from transpiler import accuracy, equal_area, tessellate  # noqa: E402

HERE = Path(__file__).resolve().parent


@dataclass
class Row:
    """One measurement: a step at one setting."""

    step: str
    knob: str
    setting: Any
    metric: str
    error: float
    seconds: float
    extra: dict[str, Any] = field(default_factory=dict)


def timed(fn: Callable[[], Any], repeat: int = 3, fast: float = 1.0) -> tuple[Any, float]:
    """fn() and its time: the best of `repeat` runs when one run takes under `fast` seconds, else one run."""
    t0 = time.perf_counter()
    out = fn()
    best = time.perf_counter() - t0
    if best < fast:
        for _ in range(repeat - 1):
            t0 = time.perf_counter()
            out = fn()
            best = min(best, time.perf_counter() - t0)
    return out, best


# ----------------------------------------------------------------------------- tessellation

# name -> (parameters, size); every shape has size 1
TESS_SHAPES: dict[str, dict[str, Any]] = {
    "sphere": {"radius": 1.0},
    "cylinder": {"radius": 1.0, "z_min": -1.0, "z_max": 1.0},
    "cone": {"radius": 1.0, "height": 2.0},
    "disk": {"radius": 1.0, "inner_radius": 0.3},
    "paraboloid": {"radius": 1.0, "z_min": 0.0, "z_max": 1.0},
    "hyperboloid": {"p1": (1.0, 0.0, -1.0), "p2": (0.0, 1.0, 1.0)},
}


def _segment_distance(rho: np.ndarray, z: np.ndarray, a: tuple[float, float], b: tuple[float, float]) -> np.ndarray:
    """Distance in the meridian plane from (rho, z) to the segment a-b."""
    d = np.subtract(b, a)
    t = np.clip(((rho - a[0]) * d[0] + (z - a[1]) * d[1]) / (d @ d), 0.0, 1.0)
    return np.hypot(rho - a[0] - t * d[0], z - a[1] - t * d[1])


def _paraboloid_distance(rho: np.ndarray, z: np.ndarray, r: float, z_max: float) -> np.ndarray:
    """Distance from (rho, z) to the profile z = k s^2, s in [0, r] (Newton on the cubic of the closest point)."""
    k = z_max / r ** 2
    s = rho.copy()
    for _ in range(6):  # f(s) = 2 k^2 s^3 + (1 - 2 k z) s - rho
        f = 2 * k * k * s ** 3 + (1 - 2 * k * z) * s - rho
        s = s - f / (6 * k * k * s ** 2 + 1 - 2 * k * z)
    s = np.clip(s, 0.0, r)
    return np.hypot(rho - s, z - k * s * s)


def _hyperboloid_distance(rho: np.ndarray, z: np.ndarray, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """Distance from (rho, z) to the profile (|p1_xy + t d_xy|, p1_z + t d_z), t in [0, 1] (Newton in t)."""
    d = p2 - p1
    qa, qb, qc = d[:2] @ d[:2], 2 * p1[:2] @ d[:2], p1[:2] @ p1[:2]
    t = np.clip((z - p1[2]) / d[2], 0.0, 1.0)
    for _ in range(6):  # the points lie within 1e-1 of the surface: quadratic convergence from there
        r = np.sqrt(qa * t * t + qb * t + qc)
        r1 = (2 * qa * t + qb) / (2 * r)
        r2 = (2 * qa - 2 * r1 * r1) / (2 * r)
        g = (r - rho) * r1 + (p1[2] + t * d[2] - z) * d[2]
        h = r1 * r1 + (r - rho) * r2 + d[2] ** 2
        t = np.clip(t - g / h, 0.0, 1.0)
    return np.hypot(np.sqrt(qa * t * t + qb * t + qc) - rho, p1[2] + t * d[2] - z)


def surface_distance(shape: str, p: np.ndarray) -> np.ndarray:
    """Exact distance from points p (N, 3) to the shape of TESS_SHAPES (a full surface of revolution about z)."""
    q = TESS_SHAPES[shape]
    rho, z = np.hypot(p[:, 0], p[:, 1]), p[:, 2]
    if shape == "sphere":
        return np.abs(np.hypot(rho, z) - q["radius"])
    if shape == "cylinder":
        return _segment_distance(rho, z, (q["radius"], q["z_min"]), (q["radius"], q["z_max"]))
    if shape == "cone":
        return _segment_distance(rho, z, (q["radius"], 0.0), (0.0, q["height"]))
    if shape == "disk":
        return _segment_distance(rho, z, (q["inner_radius"], 0.0), (q["radius"], 0.0))
    if shape == "paraboloid":
        return _paraboloid_distance(rho, z, q["radius"], q["z_max"])
    return _hyperboloid_distance(rho, z, np.asarray(q["p1"], float), np.asarray(q["p2"], float))


def _lattice(m: int) -> np.ndarray:
    """Barycentric points (i/m, j/m, 1 - i/m - j/m), i + j <= m: (K, 3)."""
    i, j = np.meshgrid(np.arange(m + 1), np.arange(m + 1), indexing="ij")
    keep = i + j <= m
    a, b = i[keep] / m, j[keep] / m
    return np.stack([a, b, 1.0 - a - b], axis=1)


def sampled_deviation(shape: str, positions: np.ndarray, indices: np.ndarray, m: int = 6,
                      cap: int = 200_000) -> float:
    """Largest distance to the exact surface over a barycentric lattice of every triangle (chunked); of a
    mesh with more than `cap` triangles, `cap` of them drawn at random (seed 0)."""
    bary = _lattice(m)
    if len(indices) > cap:
        indices = indices[np.random.default_rng(0).choice(len(indices), cap, replace=False)]
    worst = 0.0
    for t0 in range(0, len(indices), 50_000):
        tri = positions[indices[t0:t0 + 50_000]]  # (T, 3, 3)
        pts = np.einsum("kc,tcx->tkx", bary, tri).reshape(-1, 3)
        worst = max(worst, float(surface_distance(shape, pts).max()))
    return worst


def bench_tessellation(segments: list[int]) -> tuple[list[Row], list[dict]]:
    """Rows (worst shape per setting) and the per-shape details."""
    rows, details = [], []
    for n in segments:
        per = []
        for shape, params in TESS_SHAPES.items():
            fn = tessellate.SHAPES[shape][0]
            (mesh, bound), sec = timed(lambda: fn(**params, resolution=n))
            sampled = sampled_deviation(shape, mesh.positions, mesh.indices)
            per.append({"shape": shape, "segments": n, "triangles": mesh.n_triangles, "bound": bound,
                        "sampled": sampled, "seconds": sec})
        details += per
        worst = max(per, key=lambda d: d["sampled"])
        rows.append(Row("tessellation", "tessellation.segments", n, "max deviation / size", worst["sampled"],
                        sum(d["seconds"] for d in per),
                        {"bound": max(d["bound"] for d in per), "worst": worst["shape"],
                         "triangles": sum(d["triangles"] for d in per)}))
        print(f"  tessellation {n}: {rows[-1].error:.3g} ({rows[-1].seconds:.3f} s)", file=sys.stderr, flush=True)
    return rows, details


# ----------------------------------------------------------------------------- environment maps

SUN_DIR = np.array([math.cos(math.radians(30)) * math.cos(math.radians(40)),
                    math.cos(math.radians(30)) * math.sin(math.radians(40)), math.sin(math.radians(30))])
SUN_COS = math.cos(math.radians(2.0))
SUN_RGB = np.array([400.0, 360.0, 300.0])


def environment(d: np.ndarray) -> np.ndarray:
    """The analytic environment at unit directions d (..., 3): sky gradient in z and x, plus the sun disc; (..., 3)."""
    x, z = d[..., 0:1], d[..., 2:3]
    sky = np.array([0.3, 0.5, 0.9]) * (0.6 + 0.4 * z) + np.array([0.4, 0.3, 0.1]) * (0.5 + 0.5 * x)
    sun = (d @ SUN_DIR >= SUN_COS)[..., None] * SUN_RGB
    return sky + sun


def _strata(m: int) -> np.ndarray:
    return (np.arange(m) + 0.5) / m


def latlong_means(h: int, w: int, m: int = 32) -> np.ndarray:
    """The environment's mean over each lat-long texel (uniform in phi and z = cos theta: uniform solid angle)."""
    f = _strata(m)
    phi = 2 * np.pi * (np.arange(w)[:, None] + f[None, :]) / w  # (W, m)
    edges = np.cos(np.pi * np.arange(h + 1) / h)
    out = np.empty((h, w, 3))
    for j in range(h):  # one row of texels at a time (h x w x m^2 samples in all)
        zz = edges[j] + (edges[j + 1] - edges[j]) * f  # (m,)
        st = np.sqrt(np.maximum(1 - zz * zz, 0.0))
        d = np.stack(np.broadcast_arrays(st[None, None, :] * np.cos(phi)[:, :, None],
                                         st[None, None, :] * np.sin(phi)[:, :, None],
                                         zz[None, None, :]), axis=-1)  # (W, m, m, 3)
        out[j] = environment(d).mean(axis=(1, 2))
    return out


def equal_area_means(res: int, m: int = 32) -> np.ndarray:
    """The environment's mean over each equal-area texel (uniform in the square: uniform solid angle)."""
    f = _strata(m)
    out = np.empty((res, res, 3))
    u = (np.arange(res)[:, None] + f[None, :]) / res  # (cols, m)
    for j in range(res):
        v = (j + f) / res  # (m,)
        uv = np.stack(np.broadcast_arrays(u[:, :, None], v[None, None, :]), axis=-1)  # (cols, m, m, 2)
        out[j] = environment(equal_area.square_to_sphere(uv)).mean(axis=(1, 2))
    return out


def rel_rms(a: np.ndarray, ref: np.ndarray) -> float:
    """sqrt(sum (a - ref)^2 / sum ref^2)."""
    return float(np.sqrt(np.sum((np.asarray(a, np.float64) - ref) ** 2) / np.sum(ref ** 2)))


def sphere_l1(square_map: np.ndarray, grid: int) -> float:
    """Relative L1 over the sphere, int |map - L| dw / int L dw, of an equal-area map read nearest-texel (as
    pbrt-v4 reads it) against the environment itself, at the grid^2 texel centres of an equal-area grid."""
    res = square_map.shape[0]
    c = (np.arange(grid) + 0.5) / grid
    num = den = 0.0
    for j0 in range(0, grid, 128):
        uv = np.stack(np.meshgrid(c, c[j0:j0 + 128], indexing="xy"), axis=-1)  # (rows, grid, 2)
        exact = environment(equal_area.square_to_sphere(uv))
        col = np.minimum((uv[..., 0] * res).astype(int), res - 1)
        row = np.minimum((uv[..., 1] * res).astype(int), res - 1)
        num += float(np.sum(np.abs(square_map[row, col] - exact)))
        den += float(np.sum(exact))
    return num / den


ENV_METRIC = "rel. RMS vs s={ref} result"


def bench_envmap(supersamples: list[int], resolutions: list[int], h: int, m: int, grid: int,
                 ref_s: int) -> list[Row]:
    """Supersampling both ways at the default resolution, then the resolution of lat-long -> equal-area."""
    rows = []
    w = 2 * h
    res = equal_area.default_equal_area_resolution(h, w)
    src_ll = latlong_means(h, w, m)  # the lat-long source, and the exact means of the way back
    src_ea = equal_area_means(res, m)  # the equal-area source, and the exact means of the way there
    ways = [(f"envmap lat-long {w}x{h} -> equal-area {res}", src_ll, src_ea,
             lambda s: equal_area.latlong_to_equal_area(src_ll, res, s)),
            (f"envmap equal-area {res} -> lat-long {w}x{h}", src_ea, src_ll,
             lambda s: equal_area.equal_area_to_latlong(src_ea, w, h, s))]
    for step, _src, exact, run in ways:
        top = run(ref_s)
        for s in supersamples:
            out, sec = timed(lambda: run(s))
            rows.append(Row(step, "envmap.supersample", s, ENV_METRIC.format(ref=ref_s), rel_rms(out, top), sec,
                            {"vs_exact": rel_rms(out, exact)}))
            print(f"  {step} s={s}: {rows[-1].error:.4g} ({sec:.3f} s)", file=sys.stderr, flush=True)
    for r in resolutions:
        out, sec = timed(lambda: equal_area.latlong_to_equal_area(src_ll, r, equal_area.DEFAULT_SUPERSAMPLE))
        rows.append(Row(f"envmap resolution (lat-long {w}x{h} -> equal-area R)", "envmap.resolution", r,
                        "rel. L1 over the sphere vs the environment", sphere_l1(out, grid), sec,
                        {"default": r == res}))
        print(f"  envmap resolution {r}: {rows[-1].error:.4g} ({sec:.3f} s)", file=sys.stderr, flush=True)
    return rows


# ----------------------------------------------------------------------------- spectra, plastic fit

def bench_spectrum(steps: list[float]) -> tuple[list[Row], str | None]:
    """The CIE integration step of named spectra and blackbodies, when color/spectrum take `step_nm`."""
    try:
        from transpiler.converters.common import color
        from transpiler.converters.common import spectrum
    except Exception as exc:  # another engineer's module in flux
        return [], f"spectrum integration skipped: converters cannot be imported ({exc})"
    if not all(hasattr(m, n) for m, n in ((color, "reduce_rgb"), (spectrum, "blackbody_rgb"),
                                           (spectrum, "named_samples"), (spectrum, "NAMED_SPECTRA"))) \
            or "step_nm" not in inspect.signature(color.reduce_rgb).parameters:
        return [], "spectrum integration skipped: no step_nm knob in converters/common/color.py, spectrum.py"
    names = list(spectrum.NAMED_SPECTRA)
    temps = (1000.0, 2700.0, 6500.0, 20000.0)

    def reduce_all(step: float) -> np.ndarray:
        out = [color.reduce_rgb(spectrum.named_samples(n), illuminant=False, extrapolate=n.startswith("glass-"),
                                step_nm=step) for n in names]
        out += [np.asarray(spectrum.blackbody_rgb(t, step).value, dtype=np.float64) for t in temps]
        return np.asarray(out, dtype=np.float64)

    ref = reduce_all(0.05)
    scale = np.maximum(np.max(np.abs(ref), axis=1), 0.01)  # an absolute floor for (nearly) zero spectra
    rows = []
    for h in steps:
        out, sec = timed(lambda: reduce_all(h))
        each = np.max(np.abs(out - ref), axis=1) / scale
        rows.append(Row(f"spectrum -> RGB ({len(names)} named + {len(temps)} blackbodies)", "spectrum.step_nm", h,
                        "max abs(rgb - ref) / max(max abs(ref), 0.01)", float(each.max()), sec,
                        {"median": float(np.median(each)), "worst": (names + [f"blackbody {t:g} K" for t in temps])
                         [int(np.argmax(each))]}))
        print(f"  spectrum step {h}: {each.max():.3g} ({sec:.3f} s)", file=sys.stderr, flush=True)
    return rows, None


def bench_plastic(quadratures: list[float], ref_q: float) -> tuple[list[Row], str | None]:
    """The Gauss-Legendre node multiplier (fit.quadrature) of the plastic albedo fit, on a set of coats."""
    try:
        from transpiler.converters.common import plastic_fit
    except Exception as exc:  # another engineer's module in flux
        return [], f"plastic fit skipped: converters/common/plastic_fit.py cannot be imported ({exc})"
    coats = [(eta, alpha, dist) for eta in (1.33, 1.5, 2.0) for alpha in (0.0, 0.02, 0.1, 0.3, 0.6, 1.0)
             for dist in ("ggx", "beckmann")]
    coats = [c for c in coats if c[1] > 0 or c[2] == "ggx"]  # a smooth coat has no distribution

    def fit_all(q: float) -> np.ndarray:
        plastic_fit.interface.cache_clear()  # time the quadrature, not the cache
        with accuracy.using({"fit.quadrature": q}):
            return np.array([[plastic_fit.plastic_albedo(0.5, eta, alpha, dist, nl)
                              for nl in (False, True)] for eta, alpha, dist in coats], dtype=np.float64)

    ref = fit_all(ref_q)
    rows = []
    for q in quadratures:
        out, sec = timed(lambda: fit_all(q))
        each = np.max(np.abs(out - ref) / ref, axis=1)
        eta, alpha, dist = coats[int(np.argmax(each))]
        rows.append(Row(f"plastic albedo fit ({len(coats)} coats x linear/nonlinear)", "fit.quadrature", q,
                        f"max rel. error of the diffuse albedo (rho 0.5) vs q={ref_q:g}", float(each.max()), sec,
                        {"median": float(np.median(each)), "worst": f"eta {eta} alpha {alpha} {dist}"}))
        print(f"  plastic fit quadrature {q}: {each.max():.3g} ({sec:.3f} s)", file=sys.stderr, flush=True)
    plastic_fit.interface.cache_clear()
    return rows, None


# ----------------------------------------------------------------------------- output

def _fmt_setting(r: Row) -> str:
    return f"{r.setting:g}" if isinstance(r.setting, float) else str(r.setting)


def levels_at(r: Row) -> list[str]:
    """The accuracy levels (fast/default/high) whose knob value is this row's setting."""
    knob = accuracy.KNOBS.get(r.knob)
    if knob is None:
        return []
    out = []
    for level, value in zip(accuracy.LEVELS, knob.levels):
        if value == r.setting or (value is None and r.extra.get("default")):
            out.append(level)
    return out


def table(rows: list[Row]) -> str:
    """The markdown table of every row."""
    lines = ["| step | knob = setting | error metric | error | time | levels | note |",
             "|---|---|---|---:|---:|---|---|"]
    for r in rows:
        note = ""
        if "bound" in r.extra:
            note = f"module's bound {r.extra['bound']:.3g}; worst: {r.extra['worst']}; {r.extra['triangles']} triangles"
        if r.extra.get("default"):
            note = "the source's texel count (the knob unset)"
        if "median" in r.extra:
            note = f"worst: {r.extra['worst']}; median {r.extra['median']:.2g}"
        if "vs_exact" in r.extra:
            note = f"vs the environment's exact texel means: {r.extra['vs_exact']:.3g}"
        lines.append(f"| {r.step} | {r.knob}={_fmt_setting(r)} | {r.metric} | {r.error:.3g} | "
                     f"{r.seconds * 1e3:.3g} ms | {', '.join(levels_at(r))} | {note} |")
    return "\n".join(lines)


def detail_table(details: list[dict]) -> str:
    """Tessellation per shape: the sampled deviation beside the module's bound."""
    lines = ["| shape | segments | triangles | sampled (mesh -> surface) | module's bound (surface -> mesh) | "
             "sampled / bound | time |", "|---|---:|---:|---:|---:|---:|---:|"]
    for d in details:
        ratio = d["sampled"] / d["bound"] if d["bound"] else float("nan")
        lines.append(f"| {d['shape']} | {d['segments']} | {d['triangles']} | {d['sampled']:.3g} | {d['bound']:.3g} | "
                     f"{ratio:.3f} | {d['seconds'] * 1e3:.3g} ms |")
    return "\n".join(lines)


def knee(rows: list[Row]) -> Row:
    """The point nearest the lower left corner once log time and log error are scaled to [0, 1]."""
    lt = np.log10([max(r.seconds, 1e-9) for r in rows])
    le = np.log10([max(r.error, 1e-300) for r in rows])
    span = lambda a: (a - a.min()) / (np.ptp(a) or 1.0)  # noqa: E731
    return rows[int(np.argmin(np.hypot(span(lt), span(le))))]


def curves(rows: list[Row]) -> dict[str, list[Row]]:
    out: dict[str, list[Row]] = {}
    for r in rows:
        out.setdefault(r.step, []).append(r)
    return out


def plot(rows: list[Row], path: Path) -> str | None:
    """Write the log-log plot of error against time; a note instead when matplotlib is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return "plot skipped: matplotlib is not installed (pip install '.[bench]')"
    fig, ax = plt.subplots(figsize=(13, 6.5), dpi=110)
    marks = {"fast": ("v", "fast"), "default": ("*", "default"), "high": ("^", "high")}
    seen: set[str] = set()
    for i, (step, rs) in enumerate(curves(rows).items()):
        t = [max(r.seconds, 1e-6) for r in rs]
        e = [max(r.error, 1e-12) for r in rs]
        (line,) = ax.loglog(t, e, "o-", ms=4, color=f"C{i % 10}", label=f"{step} [{rs[0].knob}]")
        if all("vs_exact" in r.extra for r in rs):
            ax.loglog(t, [r.extra["vs_exact"] for r in rs], "--", color=line.get_color(), alpha=0.6, lw=1,
                      label="  the same vs the environment's exact texel means")
        for r, x, y in zip(rs, t, e):
            ax.annotate(_fmt_setting(r), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7,
                        color=line.get_color())
            for level in levels_at(r):
                sym, name = marks[level]
                ax.plot([x], [y], sym, ms=13, mfc="none", mec="black", mew=1.2,
                        label=f"accuracy level {name}" if name not in seen else None)
                seen.add(name)
    ax.set_xlabel("time of the step (s, best of 3 when fast)")
    ax.set_ylabel("error (metric per step: see benchmarks/accuracy.md)")
    ax.set_title("Accuracy against time of the approximate steps (python -m transpiler.bench accuracy)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return None


def main(argv: list[str] | None = None) -> int:
    """Run every step's sweep, print the table, write accuracy.md and accuracy.png."""
    ap = argparse.ArgumentParser(prog="python -m transpiler.bench accuracy", description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a smoke run: fewer, cheaper settings (< 20 s)")
    ap.add_argument("--out", type=Path, default=None, help="folder for accuracy.md and accuracy.png "
                    "(default benchmarks/; --quick writes files only when this is given)")
    ns = ap.parse_args(argv)
    out = ns.out if ns.out is not None else (None if ns.quick else HERE)
    t_start = time.perf_counter()
    if ns.quick:
        segs, sss, ress, h, m, grid, ref_s = [8, 16, 32, 64], [1, 2, 4], [23, 46, 64], 32, 8, 256, 16
        steps = [10.0, 5.0, 1.0]
        quads, ref_q = [0.0625, 0.125, 0.25], 0.5
    else:
        segs = [8, 16, 32, 64, 128, 256, 512, 1024]
        sss, ress, h, m, grid, ref_s = [1, 2, 4, 8, 16], [46, 64, 91, 128, 182, 256, 364], 128, 16, 1024, 32
        steps = [50.0, 20.0, 10.0, 5.0, 2.0, 1.0, 0.5]
        quads, ref_q = [0.0625, 0.125, 0.25, 0.5, 1.0], 2.0
    notes: list[str] = []
    tess, details = bench_tessellation(segs)
    env = bench_envmap(sss, ress, h, m, grid, ref_s)
    spec, note = bench_spectrum(steps)
    fit, fit_note = bench_plastic(quads, ref_q)
    notes += [n for n in (note, fit_note) if n]
    rows = tess + env + spec + fit
    text = table(rows)
    print(text)
    print()
    print("knee of each curve (nearest the lower left corner, log time and log error scaled to [0, 1]):")
    knees = []
    for step, rs in curves(rows).items():
        k = knee(rs)
        knees.append(f"- {step}: {k.knob}={_fmt_setting(k)} (error {k.error:.3g}, {k.seconds * 1e3:.3g} ms)")
        print(knees[-1])
    for n in notes:
        print("note: " + n)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        note = plot(rows, out / "accuracy.png")
        if note:
            notes.append(note)
            print("note: " + note)
        else:
            print(f"wrote {out / 'accuracy.png'}")
    elapsed = time.perf_counter() - t_start
    print(f"benchmark took {elapsed:.1f} s{' (--quick)' if ns.quick else ''}")
    if out is not None:
        md = ["# Accuracy against time of the approximate steps", "",
              "Written by `python -m transpiler.bench accuracy` (benchmarks/accuracy.py; metrics in its docstring). "
              f"The whole run took {elapsed:.0f} s here{' (--quick)' if ns.quick else ''}.", "", text, "",
              "Knee of each curve (nearest the lower left corner, log time and log error scaled to [0, 1]):", "",
              *knees, "", "Tessellation per shape (the sampled figure is a lower bound of the true mesh -> surface "
              "maximum, the module's a proven upper bound of the surface -> mesh one):", "", detail_table(details), ""]
        md += [f"Note: {n}" for n in notes]
        (out / "accuracy.md").write_text("\n".join(md) + "\n", encoding="utf-8")
        print(f"wrote {out / 'accuracy.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
