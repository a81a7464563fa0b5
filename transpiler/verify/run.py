"""`transpiler verify`: convert a scene, render both sides with their own renderers, and compare (issue 6).

One scene: `verify()` converts INPUT into OUTDIR/converted/, renders the source (or `reference`, another
version of the same scene for a source no renderer here reads) and the converted scene with the same
settings (`settings.choose`), K seeds each, and writes OUTDIR/verify.json and OUTDIR/verify.png.
A folder: `verify_folder()` does that for every scene file in it, `jobs` at a time, one subfolder each.
"""
from __future__ import annotations

import json
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import formats
from .adapters import RenderError, not_verifiable, renderer_for
from .progress import Progress
from .settings import SPECTRAL_CHANNEL_TOLERANCE, SPECTRAL_LUMINANCE_TOLERANCE, RenderSettings, choose

#: Exit status of `transpiler verify` per verdict (0 and 1 as for `convert`; 2 stays wrong usage).
EXIT = {"pass": 0, "fail": 1, "error": 1, "inconclusive": 3, "not verifiable": 4}
#: Scene files a folder verification picks up, with the text that marks a whole scene (not an include).
from ..batch import find_scenes  # noqa: E402,F401 - the scenes of a folder, shared with `convert DIR`


@dataclass
class VerifyResult:
    """What one verification found; `to_dict()` is the JSON report."""

    scene: str
    source_format: str | None
    target: str
    reference: str | None
    verdict: str
    reason: str
    settings: RenderSettings | None = None
    comparison: Any = None  # compare.Comparison
    converted: str | None = None
    picture: str | None = None
    times: dict[str, float] = field(default_factory=dict)
    renderers: dict[str, str] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)  # how the comparison was made, when it departs from the default

    @property
    def exit_code(self) -> int:
        return EXIT[self.verdict]

    def to_dict(self) -> dict[str, Any]:
        return {"scene": self.scene, "from": self.source_format, "to": self.target, "reference": self.reference,
                "verdict": self.verdict, "reason": self.reason, "renderers": self.renderers,
                "settings": self.settings.to_dict() if self.settings else None,
                "comparison": self.comparison.to_dict() if self.comparison is not None else None,
                "converted": self.converted, "picture": self.picture, "notes": self.notes,
                "times_s": {k: round(v, 3) for k, v in self.times.items()}}


def verify(input: str | Path, to: str, outdir: str | Path, *, from_format: str | None = None,
           reference: str | Path | None = None, width: int | None = None, height: int | None = None,
           spp: int | None = None, seeds: int | None = None, pbrt: str | None = None, pbrt3: str | None = None,
           tolerance: float = 0.05,
           tiles: tuple[int, int] = (4, 4), progress: Progress | None = None, show_progress: bool = True,
           convert_options: dict[str, Any] | None = None) -> VerifyResult:
    """Verify the conversion of INPUT to `to`; conversion errors propagate (TranspileError)."""
    from .. import api

    t_start = time.monotonic()
    input, outdir = Path(input), Path(outdir)
    times: dict[str, float] = {}
    scene = api.load(input, from_format, **({"allow_outside_assets": True} if convert_options and
                                             convert_options.get("allow_outside_assets") else {}))
    ref_path = Path(reference) if reference else input
    ref_format = formats.detect(ref_path) if reference else scene.format
    settings = choose(scene.tree, width=width, height=height, spp=spp, seeds=seeds)
    result = VerifyResult(str(input), scene.format, to, str(reference) if reference else None, "error", "",
                          settings=settings, times=times)
    opts = {k: v for k, v in (convert_options or {}).items() if k != "allow_outside_assets"}
    outdir.mkdir(parents=True, exist_ok=True)
    # OUTDIR/converted is verify's own, rewritten by each run like verify.png (README, transpiler verify)
    converted = api.save(scene, outdir / "converted", to, overwrite=True, **opts)
    scene.report.write_json(outdir / "converted-report.json")
    result.converted = str(converted)
    times["convert"] = time.monotonic() - t_start
    exes = {"pbrt": pbrt, "pbrt3": pbrt3}
    ref_why, conv_why = not_verifiable(ref_format, **exes), not_verifiable(to, **exes)
    if ref_why or conv_why:
        what = f"{'the reference' if reference else 'the source'} ({ref_format})" if ref_why else \
            f"the converted scene ({to})"
        result.verdict, result.reason = "not verifiable", f"{what}: {ref_why or conv_why}"
        _write_json(outdir, result, times, t_start)
        return result
    # Mitsuba 3 renders in RGB, as the RGB-authored scenes of the other formats mean their colours (its spectral
    # variants upsample an RGB conductor eta/k into a smooth curve: the sample box's gold differs by 14% from
    # pbrt-v4's measured Au); a spectral renderer (pbrt-v4) against an RGB one is judged at the
    # SPECTRAL_*_TOLERANCE bands (verify/settings.py).
    ref_renderer = renderer_for(ref_format, **exes)
    conv_renderer = renderer_for(to, **exes)
    assert ref_renderer is not None and conv_renderer is not None
    result.renderers = {"source": ref_renderer.name, "converted": conv_renderer.name}
    mixed = ref_renderer.spectral != conv_renderer.spectral
    channel_tolerance = max(tolerance, SPECTRAL_CHANNEL_TOLERANCE) if mixed else tolerance
    if mixed:
        tolerance = max(tolerance, SPECTRAL_LUMINANCE_TOLERANCE)
        spec, rgb = (ref_renderer, conv_renderer) if ref_renderer.spectral else (conv_renderer, ref_renderer)
        result.notes.append(f"{spec.name} renders spectrally and {rgb.name} in RGB: luminance judged at "
                            f"+-{tolerance:g} and colour channels at +-{channel_tolerance:g} "
                            "(verify/settings.py SPECTRAL_LUMINANCE_TOLERANCE)")
    own = progress is None
    bar = progress or Progress(2 * settings.seeds, f"renders of {input.name}", enabled=show_progress)
    work = outdir / ".work"
    seed_list = list(range(settings.seeds))
    try:
        t = time.monotonic()
        src = ref_renderer.render(ref_path, settings, seed_list, work, bar.step)
        times["render_source"] = time.monotonic() - t
        t = time.monotonic()
        conv = conv_renderer.render(converted, settings, seed_list, work, bar.step)
        times["render_converted"] = time.monotonic() - t
    except RenderError as exc:
        result.verdict, result.reason = "error", str(exc)
        _write_json(outdir, result, times, t_start)
        return result
    finally:
        _rmdir(work)
        if own and bar.done < bar.total:
            bar.step(bar.total - bar.done)
    if src.shape[1:3] != conv.shape[1:3]:
        result.verdict = "fail"
        result.reason = (f"the converted scene renders {conv.shape[2]}x{conv.shape[1]} pixels where the source "
                         f"renders {src.shape[2]}x{src.shape[1]} at the same settings")
        _write_json(outdir, result, times, t_start)
        return result
    from .compare import compare
    from .picture import write_comparison_png

    t = time.monotonic()
    cmp = compare(src, conv, tiles=tiles, tolerance=tolerance, channel_tolerance=channel_tolerance)
    png = outdir / "verify.png"
    write_comparison_png(png, _mean(src), _mean(conv),
                         titles=(f"source: {ref_renderer.name}", f"converted: {conv_renderer.name}",
                                 "luminance difference"))
    times["compare"] = time.monotonic() - t
    result.comparison, result.verdict, result.reason, result.picture = cmp, cmp.verdict, cmp.reason, str(png)
    if result.notes:
        result.reason += "; " + "; ".join(result.notes)
    _write_json(outdir, result, times, t_start)
    return result


def _mean(images: Any) -> Any:
    """Per-pixel mean of K renders, skipping a render's non-finite samples (the picture stays finite)."""
    import numpy as np

    a = np.where(np.isfinite(images), images, np.nan)
    with np.errstate(all="ignore"):
        return np.nan_to_num(np.nanmean(a, axis=0), nan=0.0)


def _rmdir(path: Path) -> None:
    import shutil

    shutil.rmtree(path, ignore_errors=True)


def _write_json(outdir: Path, result: VerifyResult, times: dict[str, float], t_start: float) -> None:
    times["total"] = time.monotonic() - t_start
    (outdir / "verify.json").write_text(json.dumps(result.to_dict(), indent=1, allow_nan=False) + "\n",
                                        encoding="utf-8")


def verify_folder(folder: str | Path, to: str, outdir: str | Path, *, jobs: int = 1, seeds: int | None = None,
                  show_progress: bool = True, **options: Any) -> list[VerifyResult]:
    """Verify every scene in `folder`, `jobs` at a time; a scene's error is its row, not the end of the run."""
    from ..errors import TranspileError

    folder, outdir = Path(folder), Path(outdir)
    scenes = find_scenes(folder, exclude=outdir)
    k = seeds or choose({}).seeds
    bar = Progress(2 * k * max(len(scenes), 1), f"renders of {len(scenes)} scenes", enabled=show_progress)

    def one(path: Path) -> VerifyResult:
        rel = path.relative_to(folder)
        sub = outdir / "__".join(rel.with_suffix("").parts)
        t = time.monotonic()
        try:
            return verify(path, to, sub, seeds=k, progress=bar, **options)
        except (TranspileError, OSError, ValueError) as exc:
            bar.step(2 * k)
            r = VerifyResult(str(path), None, to, None, "error", f"{type(exc).__name__}: {exc}")
            r.times["total"] = time.monotonic() - t
            return r

    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        return list(pool.map(one, scenes))


def table(results: list[VerifyResult]) -> str:
    """One scene a row: verdict, the worst tile and its relative difference, relMSE and the time taken."""
    rows = [("scene", "from -> to", "verdict", "worst tile", "rel diff", "relMSE", "time s")]
    for r in results:
        c = r.comparison
        worst = f"({c.worst_tile.row},{c.worst_tile.col}) {c.worst_tile.quantity}" if c is not None else "-"
        rel = f"{c.worst_tile.diff(c.worst_tile.quantity)[0]:+.2%}" if c is not None else "-"
        relmse = f"{c.relmse:.4f}" if c is not None else "-"
        rows.append((r.scene, f"{r.source_format or '?'} -> {r.target}", r.verdict, worst, rel, relmse,
                     f"{r.times.get('total', 0.0):.1f}"))
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)

