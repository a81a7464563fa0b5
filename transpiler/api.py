"""The Python API: load a scene into the canonical tree, save it in a format, convert in one call, or convert
many on any `concurrent.futures.Executor`. The CLI is a thin layer over these functions. Every failure is a
`TranspileError` (ParseError, ConversionError, StrictError, UnknownFormat, RuleError, ...) whose str() is one
located line; nothing is printed.

The canonical tree (`Scene.tree`) is checked by `transpiler/schemas/canonical.schema.json`; its conventions
(units, frames, matrix layout, colour values) are in `docs/canonical.md`, shipped in the package too
(`transpiler.resources.docs_dir() / "canonical.md"`)."""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from . import assets, canonical, formats, generated, inputs, meshes, passes, progress
from . import outdir as output
from .engine import gc_paused
from .engine.exporter import Exporter
from .engine.importer import Importer
from .engine.tables import load_table
from .errors import ConversionError, Loc, MissingAsset, ParseError, RuleError, StrictError, TranspileError
from .report import Report
from .resources import using_rules

PathLike = str | os.PathLike


@dataclass
class Scene:
    """A canonical scene tree (conventions: docs/canonical.md, `resources.docs_dir()`) with its report.

    `report` is the load's report until the scene is saved, then the last save's: each save starts again from
    the load's entries (`imported`), so saving one scene twice gives two reports, not one that grows."""

    tree: dict
    report: Report
    format: str
    source: Path
    files: list[Path] = field(default_factory=list)
    #: what the scene may read (outside files, sizes), kept for the files export reads (meshes)
    policy: inputs.Policy = field(default_factory=inputs.Policy)
    #: the rules folder it was read with (None: the bundled tables or $TRANSPILER_RULES); save uses it too
    rules: Path | None = None
    #: the load's own entries, which every save's report starts from
    imported: list = field(default_factory=list)

    def __post_init__(self) -> None:
        if not self.imported:
            self.imported = list(self.report.entries)


def _rules_folder(rules: PathLike | None) -> Path | None:
    """`rules` as a folder of rule tables (None stays None); a RuleError when it is not a folder."""
    if rules is None:
        return None
    folder = Path(rules)
    if not folder.is_dir():
        raise RuleError("rules: not a folder of rule tables", Loc(str(folder)))
    return folder.resolve()


def _located(exc: TranspileError, path: Path) -> TranspileError:
    """exc located at `path` when it knows no place of its own, so that str() names the file."""
    if exc.loc is None:
        exc.loc = Loc(str(path))
    return exc


def load(path: PathLike, format: str | None = None, *, allow_outside_assets: bool = False,
         max_input_size: int = inputs.DEFAULT_MAX_INPUT_SIZE, rules: PathLike | None = None) -> Scene:
    """Read a scene file into the canonical tree (validated against the schema).

    `format` is detected when None (formats.detect). Referenced and included files must lie in the scene's
    folder unless allow_outside_assets is true; no scene file, and no compressed stream once inflated, may
    hold more than max_input_size bytes (transpiler/inputs.py). `rules` names a folder of rule tables to use
    instead of the bundled ones (the CLI's `--rules DIR`). Errors name the file: str(error) is `path: what`."""
    path = Path(path)
    if format is not None:
        formats.get(format)  # an unknown format: UnknownFormat, before the file is read
    folder = _rules_folder(rules)
    try:
        with using_rules(folder), gc_paused():
            return _load(path, format, allow_outside_assets, max_input_size, folder)
    except TranspileError as exc:
        raise _located(exc, path) from None


def _load(path: Path, format: str | None, allow_outside_assets: bool, max_input_size: int,
          rules: Path | None) -> Scene:
    if not path.is_file():
        raise ParseError("input file not found" if not path.exists() else "input is not a file", Loc(str(path)))
    policy = inputs.Policy(allow_outside=allow_outside_assets, max_input_size=max_input_size)
    with inputs.using(policy):
        fmt = format or formats.detect(path)
        progress.stage(f"reading {path.name}")
        try:
            native = formats.get(fmt).read(path)
        except ParseError as exc:
            if exc.loc is None or exc.loc.file == str(path):  # the main file itself does not parse as fmt
                hint = formats.mismatch_hint(path, fmt)
                if hint:
                    exc.message += f" ({hint})"
            raise
        report = Report(source=str(path), source_format=fmt)
        progress.stage("import")
        tree = Importer(load_table(fmt), native, report, {"allow_outside_assets": allow_outside_assets}).run()
        progress.stage("checking meshes")
        tree = passes.run(tree, None, report)  # the target-independent passes: finite values before validation
    progress.stage("validating")
    canonical.validate(tree, "after import")
    return Scene(tree, report, fmt, path, list(native.files) or [path], policy, rules)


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


def save(scene: Scene, outdir: PathLike, format: str, *, missing_assets: str = "error",
         name: str | None = None, tessellation: int | None = None, envmap_resolution: int | None = None,
         envmap_supersample: int | None = None, accuracy: str = "default", settings: dict | None = None,
         overwrite: bool = False, rules: PathLike | None = None) -> Path:
    """Write the scene and every file it references into OUTDIR; return the scene file's path.

    A file already in OUTDIR is replaced only with `overwrite`; without it the save refuses, naming the
    file, before anything is written. Everything is written into a staging folder first and moved into
    place at the end, the scene file last, so a failure leaves no half-written output (transpiler/outdir.py);
    input files are never overwritten. `accuracy` and `settings` choose the approximate steps' knobs
    (transpiler/accuracy.py). `rules`: a folder of rule tables (default: the one the scene was loaded with).
    The save's report (the load's entries, then this export's) becomes `scene.report`.
    """
    return _save_scene(scene, outdir, format, missing_assets, name, tessellation, envmap_resolution,
                       envmap_supersample, accuracy, settings, overwrite, rules, validated=False)


def _save_scene(scene: Scene, outdir: PathLike, format: str, missing_assets: str, name: str | None,
                tessellation: int | None, envmap_resolution: int | None, envmap_supersample: int | None,
                accuracy: str, settings: dict | None, overwrite: bool, rules: PathLike | None,
                validated: bool) -> Path:
    """`save`; `validated`: the tree is the one `load` validated, untouched since (`convert`), so it is not
    validated again."""
    outdir = Path(outdir)
    fmt = formats.get(format)
    if fmt.write is None:
        raise ConversionError(f"writing {format} is not supported yet")
    folder = _rules_folder(rules) or scene.rules
    with using_rules(folder), gc_paused():
        return _save(scene, outdir, fmt, missing_assets, name, overwrite,
                     export_options(missing_assets, accuracy, settings, tessellation, envmap_resolution,
                                    envmap_supersample), accuracy, validated)


def _save(scene: Scene, outdir: Path, fmt: formats.Format, missing_assets: str, name: str | None, overwrite: bool,
          options_knobs: tuple[dict, dict], level: str, validated: bool = False) -> Path:
    format = fmt.id
    output.check(outdir, [], overwrite)  # an OUTDIR that is a file is refused before the work
    options, knobs = options_knobs
    report = Report(str(scene.source), scene.format, format, entries=list(scene.imported))
    report.accuracy = {"level": level, "knobs": knobs}
    scene.report = report
    if not validated:  # a tree the caller may have changed since `load`
        canonical.validate(scene.tree, "before export")
    table = load_table(format)
    from . import accuracy

    try:
        # export's mesh reads are bounded as the scene's, and each mesh file is read once
        with accuracy.using(knobs), inputs.using(scene.policy), meshes.shared_reads(), generated.recording() as made:
            tree = passes.run(scene.tree, format, report, options)
            native = Exporter(table, tree, report, options).run()
        progress.stage("finding assets")
        plan = assets.collect(native, scene.source.parent, missing_assets, report, table.images)
    except MissingAsset as exc:  # the first one stops the run: say how many there are
        raise assets.missing_summary(exc, scene.tree, scene.source.parent) from None
    stem = name or scene.source.stem
    stem = fmt.file_stem(stem) if fmt.file_stem else stem
    progress.stage(f"writing {fmt.id}")
    written = fmt.write(native, scene.source.name, stem)
    # A writer returns the scene text, or (suffix, text) pairs when the format splits a scene over
    # several files (LuxCore .cfg + .scn, Lux .lxs + .lxm + .lxo); the first is the one to open.
    files = [(stem + fmt.extension, written)] if isinstance(written, str) else \
        [(stem + suffix, text) for suffix, text in written]
    scene_name = files[0][0]
    input_files = {p.resolve() for p in scene.files}
    for rel in [*(f for f, _ in files), *plan.values()]:
        if (outdir / rel).resolve() in input_files:
            raise ConversionError(f"refusing to overwrite the input file {outdir / rel}")
    # An asset already where the output puts it (OUTDIR is the scene's folder) is neither copied nor replaced.
    copies = {src: rel for src, rel in plan.items() if not _same_file(src, outdir / rel)}
    output.clean_leftovers(outdir)
    output.check(outdir, [*(f for f, _ in files), *copies.values()], overwrite)
    progress.stage(f"copying {len(copies)} files" if copies else "writing files")
    output.write(outdir, files, lambda stage: assets.copy_into(copies, stage, made))
    report.outputs = [f for f, _ in files] + sorted(plan.values())
    return outdir / scene_name


def convert(input: PathLike, outdir: PathLike, to: str, *, from_format: str | None = None,
            strict: bool = False, missing_assets: str = "error", allow_outside_assets: bool = False,
            tessellation: int | None = None, envmap_resolution: int | None = None,
            envmap_supersample: int | None = None, accuracy: str = "default",
            settings: dict | None = None, max_input_size: int = inputs.DEFAULT_MAX_INPUT_SIZE,
            overwrite: bool = False, rules: PathLike | None = None) -> tuple[Path, Report]:
    """Read INPUT, write it as format `to` into OUTDIR; return the scene file's path and the report.

    With strict, any approximation or drop is a StrictError and nothing is written. max_input_size bounds
    every scene file and inflated stream read (transpiler/inputs.py); a file already in OUTDIR is replaced
    only with overwrite (`save`); `rules` names a folder of rule tables (`load`)."""
    if formats.get(to).write is None:  # an unknown target: UnknownFormat before any work
        raise ConversionError(f"writing {to} is not supported yet")
    output.check(Path(outdir), [], overwrite)  # an OUTDIR that is a file: refused before any work
    with gc_paused():  # the whole conversion, as load and save each pause it (engine.gc_paused)
        return _convert(input, outdir, to, from_format, strict, missing_assets, allow_outside_assets, tessellation,
                        envmap_resolution, envmap_supersample, accuracy, settings, max_input_size, overwrite, rules)


def _convert(input: PathLike, outdir: PathLike, to: str, from_format: str | None, strict: bool, missing_assets: str,
             allow_outside_assets: bool, tessellation: int | None, envmap_resolution: int | None,
             envmap_supersample: int | None, accuracy: str, settings: dict | None, max_input_size: int,
             overwrite: bool, rules: PathLike | None) -> tuple[Path, Report]:
    scene = load(input, from_format, allow_outside_assets=allow_outside_assets, max_input_size=max_input_size,
                 rules=rules)
    knob_args = dict(tessellation=tessellation, envmap_resolution=envmap_resolution,
                     envmap_supersample=envmap_supersample, accuracy=accuracy, settings=settings)
    if strict:
        # Run the export into a throwaway report first so a lossy conversion writes nothing.
        probe = Report(str(scene.source), scene.format, to, entries=list(scene.imported))
        from . import accuracy

        probe_options, probe_knobs = export_options(missing_assets, **knob_args)
        with using_rules(scene.rules), accuracy.using(probe_knobs), inputs.using(scene.policy):
            Exporter(load_table(to), passes.run(scene.tree, to, probe, probe_options), probe, probe_options).run()
        lossy = probe.lossy()
        if lossy:
            first = lossy[0]
            raise StrictError(f"strict: {first.status} {first.element}"
                              + (f" parameter {first.param!r}" if first.param else "")
                              + (f": {first.reason}" if first.reason else "")
                              + (f" ({len(lossy) - 1} more)" if len(lossy) > 1 else ""),
                              _loc_of(first.source), lossy)
    # The tree is load's, validated there, and nothing between changed it (the strict probe's passes build
    # new trees): validating it again before the export would only repeat that.
    path = _save_scene(scene, outdir, to, missing_assets, None, tessellation, envmap_resolution, envmap_supersample,
                       accuracy, settings, overwrite, None, validated=True)
    return path, scene.report


def _same_file(a: Path, b: Path) -> bool:
    """Whether b exists and is the file a (the same inode, whatever the path)."""
    try:
        return b.exists() and os.path.samefile(a, b)
    except OSError:
        return False


def _loc_of(source: str | None):
    from .errors import Loc

    if not source:
        return None
    parts = source.rsplit(":", 2)
    if len(parts) == 3 and parts[1].isdigit():
        return Loc(parts[0], int(parts[1]), int(parts[2]) if parts[2].isdigit() else 0)
    return Loc(source)


__all__ = ["Scene", "load", "save", "convert", "TranspileError"]
