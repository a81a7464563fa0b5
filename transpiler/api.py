"""The Python API: load a scene into the canonical tree, save it in a format,
or convert in one call. The CLI is a thin layer over these three functions."""
from __future__ import annotations

import os
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from . import assets, canonical, formats
from .engine.exporter import Exporter
from .engine.importer import Importer
from .engine.tables import load_table
from .errors import ConversionError, ParseError, TranspileError
from .report import Report


@dataclass
class Scene:
    """A canonical scene tree with the report of how it was read."""

    tree: dict
    report: Report
    format: str
    source: Path
    files: list[Path] = field(default_factory=list)


def load(path: str | os.PathLike, format: str | None = None, *, allow_outside_assets: bool = False) -> Scene:
    """Read a scene file into the canonical tree (validated against the schema).

    Referenced files must lie in the scene's folder unless allow_outside_assets is true."""
    path = Path(path)
    if not path.is_file():
        raise ParseError("input file not found" if not path.exists() else "input is not a file", None) from None
    fmt = format or formats.detect(path)
    native = formats.get(fmt).read(path)
    report = Report(source=str(path), source_format=fmt)
    tree = Importer(load_table(fmt), native, report, {"allow_outside_assets": allow_outside_assets}).run()
    canonical.validate(tree, "after import")
    return Scene(tree, report, fmt, path, list(native.files) or [path])


def export_options(missing_assets: str = "error", accuracy: str = "default", settings: dict | None = None,
                   tessellation: int | None = None, envmap_resolution: int | None = None,
                   envmap_supersample: int | None = None) -> tuple[dict, dict]:
    """The exporter's options and the accuracy knob values: `accuracy` picks a level, `settings` (knob name ->
    value) and the shortcut arguments override single knobs (transpiler/accuracy.py)."""
    from . import accuracy as acc

    shortcuts = {"tessellation.segments": tessellation, "envmap.resolution": envmap_resolution,
                 "envmap.supersample": envmap_supersample}
    try:
        knobs = acc.resolve(accuracy, {**{k: v for k, v in shortcuts.items() if v is not None}, **(settings or {})})
    except ValueError as exc:
        raise ConversionError(str(exc)) from None
    return {"missing_assets": missing_assets, **acc.options(knobs), "accuracy_knobs": knobs}, knobs


def save(scene: Scene, outdir: str | os.PathLike, format: str, *, missing_assets: str = "error",
         name: str | None = None, tessellation: int | None = None, envmap_resolution: int | None = None,
         envmap_supersample: int | None = None, accuracy: str = "default", settings: dict | None = None) -> Path:
    """Write the scene and every file it references into OUTDIR; return the scene file's path.

    Everything is written into a staging folder first and moved into place at
    the end, so a failure leaves no half-written output; input files are never
    overwritten. `accuracy` and `settings` choose the approximate steps' knobs (transpiler/accuracy.py).
    """
    outdir = Path(outdir)
    fmt = formats.get(format)
    if fmt.write is None:
        raise ConversionError(f"writing {format} is not supported yet")
    options, knobs = export_options(missing_assets, accuracy, settings, tessellation, envmap_resolution,
                                    envmap_supersample)
    report = scene.report
    report.target_format = format
    report.accuracy = {"level": accuracy, "knobs": knobs}
    canonical.validate(scene.tree, "before export")
    table = load_table(format)
    from . import accuracy

    with accuracy.using(knobs):
        native = Exporter(table, scene.tree, report, options).run()
    plan = assets.collect(native, scene.source.parent, missing_assets, report, table.images)
    stem = name or scene.source.stem
    stem = fmt.file_stem(stem) if fmt.file_stem else stem
    written = fmt.write(native, scene.source.name, stem)
    # A writer returns the scene text, or (suffix, text) pairs when the format splits a scene over
    # several files (LuxCore .cfg + .scn, Lux .lxs + .lxm + .lxo); the first is the one to open.
    files = [(stem + fmt.extension, written)] if isinstance(written, str) else \
        [(stem + suffix, text) for suffix, text in written]
    scene_name = files[0][0]
    inputs = {p.resolve() for p in scene.files}
    for rel in [*(f for f, _ in files), *plan.values()]:
        if (outdir / rel).resolve() in inputs:
            raise ConversionError(f"refusing to overwrite the input file {outdir / rel}")
    outdir.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=".transpiler-", dir=outdir.parent if not outdir.exists() else outdir))
    try:
        for rel, text in files:
            (stage / rel).write_text(text, encoding="utf-8")
        assets.copy_into(plan, stage)
        if not outdir.exists():
            stage.rename(outdir)
        else:
            for src in sorted(p for p in stage.rglob("*") if p.is_file()):
                dest = outdir / src.relative_to(stage)
                dest.parent.mkdir(parents=True, exist_ok=True)
                os.replace(src, dest)
            shutil.rmtree(stage, ignore_errors=True)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    report.outputs = [f for f, _ in files] + sorted(plan.values())
    return outdir / scene_name


def convert(input: str | os.PathLike, outdir: str | os.PathLike, to: str, *, from_format: str | None = None,
            strict: bool = False, missing_assets: str = "error", allow_outside_assets: bool = False,
            tessellation: int | None = None, envmap_resolution: int | None = None,
            envmap_supersample: int | None = None, accuracy: str = "default",
            settings: dict | None = None) -> tuple[Path, Report]:
    """Read INPUT, write it as format `to` into OUTDIR; with strict, any loss is an error."""
    scene = load(input, from_format, allow_outside_assets=allow_outside_assets)
    knob_args = dict(tessellation=tessellation, envmap_resolution=envmap_resolution,
                     envmap_supersample=envmap_supersample, accuracy=accuracy, settings=settings)
    if strict:
        # Run the export into a throwaway folder first so a lossy conversion writes nothing.
        probe = Report(str(scene.source), scene.format, to)
        probe.entries = list(scene.report.entries)
        from . import accuracy

        probe_options, probe_knobs = export_options(missing_assets, **knob_args)
        with accuracy.using(probe_knobs):
            Exporter(load_table(to), scene.tree, probe, probe_options).run()
        lossy = probe.lossy()
        if lossy:
            first = lossy[0]
            raise ConversionError(f"--strict: {first.status} {first.element}"
                                  + (f" parameter {first.param!r}" if first.param else "")
                                  + (f": {first.reason}" if first.reason else "")
                                  + (f" ({len(lossy) - 1} more)" if len(lossy) > 1 else ""),
                                  _loc_of(first.source))
    path = save(scene, outdir, to, missing_assets=missing_assets, **knob_args)
    return path, scene.report


def _loc_of(source: str | None):
    from .errors import Loc

    if not source:
        return None
    parts = source.rsplit(":", 2)
    if len(parts) == 3 and parts[1].isdigit():
        return Loc(parts[0], int(parts[1]), int(parts[2]) if parts[2].isdigit() else 0)
    return Loc(source)


__all__ = ["Scene", "load", "save", "convert", "TranspileError"]
