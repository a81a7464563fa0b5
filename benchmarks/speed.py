"""Speed benchmark (issue 15): read, load and convert times of generated scenes against peers in the same run.

    python benchmarks/speed.py [--quick] [--sizes mesh=1,10,100 small=10000,100000 mitsuba=1,10,100]
                               [--max-mb MB] [--convert-max mitsuba=3] [--repeat 3] [--workdir DIR]
                               [--minipbrt EXE | --minipbrt-src DIR] [--out benchmarks/speed.md] [--json FILE]

Inputs, generated deterministically (seed 1234, floats written with %.7g) into a temporary folder or --workdir,
never into the repository:

* `mesh_<N>MB.pbrt`: pbrt-v3, a header (camera, sampler, film, integrator, 24 named materials of six types,
  infinite, distant and point lights, 3 area-light spheres) and inline `trianglemesh` shapes (P, N, uv,
  indices), perturbed grids of 10-40 x 10-40 vertices, until the file has N MB (1 MB = 10^6 bytes).
* `small_<N>.pbrt`: the same header and N small shapes (sphere, disk, cylinder, one-triangle mesh), each
  `AttributeBegin / Translate / Rotate / Material or NamedMaterial / Shape / AttributeEnd`.
* `mitsuba_<N>MB.xml`: Mitsuba 0.6, 32 bsdfs, emitters, then shapes (obj, ply, serialized, sphere, cube,
  rectangle) each with a `toWorld` (a matrix, or scale, rotate and translate) and a `<ref>` or an inline
  twosided diffuse bsdf, until the file has N MB; the meshes they name are small files beside it.

Stages, each in a fresh process (`--child`): `read` (the format's reader alone, `transpiler.formats`), `load`
(`transpiler.load`: read, import, validate) and `convert -> T` (`transpiler.convert`, output written). Peers in
the same run: `pbrt --upgrade` and `pbrt --upgrade --toply` (pbrt-v4 on PATH), minipbrt's loader (a driver,
benchmarks/minipbrt_driver.cpp, built from --minipbrt-src; skipped with a note otherwise), Mitsuba 3's
`mitsuba.parser.parse_file` (`mi.load_file` where the installed mitsuba has no parser module) and lxml parse
plus a walk over every element. Runs are interleaved (repetition 1 of everything, then repetition 2, ...) and
the median of --repeat is kept; a run longer than --long seconds is not repeated, and a series stops growing
once one of its runs took longer than --give-up seconds (both noted in the table).

Every run records its process's CPU time (user + system) and peak RSS (`os.wait4`), the wall time, and the
timed region's CPU and wall time (what the stage itself took, without interpreter start-up and imports; for
minipbrt its own timing of `load()`; for pbrt the whole process). Writes --out (markdown: the goals of issue
15 as ratios to peers measured in the same run, then every measurement, the machine and the command) and a
plot beside it (`speed.png`, time against input size, log-log). A measurement, not a test: nothing is asserted.
"""
from __future__ import annotations

import argparse
import compileall
import datetime as _dt
import json
import os
import platform
import shutil
import statistics
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent
SEED = 1234
#: Part of every generated file's cache key: bump it when a generator changes what it writes.
GENERATOR_VERSION = 1
RESULT_ENV = "SPEED_BENCH_RESULT"
MB = 1_000_000

FULL_SIZES: dict[str, list[float]] = {"mesh": [1, 10, 100, 500], "small": [10_000, 100_000, 300_000],
                                      "mitsuba": [1, 10, 100]}
QUICK_SIZES: dict[str, list[float]] = {"mesh": [0.5, 2], "small": [500, 2_000], "mitsuba": [0.1, 0.4]}
#: Conversions timed for each kind of input (target formats).
CONVERT_TO: dict[str, tuple[str, ...]] = {"mesh": ("pbrt-v4", "mitsuba-3"), "small": ("pbrt-v4", "mitsuba-3"),
                                          "mitsuba": ("pbrt-v3", "mitsuba-3")}
#: The format each kind of input is in.
SOURCE_FORMAT = {"mesh": "pbrt-v3", "small": "pbrt-v3", "mitsuba": "mitsuba-0.6"}
#: Bytes a small shape takes in `small_<N>.pbrt`, about (for --max-mb).
SMALL_SHAPE_BYTES = 205


# -- generators -----------------------------------------------------------------------------------------------------
def _f(values: Any) -> str:
    """Numbers as pbrt and Mitsuba text: %.7g, space-separated (bulk %-formatting, the fastest pure-Python way)."""
    flat = np.asarray(values, dtype=np.float64).ravel().tolist()
    return ("%.7g " * len(flat) % tuple(flat)).rstrip()


def _i(values: Any) -> str:
    flat = np.asarray(values, dtype=np.int64).ravel().tolist()
    return ("%d " * len(flat) % tuple(flat)).rstrip()


MATERIAL_TYPES = ("matte", "plastic", "metal", "glass", "uber", "substrate")


def _pbrt_material(kind: str, rng: np.random.Generator) -> str:
    """The parameters of one pbrt-v3 material of `kind`."""
    kd = f'"rgb Kd" [ {_f(rng.random(3))} ]'
    if kind == "matte":
        return f'"string type" [ "matte" ] {kd}'
    if kind == "plastic":
        return f'"string type" [ "plastic" ] {kd} "rgb Ks" [ 0.2 0.2 0.2 ] "float roughness" [ {rng.random():.7g} ]'
    if kind == "metal":
        return (f'"string type" [ "metal" ] "rgb eta" [ 0.2 0.9 1.1 ] "rgb k" [ 3.9 2.4 2.2 ] '
                f'"float roughness" [ {rng.random() * 0.3:.7g} ]')
    if kind == "glass":
        return '"string type" [ "glass" ] "float index" [ 1.5 ]'
    if kind == "uber":
        return f'"string type" [ "uber" ] {kd} "rgb Ks" [ 0.1 0.1 0.1 ] "float roughness" [ 0.1 ]'
    return f'"string type" [ "substrate" ] {kd} "rgb Ks" [ 0.04 0.04 0.04 ] "float uroughness" [ 0.1 ] ' \
           '"float vroughness" [ 0.1 ]'


def pbrt_header(rng: np.random.Generator) -> str:
    """Camera, sampler, film, integrator, 24 named materials, infinite, distant and point lights and three
    area-light spheres: what every generated pbrt-v3 file starts with."""
    lines = ["LookAt 0 5 -30  0 0 0  0 1 0", 'Camera "perspective" "float fov" [ 45 ]',
             'Sampler "halton" "integer pixelsamples" [ 16 ]',
             'Film "image" "integer xresolution" [ 64 ] "integer yresolution" [ 48 ] "string filename" [ "out.exr" ]',
             'Integrator "path" "integer maxdepth" [ 5 ]', "WorldBegin",
             'LightSource "infinite" "rgb L" [ 0.1 0.1 0.1 ]',
             'LightSource "distant" "point from" [ 0 10 0 ] "point to" [ 0 0 0 ] "rgb L" [ 1 1 1 ]',
             'LightSource "point" "point from" [ 0 5 0 ] "rgb I" [ 10 10 10 ]']
    for k in range(3):
        lines += ["AttributeBegin", 'AreaLightSource "diffuse" "rgb L" [ 4 4 4 ]', f"Translate {k * 4 - 4} 8 0",
                  'Shape "sphere" "float radius" [ 0.5 ]', "AttributeEnd"]
    for k in range(24):
        lines.append(f'MakeNamedMaterial "m{k}" {_pbrt_material(MATERIAL_TYPES[k % 6], rng)}')
    return "\n".join(lines) + "\n"


@dataclass
class Generated:
    """A generated input and what it holds (for the table and the memory goal)."""

    name: str
    kind: str
    path: str
    bytes: int
    shapes: int = 0
    vertices: int = 0
    triangles: int = 0
    #: float32 P + N + uv and int32 indices of every inline mesh: what a reader must at least hold
    payload_bytes: int = 0

    @property
    def mb(self) -> float:
        return self.bytes / MB


def _grid(rng: np.random.Generator, nx: int, ny: int) -> tuple[np.ndarray, ...]:
    """A perturbed nx x ny grid: positions, unit normals, uvs, triangle indices."""
    u, v = np.meshgrid(np.linspace(0, 1, nx), np.linspace(0, 1, ny))
    size = 1 + 4 * rng.random(2)
    p = np.stack([u * size[0], v * size[1], 0.05 * rng.standard_normal(u.shape)], axis=-1).reshape(-1, 3)
    n = np.concatenate([0.1 * rng.standard_normal((nx * ny, 2)), np.ones((nx * ny, 1))], axis=1)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    uv = np.stack([u, v], axis=-1).reshape(-1, 2)
    i = np.arange(nx * ny).reshape(ny, nx)
    a, b, c, d = i[:-1, :-1].ravel(), i[:-1, 1:].ravel(), i[1:, :-1].ravel(), i[1:, 1:].ravel()
    tri = np.stack([np.stack([a, b, d], 1), np.stack([a, d, c], 1)], 1).reshape(-1, 3)
    return p, n, uv, tri


def gen_mesh_pbrt(path: Path, mb: float) -> Generated:
    """pbrt-v3 with inline triangle meshes until the file has `mb` MB."""
    rng = np.random.default_rng(SEED)
    target = int(mb * MB)
    g = Generated(path.name, "mesh", str(path), 0)
    with open(path, "w", encoding="ascii", newline="\n") as f:
        written = f.write(pbrt_header(rng))
        while written < target:
            nx, ny = (int(x) for x in rng.integers(10, 41, 2))
            p, n, uv, tri = _grid(rng, nx, ny)
            offset = rng.uniform(-50, 50, 3)
            written += f.write(
                f"AttributeBegin\nTranslate {_f(offset)}\nNamedMaterial \"m{g.shapes % 24}\"\n"
                f'Shape "trianglemesh" "integer indices" [ {_i(tri)} ] "point P" [ {_f(p)} ]\n'
                f'  "normal N" [ {_f(n)} ] "float uv" [ {_f(uv)} ]\nAttributeEnd\n')
            g.shapes += 1
            g.vertices += len(p)
            g.triangles += len(tri)
        written += f.write("WorldEnd\n")
    g.bytes = written
    g.payload_bytes = g.vertices * (3 + 3 + 2) * 4 + g.triangles * 3 * 4
    return g


def _axis(rng: np.random.Generator) -> np.ndarray:
    a = rng.standard_normal(3)
    return a / np.linalg.norm(a)


def gen_small_pbrt(path: Path, count: int) -> Generated:
    """pbrt-v3 with `count` small shapes, each in its own attribute block with a Translate, a Rotate and a
    material (an inline matte or a named one)."""
    rng = np.random.default_rng(SEED)
    g = Generated(path.name, "small", str(path), 0)
    with open(path, "w", encoding="ascii", newline="\n") as f:
        written = f.write(pbrt_header(rng))
        for k in range(int(count)):
            t, ax, ang = rng.uniform(-50, 50, 3), _axis(rng), rng.uniform(0, 360)
            mat = (f'NamedMaterial "m{k % 24}"' if k % 2 else
                   f'Material "matte" "rgb Kd" [ {_f(rng.random(3))} ]')
            r = 0.05 + 0.5 * rng.random()
            kind = k % 4
            if kind == 0:
                shape = f'Shape "sphere" "float radius" [ {r:.7g} ]'
            elif kind == 1:
                shape = f'Shape "disk" "float radius" [ {r:.7g} ]'
            elif kind == 2:
                shape = f'Shape "cylinder" "float radius" [ {r:.7g} ] "float zmin" [ 0 ] "float zmax" [ {2 * r:.7g} ]'
            else:
                shape = f'Shape "trianglemesh" "integer indices" [ 0 1 2 ] "point P" [ {_f(rng.random(9))} ]'
                g.vertices += 3
                g.triangles += 1
            written += f.write(f"AttributeBegin\nTranslate {_f(t)}\nRotate {ang:.7g} {_f(ax)}\n{mat}\n{shape}\n"
                               "AttributeEnd\n")
        written += f.write("WorldEnd\n")
    g.shapes = int(count)
    g.bytes = written
    g.payload_bytes = g.vertices * 3 * 4 + g.triangles * 3 * 4
    return g


MESH_FILES = 4  # of each of obj, ply, serialized


def _write_obj(path: Path, p: np.ndarray, uv: np.ndarray, tri: np.ndarray) -> None:
    lines = [f"v {_f(x)}" for x in p] + [f"vt {_f(x)}" for x in uv]
    lines += ["f " + " ".join(f"{i + 1}/{i + 1}" for i in t) for t in tri.tolist()]
    path.write_text("\n".join(lines) + "\n", encoding="ascii")


def _write_ply(path: Path, p: np.ndarray, n: np.ndarray, uv: np.ndarray, tri: np.ndarray) -> None:
    """Binary little-endian PLY with positions, normals, uvs and triangles."""
    head = ("ply\nformat binary_little_endian 1.0\n"
            f"element vertex {len(p)}\nproperty float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\nproperty float u\nproperty float v\n"
            f"element face {len(tri)}\nproperty list uchar int vertex_indices\nend_header\n")
    verts = np.concatenate([p, n, uv], axis=1).astype("<f4")
    faces = np.zeros(len(tri), dtype=[("n", "u1"), ("i", "<i4", 3)])
    faces["n"], faces["i"] = 3, tri
    with open(path, "wb") as f:
        f.write(head.encode("ascii"))
        f.write(verts.tobytes())
        f.write(faces.tobytes())


def _write_serialized(path: Path, p: np.ndarray, n: np.ndarray, uv: np.ndarray, tri: np.ndarray) -> None:
    """One version-4 Mitsuba `.serialized` mesh (single precision, normals and uvs) with its dictionary
    (Mitsuba 0.6 documentation, "The serialized mesh format"; src/librender/trimesh.cpp)."""
    flags = 0x1000 | 0x0001 | 0x0002
    body = (struct.pack("<I", flags) + b"mesh\0" + struct.pack("<QQ", len(p), len(tri))
            + p.astype("<f4").tobytes() + n.astype("<f4").tobytes() + uv.astype("<f4").tobytes()
            + tri.astype("<u4").tobytes())
    with open(path, "wb") as f:
        f.write(struct.pack("<HH", 0x041C, 4))
        f.write(zlib.compress(body, 1))
        f.write(struct.pack("<QI", 0, 1))


def _mitsuba_bsdf(k: int, rng: np.random.Generator) -> str:
    rgb = ", ".join(f"{x:.7g}" for x in rng.random(3))
    kind = k % 4
    if kind == 0:
        return f'<bsdf type="diffuse" id="b{k}"><rgb name="reflectance" value="{rgb}"/></bsdf>'
    if kind == 1:
        return f'<bsdf type="plastic" id="b{k}"><rgb name="diffuseReflectance" value="{rgb}"/></bsdf>'
    if kind == 2:
        return (f'<bsdf type="roughconductor" id="b{k}"><string name="material" value="Cu"/>'
                f'<float name="alpha" value="{0.05 + 0.3 * rng.random():.7g}"/></bsdf>')
    return f'<bsdf type="dielectric" id="b{k}"><float name="intIOR" value="1.5"/></bsdf>'


def gen_mitsuba(path: Path, mb: float) -> Generated:
    """Mitsuba 0.6 XML with 32 bsdfs, emitters and shapes until the file has `mb` MB; the obj, ply and
    serialized meshes it names are written into `meshes/` beside it."""
    rng = np.random.default_rng(SEED)
    meshes = path.parent / "meshes"
    meshes.mkdir(parents=True, exist_ok=True)
    for k in range(MESH_FILES):
        p, n, uv, tri = _grid(rng, 6 + k, 6 + k)
        _write_obj(meshes / f"m{k}.obj", p, uv, tri)
        _write_ply(meshes / f"m{k}.ply", p, n, uv, tri)
        _write_serialized(meshes / f"m{k}.serialized", p, n, uv, tri)
    target = int(mb * MB)
    g = Generated(path.name, "mitsuba", str(path), 0)
    head = ['<?xml version="1.0" encoding="utf-8"?>', '<scene version="0.6.0">',
            '<integrator type="path"><integer name="maxDepth" value="5"/></integrator>',
            '<sensor type="perspective"><float name="fov" value="45"/><transform name="toWorld">'
            '<lookat origin="0, 5, -30" target="0, 0, 0" up="0, 1, 0"/></transform>'
            '<sampler type="independent"><integer name="sampleCount" value="16"/></sampler>'
            '<film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/></film>'
            "</sensor>",
            '<emitter type="constant"><spectrum name="radiance" value="0.1"/></emitter>',
            '<emitter type="point"><point name="position" x="0" y="5" z="0"/>'
            '<spectrum name="intensity" value="10"/></emitter>',
            '<emitter type="directional"><vector name="direction" x="0" y="-1" z="0"/>'
            '<spectrum name="irradiance" value="1"/></emitter>']
    head += [_mitsuba_bsdf(k, rng) for k in range(32)]
    for k in range(3):
        head.append(f'<shape type="sphere"><point name="center" x="{k * 4 - 4}" y="8" z="0"/>'
                    '<float name="radius" value="0.5"/><emitter type="area"><spectrum name="radiance" value="4"/>'
                    "</emitter></shape>")
    kinds = ("obj", "ply", "serialized", "sphere", "cube", "rectangle")
    with open(path, "w", encoding="ascii", newline="\n") as f:
        written = f.write("\n".join(head) + "\n")
        while written < target:
            k = g.shapes
            kind = kinds[k % 6]
            inner = ""
            if kind in ("obj", "ply", "serialized"):
                inner = f'<string name="filename" value="meshes/m{k % MESH_FILES}.{kind}"/>'
                if kind == "serialized":
                    inner += '<integer name="shapeIndex" value="0"/>'
            if k % 3 == 0:
                ang = rng.uniform(0, 2 * np.pi)
                c, s = np.cos(ang), np.sin(ang)
                t = rng.uniform(-50, 50, 3)
                m = [c, 0, s, t[0], 0, 1, 0, t[1], -s, 0, c, t[2], 0, 0, 0, 1]
                xf = f'<matrix value="{_f(m)}"/>'
            else:
                t, ax = rng.uniform(-50, 50, 3), _axis(rng)
                xf = (f'<scale value="{0.2 + rng.random():.7g}"/><rotate x="{ax[0]:.7g}" y="{ax[1]:.7g}" '
                      f'z="{ax[2]:.7g}" angle="{rng.uniform(0, 360):.7g}"/>'
                      f'<translate x="{t[0]:.7g}" y="{t[1]:.7g}" z="{t[2]:.7g}"/>')
            if k % 2:
                bsdf = f'<ref id="b{k % 32}"/>'
            else:
                rgb = ", ".join(f"{x:.7g}" for x in rng.random(3))
                bsdf = f'<bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="{rgb}"/></bsdf></bsdf>'
            written += f.write(f'<shape type="{kind}">{inner}<transform name="toWorld">{xf}</transform>{bsdf}</shape>\n')
            g.shapes += 1
        written += f.write("</scene>\n")
    g.bytes = written
    return g


GENERATORS: dict[str, Callable[[Path, float], Generated]] = {"mesh": gen_mesh_pbrt, "small": gen_small_pbrt,
                                                              "mitsuba": gen_mitsuba}


def input_name(kind: str, size: float) -> str:
    """The file name of a generated input: mesh_10MB.pbrt, small_100000.pbrt, mitsuba_10MB.xml."""
    s = f"{size:g}"
    return {"mesh": f"mesh_{s}MB.pbrt", "small": f"small_{int(size)}.pbrt", "mitsuba": f"mitsuba_{s}MB.xml"}[kind]


def generate(kind: str, size: float, workdir: Path) -> Generated:
    """The input of `kind` and `size` in workdir (its own folder), generated unless already there from the same
    generator version."""
    folder = workdir / "inputs" / f"{kind}_{size:g}"
    path = folder / input_name(kind, size)
    stamp = folder / f"generated-v{GENERATOR_VERSION}.json"
    if stamp.exists() and path.exists():
        return Generated(**json.loads(stamp.read_text()))
    folder.mkdir(parents=True, exist_ok=True)
    g = GENERATORS[kind](path, size)
    stamp.write_text(json.dumps(asdict(g)))
    return g


# -- what runs in a child process -----------------------------------------------------------------------------------
def _lxml_walk(path: str) -> dict:
    """lxml parse plus a walk over every element, each matrix converted with np.fromstring (the floor of a
    reader that builds a tree with lxml)."""
    from lxml import etree

    root = etree.parse(path).getroot()
    shapes = matrices = 0
    for el in root.iter():
        tag = el.tag
        if tag == "shape":
            shapes += 1
        elif tag == "matrix":
            np.fromstring(el.get("value"), sep=" ")
            matrices += 1
        el.attrib.get("name")
    return {"shapes": shapes, "matrices": matrices}


def _report_of(n: int) -> Any:
    """A conversion report of `n` entries as a small-shape conversion makes them (seeded): per element one entry
    for the element and about ten for its parameters, mostly exact, some converted, a few approximated or
    dropped with a reason that holds the element's figures, each at its own file:line:col."""
    from transpiler.report import Report

    rng = np.random.default_rng(SEED)
    report = Report(source="/scenes/big.pbrt", source_format="pbrt-v3", target_format="pbrt-v4")
    params = ("radius", "Kd", "Ks", "roughness", "eta", "k", "zmin", "zmax", "phimax", "indices")
    draws = rng.random(n)
    for i in range(n):
        element, line = f"shape _shape{i // 11} (sphere)", i // 11 + 7
        source = f"/scenes/big.pbrt:{line}:{1 + i % 11 * 9}"
        if i % 11 == 0:
            report.add("import", element, "exact", source=source)
            continue
        param, d = params[i % 11 - 1], draws[i]
        if d < 0.8:
            report.add("import", element, "exact", param=param, source=source)
        elif d < 0.95:
            report.add("export", element, "converted", param=param, converter="common.roughness.to_alpha",
                       source=source)
        elif d < 0.99:
            report.add("export", element, "approximated", param=param, converter="common.ior.fit",
                       reason=f"fitted to {d:.6f} (error {d / 7:.2e})", source=source)
        else:
            report.add("export", element, "dropped", param=param, reason="pbrt-v4 sphere has no counterpart",
                       source=source)
    return report


def _report_run(report: Any, path: str) -> dict:
    """The report's part of a conversion: the JSON streamed to a file, and the summary for stderr."""
    report.write_json(path)
    summary = report.summary()
    return {"entries": len(report.entries), "json_mb": os.path.getsize(path) / MB, "summary_lines": summary.count("\n") + 1}


def _import_stage_modules(source: str, target: str | None, task: str) -> None:
    """Import what the stage would import lazily on its first call (the reader's module; for load and convert the
    engine and every converter module; for convert the writers), so that the region times the stage and the
    imports stay in the process CPU and the CLI fixed cost, as the child's docstring says."""
    import importlib

    from transpiler import formats

    for fid in (source, target) if task == "convert" else (source,):
        for entry in (formats.FORMATS[fid].declaration.get(key) for key in ("read", "write")):
            if isinstance(entry, dict) and "python" in entry:
                importlib.import_module(entry["python"].rpartition(".")[0])
    if task == "read":
        return
    from transpiler import converters

    converters.load_all()
    for module in ("transpiler.api", "transpiler.engine.importer", "transpiler.passes", "transpiler.canonical",
                   "transpiler.schema_check", "transpiler.report", "transpiler.meshes", "transpiler.meshio.ply"):
        importlib.import_module(module)
    if task == "convert":
        for module in ("transpiler.engine.exporter", "transpiler.writers.template", "transpiler.assets",
                       "transpiler.outdir", "transpiler.generated"):
            importlib.import_module(module)


def child(spec: dict) -> None:
    """Run one stage on one input in this (fresh) process; write the timed region's CPU and wall seconds to the
    file named by $SPEED_BENCH_RESULT. Imports happen before the region, the stage's lazy ones included
    (`_import_stage_modules`); reading the cached rule tables and templates stays in it."""
    task = spec["task"]
    path = spec["path"]
    if task in ("read", "load", "convert"):
        import transpiler
        from transpiler import formats, inputs

        _import_stage_modules(spec["format"], spec.get("to"), task)
    elif task == "mi_parse":
        import mitsuba as mi
        parser = getattr(mi, "parser", None)
        if parser is not None:
            config = parser.ParserConfig("scalar_rgb")
        else:
            mi.set_variant("scalar_rgb")
    elif task == "report":
        report = _report_of(int(spec["entries"]))
    w0, c0 = time.perf_counter(), time.process_time()
    info: dict = {}
    if task == "read":
        with inputs.using(inputs.Policy()):
            formats.get(spec["format"]).read(Path(path))
    elif task == "load":
        transpiler.load(path, spec["format"])
    elif task == "convert":
        transpiler.convert(path, spec["out"], spec["to"], from_format=spec["format"])
    elif task == "report":
        info = _report_run(report, path)
    elif task == "lxml":
        info = _lxml_walk(path)
    elif task == "mi_parse":
        if parser is not None:
            state = parser.parse_file(config, path)
            info = {"nodes": len(state.nodes)}
        else:
            mi.load_file(path)
    else:
        raise SystemExit(f"unknown task {task}")
    region = {"region_cpu": time.process_time() - c0, "region_wall": time.perf_counter() - w0, **info}
    Path(os.environ[RESULT_ENV]).write_text(json.dumps(region))


# -- measurements ---------------------------------------------------------------------------------------------------
@dataclass
class Run:
    """One run of a measurement in a fresh process."""

    cpu: float  # the process's user + system seconds
    wall: float
    rss_mb: float  # the process's peak resident set
    region_cpu: float | None = None
    region_wall: float | None = None
    error: str | None = None
    info: dict = field(default_factory=dict)


@dataclass
class Measurement:
    """A stage or peer on one input: its command and its runs."""

    input: str
    kind: str
    what: str  # "read", "load", "convert -> pbrt-v4", "pbrt --upgrade", "minipbrt", ...
    ours: bool
    argv: list[str]
    region_from: str  # "child" (our JSON), "stdout" (the minipbrt driver's JSON), "process" (whole process)
    runs: list[Run] = field(default_factory=list)
    note: str = ""

    def median(self, attr: str) -> float | None:
        values = [getattr(r, attr) for r in self.runs if r.error is None and getattr(r, attr) is not None]
        return statistics.median(values) if values else None

    @property
    def region(self) -> float | None:
        """The timed region's median CPU seconds (the whole process's for a native peer)."""
        return self.median("region_cpu")

    @property
    def failed(self) -> str | None:
        return next((r.error for r in self.runs if r.error), None)


#: Runs a command and writes its CPU seconds, peak RSS and wall seconds as JSON (argv: result file, command...).
#: A small interpreter (-S, no site) in between, because Linux counts the memory of the process that forked a
#: child in the child's peak RSS: forked straight from this script, every child would report this script's size.
LAUNCHER = """
import json, os, sys, time
out, argv = sys.argv[1], sys.argv[2:]
t = time.perf_counter()
pid = os.posix_spawnp(argv[0], argv, os.environ)
_, status, ru = os.wait4(pid, 0)
wall = time.perf_counter() - t
with open(out, "w") as f:
    json.dump({"cpu": ru.ru_utime + ru.ru_stime, "wall": wall, "rss_kb": ru.ru_maxrss}, f)
sys.exit(os.waitstatus_to_exitcode(status))
"""


def run_once(m: Measurement, workdir: Path) -> Run:
    """Run `m` once in a fresh process inside a fresh folder (its outputs are removed after)."""
    rundir = Path(tempfile.mkdtemp(prefix="run-", dir=workdir))
    result, usage = rundir / "result.json", rundir / "usage.json"
    # OpenBLAS on one thread in every child, as the `transpiler` command runs (transpiler/console.py): its thread
    # pool costs about 80 ms of CPU at numpy's import and does nothing for these stages.
    env = dict(os.environ, **{RESULT_ENV: str(result), "PYTHONPATH": str(ROOT),
                              "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS", "1")})
    argv = [a.replace("{rundir}", str(rundir)) for a in m.argv]
    try:
        with open(rundir / "stdout", "wb") as out, open(rundir / "stderr", "wb") as err:
            proc = subprocess.run([sys.executable, "-S", "-c", LAUNCHER, str(usage), *argv], cwd=rundir,
                                  stdout=out, stderr=err, env=env)
        u = json.loads(usage.read_text()) if usage.exists() else {"cpu": 0.0, "wall": 0.0, "rss_kb": 0}
        run = Run(u["cpu"], u["wall"], u["rss_kb"] / 1024)
        if proc.returncode != 0:
            tail = (rundir / "stderr").read_text(errors="replace").strip().splitlines()[-3:]
            run.error = f"exit {proc.returncode}: " + " | ".join(tail)[:300]
        elif m.region_from == "child":
            data = json.loads(result.read_text())
            run.region_cpu, run.region_wall = data.pop("region_cpu"), data.pop("region_wall")
            run.info = data
        elif m.region_from == "stdout":
            data = json.loads((rundir / "stdout").read_text().strip().splitlines()[-1])
            run.region_cpu, run.region_wall = data.pop("cpu_seconds"), data.pop("seconds")
            run.info = data
        else:
            run.region_cpu, run.region_wall = run.cpu, run.wall
        return run
    finally:
        shutil.rmtree(rundir, ignore_errors=True)


def _child_argv(task: str, g: Generated, **extra: str) -> list[str]:
    spec = {"task": task, "path": g.path, "format": SOURCE_FORMAT[g.kind], **extra}
    return [sys.executable, str(Path(__file__).resolve()), "--child", json.dumps(spec)]


def measurements_for(g: Generated, convert: bool, peers: dict[str, Any]) -> list[Measurement]:
    """Our stages and the peers for one input."""
    fmt = SOURCE_FORMAT[g.kind]
    out = [Measurement(g.name, g.kind, "read", True, _child_argv("read", g), "child"),
           Measurement(g.name, g.kind, "load", True, _child_argv("load", g), "child")]
    if convert:
        for to in CONVERT_TO[g.kind]:
            out.append(Measurement(g.name, g.kind, f"convert -> {to}", True,
                                   _child_argv("convert", g, to=to, out="{rundir}/out"), "child"))
    if fmt == "pbrt-v3":
        if peers.get("pbrt"):
            out.append(Measurement(g.name, g.kind, "pbrt --upgrade", False,
                                   ["sh", "-c", f'exec "{peers["pbrt"]}" --upgrade "{g.path}" > upgraded.pbrt'],
                                   "process"))
            if g.kind == "mesh":
                out.append(Measurement(g.name, g.kind, "pbrt --upgrade --toply", False,
                                       ["sh", "-c",
                                        f'exec "{peers["pbrt"]}" --upgrade --toply "{g.path}" > upgraded.pbrt'],
                                       "process"))
        if peers.get("minipbrt"):
            out.append(Measurement(g.name, g.kind, "minipbrt", False, [peers["minipbrt"], g.path], "stdout"))
    else:
        out.append(Measurement(g.name, g.kind, "lxml parse + walk", False, _child_argv("lxml", g), "child"))
        if peers.get("mitsuba"):
            out.append(Measurement(g.name, g.kind, peers["mitsuba"], False, _child_argv("mi_parse", g), "child"))
    return out


def fixed_cost_measurements(workdir: Path) -> list[Measurement]:
    """A CLI call on a one-shape scene and an empty Python process: their difference is the fixed cost."""
    tiny = workdir / "inputs" / "tiny" / "tiny.pbrt"
    tiny.parent.mkdir(parents=True, exist_ok=True)
    tiny.write_text(pbrt_header(np.random.default_rng(SEED)) + 'Shape "sphere"\nWorldEnd\n', encoding="ascii")
    return [Measurement("tiny.pbrt", "fixed", "CLI convert -> pbrt-v4", True,
                        [sys.executable, "-m", "transpiler", "convert", str(tiny), "--to", "pbrt-v4", "-o",
                         "{rundir}/out", "-q"], "process"),
            Measurement("tiny.pbrt", "fixed", "python -c pass", False, [sys.executable, "-c", "pass"], "process")]


#: Entries of the report measurement (--quick: a tenth).
REPORT_ENTRIES = 1_000_000


def report_measurements(workdir: Path, quick: bool) -> list[Measurement]:
    """Writing and summarising a report of a million entries (what a conversion of ~90k small shapes makes)."""
    n = REPORT_ENTRIES // 10 if quick else REPORT_ENTRIES
    spec = {"task": "report", "entries": n, "path": "{rundir}/report.json"}
    return [Measurement(f"{n:,} entries", "report", "report: write_json + summary", True,
                        [sys.executable, str(Path(__file__).resolve()), "--child", json.dumps(spec)], "child")]


def find_peers(args: argparse.Namespace, workdir: Path) -> tuple[dict[str, Any], list[str]]:
    """The peers available here, and a note for each one that is not."""
    peers: dict[str, Any] = {}
    notes = []
    pbrt = shutil.which("pbrt")
    if pbrt:
        peers["pbrt"] = pbrt
    else:
        notes.append("`pbrt` (pbrt-v4) is not on PATH: its `--upgrade` rows are missing.")
    mini = args.minipbrt or os.environ.get("MINIPBRT")
    src = args.minipbrt_src or os.environ.get("MINIPBRT_SRC")
    if not mini and src:
        mini = build_minipbrt(Path(src), workdir)
    if mini:
        peers["minipbrt"] = str(mini)
        notes.append(f"minipbrt: benchmarks/minipbrt_driver.cpp built with g++ -O2 against {src}." if src and
                     not args.minipbrt else f"minipbrt: the driver {mini}.")
    else:
        notes.append("minipbrt is not built (give --minipbrt-src with a checkout of "
                     "https://github.com/vilya/minipbrt): its rows are missing.")
    try:
        import mitsuba as mi

        if getattr(mi, "parser", None) is not None and hasattr(mi.parser, "parse_file"):
            peers["mitsuba"] = "mitsuba.parser.parse_file"
        else:
            peers["mitsuba"] = "mitsuba load_file"
            notes.append(f"mitsuba {mi.__version__} has no `mitsuba.parser`: `mi.load_file` (which also loads "
                         "meshes and builds the scene) stands in for its parser.")
    except ImportError:
        notes.append("mitsuba is not installed: its parser's rows are missing.")
    # An install compiles the package's bytecode; a source tree run with PYTHONDONTWRITEBYTECODE set would have
    # every child compile every module it imports (0.2 s of the CLI's fixed cost here, and part of the regions,
    # which import readers and converters lazily). py_compile writes the .pyc files whatever that variable says.
    compileall.compile_dir(str(ROOT / "transpiler"), quiet=1)
    notes.append("bytecode: transpiler/ was compiled to __pycache__ before the runs, as an install does.")
    # the children import transpiler from ROOT: the extension counts only if it was built there
    built = any(p.suffix in (".so", ".pyd") for p in ROOT.joinpath("transpiler").glob("_numtext*"))
    notes.append("numbers: the compiled parser (transpiler/_numtext.c) was built." if built else
                 "numbers: transpiler/_numtext.c is not built here: numpy's parser was used (transpiler/numtext.py).")
    return peers, notes


def build_minipbrt(src: Path, workdir: Path) -> str | None:
    """Compile the minipbrt driver against the minipbrt sources in `src` (g++ -O2, as its own build); None when
    that fails."""
    exe = workdir / "minipbrt_driver"
    if exe.exists():
        return str(exe)
    cxx = shutil.which("g++") or shutil.which("c++")
    if not cxx or not (src / "minipbrt.cpp").exists():
        return None
    proc = subprocess.run([cxx, "-O2", "-std=c++11", f"-I{src}", str(HERE / "minipbrt_driver.cpp"),
                           str(src / "minipbrt.cpp"), "-o", str(exe)], capture_output=True, text=True)
    if proc.returncode != 0:
        print(f"building minipbrt failed: {proc.stderr[-500:]}", file=sys.stderr)
        return None
    return str(exe)


def schedule(ms: list[Measurement], workdir: Path, repeat: int, long_s: float, give_up_s: float,
             log: Callable[[str], None], after_run: Callable[[], None] = lambda: None) -> None:
    """Interleaved runs: repetition 1 of every measurement, then repetition 2, ...; a run longer than `long_s` is
    not repeated, and once a run of a series (kind, what) took more than `give_up_s` its larger inputs are
    skipped. `after_run` is called after every run (to save what is measured so far)."""
    given_up: dict[tuple[str, str], str] = {}
    for rep in range(repeat):
        for m in ms:
            series = (m.kind, m.what)
            if rep == 0 and series in given_up:
                m.note = f"skipped: {given_up[series]}"
                continue
            if rep > 0:
                if not m.runs or m.failed:
                    continue
                if m.runs[0].wall > long_s:
                    m.note = f"1 run (over {long_s:g} s)"
                    continue
            r = run_once(m, workdir)
            m.runs.append(r)
            log(f"[{rep + 1}/{repeat}] {m.input:22s} {m.what:28s} cpu {r.cpu:8.2f} s  wall {r.wall:8.2f} s  "
                f"region {r.region_cpu if r.region_cpu is not None else float('nan'):8.2f} s  "
                f"rss {r.rss_mb:7.0f} MB" + (f"  FAILED {r.error}" if r.error else ""))
            if rep == 0 and r.wall > give_up_s:
                given_up[series] = f"{m.input} took {r.wall:.0f} s"
            after_run()


# -- the report -----------------------------------------------------------------------------------------------------
def _machine() -> dict[str, str]:
    model = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    versions = {"python": platform.python_version(), "numpy": np.__version__}
    for mod in ("lxml", "mitsuba"):
        try:
            versions[mod] = __import__(mod).__version__
        except (ImportError, AttributeError):
            pass
    return {"nproc": str(os.cpu_count()), "cpu": model, "load": " ".join(f"{x:.1f}" for x in os.getloadavg()),
            **versions}


def _fmt_s(x: float | None) -> str:
    return "-" if x is None else f"{x:.3f}" if x < 10 else f"{x:.1f}"


def _ratio(a: float | None, b: float | None) -> float | None:
    return None if a is None or b is None or b == 0 else a / b


def _r(x: float | None, digits: int = 2) -> str:
    return "-" if x is None else f"{x:.{digits}f}"


def goals(ms: list[Measurement], inputs: dict[str, Generated]) -> list[str]:
    """The goals of issue 15, each as ratios measured in this run: one table row per goal and input."""
    by = {(m.input, m.what): m for m in ms}
    rows = ["| goal | input | measured | target | met |", "|---|---|---|---|---|"]

    def row(goal: str, inp: str, value: float | None, text: str, ok: bool | None) -> None:
        met = "-" if ok is None or value is None else ("yes" if ok else "**no**")
        rows.append(f"| {goal} | {inp} | {text if value is not None else '-'} | {target[goal]} | {met} |")

    target = {"faster than pbrt --upgrade": "ours / peer < 1 (process CPU)",
              "faster than pbrt --upgrade --toply": "ours / peer < 1 (process CPU)",
              "pbrt read vs minipbrt": ">= 0.5x mesh-heavy, >= 0.3x small shapes",
              "Mitsuba read vs mitsuba.parser": ">= 1x (ours at least as fast)",
              "Mitsuba read vs lxml parse + walk": "(reference)",
              "load / read": "<= 1.5", "convert / load": "<= 1.5",
              "time per element, largest / smallest": "<= 1.3",
              "peak RSS / (2 x float32 payload + 100 MB)": "<= 1",
              "CLI fixed cost": "< 0.2 s CPU",
              "report of 1M entries, streamed": "seconds (< 10 s CPU)"}
    for name, g in inputs.items():
        conv = by.get((name, "convert -> pbrt-v4"))
        for peer in ("pbrt --upgrade", "pbrt --upgrade --toply"):
            p = by.get((name, peer))
            if conv and p:
                v = _ratio(conv.median("cpu"), p.median("cpu"))
                row(f"faster than {peer}", name, v,
                    f"{_r(v)}x ({_fmt_s(conv.median('cpu'))} s / {_fmt_s(p.median('cpu'))} s)",
                    None if v is None else v < 1)
    for name, g in inputs.items():
        read, mini = by.get((name, "read")), by.get((name, "minipbrt"))
        if read and mini:
            v = _ratio(mini.region, read.region)
            row("pbrt read vs minipbrt", name, v, f"{_r(v, 3)}x ({g.mb / read.region:.1f} vs "
                f"{g.mb / mini.region:.1f} MB/s)" if v else "-",
                None if v is None else v >= (0.5 if g.kind == "mesh" else 0.3))
    for name, g in inputs.items():
        read = by.get((name, "read"))
        for peer, goal in (("mitsuba.parser.parse_file", "Mitsuba read vs mitsuba.parser"),
                           ("mitsuba load_file", "Mitsuba read vs mitsuba.parser"),
                           ("lxml parse + walk", "Mitsuba read vs lxml parse + walk")):
            p = by.get((name, peer))
            if read and p and read.region and p.region:
                v = _ratio(p.region, read.region)
                row(goal, name, v, f"{_r(v, 3)}x ({g.mb / read.region:.1f} vs {g.mb / p.region:.1f} MB/s)",
                    None if "lxml" in peer else v >= 1)
    for name, g in inputs.items():
        read, load = by.get((name, "read")), by.get((name, "load"))
        if read and load:
            v = _ratio(load.region, read.region)
            row("load / read", name, v, f"{_r(v)} ({_fmt_s(load.region)} / {_fmt_s(read.region)} s)",
                None if v is None else v <= 1.5)
        for to in CONVERT_TO.get(g.kind, ()):
            conv = by.get((name, f"convert -> {to}"))
            if conv and load:
                v = _ratio(conv.region, load.region)
                row("convert / load", f"{name} -> {to}", v,
                    f"{_r(v)} ({_fmt_s(conv.region)} / {_fmt_s(load.region)} s)", None if v is None else v <= 1.5)
    for kind in ("mesh", "small", "mitsuba"):
        names = sorted((n for n, g in inputs.items() if g.kind == kind), key=lambda n: inputs[n].bytes)
        whats = sorted({m.what for m in ms if m.kind == kind and m.ours})
        for what in whats:
            pts = [(inputs[n], by[(n, what)].region) for n in names if (n, what) in by and by[(n, what)].region]
            if len(pts) < 2:
                continue
            (g0, t0), (g1, t1) = pts[0], pts[-1]
            e0, e1 = (g0.mb, g1.mb) if kind == "mesh" else (g0.shapes, g1.shapes)
            v = (t1 / e1) / (t0 / e0)
            scale = 1e3 if kind == "mesh" else 1e6
            per = "ms/MB" if kind == "mesh" else "µs/shape"
            row("time per element, largest / smallest", f"{kind}: {what} ({g0.name} -> {g1.name})", v,
                f"{_r(v)} ({t0 / e0 * scale:.0f} -> {t1 / e1 * scale:.0f} {per})", v <= 1.3)
    for name, g in inputs.items():
        if g.kind != "mesh":
            continue
        bound = (2 * g.payload_bytes + 100 * MB) / 2**20
        for m in ms:
            if m.input == name and m.ours and m.median("rss_mb"):
                v = m.median("rss_mb") / bound
                row("peak RSS / (2 x float32 payload + 100 MB)", f"{name}: {m.what}", v,
                    f"{_r(v)} ({m.median('rss_mb'):.0f} MB; payload {g.payload_bytes / 2**20:.0f} MB)", v <= 1)
    cli, empty = by.get(("tiny.pbrt", "CLI convert -> pbrt-v4")), by.get(("tiny.pbrt", "python -c pass"))
    if cli and empty and cli.median("cpu") is not None and empty.median("cpu") is not None:
        v = cli.median("cpu") - empty.median("cpu")
        row("CLI fixed cost", "a one-shape pbrt-v3 scene -> pbrt-v4", v,
            f"{v:.2f} s ({cli.median('cpu'):.2f} s, less {empty.median('cpu'):.2f} s for `python -c pass`)", v < 0.2)
    for m in ms:
        if m.kind == "report" and m.region is not None:
            rss = m.median("rss_mb")
            row("report of 1M entries, streamed", f"{m.input}: JSON written and summarised", m.region,
                f"{m.region:.2f} s CPU (peak RSS {rss:.0f} MB with the entries held, as in a conversion)"
                if rss else f"{m.region:.2f} s CPU", m.region < 10)
    return rows


def measurement_table(ms: list[Measurement], inputs: dict[str, Generated]) -> list[str]:
    rows = ["| input | MB | shapes | what | runs | CPU s (process) | wall s | region CPU s | MB/s (region) | "
            "peak RSS MB | note |", "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---|"]
    for m in ms:
        g = inputs.get(m.input)
        mb = f"{g.mb:.1f}" if g else "-"
        shapes = f"{g.shapes:,}" if g else "-"
        ok = [r for r in m.runs if r.error is None]
        rate = f"{g.mb / m.region:.1f}" if g and m.region else "-"
        note = m.note or (f"failed: {m.failed}" if m.failed else "")
        rss = m.median("rss_mb")
        rows.append(f"| {m.input} | {mb} | {shapes} | {m.what}{'' if m.ours else ' (peer)'} | {len(ok)} | "
                    f"{_fmt_s(m.median('cpu'))} | {_fmt_s(m.median('wall'))} | {_fmt_s(m.region)} | {rate} | "
                    f"{'-' if rss is None else f'{rss:.0f}'} | {note} |")
    return rows


def plot(ms: list[Measurement], inputs: dict[str, Generated], path: Path) -> str | None:
    """Median region CPU seconds against input MB, log-log, a panel per kind of input; None when matplotlib is
    absent (the `bench` extra), else the path."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    kinds = [k for k in ("mesh", "small", "mitsuba") if any(g.kind == k for g in inputs.values())]
    fig, axes = plt.subplots(1, len(kinds), figsize=(5.2 * len(kinds), 4.6), squeeze=False)
    titles = {"mesh": "pbrt-v3, inline meshes", "small": "pbrt-v3, small shapes", "mitsuba": "Mitsuba 0.6 XML"}
    for ax, kind in zip(axes[0], kinds):
        whats = list(dict.fromkeys(m.what for m in ms if m.kind == kind))
        for what in whats:
            pts = sorted((inputs[m.input].mb, m.region) for m in ms
                         if m.kind == kind and m.what == what and m.region)
            if not pts:
                continue
            ours = next(m.ours for m in ms if m.kind == kind and m.what == what)
            ax.plot(*zip(*pts), marker="o" if ours else "s", linestyle="-" if ours else "--",
                    label=what + ("" if ours else " (peer)"))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("input size, MB")
        ax.set_ylabel("CPU seconds (median)")
        ax.set_title(titles[kind])
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return str(path)


def write_markdown(path: Path, ms: list[Measurement], inputs: dict[str, Generated], notes: list[str],
                   command: str, seconds: float, machine: dict[str, str], png: str | None,
                   repeat: int, date: str | None = None) -> None:
    """The report: how it was measured, the goals as ratios, every measurement, notes, the plot."""
    date = date or _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M")
    sizes = ", ".join(f"{g.name} ({g.mb:.1f} MB, {g.shapes:,} shapes)" for g in inputs.values())
    text = [
        "# Speed: read, load and convert against peers (issue 15)", "",
        f"`{command}` on {date} UTC, {seconds / 60:.0f} min. "
        f"Machine: {machine['nproc']} cores, {machine['cpu']}, load average {machine['load']} at the end "
        "(a shared machine: compare only ratios measured in the same run); "
        + ", ".join(f"{k} {v}" for k, v in machine.items() if k not in ("nproc", "cpu", "load")) + ".", "",
        f"Inputs (generated by `benchmarks/speed.py`, seed {SEED}): {sizes}.", "",
        f"Every number is the median of up to {repeat} runs, each in a fresh process, interleaved (repetition 1 "
        "of everything, then 2, ...). *Process* CPU is the child's user + system time, start-up and imports "
        "included; *region* CPU is the stage alone (read: the reader; load: read, import and validate; convert: "
        "load, export and writing every file; the modules a stage imports on its first call are imported before "
        "its region), and for pbrt the whole process; for minipbrt, its `load()`. "
        "The CLI goals compare process CPU, the reader goals region CPU. Peak RSS is the child's own "
        "(about 10 MB is the floor: the small launcher it is started from). MB is 10^6 bytes.", "",
        "## Goals", "", *goals(ms, inputs), "",
        "Not measured here: the progress bar (tests/cli/test_progress.py checks when it shows).", "",
        "## Every measurement", "", *measurement_table(ms, inputs), ""]
    if notes:
        text += ["## Notes", "", *[f"- {n}" for n in notes], ""]
    if png:
        text += [f"![time against input size]({Path(png).name})", ""]
    path.write_text("\n".join(text), encoding="utf-8")


# -- command line ---------------------------------------------------------------------------------------------------
def _parse_sizes(text: list[str] | None, base: dict[str, list[float]]) -> dict[str, list[float]]:
    out = {k: list(v) for k, v in base.items()}
    for item in text or []:
        kind, _, values = item.partition("=")
        if kind not in base:
            raise SystemExit(f"--sizes: unknown kind {kind!r} (one of {', '.join(base)})")
        out[kind] = [float(v) for v in values.split(",") if v]
    return out


def _input_mb(kind: str, size: float) -> float:
    return size * SMALL_SHAPE_BYTES / MB if kind == "small" else size


def plan(args: argparse.Namespace) -> list[tuple[str, float, bool]]:
    """(kind, size, convert?) for every input of this run."""
    sizes = _parse_sizes(args.sizes, QUICK_SIZES if args.quick else FULL_SIZES)
    convert_max = {k: float(v) for k, _, v in (s.partition("=") for s in args.convert_max or [])}
    out = []
    for kind in args.kinds.split(","):
        for size in sizes.get(kind, []):
            if args.max_mb is not None and _input_mb(kind, size) > args.max_mb:
                continue
            out.append((kind, size, size <= convert_max.get(kind, float("inf"))))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--quick", action="store_true", help="small sizes, one run each (a smoke run)")
    ap.add_argument("--sizes", nargs="*", metavar="KIND=A,B", help="mesh=MB,.. small=SHAPES,.. mitsuba=MB,..")
    ap.add_argument("--max-mb", type=float, help="leave out inputs larger than this")
    ap.add_argument("--convert-max", nargs="*", metavar="KIND=SIZE",
                    help="time conversions only up to this size of that kind (read and load at every size)")
    ap.add_argument("--kinds", default="mesh,small,mitsuba")
    ap.add_argument("--repeat", type=int)
    ap.add_argument("--long", type=float, default=90.0, help="a run longer than this (s) is not repeated")
    ap.add_argument("--give-up", type=float, default=400.0,
                    help="a series whose run took longer than this (s) skips its larger inputs")
    ap.add_argument("--workdir", type=Path, help="where inputs are generated and runs write (default: a temp dir)")
    ap.add_argument("--minipbrt", help="a built benchmarks/minipbrt_driver.cpp")
    ap.add_argument("--minipbrt-src", help="a checkout of vilya/minipbrt to build the driver against")
    ap.add_argument("--out", type=Path, default=HERE / "speed.md")
    ap.add_argument("--json", type=Path, help="also write every run as JSON")
    ap.add_argument("--from-json", type=Path, help="write --out and its plot again from a --json of an earlier run")
    args = ap.parse_args(argv)
    if args.child:
        child(json.loads(args.child))
        return 0
    if args.from_json:
        return rewrite(args.from_json, args.out)
    repeat = args.repeat or (1 if args.quick else 3)
    command = "python benchmarks/speed.py " + " ".join(argv if argv is not None else sys.argv[1:])
    t0 = time.time()
    own_tmp = None
    if args.workdir is None:
        own_tmp = tempfile.TemporaryDirectory(prefix="speed-bench-")
        workdir = Path(own_tmp.name)
    else:
        workdir = args.workdir.resolve()
        workdir.mkdir(parents=True, exist_ok=True)
    if workdir == ROOT or ROOT in workdir.parents:
        raise SystemExit("--workdir must lie outside the repository")

    def log(msg: str) -> None:
        print(msg, file=sys.stderr, flush=True)

    try:
        peers, notes = find_peers(args, workdir)
        inputs: dict[str, Generated] = {}
        ms: list[Measurement] = []
        for kind, size, convert in plan(args):
            t = time.time()
            g = generate(kind, size, workdir)
            log(f"generated {g.name}: {g.mb:.1f} MB, {g.shapes:,} shapes, {g.triangles:,} triangles "
                f"({time.time() - t:.1f} s)")
            inputs[g.name] = g
            ms += measurements_for(g, convert, peers)
        ms += fixed_cost_measurements(workdir)
        ms += report_measurements(workdir, args.quick)

        def save(machine: dict[str, str] | None = None) -> None:
            """The runs so far as --json (after every run, so that a run cut short keeps what it measured;
            --from-json writes the report from it)."""
            if args.json:
                args.json.write_text(json.dumps(
                    {"inputs": {k: asdict(v) for k, v in inputs.items()}, "measurements": [asdict(m) for m in ms],
                     "notes": notes, "command": command, "seconds": time.time() - t0,
                     "machine": machine or _machine(), "repeat": repeat,
                     "date": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M")}, indent=1))

        schedule(ms, workdir, repeat, args.long, args.give_up, log, save)
        png = plot(ms, inputs, args.out.with_suffix(".png"))
        if png is None:
            notes.append("matplotlib is absent (the `bench` extra): no plot.")
        machine = _machine()
        write_markdown(args.out, ms, inputs, notes, command, time.time() - t0, machine, png, repeat)
        save(machine)
        log(f"wrote {args.out}" + (f" and {png}" if png else ""))
    finally:
        if own_tmp is not None:
            own_tmp.cleanup()
    return 0


def rewrite(source: Path, out: Path) -> int:
    """--from-json: the markdown and the plot of an earlier run, from its --json."""
    data = json.loads(source.read_text())
    inputs = {k: Generated(**v) for k, v in data["inputs"].items()}
    ms = []
    for m in data["measurements"]:
        runs = [Run(**r) for r in m.pop("runs")]
        ms.append(Measurement(**m, runs=runs))
    png = plot(ms, inputs, out.with_suffix(".png"))
    write_markdown(out, ms, inputs, data.get("notes", []), data.get("command", "python benchmarks/speed.py"),
                   data.get("seconds", 0.0), data.get("machine") or _machine(), png, data.get("repeat", 3),
                   data.get("date"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
