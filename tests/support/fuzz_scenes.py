"""Seeded mutation fuzzing of the converter (issue 14, "Hardening"): mutants of the project's own sample scenes
(scenes/) and of small scenes written here, in every format, each converted in-process by `transpiler.cli.main`
to a target picked by the same seed. A run must end in exit 0 (and then no NaN or inf in any output file), or in
exit 1 with exactly one stderr line `transpiler: error: file:line[:col]: message`; never an internal error, a
traceback or a printed warning.

`python tests/support/fuzz_scenes.py [COUNT] [--seed S] [--show N]` runs COUNT mutants and prints the counts and the
failures grouped by their first line; tests/api/test_fuzz.py runs it under pytest (TRANSPILER_FUZZ=COUNT).
"""
from __future__ import annotations

import contextlib
import io
import random
import re
import shutil
import struct
import sys
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"
TARGETS = ("pbrt-v3", "pbrt-v4", "mitsuba-0.6", "mitsuba-3", "luxrender", "luxcore")

# -- seed scenes written here (small, each format's main features) -------------------------------------------
PBRT_V3 = """LookAt 0 1 4  0 1 0  0 1 0
Camera "perspective" "float fov" [ 40 ]
Film "image" "integer xresolution" [ 32 ] "integer yresolution" [ 24 ] "string filename" "out.exr"
Sampler "halton" "integer pixelsamples" [ 4 ]
Integrator "path" "integer maxdepth" [ 5 ]
WorldBegin
Texture "checks" "spectrum" "checkerboard" "float uscale" [ 4 ] "float vscale" [ 4 ]
  "rgb tex1" [ 1 0 0 ] "rgb tex2" [ 0 0 1 ]
Texture "amount" "float" "constant" "float value" [ 0.3 ]
Texture "scaled" "spectrum" "scale" "texture tex1" "checks" "rgb tex2" [ 0.5 0.5 0.5 ]
MakeNamedMaterial "a" "string type" [ "matte" ] "texture Kd" "scaled"
MakeNamedMaterial "b" "string type" [ "plastic" ] "rgb Kd" [ 0.2 0.3 0.4 ] "float roughness" [ 0.1 ]
MakeNamedMaterial "ab" "string type" [ "mix" ] "string namedmaterial1" "a" "string namedmaterial2" "b"
  "texture amount" "amount"
MakeNamedMedium "fog" "string type" "homogeneous" "rgb sigma_a" [ 0.1 0.1 0.1 ] "rgb sigma_s" [ 0.2 0.2 0.2 ]
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [ 4 4 4 ]
  Translate 0 1.9 0
  Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ]
    "point P" [ -0.3 0 -0.3  0.3 0 -0.3  0.3 0 0.3  -0.3 0 0.3 ]
AttributeEnd
LightSource "point" "point from" [ 0 1 1 ] "rgb I" [ 1 1 1 ]
LightSource "spot" "point from" [ 0 2 0 ] "point to" [ 0 0 0 ] "float coneangle" [ 30 ]
ObjectBegin "thing"
  NamedMaterial "ab"
  Shape "sphere" "float radius" [ 0.3 ]
ObjectEnd
AttributeBegin
  Translate 0.5 0.3 0
  ObjectInstance "thing"
AttributeEnd
AttributeBegin
  MediumInterface "fog" ""
  Material "glass" "float eta" [ 1.5 ]
  Shape "trianglemesh" "integer indices" [ 0 1 2 ] "point P" [ 0 0 0  1 0 0  0 1 0 ]
    "normal N" [ 0 0 1  0 0 1  0 0 1 ] "float uv" [ 0 0 1 0 0 1 ]
AttributeEnd
Shape "plymesh" "string filename" "tri.ply"
Shape "disk" "float radius" [ 2 ]
WorldEnd
"""

PBRT_V4 = """Film "rgb" "integer xresolution" [ 32 ] "integer yresolution" [ 24 ] "string filename" "out.exr"
LookAt 0 1 4  0 1 0  0 1 0
Camera "perspective" "float fov" [ 40 ]
Sampler "zsobol" "integer pixelsamples" [ 4 ]
Integrator "volpath" "integer maxdepth" [ 5 ]
ColorSpace "srgb"
WorldBegin
Texture "checks" "spectrum" "checkerboard" "float uscale" [ 4 ] "rgb tex1" [ 1 0 0 ] "rgb tex2" [ 0 0 1 ]
Texture "w" "float" "constant" "float value" [ 0.5 ]
Texture "m" "spectrum" "mix" "texture tex1" "checks" "rgb tex2" [ 0.1 0.2 0.3 ] "texture amount" "w"
Texture "s" "spectrum" "scale" "texture tex" "m" "float scale" [ 0.5 ]
MakeNamedMaterial "a" "string type" "diffuse" "texture reflectance" "s"
MakeNamedMaterial "b" "string type" "coateddiffuse" "rgb reflectance" [ 0.2 0.3 0.4 ] "float roughness" [ 0.1 ]
MakeNamedMaterial "c" "string type" "conductor" "spectrum eta" "metal-Cu-eta" "spectrum k" "metal-Cu-k"
MakeNamedMaterial "ab" "string type" "mix" "string materials" [ "a" "b" ] "float amount" [ 0.3 ]
MakeNamedMedium "fog" "string type" "homogeneous" "rgb sigma_a" [ 0.1 0.1 0.1 ] "rgb sigma_s" [ 0.2 0.2 0.2 ]
LightSource "infinite" "rgb L" [ 0.2 0.2 0.2 ]
LightSource "distant" "point3 from" [ 0 1 0 ] "point3 to" [ 0 0 0 ] "blackbody L" [ 5500 ] "float scale" [ 2 ]
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [ 4 4 4 ] "bool twosided" true
  Translate 0 1.9 0
  Shape "bilinearmesh" "point3 P" [ -0.3 0 -0.3  0.3 0 -0.3  -0.3 0 0.3  0.3 0 0.3 ] "integer indices" [ 0 1 2 3 ]
AttributeEnd
AttributeBegin
  NamedMaterial "ab"
  Shape "sphere" "float radius" [ 0.3 ]
  NamedMaterial "c"
  Shape "trianglemesh" "integer indices" [ 0 1 2 ] "point3 P" [ 0 0 0  1 0 0  0 1 0 ]
    "normal N" [ 0 0 1  0 0 1  0 0 1 ] "point2 uv" [ 0 0 1 0 0 1 ]
AttributeEnd
Shape "plymesh" "string filename" "tri.ply"
Shape "cylinder" "float radius" [ 0.2 ] "float zmin" [ 0 ] "float zmax" [ 1 ]
"""

MITSUBA_06 = """<?xml version="1.0"?>
<scene version="0.6.0">
  <integrator type="path"><integer name="maxDepth" value="5"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="toWorld"><lookat origin="0, 1, 4" target="0, 1, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sampleCount" value="4"/></sampler>
    <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="24"/>
      <rfilter type="gaussian"/></film>
  </sensor>
  <texture type="checkerboard" id="checks"><rgb name="color0" value="1 0 0"/><rgb name="color1" value="0 0 1"/>
    <float name="uscale" value="4"/></texture>
  <bsdf type="twosided" id="a"><bsdf type="diffuse"><ref name="reflectance" id="checks"/></bsdf></bsdf>
  <bsdf type="roughplastic" id="b"><float name="alpha" value="0.1"/><spectrum name="diffuseReflectance" value="0.5"/></bsdf>
  <bsdf type="blendbsdf" id="ab"><float name="weight" value="0.3"/><ref id="a"/><ref id="b"/></bsdf>
  <bsdf type="roughconductor" id="c"><string name="material" value="Cu"/><float name="alpha" value="0.2"/></bsdf>
  <medium type="homogeneous" id="fog"><rgb name="sigmaA" value="0.1, 0.1, 0.1"/><rgb name="sigmaS" value="0.2 0.2 0.2"/>
    <phase type="hg"><float name="g" value="0.5"/></phase></medium>
  <shape type="rectangle">
    <transform name="toWorld"><scale value="0.3"/><rotate x="1" angle="90"/><translate y="1.9"/></transform>
    <emitter type="area"><rgb name="radiance" value="4, 4, 4"/></emitter>
  </shape>
  <shape type="sphere"><point name="center" x="0" y="0.3" z="0"/><float name="radius" value="0.3"/><ref id="ab"/></shape>
  <shape type="cube"><transform name="toWorld"><matrix value="0.2 0 0 0.5 0 0.2 0 0.2 0 0 0.2 0 0 0 0 1"/></transform>
    <ref id="c"/><ref name="interior" id="fog"/></shape>
  <shape type="ply"><string name="filename" value="tri.ply"/><bsdf type="dielectric"><float name="intIOR" value="1.5"/></bsdf></shape>
  <shape type="obj"><string name="filename" value="quad.obj"/></shape>
  <emitter type="point"><point name="position" x="0" y="1" z="1"/><spectrum name="intensity" value="400:1, 700:2"/></emitter>
  <emitter type="constant"><spectrum name="radiance" value="0.2"/></emitter>
</scene>
"""

MITSUBA_3 = """<scene version="3.0.0">
  <default name="spp" value="4"/>
  <integrator type="path"><integer name="max_depth" value="5"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 1, 4" target="0, 1, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
    <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="24"/></film>
  </sensor>
  <bsdf type="principled" id="p"><rgb name="base_color" value="0.8, 0.2, 0.1"/><float name="roughness" value="0.3"/></bsdf>
  <bsdf type="mask" id="m"><float name="opacity" value="0.5"/><bsdf type="diffuse"/></bsdf>
  <bsdf type="bumpmap" id="bump"><texture type="bitmap"><string name="filename" value="tex.png"/><boolean name="raw" value="true"/></texture>
    <bsdf type="roughconductor"/></bsdf>
  <shape type="sphere"><float name="radius" value="0.3"/><ref id="p"/></shape>
  <shape type="disk"><ref id="m"/><emitter type="area"><rgb name="radiance" value="1 1 1"/></emitter></shape>
  <shape type="ply"><string name="filename" value="tri.ply"/><ref id="bump"/></shape>
  <emitter type="envmap"><string name="filename" value="env.png"/><float name="scale" value="0.5"/></emitter>
  <emitter type="spot"><transform name="to_world"><lookat origin="0 2 0" target="0 0 0" up="0 0 1"/></transform>
    <float name="cutoff_angle" value="30"/></emitter>
</scene>
"""

LUXRENDER = """LookAt 0 1 4  0 1 0  0 1 0
Camera "perspective" "float fov" [40]
Film "fleximage" "integer xresolution" [32] "integer yresolution" [24] "integer haltspp" [4]
Sampler "metropolis"
SurfaceIntegrator "path" "integer maxdepth" [5]
VolumeIntegrator "single"
PixelFilter "mitchell" "float B" [0.3]
WorldBegin
Texture "kd" "color" "constant" "color value" [0.1 0.2 0.3]
Texture "img" "color" "imagemap" "string filename" ["tex.png"] "float gamma" [2.2]
Texture "ior" "fresnel" "constant" "float value" [1.7]
Texture "sc" "color" "scale" "texture tex1" ["img"] "color tex2" [0.5 0.5 0.5]
MakeNamedMaterial "red" "string type" ["matte"] "texture Kd" "sc"
MakeNamedMaterial "shiny" "string type" ["glossy"] "color Kd" [0.5 0.5 0.5] "float index" [1.5]
  "float uroughness" [0.1] "float vroughness" [0.2]
MakeNamedMaterial "both" "string type" ["mix"] "string namedmaterial1" ["red"] "string namedmaterial2" ["shiny"]
  "float amount" [0.25]
MakeNamedMaterial "gold" "string type" ["metal"] "string name" ["gold"]
MakeNamedVolume "fog" "homogeneous" "color sigma_a" [0.1 0.1 0.1] "color sigma_s" [0.5 0.5 0.5]
AttributeBegin
  NamedMaterial "both"
  Interior "fog"
  Shape "trianglemesh" "point P" [0 0 0 1 0 0 1 1 0 0 1 0] "integer quadindices" [0 1 2 3] "float uv" [0 0 1 0 1 1 0 1]
AttributeEnd
AttributeBegin
  NamedMaterial "gold"
  Translate 0 1.9 0
  AreaLightSource "area" "color L" [1 1 1] "float power" [10] "float efficacy" [17]
  Shape "trianglemesh" "point P" [-1 0 -1 1 0 -1 1 0 1 -1 0 1] "integer triindices" [0 1 2 0 2 3]
AttributeEnd
AttributeBegin
  Material "glass2"
  Shape "sphere" "float radius" [0.5]
  Shape "plymesh" "string filename" ["tri.ply"]
AttributeEnd
LightSource "sunsky2" "vector sundir" [0 1 1] "float turbidity" [3]
LightSource "point" "point from" [0 3 0] "color L" [2 2 2] "float gain" [1.5]
WorldEnd
"""

LUXCORE_CFG = """scene.file = "s.scn"
film.width = 32
film.height = 24
renderengine.type = PATHCPU
sampler.type = SOBOL
batch.haltspp = 4
path.pathdepth.total = 5
path.pathdepth.diffuse = 3
film.imagepipelines.0.0.type = TONEMAP_LINEAR
film.imagepipelines.0.0.scale = 1
"""
LUXCORE_SCN = """scene.camera.lookat.orig = 0 1 4
scene.camera.lookat.target = 0 1 0
scene.camera.up = 0 1 0
scene.camera.fieldofview = 40
scene.textures.checks.type = checkerboard2d
scene.textures.checks.texture1 = 0.9 0.9 0.9
scene.textures.checks.texture2 = 0.1 0.1 0.1
scene.textures.checks.mapping.uvscale = 8 4
scene.textures.c3.type = constfloat3
scene.textures.c3.value = 0.25 0.5 0.75
scene.textures.sc.type = scale
scene.textures.sc.texture1 = checks
scene.textures.sc.texture2 = 0.5
scene.textures.img.type = imagemap
scene.textures.img.file = "tex.png"
scene.textures.img.gamma = 2.2
scene.volumes.inside.type = homogeneous
scene.volumes.inside.absorption = 0.1 0.2 0.3
scene.volumes.inside.scattering = 0.1 0.1 0.1
scene.volumes.inside.asymmetry = 0.2 0.2 0.2
scene.materials.floor.type = matte
scene.materials.floor.kd = sc
scene.materials.rough.type = roughmatte
scene.materials.rough.kd = c3
scene.materials.gold.type = metal2
scene.materials.gold.preset = gold
scene.materials.gold.uroughness = 0.05
scene.materials.water.type = glass
scene.materials.water.interiorior = 1.33
scene.materials.water.volume.interior = inside
scene.materials.blend.type = mix
scene.materials.blend.material1 = floor
scene.materials.blend.material2 = gold
scene.materials.blend.amount = 0.25
scene.materials.lamp.type = matte
scene.materials.lamp.kd = 0 0 0
scene.materials.lamp.emission = 2 4 6
scene.materials.lamp.emission.gain = 0.5 0.5 0.5
scene.lights.bulb.type = point
scene.lights.bulb.position = 1 2 3
scene.lights.bulb.color = 1 1 1
scene.lights.bulb.gain = 2 2 2
scene.lights.sky.type = sky2
scene.lights.sky.dir = 0 0 1
scene.lights.sun.type = sun
scene.lights.sun.dir = 0 0 1
scene.shapes.tri.type = mesh
scene.shapes.tri.ply = "tri.ply"
scene.shapes.floor.type = inlinedmesh
scene.shapes.floor.vertices = -4 0 4  4 0 4  4 0 -4  -4 0 -4
scene.shapes.floor.faces = 0 1 2  0 2 3
scene.shapes.floor.uvs = 0 0  1 0  1 1  0 1
scene.objects.a.shape = tri
scene.objects.a.material = blend
scene.objects.a.transformation = 1 0 0 0  0 1 0 0  0 0 1 0  0 1 0 1
scene.objects.b.shape = floor
scene.objects.b.material = rough
scene.objects.c.ply = "tri.ply"
scene.objects.c.material = water
scene.objects.d.shape = floor
scene.objects.d.material = lamp
"""

TRI_PLY = b"""ply
format ascii 1.0
element vertex 3
property float x
property float y
property float z
property float nx
property float ny
property float nz
property float u
property float v
element face 1
property list uchar int vertex_indices
end_header
0 0 0 0 0 1 0 0
1 0 0 0 0 1 1 0
0 1 0 0 0 1 0 1
3 0 1 2
"""

QUAD_OBJ = b"""# a quad
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
f 1/1/1 2/2/1 3/3/1 4/4/1
"""


def _png() -> bytes:
    """A 2 x 2 RGB PNG, written by hand (no imaging library needed)."""
    import zlib

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    raw = b"".join(b"\x00" + bytes([200, 100, 50] * 2) for _ in range(2))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 2, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


@dataclass
class Seed:
    """One scene: its files (relative name -> bytes), the main file, its format (None: detected) and the files
    worth mutating."""

    name: str
    files: dict[str, bytes]
    main: str
    fmt: str | None = None
    mutable: list[str] = field(default_factory=list)


def seeds() -> list[Seed]:
    """Every seed scene: the samples in scenes/ and the small scenes above."""
    shared = {"tri.ply": TRI_PLY, "quad.obj": QUAD_OBJ, "tex.png": _png(), "env.png": _png()}
    out = []
    for path in sorted(SCENES.rglob("*")):
        if path.suffix not in (".pbrt", ".xml", ".cfg"):
            continue
        folder = path.parent
        files = {p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*") if p.is_file()
                 and p.suffix != ".ply" or p.suffix == ".ply" and p.parent.name == "meshes"}
        main = path.name
        mutable = [main] + (["probe.scn"] if main == "probe.cfg" else [])
        if main == "probe.xml":
            mutable.append("meshes/sphere.ply")
        out.append(Seed(f"scenes/{path.relative_to(SCENES).as_posix()}", files, main, None, mutable))
    for name, text, main, fmt, extra in (
            ("pbrt-v3", PBRT_V3, "s.pbrt", "pbrt-v3", {}),
            ("pbrt-v4", PBRT_V4, "s.pbrt", "pbrt-v4", {}),
            ("mitsuba-0.6", MITSUBA_06, "s.xml", None, {}),
            ("mitsuba-3", MITSUBA_3, "s.xml", None, {}),
            ("luxrender", LUXRENDER, "s.lxs", None, {}),
            ("luxcore", LUXCORE_CFG, "s.cfg", None, {"s.scn": LUXCORE_SCN.encode()})):
        files = {main: text.encode(), **extra, **shared}
        mutable = [main, *extra] + ["tri.ply", "quad.obj"] * (name in ("mitsuba-0.6",)) + ["tri.ply"] * (name == "pbrt-v4")
        out.append(Seed(name, files, main, fmt, mutable))
    return out


# -- mutations --------------------------------------------------------------------------------------------------
_NUMBER = re.compile(rb"(?<![\w.])[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?(?![\w.])")
_HUGE = [b"1e309", b"-1e309", b"nan", b"NaN", b"inf", b"-inf", b"Infinity", b"1e38", b"3.5e38", b"-3e38",
         b"99999999999999999999999999", b"9223372036854775808", b"-9223372036854775809", b"4294967296",
         b"2147483648", b"1e-320", b"-0", b"0", b"1" + b"0" * 5000, b"1e99999", b"0x10", b"1.5.5", b"--1", b"1e"]
_JUNK = b'"[]<>/=\n\x00 #\'{}$&;,.:\\\t-e+'


def _mutate_text(data: bytes, rng: random.Random, name: str) -> tuple[bytes, str]:
    """One mutation of a text file; returns the new bytes and a description."""
    kind = rng.choice(["flip", "flip", "truncate", "number", "number", "number", "empty", "bracket", "line",
                       "count", "string", "deep", "repeat"])
    n = len(data)
    if kind == "flip" and n:
        i = rng.randrange(n)
        b = rng.choice(_JUNK) if rng.random() < 0.7 else rng.randrange(256)
        return data[:i] + bytes([b]) + data[i + 1:], f"flip byte {i} to {b!r}"
    if kind == "truncate" and n:
        i = rng.randrange(n)
        return data[:i], f"truncate at {i}"
    if kind == "number":
        spans = [m.span() for m in _NUMBER.finditer(data)]
        if spans:
            a, b = rng.choice(spans)
            new = rng.choice(_HUGE)
            return data[:a] + new + data[b:], f"number at {a} -> {new[:20]!r}"
    if kind == "count":
        spans = [m.span() for m in _NUMBER.finditer(data)]
        if spans:
            a, b = rng.choice(spans)
            if rng.random() < 0.5:
                return data[:a] + data[b:], f"number at {a} removed"
            extra = b" ".join([data[a:b]] * rng.choice([1, 2, 5, 1000]))
            return data[:b] + b" " + extra + data[b:], f"number at {a} repeated"
    if kind == "empty":
        # an empty value: after '=', inside [ ], inside value="..."
        spans = [m.span(1) for m in re.finditer(rb'=\s*([^\n]*)', data)]
        spans += [m.span(1) for m in re.finditer(rb'\[([^\]\n]*)\]', data)]
        spans += [m.span(1) for m in re.finditer(rb'value="([^"]*)"', data)]
        if spans:
            a, b = rng.choice(spans)
            return data[:a] + data[b:], f"empty value at {a}"
    if kind == "bracket":
        spans = [m.start() for m in re.finditer(rb'[\[\]<>"]', data)]
        if spans:
            i = rng.choice(spans)
            if rng.random() < 0.5:
                return data[:i] + data[i + 1:], f"bracket at {i} removed"
            c = rng.choice(b'[]<>"')
            return data[:i] + bytes([c]) + data[i:], f"bracket {chr(c)} inserted at {i}"
    if kind == "line":
        lines = data.split(b"\n")
        i = rng.randrange(len(lines))
        op = rng.choice(["delete", "duplicate", "swap"])
        if op == "delete":
            del lines[i]
        elif op == "duplicate":
            lines.insert(i, lines[i])
        else:
            j = rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
        return b"\n".join(lines), f"line {i + 1} {op}"
    if kind == "string":
        spans = [m.span(1) for m in re.finditer(rb'"([^"\n]+)"', data)]
        if spans:
            a, b = rng.choice(spans)
            i = rng.randrange(a, b + 1)
            ins = rng.choice([b"\\n", b"\\", b"\n", b"'", b"]", b"[", b"<", b"&", b"\\\"", b"\x00", b"\xff\xfe", b"#"])
            return data[:i] + ins + data[i:], f"{ins!r} inserted into a string at {i}"
    if kind == "deep":
        return _deep(data, rng, name)
    if kind == "repeat":
        lines = data.split(b"\n")
        i = rng.randrange(len(lines))
        k = rng.choice([100, 2000])
        return b"\n".join(lines[:i] + [lines[i]] * k + lines[i + 1:]), f"line {i + 1} repeated {k} times"
    return data, "unchanged"


def _deep(data: bytes, rng: random.Random, name: str) -> tuple[bytes, str]:
    """Deep nesting, in the syntax of the file."""
    depth = rng.choice([200, 1000, 3000])
    lines = data.split(b"\n")
    if name.endswith((".pbrt", ".lxs")):
        i = rng.randrange(len(lines))
        if rng.random() < 0.5:
            wrap = lines[:i] + [b"AttributeBegin"] * depth + [lines[i]] + [b"AttributeEnd"] * depth + lines[i + 1:]
            return b"\n".join(wrap), f"{depth} AttributeBegin around line {i + 1}"
        v4 = b'"string type"' in data and b"WorldEnd" not in data
        chain = [b'Texture "t0" "spectrum" "constant" "rgb value" [ 0.5 0.5 0.5 ]'
                 if not name.endswith(".lxs") else b'Texture "t0" "color" "constant" "color value" [0.5 0.5 0.5]']
        kind = rng.choice([b"scale", b"mix"])
        for k in range(1, depth):
            if name.endswith(".lxs"):
                chain.append(b'Texture "t%d" "color" "%s" "texture tex1" "t%d" "color tex2" [0.9 0.9 0.9]' % (k, kind, k - 1))
            elif v4 and kind == b"scale":
                chain.append(b'Texture "t%d" "spectrum" "scale" "texture tex" "t%d" "float scale" [ 0.9 ]' % (k, k - 1))
            else:
                chain.append(b'Texture "t%d" "spectrum" "%s" "texture tex1" "t%d" "rgb tex2" [ 0.9 0.9 0.9 ]' % (k, kind, k - 1))
        chain.append(b'Material "matte" "texture Kd" "t%d"' % (depth - 1) if not v4 else
                     b'Material "diffuse" "texture reflectance" "t%d"' % (depth - 1))
        chain.append(b'Shape "sphere"')
        at = next((j + 1 for j, ln in enumerate(lines) if ln.strip() == b"WorldBegin"), len(lines))
        return b"\n".join(lines[:at] + chain + lines[at:]), f"{depth} chained {kind.decode()} textures"
    if name.endswith(".xml"):
        i = data.rfind(b"</scene>")
        if i < 0:
            i = len(data)
        kind = rng.choice(["twosided", "blend", "ref"])
        if kind == "twosided":
            body = b'<bsdf type="twosided">' * depth + b'<bsdf type="diffuse"/>' + b"</bsdf>" * depth
            body = b'<shape type="sphere">' + body + b"</shape>"
        elif kind == "blend":
            body = b'<bsdf type="blendbsdf">' * depth + b'<bsdf type="diffuse"/><bsdf type="diffuse"/>' \
                + b'</bsdf><bsdf type="conductor"/>' * (depth - 1) + b"</bsdf>"
            body = b'<shape type="sphere">' + body + b"</shape>"
        else:
            body = b'<bsdf type="diffuse" id="b0"/>' + b"".join(
                b'<bsdf type="blendbsdf" id="b%d"><ref id="b%d"/><bsdf type="diffuse"/></bsdf>' % (k, k - 1)
                for k in range(1, depth)) + b'<shape type="sphere"><ref id="b%d"/></shape>' % (depth - 1)
        return data[:i] + body + data[i:], f"{depth} nested {kind} bsdfs"
    # LuxCore: a chain of scale textures, or of mix materials
    if rng.random() < 0.5:
        chain = [b"scene.textures.t0.type = constfloat3", b"scene.textures.t0.value = 0.5 0.5 0.5"]
        for k in range(1, depth):
            chain += [b"scene.textures.t%d.type = scale" % k, b"scene.textures.t%d.texture1 = t%d" % (k, k - 1),
                      b"scene.textures.t%d.texture2 = 0.9" % k]
        chain += [b"scene.materials.deep.type = matte", b"scene.materials.deep.kd = t%d" % (depth - 1)]
        what = "scale textures"
    else:
        chain = [b"scene.materials.m0.type = matte"]
        for k in range(1, depth):
            chain += [b"scene.materials.m%d.type = mix" % k, b"scene.materials.m%d.material1 = m%d" % (k, k - 1),
                      b"scene.materials.m%d.material2 = m0" % k]
        chain += [b"scene.materials.deep.type = mix", b"scene.materials.deep.material1 = m%d" % (depth - 1),
                  b"scene.materials.deep.material2 = m0"]
        what = "mix materials"
    chain += [b"scene.objects.deep.ply = tri.ply" if b"tri.ply" in data else b"scene.objects.deep.shape = sphere",
              b"scene.objects.deep.material = deep"]
    return data + b"\n" + b"\n".join(chain) + b"\n", f"{depth} chained LuxCore {what}"


def _mutate_binary(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """A mutation of a binary file (a PLY's body): flipped bytes, a non-finite float, truncation."""
    body = data.find(b"end_header\n") + 11 if b"end_header\n" in data else 0
    kind = rng.choice(["flip", "float", "float", "truncate", "header"])
    if kind == "flip":
        out = bytearray(data)
        for _ in range(rng.choice([1, 4, 32])):
            out[rng.randrange(len(out))] = rng.randrange(256)
        return bytes(out), "bytes flipped"
    if kind == "float" and len(data) - body >= 4:
        i = body + 4 * rng.randrange((len(data) - body) // 4)
        v = rng.choice([float("nan"), float("inf"), -float("inf"), 3e38])
        return data[:i] + struct.pack("<f", v) + data[i + 4:], f"float at {i} -> {v}"
    if kind == "header" and body:
        head, rest = data[:body], data[body:]
        new, what = _mutate_text(head, rng, "x.ply")
        return new + rest, "header: " + what
    i = rng.randrange(len(data) + 1)
    return data[:i], f"truncate at {i}"


def mutate(seed: Seed, rng: random.Random) -> tuple[dict[str, bytes], str]:
    """The seed's files with one of them mutated (once or twice); and a description."""
    files = dict(seed.files)
    name = rng.choice(seed.mutable)
    data = files[name]
    what = []
    for _ in range(1 if rng.random() < 0.8 else 2):
        if name.endswith(".ply") and b"binary" in data[:200]:
            data, w = _mutate_binary(data, rng)
        else:
            data, w = _mutate_text(data, rng, name)
        what.append(w)
    files[name] = data
    return files, f"{name}: {'; '.join(what)}"


# -- running ----------------------------------------------------------------------------------------------------
_LOCATED = re.compile(r"^transpiler: error: (.+?):(\d+)(?::(\d+))?: \S")


@dataclass
class Outcome:
    """What one mutant did: 'ok' (exit 0), 'located' (exit 1, one located line) or 'fail' (anything else)."""

    kind: str
    rc: object
    stderr: str
    why: str = ""


def run_one(files: dict[str, bytes], main: str, fmt: str | None, to: str, work: Path) -> Outcome:
    """Write `files` into a fresh folder under `work`, convert `main` to `to` in-process, and judge the result."""
    from transpiler import cli

    src = work / "in"
    out = work / "out"
    for d in (src, out):
        if d.exists():
            shutil.rmtree(d)
    for rel, data in files.items():
        p = src / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(data)
    argv = ["convert", str(src / main), "--to", to, "-o", str(out), "-q"] + (["--from", fmt] if fmt else [])
    err, std = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(std), \
            warnings.catch_warnings(record=True) as caught, \
            np.errstate(divide="warn", over="warn", invalid="warn", under="ignore"):  # numpy's defaults
        warnings.simplefilter("always")
        try:
            rc = cli.main(argv)
        except BaseException as exc:  # noqa: BLE001 - a escaped exception is the failure being looked for
            import traceback

            rc = None
            err.write(f"RAISED {type(exc).__name__}: {exc}\n{traceback.format_exc()}")
    text = err.getvalue()
    lines = [ln for ln in text.split("\n") if ln.strip()]
    if caught:
        return Outcome("fail", rc, text, f"warning: {caught[0].category.__name__}: {caught[0].message}")
    if std.getvalue().strip():
        return Outcome("fail", rc, text, f"stdout: {std.getvalue().strip()[:200]}")
    if rc == 0:
        bad = _non_finite_output(out)
        return Outcome("fail", rc, text, bad) if bad else Outcome("ok", rc, text)
    if rc == 1 and len(lines) == 1 and _LOCATED.match(lines[0]) and "internal error" not in text:
        return Outcome("located", rc, text)
    return Outcome("fail", rc, text, lines[0] if lines else f"exit {rc} with no message")


_NONFINITE_TEXT = re.compile(rb"(?<![\w.-])[+-]?(?:nan|inf|infinity)(?![\w.])", re.I)


def _non_finite_output(out: Path) -> str:
    """A description of the first NaN or inf in the output files ('' when there is none)."""
    if not out.exists():
        return ""
    for p in sorted(out.rglob("*")):
        if not p.is_file():
            continue
        data = p.read_bytes()
        if p.suffix == ".ply":
            from transpiler.meshio.ply import read_ply

            try:
                mesh = read_ply(p)
            except Exception as exc:  # noqa: BLE001
                return f"output {p.name} does not re-read: {exc}"
            for what in ("positions", "normals", "uvs"):
                a = getattr(mesh, what)
                if a is not None and not np.all(np.isfinite(a)):
                    return f"output {p.name}: non-finite {what}"
        elif p.suffix in (".pbrt", ".xml", ".cfg", ".scn", ".lxs", ".lxm", ".lxo"):
            m = _NONFINITE_TEXT.search(data)
            if m:
                line = data[:m.start()].count(b"\n") + 1
                return f"output {p.name}:{line}: non-finite number {m.group().decode()!r}"
    return ""


def run(count: int, seed: int = 0, work: Path | None = None, on_result=None) -> dict:
    """Run `count` mutants (deterministic for a given `seed`); returns the counts and the failures."""
    import tempfile

    rng = random.Random(seed)
    all_seeds = seeds()
    own = work is None
    work = Path(tempfile.mkdtemp(prefix="fuzz-")) if own else work
    counts = {"ok": 0, "located": 0, "fail": 0}
    failures = []
    try:
        for k in range(count):
            s = all_seeds[k % len(all_seeds)]
            mrng = random.Random(rng.getrandbits(64))
            files, what = mutate(s, mrng)
            to = mrng.choice(TARGETS)
            o = run_one(files, s.main, s.fmt, to, work)
            counts[o.kind] += 1
            if o.kind == "fail":
                failures.append((k, s, files, what, to, o))
            if on_result:
                on_result(k, s, what, to, o)
    finally:
        if own:
            shutil.rmtree(work, ignore_errors=True)
    return {"counts": counts, "failures": failures}


def _signature(o: Outcome) -> str:
    first = o.why or o.stderr
    first = re.sub(r"/tmp/\S+", "F", first)
    first = re.sub(r"\d+", "N", first)
    return first[:160]


def main(argv: list[str]) -> int:
    import argparse
    import time

    ap = argparse.ArgumentParser()
    ap.add_argument("count", type=int, nargs="?", default=2000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--show", type=int, default=3)
    ap.add_argument("--dump", type=Path, help="write each failing mutant into this folder")
    args = ap.parse_args(argv)
    t0 = time.time()
    res = run(args.count, args.seed)
    groups: dict[str, list] = {}
    for f in res["failures"]:
        groups.setdefault(_signature(f[5]), []).append(f)
    for sig, items in sorted(groups.items(), key=lambda kv: -len(kv[1])):
        print(f"{len(items):5d}  {sig}")
        for k, s, files, what, to, o in items[:args.show]:
            print(f"         #{k} {s.name} -> {to}: {what}")
            if args.dump:
                d = args.dump / f"m{k}"
                for rel, data in files.items():
                    (d / rel).parent.mkdir(parents=True, exist_ok=True)
                    (d / rel).write_bytes(data)
                (d / "WHAT").write_text(f"{s.name} -> {to} (main {s.main}, from {s.fmt}): {what}\n{o.stderr}\n")
    print(f"{res['counts']} in {time.time() - t0:.0f} s")
    return 0 if not res["failures"] else 1


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.exit(main(sys.argv[1:]))
