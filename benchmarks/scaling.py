"""Scaling benchmark (issue 14 item 9): is every stage linear in the number of elements?

    python benchmarks/scaling.py [--sizes 1000,10000,100000] [--formats ...] [--kinds ...] [--out benchmarks/scaling.md]

For each format and each kind of element (shapes, materials, textures, lights, nested materials, texture chains)
a scene of N elements is generated in that format, read and imported (`transpiler.load`), then exported and
written back in the same format (`transpiler.save`). The time per element of each stage at every N is
tabulated, with the growth of the whole conversion's time per element from the smallest N to the largest: a
linear stage keeps it near 1 (the target is at most 1.5). Nested materials and texture chains are chains of
25 (below transpiler.limits.MAX_NESTING), as many chains as N needs; Mitsuba's nested materials are anonymous,
nested inline in their shapes (where the exporter once searched every material for each one).
Each conversion runs in a fresh process, so one size's memory and caches do not count against the next; times are
that process's CPU time (time.process_time), so that other jobs on the machine do not count; the best of --repeat
runs is kept. This is a measurement, not a test: it asserts nothing about speed.
"""
from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

FORMATS = ("pbrt-v3", "pbrt-v4", "mitsuba-0.6", "mitsuba-3", "luxrender", "luxcore")
KINDS = ("shapes", "materials", "textures", "lights", "nested", "chains")
CHAIN = 25
EXT = {"pbrt-v3": ".pbrt", "pbrt-v4": ".pbrt", "mitsuba-0.6": ".xml", "mitsuba-3": ".xml", "luxrender": ".lxs",
       "luxcore": ".scn"}


# -- scene generators: (format, kind, n) -> text ------------------------------------------------------------------
def _pbrt(fmt: str, kind: str, n: int) -> str:
    v4, lux = fmt == "pbrt-v4", fmt == "luxrender"
    head = ['Film "rgb"' if v4 else 'Film "fleximage"' if lux else 'Film "image"',
            "LookAt 0 0 5  0 0 0  0 1 0", 'Camera "perspective"', "WorldBegin"]
    diffuse = '"diffuse"' if v4 else '"matte"'
    color = "color" if lux else "rgb"
    spectrum = "color" if lux else "spectrum"
    body = []
    tri = 'Shape "trianglemesh" "integer indices" [ 0 1 2 ] "point{} P" [ 0 0 0  1 0 0  0 1 0 ]'.format("3" if v4 else "")
    if kind == "shapes":
        body = [f"Translate 0 0 {1e-3:g}\n" + tri for _ in range(n)]
    elif kind == "materials":
        body = [f'MakeNamedMaterial "m{i}" "string type" {diffuse} "{color} {"reflectance" if v4 else "Kd"}" '
                f"[ {i % 7 / 7:g} 0.5 0.5 ]" for i in range(n)] + [tri]
    elif kind == "textures":
        body = [f'Texture "t{i}" "{spectrum}" "constant" "{color} value" [ {i % 7 / 7:g} 0.5 0.5 ]' for i in range(n)]
        body.append(tri)
    elif kind == "lights":
        body = [f'LightSource "point" "point{"3" if v4 else ""} from" [ {i % 100} 1 {i // 100} ] "{color} '
                f'{"I" if not lux else "L"}" [ 1 1 1 ]' for i in range(n)] + [tri]
    elif kind == "nested":
        for c in range(max(1, n // CHAIN)):
            body.append(f'MakeNamedMaterial "c{c}m0" "string type" {diffuse}')
            for k in range(1, CHAIN):
                if v4:
                    body.append(f'MakeNamedMaterial "c{c}m{k}" "string type" "mix" "string materials" '
                                f'[ "c{c}m{k - 1}" "c{c}m0" ] "float amount" [ 0.5 ]')
                else:
                    body.append(f'MakeNamedMaterial "c{c}m{k}" "string type" "mix" "string namedmaterial1" '
                                f'"c{c}m{k - 1}" "string namedmaterial2" "c{c}m0"')
            body += [f'NamedMaterial "c{c}m{CHAIN - 1}"', tri]
    elif kind == "chains":
        for c in range(max(1, n // CHAIN)):
            body.append(f'Texture "c{c}t0" "{spectrum}" "constant" "{color} value" [ 0.5 0.5 0.5 ]')
            for k in range(1, CHAIN):
                if v4:
                    body.append(f'Texture "c{c}t{k}" "spectrum" "scale" "texture tex" "c{c}t{k - 1}" "float scale" [ 0.9 ]')
                else:
                    body.append(f'Texture "c{c}t{k}" "{spectrum}" "scale" "texture tex1" "c{c}t{k - 1}" '
                                f'"{color} tex2" [ 0.9 0.9 0.9 ]')
            body += [f'Material {diffuse} "texture {"reflectance" if v4 else "Kd"}" "c{c}t{CHAIN - 1}"', tri]
    tail = [] if v4 else ["WorldEnd"]
    return "\n".join(head + body + tail) + "\n"


def _mitsuba(fmt: str, kind: str, n: int) -> str:
    v3 = fmt == "mitsuba-3"
    version = "3.0.0" if v3 else "0.6.0"
    to_world = "to_world" if v3 else "toWorld"
    rect = (f'<shape type="rectangle"><transform name="{to_world}"><translate x="{{x}}"/></transform>{{inner}}'
            "</shape>")
    body = []
    if kind == "shapes":
        body = [rect.format(x=i % 100, inner="") for i in range(n)]
    elif kind == "materials":
        body = [f'<bsdf type="diffuse" id="m{i}"><rgb name="reflectance" value="{i % 7 / 7:g} 0.5 0.5"/></bsdf>'
                for i in range(n)] + [rect.format(x=0, inner="")]
    elif kind == "textures":
        body = [f'<texture type="checkerboard" id="t{i}"><rgb name="color0" value="{i % 7 / 7:g} 0.5 0.5"/></texture>'
                for i in range(n)] + [rect.format(x=0, inner="")]
    elif kind == "lights":
        body = [f'<emitter type="point"><point name="position" x="{i % 100}" y="1" z="{i // 100}"/></emitter>'
                for i in range(n)] + [rect.format(x=0, inner="")]
    elif kind == "nested":
        # anonymous: each shape holds its chain inline, a blend of a blend of ... of two diffuse bsdfs
        for c in range(max(1, n // CHAIN)):
            inner = '<bsdf type="diffuse"/>'
            for _ in range(CHAIN - 1):
                inner = f'<bsdf type="blendbsdf"><float name="weight" value="0.5"/>{inner}<bsdf type="diffuse"/></bsdf>'
            body.append(rect.format(x=c % 100, inner=inner))
    elif kind == "chains":
        for c in range(max(1, n // CHAIN)):
            inner = '<texture type="checkerboard"/>'
            for _ in range(CHAIN - 1):
                if v3:  # Mitsuba 3 has no scale texture: a checkerboard whose colour0 is the previous one
                    inner = '<texture type="checkerboard">' + inner.replace("<texture ", '<texture name="color0" ', 1) \
                        + "</texture>"
                else:
                    inner = '<texture type="scale"><float name="scale" value="0.9"/>' + inner + "</texture>"
            inner = inner.replace("<texture ", '<texture name="reflectance" ', 1)
            body.append(rect.format(x=c % 100, inner=f'<bsdf type="diffuse">{inner}</bsdf>'))
    return (f'<scene version="{version}">\n<sensor type="perspective"><film type="hdrfilm"/></sensor>\n'
            + "\n".join(body) + "\n</scene>\n")


def _luxcore(fmt: str, kind: str, n: int) -> str:
    head = ["scene.camera.lookat.orig = 0 0 5", "scene.camera.lookat.target = 0 0 0"]
    tri = ["scene.shapes.s.type = inlinedmesh", "scene.shapes.s.vertices = 0 0 0  1 0 0  0 1 0",
           "scene.shapes.s.faces = 0 1 2"]
    obj = ["scene.materials.base.type = matte", "scene.objects.o.shape = s", "scene.objects.o.material = base"]
    body = []
    if kind == "shapes":
        body = tri + ["scene.materials.base.type = matte"]
        for i in range(n):
            body += [f"scene.objects.o{i}.shape = s", f"scene.objects.o{i}.material = base",
                     f"scene.objects.o{i}.transformation = 1 0 0 0  0 1 0 0  0 0 1 0  {i % 100} 0 0 1"]
    elif kind == "materials":
        for i in range(n):
            body += [f"scene.materials.m{i}.type = matte", f"scene.materials.m{i}.kd = {i % 7 / 7:g} 0.5 0.5"]
        body += tri + obj
    elif kind == "textures":
        for i in range(n):
            body += [f"scene.textures.t{i}.type = checkerboard2d", f"scene.textures.t{i}.texture1 = {i % 7 / 7:g}"]
        body += tri + obj
    elif kind == "lights":
        for i in range(n):
            body += [f"scene.lights.l{i}.type = point", f"scene.lights.l{i}.position = {i % 100} 1 {i // 100}"]
        body += tri + obj
    elif kind == "nested":
        body += tri
        for c in range(max(1, n // CHAIN)):
            body.append(f"scene.materials.c{c}m0.type = matte")
            for k in range(1, CHAIN):
                body += [f"scene.materials.c{c}m{k}.type = mix", f"scene.materials.c{c}m{k}.material1 = c{c}m{k - 1}",
                         f"scene.materials.c{c}m{k}.material2 = c{c}m0", f"scene.materials.c{c}m{k}.amount = 0.5"]
            body += [f"scene.objects.o{c}.shape = s", f"scene.objects.o{c}.material = c{c}m{CHAIN - 1}"]
    elif kind == "chains":
        body += tri
        for c in range(max(1, n // CHAIN)):
            body += [f"scene.textures.c{c}t0.type = checkerboard2d"]
            for k in range(1, CHAIN):
                body += [f"scene.textures.c{c}t{k}.type = scale", f"scene.textures.c{c}t{k}.texture1 = c{c}t{k - 1}",
                         f"scene.textures.c{c}t{k}.texture2 = 0.9"]
            body += [f"scene.materials.c{c}.type = matte", f"scene.materials.c{c}.kd = c{c}t{CHAIN - 1}",
                     f"scene.objects.o{c}.shape = s", f"scene.objects.o{c}.material = c{c}"]
    return "\n".join(head + body) + "\n"


def scene_text(fmt: str, kind: str, n: int) -> str:
    """A scene of about `n` elements of `kind` in format `fmt`."""
    if fmt.startswith("mitsuba"):
        return _mitsuba(fmt, kind, n)
    if fmt == "luxcore":
        return _luxcore(fmt, kind, n)
    return _pbrt(fmt, kind, n)


# -- measuring ------------------------------------------------------------------------------------------------------
def _measure(fmt: str, src: Path, warm: Path, queue) -> None:
    """In a child process: read + import, export + write `src` (after `warm`, a small scene that fills the rule
    tables' and converters' caches); put the stage times on `queue`."""
    import gc

    import transpiler
    from transpiler import api, canonical, formats, passes
    from transpiler.engine.exporter import Exporter
    from transpiler.engine.importer import Importer
    from transpiler.engine.tables import load_table
    from transpiler.report import Report

    with tempfile.TemporaryDirectory() as tmp:
        transpiler.save(transpiler.load(warm, fmt), Path(tmp) / "warm-out", fmt)
        # What the process holds so far (modules, tables, the warm-up's leftovers) is not the scene's: out of the
        # garbage collector's scans, so that they do not count against the small sizes more than the large.
        gc.collect()
        gc.freeze()
        times = {}
        t = time.process_time()
        native = formats.get(fmt).read(src)
        times["read"] = time.process_time() - t
        t = time.process_time()
        report = Report(source=str(src), source_format=fmt)
        tree = passes.run(Importer(load_table(fmt), native, report, {}).run(), None, report)
        canonical.validate(tree, "after import")
        times["import"] = time.process_time() - t
        t = time.process_time()
        canonical.validate(tree, "before export")
        options, _ = api.export_options()
        out_native = Exporter(load_table(fmt), passes.run(tree, fmt, report, options), report, options).run()
        times["export"] = time.process_time() - t
        t = time.process_time()
        formats.get(fmt).write(out_native, src.name, "scene")
        times["write"] = time.process_time() - t
    queue.put(times)


def measure(fmt: str, kind: str, n: int, repeat: int = 1) -> dict[str, float]:
    """The best stage times of `repeat` runs, each in a fresh process (the scene is written before, so that the
    child holds none of the generator's text)."""
    best: dict[str, float] = {}
    ctx = mp.get_context("spawn")
    with tempfile.TemporaryDirectory() as tmp:
        src, warm = Path(tmp) / ("scene" + EXT[fmt]), Path(tmp) / ("warm" + EXT[fmt])
        src.write_text(scene_text(fmt, kind, n))
        warm.write_text(scene_text(fmt, kind, 50))
        for _ in range(repeat):
            q = ctx.Queue()
            p = ctx.Process(target=_measure, args=(fmt, src, warm, q))
            p.start()
            times = q.get()
            p.join()
            for k, v in times.items():
                best[k] = min(best.get(k, v), v)
    return best


STAGES = ("read", "import", "export", "write")


def table(results: dict, sizes: list[int]) -> str:
    """The markdown table: per format and kind, microseconds per element of the whole conversion at each size, the
    growth from the smallest to the largest size, and the stage that grew most."""
    lines = [f"| format | elements | " + " | ".join(f"{n:,} (µs/element)" for n in sizes)
             + f" | growth {sizes[0]:,} -> {sizes[-1]:,} | largest stage growth |",
             "|---|---|" + "---|" * len(sizes) + "---|---|"]
    for (fmt, kind), per_size in results.items():
        total = {n: sum(per_size[n].values()) / n * 1e6 for n in sizes if n in per_size}
        if len(total) < 2:
            continue
        lo, hi = sizes[0], max(total)
        growth = total[hi] / total[lo]
        stage = max(STAGES, key=lambda s: (per_size[hi][s] / hi) / max(per_size[lo][s] / lo, 1e-12))
        sg = (per_size[hi][stage] / hi) / max(per_size[lo][stage] / lo, 1e-12)
        cells = " | ".join(f"{total[n]:.0f}" if n in total else "-" for n in sizes)
        flag = "" if growth <= 1.5 else " **over 1.5**"
        lines.append(f"| {fmt} | {kind} | {cells} | {growth:.2f}{flag} | {stage} {sg:.2f} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="1000,10000,100000")
    ap.add_argument("--formats", default=",".join(FORMATS))
    ap.add_argument("--kinds", default=",".join(KINDS))
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "scaling.md")
    ap.add_argument("--json", type=Path, help="also write every stage time as JSON")
    args = ap.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",")]
    results: dict = {}
    t0 = time.time()
    for fmt in args.formats.split(","):
        for kind in args.kinds.split(","):
            results[(fmt, kind)] = {}
            for n in sizes:
                results[(fmt, kind)][n] = measure(fmt, kind, n, args.repeat)
                st = results[(fmt, kind)][n]
                print(f"{fmt:12s} {kind:10s} {n:>7d}: " + "  ".join(f"{s} {st[s]:.2f}s" for s in STAGES)
                      + f"  ({sum(st.values()) / n * 1e6:.0f} µs/element)", flush=True)
    text = table(results, sizes)
    args.out.write_text(
        "# Scaling: time per element from " + f"{sizes[0]:,} to {sizes[-1]:,} elements\n\n"
        "`python benchmarks/scaling.py` (CPU time on this machine: 2 cores, shared). Each row reads and imports a generated scene "
        "of that many elements in that format and exports and writes it back in the same format; the cells are the "
        "whole conversion's microseconds per element, the growth is the ratio of the largest size's to the "
        "smallest's (1 is linear; the target is at most 1.5), and the last column names the stage whose time per "
        f"element grew most. Chains are {CHAIN} long. Total {time.time() - t0:.0f} s.\n\n" + text + "\n",
        encoding="utf-8")
    if args.json:
        args.json.write_text(json.dumps({f"{f}/{k}": v for (f, k), v in results.items()}, indent=1))
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
