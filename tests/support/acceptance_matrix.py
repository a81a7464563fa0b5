"""Acceptance matrix: every sample and corpus scene with its files present, converted to every format we
write, judged by the target's own renderer (`transpiler.verify.accept`).

Used by tests/verify/test_acceptance.py (one test per target, in CI) and runnable on its own to print the matrix
for the README: `python tests/support/acceptance_matrix.py [--jobs N] [--json FILE]`. A cell is
converted / accepted / total for one (source format, target format).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from corpus import CORPUS, SCENES, corpus_rows  # noqa: E402

TARGETS = ("pbrt-v3", "pbrt-v4", "mitsuba-0.6", "mitsuba-3", "luxrender", "luxcore")
#: INDEX.tsv's format names -> our format ids.
INDEX_FORMAT = {"pbrt-v3": "pbrt-v3", "pbrt-v4": "pbrt-v4", "mitsuba-0.5/0.6": "mitsuba-0.6",
                "mitsuba-3": "mitsuba-3", "lux-1": "luxrender", "luxcore": "luxcore"}
#: The bundled sample scenes and their formats.
SAMPLES = (("scenes/cornell-box.xml", "mitsuba-0.6"), ("scenes/cornell-box.pbrt", "pbrt-v3"))


@dataclass(frozen=True)
class Source:
    label: str  # "scenes/..." for a sample, the INDEX.tsv path for a corpus scene
    path: str
    format: str


@dataclass
class Cell:
    source: str
    source_format: str
    target: str
    converted: bool
    accepted: bool | None
    message: str
    seconds_convert: float
    seconds_judge: float


def sources() -> list[Source]:
    """The samples, then every corpus scene of a format we read whose files are present."""
    out = [Source(rel, str(SCENES.parent / rel), fmt) for rel, fmt in SAMPLES]
    for row in corpus_rows(set(INDEX_FORMAT)):
        out.append(Source(row["path"], str(CORPUS / row["path"]), INDEX_FORMAT[row["format"]]))
    return out


def convert_and_judge(source: Source, target: str, workdir: str) -> Cell:
    """Convert one source to one target in `workdir` and ask the target's renderer to accept it."""
    import transpiler
    from transpiler.verify.accept import accept

    out = Path(workdir) / "out"
    t0 = time.perf_counter()
    try:
        # LuxCore's own scenes name files from the repository root, outside the scene's folder.
        path, _ = transpiler.convert(source.path, out, target, from_format=source.format,
                                     allow_outside_assets=True)
    except transpiler.TranspileError as exc:
        return Cell(source.label, source.format, target, False, None, f"conversion failed: {exc}",
                    time.perf_counter() - t0, 0.0)
    except Exception as exc:  # noqa: BLE001 - an internal error is a cell of its own, not the end of the run
        return Cell(source.label, source.format, target, False, None,
                    f"internal error: {type(exc).__name__}: {exc}", time.perf_counter() - t0, 0.0)
    t1 = time.perf_counter()
    verdict = accept(target, path, Path(workdir) / "judge")
    return Cell(source.label, source.format, target, True, verdict.accepted, verdict.message, t1 - t0,
                verdict.seconds)


def _task(args: tuple[Source, str, str]) -> Cell:
    source, target, root = args
    with tempfile.TemporaryDirectory(dir=root) as tmp:
        return convert_and_judge(source, target, tmp)


def run(srcs: list[Source], targets: tuple[str, ...] = TARGETS, jobs: int = 2,
        root: str | None = None) -> list[Cell]:
    """Every (source, target) cell, `jobs` at a time in worker processes."""
    root = root or tempfile.mkdtemp(prefix="acceptance-")
    tasks = [(s, t, root) for s in srcs for t in targets]
    if jobs <= 1:
        return [_task(t) for t in tasks]
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(_task, tasks, chunksize=1))


def matrix_markdown(cells: list[Cell], targets: tuple[str, ...] = TARGETS) -> str:
    """source format x target format: converted / accepted / total."""
    formats = [f for f in INDEX_FORMAT.values() if any(c.source_format == f for c in cells)]
    lines = ["| source \\ target | " + " | ".join(targets) + " |", "|---" * (len(targets) + 1) + "|"]
    for f in formats:
        row = []
        for t in targets:
            mine = [c for c in cells if c.source_format == f and c.target == t]
            row.append(f"{sum(c.converted for c in mine)}/{sum(c.accepted is True for c in mine)}/{len(mine)}")
        lines.append(f"| {f} | " + " | ".join(row) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--targets", default=",".join(TARGETS))
    ap.add_argument("--sources", default="", help="only sources whose label contains this text")
    ap.add_argument("--json", help="write every cell as JSON")
    args = ap.parse_args(argv)
    targets = tuple(args.targets.split(","))
    srcs = [s for s in sources() if args.sources in s.label]
    t0 = time.time()
    cells = run(srcs, targets, args.jobs)
    if args.json:
        Path(args.json).write_text(json.dumps([asdict(c) for c in cells], indent=1), encoding="utf-8")
    print(matrix_markdown(cells, targets))
    print(f"\n{len(srcs)} sources, {len(cells)} cells, {time.time() - t0:.0f} s")
    for c in cells:
        if c.accepted is not True:
            print(f"- {c.source} -> {c.target}: {c.message}")
    slow = sorted(cells, key=lambda c: -(c.seconds_convert + c.seconds_judge))[:10]
    print("slowest: " + "; ".join(f"{c.source} -> {c.target} {c.seconds_convert:.1f}+{c.seconds_judge:.1f} s"
                                  for c in slow))
    return 0


if __name__ == "__main__":
    sys.exit(main())
