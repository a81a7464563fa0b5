"""Converting many scenes: every scene of a folder tree, or a list, into one output folder each
(`transpiler convert DIR --jobs N`, `transpiler.convert_many`).

The work goes to any `concurrent.futures.Executor`: none runs the scenes one after the other in this process,
a ProcessPoolExecutor uses this machine's cores (the CLI's `--jobs N`), and a distributed engine's executor
(Dask's `Client.get_executor()`, Ray's, ...) spreads them over a cluster. Each task is `convert_one`, a
module-level function of plain arguments, so that it pickles; a scene's failure is its row (one located line),
never the end of the run.
"""
from __future__ import annotations

import os
import re
import time
from concurrent.futures import Executor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

from .report import STATUSES, Report

#: A whole scene's main file, by extension, and a mark its text holds (include files and side files lack it).
SCENE_MARKS = {".pbrt": "WorldBegin", ".xml": "<scene", ".lxs": "WorldBegin", ".cfg": "scene.file"}
_HEAD = 1 << 20


def find_scenes(folder: Path, exclude: Path | None = None) -> list[Path]:
    """Every whole scene file under `folder` (includes and side files skipped), sorted; none under `exclude`
    (the output folder, when it lies inside)."""
    from . import formats  # local, as the module's other uses: importing formats reads the rule headers

    # Formats declared with an extension of their own and a `head_regex` (a JSON format): a file is one of their
    # scenes when that expression is found in its head, as formats.detect tells it.
    declared: dict[str, list[str]] = {}
    for f in formats.FORMATS.values():
        if f.read is not None and "head_regex" in f.detect:
            for ext in f.extensions:
                if ext not in SCENE_MARKS:
                    declared.setdefault(ext, []).append(f.detect["head_regex"])
    found = []
    skip = exclude.resolve() if exclude is not None else None
    suffixes = set(SCENE_MARKS) | set(declared)
    for path in sorted(p for p in folder.rglob("*") if p.is_file() and p.suffix.lower() in suffixes):
        if skip is not None and (path.resolve() == skip or skip in path.resolve().parents):
            continue
        try:
            with open(path, "rb") as f:
                head = f.read(_HEAD).decode("utf-8", errors="replace")
        except OSError:
            continue
        suffix = path.suffix.lower()
        if suffix in SCENE_MARKS and SCENE_MARKS[suffix] in head or \
                any(re.search(rx, head[:4096], re.M) for rx in declared.get(suffix, ())):
            found.append(path)
    return found


@dataclass
class Converted:
    """One scene of a batch: where it came from and went, its counts, or the error that stopped it."""

    input: str
    outdir: str
    output: str | None = None  # the scene file written
    source_format: str | None = None
    target: str = ""
    error: str | None = None  # one located line
    counts: dict[str, int] = field(default_factory=dict)
    seconds: float = 0.0
    report: Report | None = None

    @property
    def ok(self) -> bool:
        return self.error is None

    def to_dict(self) -> dict[str, Any]:
        return {"input": self.input, "outdir": self.outdir, "output": self.output, "from": self.source_format,
                "to": self.target, "error": self.error, "summary": self.counts, "seconds": round(self.seconds, 3),
                "report": self.report.to_dict() if self.report is not None else None}


def convert_one(input: str, to: str, outdir: str, options: dict[str, Any]) -> Converted:
    """Convert one scene (api.convert with `options`); its failure is returned as a row, not raised."""
    from . import api
    from .errors import Loc, TranspileError

    from . import formats

    t = time.monotonic()
    row = Converted(input, outdir, target=to)
    try:
        row.source_format = options.get("from_format") or formats.detect(Path(input))
        path, report = api.convert(input, outdir, to, **options)
    except TranspileError as exc:
        if exc.loc is None:
            exc.loc = Loc(input)
        row.error = str(exc)
    except OSError as exc:
        row.error = f"{exc.filename or input}: {exc.strerror or exc}"
    except Exception as exc:  # noqa: BLE001 - a bug in one scene is that scene's row, in one line
        row.error = f"{input}: internal error: {type(exc).__name__}: {exc}"
    else:
        row.output, row.report, row.source_format = str(path), report, report.source_format
        row.counts = {s: report.counts().get(s, 0) for s in STATUSES}
    row.seconds = time.monotonic() - t
    return row


def plan(inputs: str | os.PathLike | Iterable[str | os.PathLike], outdir: str | os.PathLike) -> list[tuple[Path, Path]]:
    """(scene, its output folder) for each scene: a folder stands for every scene under it (`find_scenes`), and
    each scene's folder is OUTDIR / its path from the folder (or from the inputs' common folder), suffix dropped,
    parts joined by `__`, so that no output folder lies inside another; scenes that would share a folder
    (cornell-box.pbrt and cornell-box.xml) keep their suffix in its name."""
    outdir = Path(outdir)
    items = [inputs] if isinstance(inputs, (str, os.PathLike)) else list(inputs)
    pairs: list[tuple[Path, Path]] = []
    files: list[Path] = []
    for item in map(Path, items):
        if item.is_dir():
            pairs += [(p, outdir / _name(p.relative_to(item))) for p in find_scenes(item, exclude=outdir)]
        else:
            files.append(item)
    if files:
        base = Path(os.path.commonpath([str(f.resolve().parent) for f in files]))
        pairs += [(f, outdir / _name(f.resolve().relative_to(base))) for f in files]
    from collections import Counter

    taken = Counter(out for _, out in pairs)
    return [(src, out.with_name(out.name + src.suffix.lower()) if taken[out] > 1 else out) for src, out in pairs]


def _name(rel: Path) -> str:
    return "__".join(rel.with_suffix("").parts)


def convert_many(inputs: str | os.PathLike | Iterable[str | os.PathLike], to: str, outdir: str | os.PathLike,
                 executor: Executor | None = None, **options: Any) -> list[Converted]:
    """Convert every scene of `inputs` (files, or folders searched for scenes) to format `to`, each into its own
    folder of OUTDIR (`plan`), on `executor` (None: one after the other here); the rows in the inputs' order.

    `options` are `convert`'s (strict, missing_assets, allow_outside_assets, accuracy, overwrite, rules, ...).
    An unknown `to` or option fails before any work; a scene's failure is its row's `error`."""
    import inspect

    from . import api, formats

    formats.get(to)
    unknown = set(options) - set(inspect.signature(api.convert).parameters)
    if unknown:
        raise TypeError(f"convert_many: unknown option {', '.join(sorted(unknown))}")
    pairs = plan(inputs, outdir)
    if executor is None:
        return [convert_one(str(src), to, str(out), options) for src, out in pairs]
    futures = [executor.submit(convert_one, str(src), to, str(out), options) for src, out in pairs]
    return [f.result() for f in futures]


def table(rows: list[Converted]) -> str:
    """One scene a row (scene, from -> to, exact / converted / approximated / dropped or the error, seconds,
    output), then the count of scenes converted and failed."""
    head = ("scene", "from -> to", "exact/conv/approx/dropped", "time s", "output or error")
    lines = [head]
    for r in rows:
        counts = "/".join(str(r.counts.get(s, 0)) for s in STATUSES) if r.ok else "failed"
        lines.append((r.input, f"{r.source_format or '?'} -> {r.target}", counts, f"{r.seconds:.1f}",
                      r.output if r.ok else r.error or ""))
    widths = [max(len(row[i]) for row in lines) for i in range(len(head) - 1)]
    out = ["  ".join([*(c.ljust(w) for c, w in zip(row[:-1], widths)), row[-1]]).rstrip() for row in lines]
    out.insert(1, "  ".join("-" * w for w in widths) + "  " + "-" * len(head[-1]))
    failed = sum(1 for r in rows if not r.ok)
    out.append(f"converted {len(rows) - failed} of {len(rows)} scenes" + (f", {failed} failed" if failed else ""))
    return "\n".join(out)
