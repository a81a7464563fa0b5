"""Where a conversion's time goes (issue 15): CPU time per element of each stage, and the functions that take it.

    python benchmarks/stages.py [--sizes small=10000 mesh=10 mitsuba=1] [--workdir DIR] [--repeat 3]
                                [--out benchmarks/stages.md]

The inputs are benchmarks/speed.py's (the same generators and seed). For each input and target format
(speed.CONVERT_TO) one child process converts it `--repeat` times with `transpiler.convert` and keeps the run with
the least CPU time; each stage's CPU time is charged exclusively (a stage inside another, the meshes a pass
writes, is not counted twice): read (the format's reader), import (engine.importer), passes (transpiler.passes,
both the load's and the export's), meshes (meshes.ensure_generated: hashing and writing generated files), validate
(canonical.validate), export (engine.exporter), assets (assets.collect), write (the format's writer) and rest
(everything else in convert: the report, staging and moving the output). A last, separate run of each
conversion under cProfile lists the functions with the most time of their own; profiling slows calls, so those
shares are relative. The fixed cost of a CLI call is split the same way, each part the median CPU time (user +
system) of --calls fresh processes: Python's start-up, `import numpy`, `import numpy, jinja2`, the CLI module
and a whole `transpiler convert` of speed.py's one-shape scene.

A measurement, not a test: nothing is asserted. Writes --out (markdown).
"""
from __future__ import annotations

import argparse
import cProfile
import json
import os
import pstats
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Callable

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT))

import speed  # noqa: E402 - the generators, beside this file

#: The stages, in the order a conversion meets them; `rest` is convert's time outside all of them.
STAGES = ("read", "import", "passes", "meshes", "validate", "export", "assets", "write", "rest")
DEFAULT_SIZES = {"small": [10_000], "mesh": [10], "mitsuba": [1]}
TOP = 12


class _Clock:
    """Exclusive CPU time per stage: entering a stage charges the time so far to the stage it interrupts."""

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """Start counting from now, every stage at zero."""
        self.spent = dict.fromkeys(STAGES, 0.0)
        self._stack = ["rest"]
        self._since = time.process_time()

    def stop(self) -> None:
        """Charge the time since the last switch (the end of a conversion)."""
        self._switch()

    def _switch(self) -> None:
        now = time.process_time()
        self.spent[self._stack[-1]] += now - self._since
        self._since = now

    def wrap(self, stage: str, f: Callable[..., Any]) -> Callable[..., Any]:
        def timed(*args: Any, **kwargs: Any) -> Any:
            self._switch()
            self._stack.append(stage)
            try:
                return f(*args, **kwargs)
            finally:
                self._switch()
                self._stack.pop()

        return timed


def _instrument(clock: _Clock) -> None:
    """Route every stage's entry point through `clock` (the format table's readers and writers included)."""
    import dataclasses

    from transpiler import assets, canonical, formats, meshes, passes
    from transpiler.engine import exporter, importer

    for fid, f in list(formats.FORMATS.items()):
        formats.FORMATS[fid] = dataclasses.replace(
            f, read=f.read and clock.wrap("read", f.read), write=f.write and clock.wrap("write", f.write))
    importer.Importer.run = clock.wrap("import", importer.Importer.run)
    exporter.Exporter.run = clock.wrap("export", exporter.Exporter.run)
    passes.run = clock.wrap("passes", passes.run)
    meshes.ensure_generated = clock.wrap("meshes", meshes.ensure_generated)
    canonical.validate = clock.wrap("validate", canonical.validate)
    assets.collect = clock.wrap("assets", assets.collect)


def child(spec: dict) -> dict:
    """Convert spec["input"] to spec["target"] spec["repeat"] times; the fastest run's stages and a profile."""
    import shutil

    import transpiler

    out = Path(spec["workdir"]) / "out"
    clock = _Clock()
    _instrument(clock)
    best: dict | None = None
    for _ in range(spec["repeat"]):
        shutil.rmtree(out, ignore_errors=True)
        clock.reset()
        t = time.process_time()
        transpiler.convert(spec["input"], out, spec["target"])
        clock.stop()
        total = time.process_time() - t
        if best is None or total < best["total"]:
            best = {"total": total, "stages": dict(clock.spent)}
    assert best is not None
    shutil.rmtree(out, ignore_errors=True)
    prof = cProfile.Profile()
    prof.enable()
    transpiler.convert(spec["input"], out, spec["target"])
    prof.disable()
    stats = pstats.Stats(prof).stats  # type: ignore[attr-defined]
    whole = sum(v[2] for v in stats.values())
    rows = sorted(stats.items(), key=lambda kv: -kv[1][2])[:TOP]
    best["profile"] = [{"function": f"{_short(fn)}:{line}({name})", "calls": v[1], "self_share": v[2] / whole}
                       for (fn, line, name), v in rows]
    return best


def _short(filename: str) -> str:
    """A profiled function's file as the table shows it: below the repository (transpiler/engine/exporter.py,
    templates/pbrt-v4.pbrt.j2), a package's own name and below (jinja2/runtime.py), or `builtin`."""
    p = Path(filename)
    if filename.startswith("~") or not p.is_absolute():
        return "builtin"
    if p.is_relative_to(ROOT):
        return p.relative_to(ROOT).as_posix()
    parts = p.parts
    at = max((i for i, part in enumerate(parts) if part in ("site-packages", "lib")), default=len(parts) - 2)
    return "/".join(parts[at + 1:])


def _cpu_of(argv: list[str], calls: int, env: dict) -> float:
    """Median CPU time (user + system) of `calls` fresh processes running argv."""
    spent = []
    for _ in range(calls):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        spent.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return statistics.median(spent)


def fixed_cost(workdir: Path, calls: int) -> list[tuple[str, float]]:
    """The CLI's fixed cost, part by part: each row a command and its median CPU time, alternated call by call."""
    tiny = speed.fixed_cost_measurements(workdir)[0].argv
    out = workdir / "tiny-out"
    argv = [a.replace("{rundir}/out", str(out)) for a in tiny]
    py = sys.executable
    env = {**os.environ, "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS", "1")}
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    rows = [("python -c pass", [py, "-c", "pass"]), ("import numpy", [py, "-c", "import numpy"]),
            ("import numpy, jinja2", [py, "-c", "import numpy, jinja2"]),
            ("import transpiler.cli", [py, "-c", "import transpiler.cli"]),
            ("transpiler convert tiny.pbrt --to pbrt-v4", argv)]
    spent: dict[str, list[float]] = {name: [] for name, _ in rows}
    for _ in range(calls):
        for name, cmd in rows:
            if cmd is argv:
                subprocess.run(["rm", "-rf", str(out)], check=False)
            spent[name].append(_cpu_of(cmd, 1, env))
    return [(name, statistics.median(spent[name])) for name, _ in rows]


def _markdown(results: list[dict], fixed: list[tuple[str, float]], args: argparse.Namespace, took: float) -> str:
    lines = ["# Where the time goes: CPU per element of each stage (issue 15)", "",
             f"`python benchmarks/stages.py {' '.join(args.argv)}` on "
             f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {took / 60:.0f} min; {os.cpu_count()} cores, "
             f"python {sys.version.split()[0]}. The inputs are benchmarks/speed.py's. Each conversion is the fastest "
             f"of {args.repeat} in one warm process, so start-up and first-call costs are not in it; each stage's time "
             "is its own (a stage inside another is not counted twice). µs per element: the stage's CPU time "
             "over the input's shapes (mesh inputs: per MB).", "",
             "| input | to | per | total | " + " | ".join(STAGES) + " |",
             "|---|---|---|---:|" + "---:|" * len(STAGES)]
    for r in results:
        per = r["per"]
        cells = [f"{r['stages'][s] / r['count'] * 1e6:,.0f}" for s in STAGES]
        lines.append(f"| {r['input']} | {r['target']} | {per} | {r['total'] / r['count'] * 1e6:,.0f} | "
                     + " | ".join(cells) + " |")
    lines += ["", "Shares of each stage in the whole conversion:", "",
              "| input | to | " + " | ".join(STAGES) + " |", "|---|---|" + "---:|" * len(STAGES)]
    for r in results:
        lines.append(f"| {r['input']} | {r['target']} | "
                     + " | ".join(f"{r['stages'][s] / r['total']:.0%}" for s in STAGES) + " |")
    lines += ["", "## The functions with the most time of their own", "",
              "cProfile of one more conversion of each; `self` is the function's share of the profile's total "
              "(its calls to others excluded)."]
    for r in results:
        lines += ["", f"### {r['input']} -> {r['target']}", "", "| function | calls | self |", "|---|---:|---:|"]
        lines += [f"| `{p['function']}` | {p['calls']:,} | {p['self_share']:.1%} |" for p in r["profile"]]
    lines += ["", "## The fixed cost of a CLI call", "",
              f"Median CPU time (user + system) of {args.calls} fresh processes each, alternated; OpenBLAS on one "
              "thread, as the `transpiler` command sets it (transpiler/console.py).", "",
              "| command | CPU s | over the one before |", "|---|---:|---:|"]
    prev = None
    for name, s in fixed:
        lines.append(f"| `{name}` | {s:.3f} | {'' if prev is None else f'{s - prev:+.3f}'} |")
        prev = s
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--sizes", nargs="*", metavar="KIND=A,B", help="small=SHAPES,.. mesh=MB,.. mitsuba=MB,..")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--calls", type=int, default=9, help="processes per row of the fixed cost")
    ap.add_argument("--workdir", type=Path, help="where inputs are generated (default: a temp dir)")
    ap.add_argument("--out", type=Path, default=HERE / "stages.md")
    args = ap.parse_args(argv)
    if args.child:
        print(json.dumps(child(json.loads(args.child))))
        return 0
    args.argv = list(argv if argv is not None else sys.argv[1:])
    # --sizes names the kinds to run (the others are left out); without it, DEFAULT_SIZES
    sizes = speed._parse_sizes(args.sizes, dict.fromkeys(DEFAULT_SIZES, [])) if args.sizes else DEFAULT_SIZES
    start = time.time()
    with tempfile.TemporaryDirectory(prefix="stages-") as tmp:
        workdir = args.workdir or Path(tmp)
        results = []
        for kind, values in sizes.items():
            for size in values:
                g = speed.generate(kind, size, workdir)
                for target in speed.CONVERT_TO[kind]:
                    print(f"{g.name} -> {target}", file=sys.stderr, flush=True)
                    spec = {"input": g.path, "target": target, "repeat": args.repeat,
                            "workdir": str(workdir / f"run-{g.name}-{target}")}
                    env = {**os.environ, "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS", "1")}
                    done = subprocess.run([sys.executable, __file__, "--child", json.dumps(spec)], env=env,
                                          capture_output=True, text=True, check=False)
                    if done.returncode != 0:
                        print(done.stderr, file=sys.stderr)
                        return 1
                    r = json.loads(done.stdout.splitlines()[-1])
                    mesh = kind == "mesh"
                    r.update(input=g.name, target=target, per="MB" if mesh else "shape",
                             count=g.mb if mesh else g.shapes)
                    results.append(r)
        print("fixed cost", file=sys.stderr, flush=True)
        fixed = fixed_cost(workdir, args.calls)
    args.out.write_text(_markdown(results, fixed, args, time.time() - start), encoding="utf-8")
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
