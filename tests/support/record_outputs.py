"""Byte-identical output guard: the SHA-256 of every file each conversion writes, recorded once and compared by
tests/conversions/test_output_stability.py, so that work that should not change output (speed work, refactoring) is shown to
leave it unchanged byte for byte.

Every sample scene under scenes/ and the fixed list of small corpus scenes in CORPUS_CASES (all six source
formats, chosen for variety of features and for their speed: the whole sweep runs in well under three minutes on
two cores) is converted to each of the six targets. A cell's record is the digest of every file in the output
folder, by path relative to it (scene text, generated meshes, converted images, copied assets), and the report's
content: its counts, outputs, accuracy knobs, the expensive steps without their seconds, and every entry. A
conversion that fails records its error instead, so that a change in what fails shows too.

    python tests/support/record_outputs.py [--out tests/data/output_hashes.json.gz] [--jobs 2]   # record (before a change)
    python tests/support/record_outputs.py --check [--jobs 2]                                 # compare, print differences

Only what depends on where the files lie is normalized: the scene's folder in report text (entries name their
source file by the path given to `convert`) becomes `<scene-dir>`, the output folder `<out>`, and the step
seconds are left out. Nothing in an output file is normalized: the conversion is required to write the same
bytes wherever and whenever it runs (README, "The same input gives byte-identical output").
"""
from __future__ import annotations

import argparse
import gzip
import hashlib
import json
import os
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent  # tests/support
TESTS = HERE.parent
ROOT = TESTS.parent
sys.path.insert(0, str(HERE))
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from corpus import CORPUS  # noqa: E402

TARGETS = ("pbrt-v3", "pbrt-v4", "mitsuba-0.6", "mitsuba-3", "luxrender", "luxcore")
#: gzip-compressed JSON: the report entries repeat across targets and make the plain text about 5 MB.
RECORD = TESTS / "data" / "output_hashes.json.gz"

#: The sample scenes (paths below the repository root) and their formats.
SAMPLE_CASES: tuple[tuple[str, str], ...] = (
    ("scenes/cornell-box.pbrt", "pbrt-v3"),
    ("scenes/cornell-box.xml", "mitsuba-0.6"),
    ("scenes/probe/probe-v3.pbrt", "pbrt-v3"),
    ("scenes/probe/probe-v4.pbrt", "pbrt-v4"),
    ("scenes/probe/probe.xml", "mitsuba-3"),
    ("scenes/probe/probe.cfg", "luxcore"),
)

#: Corpus scenes (paths below ../shared/corpus, as in its INDEX.tsv, all with their files present) and their
#: formats: four or five of each source format, small, with different materials, lights, media, textures and
#: meshes. Heavy scenes (large meshes, big images to convert) are left out to keep the sweep quick.
CORPUS_CASES: tuple[tuple[str, str], ...] = (
    ("lahagemann__pbr_scene_converter/test_files/pbrt/cornell-box.pbrt", "pbrt-v3"),
    ("lahagemann__pbr_scene_converter/test_files/pbrt/veach-mis.pbrt", "pbrt-v3"),
    ("lahagemann__pbr_scene_converter/test_files/pbrt/volumetric-caustic.pbrt", "pbrt-v3"),
    ("mmp__pbrt-v3/scenes/killeroo-simple.pbrt", "pbrt-v3"),
    ("gonsolo__bitterli/coffee/pbrt/scene-v4.pbrt", "pbrt-v4"),
    ("gonsolo__bitterli/cornell-box/pbrt/scene-v4.pbrt", "pbrt-v4"),
    ("gonsolo__bitterli/veach-mis/pbrt/scene-v4.pbrt", "pbrt-v4"),
    ("gonsolo__bitterli/veach-bidir/pbrt/scene-v4.pbrt", "pbrt-v4"),
    ("gonsolo__bitterli/volumetric-caustic/pbrt/scene-v4.pbrt", "pbrt-v4"),
    ("lahagemann__pbr_scene_converter/test_files/mitsuba/veach-mis.xml", "mitsuba-0.6"),
    ("mitsuba-renderer__mitsuba/data/tests/test_bsdf.xml", "mitsuba-0.6"),
    ("mitsuba-renderer__mitsuba/data/tests/test_emitter.xml", "mitsuba-0.6"),
    ("mitsuba-renderer__mitsuba/data/tests/test_phase.xml", "mitsuba-0.6"),
    ("gonsolo__bitterli/cornell-box/mitsuba/scene_v3.xml", "mitsuba-3"),
    ("mitsuba-renderer__mitsuba-tutorials/scenes/cbox.xml", "mitsuba-3"),
    ("mitsuba-renderer__mitsuba-tutorials/scenes/polarizers.xml", "mitsuba-3"),
    ("mitsuba-renderer__mitsuba-tutorials/scenes/simple.xml", "mitsuba-3"),
    ("LuxRender__TestSuite/small_test/26path.lxs", "luxrender"),
    ("LuxRender__TestSuite/core_regression_tests/tests/materials/bumpmapping/default.lxs", "luxrender"),
    ("LuxRender__TestSuite/mattetranslucent/mattetranslucenttest.lxs", "luxrender"),
    ("LuxRender__TestSuite/uvmaptest/uvmaptest.lxs", "luxrender"),
    ("LuxRender__TestSuite/sunsky_low-mid-high/sunsky_mid.lxs", "luxrender"),
    ("LuxCoreRender__LuxCore/scenes/simple/simple.cfg", "luxcore"),
    ("LuxCoreRender__LuxCore/scenes/cornell/cornell.cfg", "luxcore"),
    ("LuxCoreRender__LuxCore/scenes/sky/sky2.cfg", "luxcore"),
    ("LuxCoreRender__LuxCore/scenes/media/vol-test-mix.cfg", "luxcore"),
    ("LuxCoreRender__LuxCore/scenes/window/render-transmit.cfg", "luxcore"),
    ("LuxCoreRender__LuxCore/scenes/bigmonkey/bigmonkey.cfg", "luxcore"),
    ("LuxCoreRender__LuxCore/scenes/infinitelight/render.cfg", "luxcore"),
)


@dataclass(frozen=True)
class Case:
    """One source scene: `label` is its path below the repository ("scenes/...") or below the corpus."""

    label: str
    format: str
    corpus: bool

    @property
    def path(self) -> Path:
        return (CORPUS if self.corpus else ROOT) / self.label


def cases(include_corpus: bool = True) -> list[Case]:
    """The samples, then the corpus scenes (when asked)."""
    out = [Case(label, fmt, False) for label, fmt in SAMPLE_CASES]
    if include_corpus:
        out += [Case(label, fmt, True) for label, fmt in CORPUS_CASES]
    return out


def file_digests(folder: Path) -> dict[str, str]:
    """SHA-256 of every file below `folder`, by its path relative to it ('/'-separated), sorted."""
    out = {}
    for dirpath, dirnames, filenames in os.walk(folder):
        dirnames.sort()
        for name in sorted(filenames):
            p = Path(dirpath) / name
            h = hashlib.sha256()
            with open(p, "rb") as f:
                for chunk in iter(lambda: f.read(1 << 20), b""):
                    h.update(chunk)
            out[p.relative_to(folder).as_posix()] = h.hexdigest()
    return dict(sorted(out.items()))


def _normalize(value: Any, replacements: list[tuple[str, str]]) -> Any:
    """`value` (JSON data) with every string's environment-dependent paths replaced."""
    if isinstance(value, str):
        for old, new in replacements:
            value = value.replace(old, new)
        return value
    if isinstance(value, list):
        return [_normalize(v, replacements) for v in value]
    if isinstance(value, dict):
        return {k: _normalize(v, replacements) for k, v in value.items()}
    return value


def report_record(report_dict: dict, replacements: list[tuple[str, str]]) -> dict:
    """What of a report's JSON is recorded: everything but the measured seconds and the source's own path."""
    keep = {k: v for k, v in report_dict.items() if k not in ("source", "steps", "step_totals")}
    keep["steps"] = [{k: v for k, v in s.items() if k != "seconds"} for s in report_dict.get("steps", [])]
    keep["step_totals"] = {kind: {k: v for k, v in t.items() if k != "seconds"}
                           for kind, t in report_dict.get("step_totals", {}).items()}
    return _normalize(keep, replacements)


def convert_cell(case: Case, target: str, workdir: Path) -> dict:
    """Convert one case to one target in `workdir`; its record: {"files": {...}, "report": {...}} or
    {"error": "..."}."""
    import transpiler

    out = workdir / "out"
    replacements = [(str(out), "<out>"), (str(case.path.parent), "<scene-dir>")]
    try:
        # LuxCore's own scenes name files from the repository root, outside the scene's folder.
        _, report = transpiler.convert(case.path, out, target, from_format=case.format, allow_outside_assets=True)
    except transpiler.TranspileError as exc:
        return {"error": _normalize(f"{type(exc).__name__}: {exc}", replacements)}
    return {"files": file_digests(out), "report": report_record(report.to_dict(), replacements)}


def _case_task(case: Case) -> tuple[str, dict[str, dict]]:
    """Every target of one case, each in a fresh temporary folder."""
    cells = {}
    for target in TARGETS:
        with tempfile.TemporaryDirectory(prefix="stability-") as tmp:
            cells[target] = convert_cell(case, target, Path(tmp))
    return case.label, cells


def record(selected: list[Case], jobs: int = 2) -> dict[str, dict[str, dict]]:
    """case label -> target -> cell record, `jobs` cases at a time, each case in a fresh worker process.

    A fresh process per case, because an output name may depend on what the process converted before: an
    environment map's name gains a hash when another map of the same stem was written earlier in the same
    process (`converters/common/envmap_mapping._name`), so a reused worker would record names that depend on the
    order of the cases."""
    with ProcessPoolExecutor(max_workers=max(1, jobs), max_tasks_per_child=1) as pool:
        return dict(pool.map(_case_task, selected, chunksize=1))


def differences(expected: dict, actual: dict) -> list[str]:
    """One line for every cell, file or report field that differs between two records of the same case."""
    lines = []
    for target in sorted(set(expected) | set(actual)):
        e, a = expected.get(target), actual.get(target)
        if e == a:
            continue
        if e is None or a is None:
            lines.append(f"{target}: {'not recorded' if e is None else 'not converted now'}")
            continue
        if "error" in e or "error" in a:
            lines.append(f"{target}: was {e.get('error', 'converted')!r}, now {a.get('error', 'converted')!r}")
            continue
        ef, af = e["files"], a["files"]
        for rel in sorted(set(ef) | set(af)):
            if rel not in af:
                lines.append(f"{target}: {rel} is no longer written")
            elif rel not in ef:
                lines.append(f"{target}: {rel} is new")
            elif ef[rel] != af[rel]:
                lines.append(f"{target}: {rel} changed (sha256 {ef[rel][:12]} -> {af[rel][:12]})")
        er, ar = e["report"], a["report"]
        for key in sorted(set(er) | set(ar)):
            if er.get(key) == ar.get(key):
                continue
            if key == "entries":
                ee, ae = er.get(key, []), ar.get(key, [])
                first = next((i for i, (x, y) in enumerate(zip(ee, ae)) if x != y), min(len(ee), len(ae)))
                lines.append(f"{target}: report entries differ ({len(ee)} recorded, {len(ae)} now), first at "
                             f"#{first}: {ee[first] if first < len(ee) else None} -> "
                             f"{ae[first] if first < len(ae) else None}")
            else:
                lines.append(f"{target}: report {key!r}: {er.get(key)!r} -> {ar.get(key)!r}")
    return lines


def load_record(path: Path = RECORD) -> dict:
    """The recorded cells: case label -> target -> record."""
    with gzip.open(path, "rt", encoding="utf-8") as f:
        return json.load(f)["cases"]


def write_record(path: Path, results: dict) -> None:
    """Write the record, one key a line in sorted order; the gzip header holds no time or name, so that the
    same results give the same bytes."""
    data = {"about": "SHA-256 of every output file and the report of each (scene, target) conversion; "
                     "written by tests/support/record_outputs.py, compared by tests/conversions/test_output_stability.py",
            "targets": list(TARGETS), "cases": results}
    text = json.dumps(data, indent=0, sort_keys=True) + "\n"
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "wb") as raw, gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0) as f:
        f.write(text.encode("utf-8"))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=RECORD, help="the record to write (or to compare with --check)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--check", action="store_true", help="compare with the record instead of writing it")
    ap.add_argument("--only", default="", help="only cases whose label contains this text")
    args = ap.parse_args(argv)
    selected = [c for c in cases(CORPUS.exists()) if args.only in c.label]
    if not CORPUS.exists():
        print(f"{CORPUS} is absent: samples only", file=sys.stderr)
    results = record(selected, args.jobs)
    if args.check:
        recorded = load_record(args.out)
        bad = 0
        for label, cells in results.items():
            diff = differences(recorded.get(label, {}), cells)
            for line in diff:
                print(f"{label}: {line}")
            bad += bool(diff)
        print(f"{len(results)} cases, {bad} differ")
        return 1 if bad else 0
    write_record(args.out, results)
    errors = sum("error" in cell for cells in results.values() for cell in cells.values())
    print(f"{len(results)} cases x {len(TARGETS)} targets recorded in {args.out} ({errors} conversions failed)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
