"""`transpiler verify` on all 12 directed pairs among pbrt-v3, pbrt-v4, Mitsuba 3 and LuxCore, for the probe
(written by hand in each of the four formats: scenes/probe/) and both sample Cornell boxes (converted by
transpiler into each of the four formats first, then verified from there), with default settings.

Run: `python benchmarks/verify_pairs.py [--scenes probe,cornell-box.xml,cornell-box.pbrt] [--jobs 2]`;
writes benchmarks/verify_pairs.md (the table, the command, the date) and prints it.
"""
from __future__ import annotations

import argparse
import datetime
import platform
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

RENDERABLE = ("pbrt-v3", "pbrt-v4", "mitsuba-3", "luxcore")
PROBE = {"mitsuba-3": "scenes/probe/probe.xml", "pbrt-v4": "scenes/probe/probe-v4.pbrt",
         "pbrt-v3": "scenes/probe/probe-v3.pbrt", "luxcore": "scenes/probe/probe.cfg"}


def sources(scene: str, work: Path) -> dict[str, Path]:
    """The scene in each renderable format: the probe's own files, or a sample converted by transpiler."""
    import transpiler

    if scene == "probe":
        return {fmt: ROOT / rel for fmt, rel in PROBE.items()}
    out = {}
    for fmt in RENDERABLE:
        out[fmt] = transpiler.convert(ROOT / "scenes" / scene, work / scene / fmt, fmt)[0]
    return out


def run(scenes: list[str], jobs: int, seeds: int | None = None) -> list[dict]:
    from transpiler.verify.run import verify

    work = Path(tempfile.mkdtemp(prefix="verify-pairs-"))
    tasks = []
    for scene in scenes:
        src = sources(scene, work)
        for a in RENDERABLE:
            for b in RENDERABLE:
                if a != b:
                    tasks.append((scene, a, b, src[a]))

    def one(task):
        scene, a, b, path = task
        t = time.monotonic()
        try:
            r = verify(path, b, work / "v" / f"{scene}-{a}-{b}", from_format=a, show_progress=False, seeds=seeds)
        except Exception as exc:  # noqa: BLE001 - a row of its own, not the end of the run
            return {"scene": scene, "from": a, "to": b, "verdict": "error", "worst": "-", "pixels": "-",
                    "seconds": time.monotonic() - t, "reason": f"{type(exc).__name__}: {exc}"}
        c = r.comparison
        worst = "-"
        if c is not None:
            d = c.worst_tile.diff(c.worst_tile.quantity)[0]
            worst = f"({c.worst_tile.row},{c.worst_tile.col}) {c.worst_tile.quantity} {d:+.1%}"
        px = f"{c.significant_pixels}/{c.pixels}" if c is not None else "-"
        return {"scene": scene, "from": a, "to": b, "verdict": r.verdict, "worst": worst, "pixels": px,
                "seconds": time.monotonic() - t, "reason": r.reason}

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(one, tasks))


def markdown(rows: list[dict], command: str) -> str:
    lines = [f"# transpiler verify: 12 directed pairs\n",
             f"`{command}` on {datetime.date.today().isoformat()}, {platform.machine()}, default settings "
             "(transpiler/verify/settings.py).\n",
             "| scene | from -> to | verdict | largest tile difference | pixels differing | time s |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['scene']} | {r['from']} -> {r['to']} | {r['verdict']} | {r['worst']} | {r['pixels']} | "
                     f"{r['seconds']:.0f} |")
    counts = {v: sum(r["verdict"] == v for r in rows) for v in ("pass", "fail", "inconclusive", "error")}
    lines.append("\n" + ", ".join(f"{n} {v}" for v, n in counts.items()) + f" of {len(rows)}.")
    bad = [r for r in rows if r["verdict"] != "pass"]
    if bad:
        lines.append("\nNot passed:\n")
        lines += [f"- {r['scene']} {r['from']} -> {r['to']}: {r['reason']}" for r in bad]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", default="probe,cornell-box.xml,cornell-box.pbrt")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "verify_pairs.md"))
    args = ap.parse_args(argv)
    rows = run(args.scenes.split(","), args.jobs)
    text = markdown(rows, "python benchmarks/verify_pairs.py " + " ".join(argv or sys.argv[1:]))
    Path(args.out).write_text(text, encoding="utf-8")
    print(text)
    return 0 if all(r["verdict"] == "pass" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
