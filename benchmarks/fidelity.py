"""Render agreement on real scenes: `transpiler verify` (default settings) from every corpus scene that its own
renderer renders to every other renderable format, the conversion report checked against each difference found,
and pbrt-v3 -> pbrt-v4 against pbrt's own `--upgrade`.

Run: `python benchmarks/fidelity.py [--jobs 2] [--only TEXT] [--resume]` (hours: not in CI). Every row is kept
in benchmarks/fidelity.json as soon as it is done (`--resume` skips rows already there), and
benchmarks/fidelity.md gets the tables, the command, the date and the counts. Needs ../shared/corpus,
`pbrt`, `pbrt3`, mitsuba and pyluxcore.

Scenes: every Bitterli scene whose files are present in its pbrt-v3 and Mitsuba 3 form (PAIRS.tsv), the
Mitsuba 3 tutorial scenes, the LuxCore corpus scenes whose files are present (the first `--luxcore N`, default
36, in INDEX.tsv order), and every pbrt-v4 corpus scene whose files are present.

A scene that fails or is inconclusive is *explained* when the conversion report has an approximated or dropped
entry that can change the image (`visual_entries`: materials, lights, shapes, textures, media and the camera;
not the film, sampler, integrator or filter, which verify overrides, nor reader settings); otherwise it is
failed-with-a-clean-report, which is a bug of the converter (goal: none). An inconclusive row (the default
renders too noisy for the test to decide either way) is verified again at ESCALATE times the samples per pixel,
and the table shows both verdicts.
"""
from __future__ import annotations

import argparse
import csv
import datetime
import json
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
CORPUS = ROOT.parent / "shared" / "corpus"
RENDERABLE = ("pbrt-v3", "pbrt-v4", "mitsuba-3", "luxcore")
INDEX_FORMAT = {"pbrt-v3": "pbrt-v3", "pbrt-v4": "pbrt-v4", "mitsuba-3": "mitsuba-3", "luxcore": "luxcore"}
#: Report elements whose losses cannot change what verify renders: it overrides these (verify/adapters.py).
_NOT_VISUAL = ("film", "sampler", "integrator", "filter", "scene", "accelerator", "renderer")
#: Approximations too small to explain a failed tile (a fraction of a pixel).
_TOO_SMALL = ("raster y is one pixel off",)


def _rows() -> list[dict]:
    with open(CORPUS / "INDEX.tsv", newline="", encoding="utf-8") as f:
        return [r for r in csv.DictReader(f, delimiter="\t")
                if r["refs_present"] in ("yes", "none-needed") and r["role"] == "main"]


def scenes(luxcore: int) -> list[tuple[str, str]]:
    """(corpus path, format) of every scene the benchmark verifies."""
    rows = _rows()
    present = {r["path"] for r in rows}
    chosen: list[tuple[str, str]] = []
    with open(CORPUS / "PAIRS.tsv", newline="", encoding="utf-8") as f:
        for pair in csv.DictReader(f, delimiter="\t"):
            if pair["author"] != "Bitterli":
                continue
            for fmt, path in ((pair["format_a"], pair["path_a"]), (pair["format_b"], pair["path_b"])):
                if fmt in ("pbrt-v3", "mitsuba-3") and path in present and (path, fmt) not in chosen:
                    chosen.append((path, fmt))
    chosen += [(r["path"], "mitsuba-3") for r in rows if r["format"] == "mitsuba-3"
               and "mitsuba-tutorials" in r["path"] and (r["path"], "mitsuba-3") not in chosen]
    chosen += [(r["path"], "pbrt-v4") for r in rows if r["format"] == "pbrt-v4" and (r["path"], "pbrt-v4") not in chosen]
    chosen += [(r["path"], "luxcore") for r in rows if r["format"] == "luxcore"][:luxcore]
    return chosen


def visual_entries(report: dict) -> list[dict]:
    """The approximated and dropped entries that can change the rendered image."""
    out = []
    for e in report.get("entries", []):
        if e["status"] not in ("approximated", "dropped"):
            continue
        if e["element"].split(" ")[0] in _NOT_VISUAL:
            continue
        if any(t in (e.get("reason") or "") for t in _TOO_SMALL):
            continue
        out.append(e)
    return out


#: How many times the default samples per pixel an inconclusive row is verified again with.
ESCALATE = 4


def visual_lines(report: dict) -> list[str]:
    """The image-changing entries of a report, one line each, as the table lists them."""
    return [f"{e['element']}{' ' + e['param'] if e.get('param') else ''}: {e['status']}: "
            f"{(e.get('reason') or '')[:160]}" for e in visual_entries(report)]


def verify_row(path: str, fmt: str, target: str, work: Path, spp_factor: int = 1, spp: int | None = None) -> dict:
    """One verification; `spp` (the default settings' samples times `spp_factor`) re-runs an inconclusive row."""
    from transpiler.errors import TranspileError
    from transpiler.verify.run import verify

    out = work / "v" / (path.replace("/", "__") + "--" + target + (f"--x{spp_factor}" if spp_factor > 1 else ""))
    t = time.monotonic()
    row = {"scene": path, "from": fmt, "to": target}
    try:
        r = verify(CORPUS / path, target, out, from_format=fmt, show_progress=False, spp=spp,
                   convert_options={"allow_outside_assets": True})
    except (TranspileError, OSError, ValueError) as exc:
        row.update(verdict="error", reason=f"conversion: {exc}", seconds=time.monotonic() - t, visual=[])
        return row
    c = r.comparison
    row.update(verdict=r.verdict, reason=r.reason, seconds=time.monotonic() - t, spp=r.settings.spp)
    if c is not None:
        d = c.worst_tile.diff(c.worst_tile.quantity)[0]
        row["worst"] = f"({c.worst_tile.row},{c.worst_tile.col}) {c.worst_tile.quantity} {d:+.1%}"
        row["pixels"] = f"{c.significant_pixels}/{c.pixels}"
    report_path = out / "converted-report.json"
    report = json.loads(report_path.read_text()) if report_path.is_file() else {}
    row["visual"] = visual_lines(report)
    shutil.rmtree(out / "converted", ignore_errors=True)  # keep verify.json, the picture and the report
    return row


def upgrade_row(path: str, work: Path) -> dict:
    """pbrt-v3 source rendered by pbrt-v3 against `pbrt --upgrade`'s file and ours, rendered by pbrt-v4."""
    import numpy as np

    from transpiler import api
    from transpiler.verify.accept import stage_main_file
    from transpiler.verify.adapters import PbrtV3, PbrtV4, RenderError
    from transpiler.verify.compare import compare
    from transpiler.verify.settings import SPECTRAL_CHANNEL_TOLERANCE, SPECTRAL_LUMINANCE_TOLERANCE, choose

    src = CORPUS / path
    row = {"scene": path}
    t = time.monotonic()
    scene = api.load(src, "pbrt-v3", allow_outside_assets=True)
    settings = choose(scene.tree)
    ours = api.save(scene, work / "upgrade" / "ours", "pbrt-v4", overwrite=True)  # one scratch folder for every row
    proc = subprocess.run(["pbrt", "--upgrade", src.name], cwd=src.parent, capture_output=True, text=True)
    stage = work / "upgrade" / "pbrt-upgrade"
    stage.mkdir(parents=True, exist_ok=True)
    if proc.returncode != 0 or not proc.stdout.strip():
        row.update(upgrade="error", upgrade_reason=(proc.stderr.strip().splitlines() or ["no output"])[-1])
        upgraded = None
    else:
        upgraded = stage_main_file(src, stage, proc.stdout)
    seeds = list(range(settings.seeds))
    try:
        ref = PbrtV3().render(src, settings, seeds, work / "upgrade" / ".w3")
        for name, file in (("ours", ours), ("upgrade", upgraded)):
            if file is None:
                continue
            try:
                img = PbrtV4().render(file, settings, seeds, work / "upgrade" / f".w4{name}")
            except RenderError as exc:
                row.update({name: "error", f"{name}_reason": str(exc)})
                continue
            c = compare(ref, img, tolerance=SPECTRAL_LUMINANCE_TOLERANCE, channel_tolerance=SPECTRAL_CHANNEL_TOLERANCE)
            d = c.worst_tile.diff(c.worst_tile.quantity)[0]
            row.update({name: c.verdict,
                        f"{name}_worst": f"({c.worst_tile.row},{c.worst_tile.col}) {c.worst_tile.quantity} {d:+.1%}",
                        f"{name}_reason": c.reason, f"{name}_mean": [round(float(v), 5) for v in np.mean(img, axis=(0, 1, 2))]})
        row["source_mean"] = [round(float(v), 5) for v in np.mean(ref, axis=(0, 1, 2))]
    except RenderError as exc:
        row.update(ours="error", upgrade=row.get("upgrade", "error"), ours_reason=f"source: {exc}")
    row["seconds"] = time.monotonic() - t
    return row


def escalate(row: dict, work: Path) -> dict:
    """Re-verify an inconclusive row with ESCALATE times the samples: an inconclusive verdict says the default
    renders are too noisy to decide (compare.py), not that the images differ. The default run is kept in
    `default`; the row's verdict becomes the escalated one."""
    first = {k: row.get(k) for k in ("verdict", "reason", "worst", "pixels", "seconds", "spp")}
    if not first["spp"]:  # a row kept from a run that did not record its samples
        from transpiler import api
        from transpiler.verify.settings import choose

        first["spp"] = choose(api.load(CORPUS / row["scene"], row["from"], allow_outside_assets=True).tree).spp
    again = verify_row(row["scene"], row["from"], row["to"], work, ESCALATE, first["spp"] * ESCALATE)
    again["default"] = first
    again["seconds"] = (first["seconds"] or 0) + again["seconds"]
    return again


def rereport(row: dict, work: Path) -> dict:
    """The row's image-changing report entries from a conversion by the code as it is now (renders are kept):
    a report entry added after the renders (an approximation found by them) is then counted."""
    from transpiler import api
    from transpiler.errors import TranspileError

    if row["verdict"] == "error":
        return row
    out = work / "rereport" / (row["scene"].replace("/", "__") + "--" + row["to"])
    try:
        scene = api.load(CORPUS / row["scene"], row["from"], allow_outside_assets=True)
        api.save(scene, out, row["to"], overwrite=True)
    except (TranspileError, OSError, ValueError) as exc:
        return {**row, "visual": [f"conversion now fails: {exc}"]}
    report = json.loads(scene.report.to_json())
    row = dict(row)
    row["visual"] = visual_lines(report)
    shutil.rmtree(out, ignore_errors=True)
    return row


def classify(row: dict) -> str:
    if row["verdict"] == "pass":
        return "passed"
    if row["verdict"] == "error":
        return "error"
    if row["verdict"] == "inconclusive":
        return "inconclusive, cause reported" if row.get("visual") else "inconclusive, clean report"
    return "failed, cause reported" if row.get("visual") else "failed, clean report"


def markdown(rows: list[dict], upgrades: list[dict], command: str, jobs: int = 2, note: str = "") -> str:
    counts: dict[str, int] = {}
    for r in rows:
        counts[classify(r)] = counts.get(classify(r), 0) + 1
    lines = ["# Render agreement on real scenes", "",
             f"`{command}`, {datetime.date.today().isoformat()}, {platform.machine()}; `transpiler verify` with its "
             f"default settings (transpiler/verify/settings.py), {jobs} jobs. Each row: a corpus scene verified against "
             "one other renderer; *explained* means the conversion report has an approximated or dropped entry "
             "that can change the image (listed).", "",
             *([note, ""] if note else []),
             "| | verifications |", "|---|---|", f"| verified | {len(rows)} |"]
    for k in ("passed", "failed, cause reported", "failed, clean report", "inconclusive, cause reported",
              "inconclusive, clean report", "error"):
        lines.append(f"| {k} | {counts.get(k, 0)} |")
    lines += ["", "| scene | from -> to | verdict | largest tile difference | pixels | report: image-changing "
              "approximations and drops | time s |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        vis = "; ".join(r.get("visual", [])[:3]) + (f" (+{len(r['visual']) - 3} more)" if len(r.get("visual", [])) > 3 else "")
        vis = vis.replace("|", "/") or ("-" if r["verdict"] != "error" else r.get("reason", "")[:160].replace("|", "/"))
        verdict = r["verdict"] if "default" not in r else \
            f"{r['default']['verdict']} at {r['default']['spp']} spp, {r['verdict']} at {r.get('spp')} spp"
        lines.append(f"| {r['scene']} | {r['from']} -> {r['to']} | {verdict} | {r.get('worst', '-')} | "
                     f"{r.get('pixels', '-')} | {vis} | {r.get('seconds', 0):.0f} |")
    if upgrades:
        lines += ["", "## pbrt-v3 -> pbrt-v4: ours against `pbrt --upgrade`", "",
                  "The pbrt-v3 scene rendered by pbrt-v3 is the reference; pbrt `--upgrade`'s file and ours are "
                  "rendered by pbrt-v4 with the same settings and judged as verify judges a spectral against an "
                  "RGB renderer.", "",
                  "| scene | --upgrade | its largest difference | ours | our largest difference |",
                  "|---|---|---|---|---|"]
        for u in upgrades:
            lines.append(f"| {u['scene']} | {u.get('upgrade', '-')} | {u.get('upgrade_worst', u.get('upgrade_reason', '-'))[:120]} "
                         f"| {u.get('ours', '-')} | {u.get('ours_worst', u.get('ours_reason', '-'))[:120]} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--luxcore", type=int, default=36)
    ap.add_argument("--only", default="", help="only scenes whose path contains this text")
    ap.add_argument("--resume", action="store_true", help="keep the rows already in the JSON file")
    ap.add_argument("--no-upgrade", action="store_true")
    ap.add_argument("--no-escalate", action="store_true",
                    help=f"keep inconclusive rows as they are (default: verify them again at {ESCALATE}x spp)")
    ap.add_argument("--only-upgrade", action="store_true", help="only the pbrt --upgrade comparison")
    ap.add_argument("--note", default="", help="a paragraph for the top of the Markdown file (which runs made it)")
    ap.add_argument("--rereport", action="store_true",
                    help="recompute every kept row's report entries with the code as it is now (no renders)")
    ap.add_argument("--defer", default="volumetric",
                    help="verify scenes whose path contains this text last (default: the slow volumetric caustics)")
    ap.add_argument("--json", default=str(ROOT / "benchmarks" / "fidelity.json"))
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "fidelity.md"))
    args = ap.parse_args(argv)
    work = Path(tempfile.mkdtemp(prefix="fidelity-"))
    store = Path(args.json)
    done = json.loads(store.read_text()) if args.resume and store.is_file() else {"rows": [], "upgrades": []}
    have = {(r["scene"], r["to"]) for r in done["rows"]}
    tasks = [(p, f, t) for p, f in scenes(args.luxcore) if args.only in p for t in RENDERABLE
             if t != f and (p, t) not in have and not args.only_upgrade]
    tasks.sort(key=lambda task: bool(args.defer) and args.defer in task[0])  # stable: INDEX order otherwise
    lock = __import__("threading").Lock()

    def one(task):
        row = verify_row(*task, work)
        if row["verdict"] == "inconclusive" and not args.no_escalate:
            row = escalate(row, work)
        with lock:
            done["rows"].append(row)
            store.write_text(json.dumps(done, indent=1), encoding="utf-8")
        print(f"{row['scene']} -> {row['to']}: {row['verdict']} {row.get('worst', '')} ({row['seconds']:.0f} s)",
              flush=True)
        return row

    def again(row):
        new = escalate(row, work)
        with lock:
            done["rows"][done["rows"].index(row)] = new
            store.write_text(json.dumps(done, indent=1), encoding="utf-8")
        print(f"{new['scene']} -> {new['to']}: {row['verdict']} -> {new['verdict']} at {new.get('spp')} spp "
              f"{new.get('worst', '')} ({new['seconds']:.0f} s)", flush=True)

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        list(pool.map(one, tasks))
        if not args.no_escalate:  # rows kept by --resume from a run that did not escalate
            list(pool.map(again, [r for r in list(done["rows"]) if r["verdict"] == "inconclusive"
                                  and "default" not in r and args.only in r["scene"]]))
    if args.rereport:
        done["rows"] = [rereport(r, work) for r in done["rows"]]
        store.write_text(json.dumps(done, indent=1), encoding="utf-8")
    if not args.no_upgrade:
        have_up = {u["scene"] for u in done["upgrades"]}
        for path, fmt in scenes(args.luxcore):
            if fmt == "pbrt-v3" and args.only in path and path not in have_up:
                done["upgrades"].append(upgrade_row(path, work))
                store.write_text(json.dumps(done, indent=1), encoding="utf-8")
    order = {(p, t): i for i, (p, t) in enumerate((p, t) for p, _ in scenes(args.luxcore) for t in RENDERABLE)}
    done["rows"].sort(key=lambda r: order.get((r["scene"], r["to"]), 1 << 30))
    store.write_text(json.dumps(done, indent=1), encoding="utf-8")
    shown = list(argv or sys.argv[1:])
    if "--note" in shown:  # the note is printed as a paragraph of its own
        del shown[shown.index("--note"):shown.index("--note") + 2]
    text = markdown(done["rows"], done["upgrades"], "python benchmarks/fidelity.py " + " ".join(shown), args.jobs,
                    args.note)
    Path(args.out).write_text(text, encoding="utf-8")
    print(text)
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
