"""LuxRender 1.x writer: the exported native tree as three files, the way Lux exporters lay a scene out
(LuxRender/Lux core/luxparse.y): `<stem>.lxs` (camera, film, sampler, integrators, lights, with `Include` lines inside the world
block), `<stem>-Materials.lxm` (textures, materials, volumes) and `<stem>-Geometry.lxo` (shapes, objects,
instances). Syntax lives in templates/luxrender.lxs.j2 and in `param()`: Lux's `color` type, quoted bools,
texture references, no rgb/spectrum/blackbody types (core/paramset.cpp)."""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ConversionError
from ..native import NativeScene, Node, Param
from . import pbrt as _pbrt
from .common import _C0, comment_text, environment, has_controls, num, nums, value_kind

# The string escapes of LuxRender 1.x (LuxRender/Lux core/luxlex.l) and of LuxCore's .lxs parser
# (LuxCoreRender/LuxCore src/luxcore/luxparser/luxlex.l): \n \t \r \b \f \" \\ and \ddd, three decimal digits.
_ESCAPES = {"\\": "\\\\", '"': '\\"', "\n": "\\n", "\t": "\\t", "\r": "\\r", "\b": "\\b", "\f": "\\f"}
# Include takes its file name raw, of these characters only (LuxRender/Lux core/pbrtlex.l and core/luxlex.l,
# INCL_FILE; the later lexer adds ' \ and :).
_INCLUDE_NAME = re.compile(r"[^-a-zA-Z_.0-9/ ]")


def _string(s: str) -> str:
    """A quoted Lux string: backslash, quote and the C escapes escaped, another control character as `\\ddd`."""
    s = str(s)
    if "\\" not in s and '"' not in s and not has_controls(s):
        return '"' + s + '"'
    return '"' + "".join(_ESCAPES.get(c) or (f"\\{ord(c):03d}" if c in _C0 else c) for c in s) + '"'


def file_stem(stem: str) -> str:
    """The stem of the three output files: an `Include` names two of them, so every character Lux 1.x cannot read
    in an Include file name is `_`."""
    return _INCLUDE_NAME.sub("_", stem) or "scene"


MATERIALS_SUFFIX = "-Materials.lxm"
GEOMETRY_SUFFIX = "-Geometry.lxo"

_TYPED = {
    "texture": lambda n, x: f'"texture {n}" [{_string(x)}]',
    "ref": lambda n, x: f'"string {n}" [{_string(x)}]',
    "rgb": lambda n, x: f'"color {n}" [{nums(x)}]',
    "file": lambda n, x: f'"string {n}" [{_string(x)}]',
}


def param(name: str, p: Param) -> str:
    """One `"type name" [values]` pair in Lux 1.x syntax."""
    slot, v = p.type, p.value
    if isinstance(v, dict) and "native" in v:
        slot, v = v["native"], v["value"]
    if isinstance(v, dict):
        kind = value_kind(v)
        if kind not in _TYPED:
            raise ConversionError(f"parameter {name!r}: a {kind} value needs a rule converter for LuxRender")
        return _TYPED[kind](name, v[kind])
    if slot == "bool" or isinstance(v, (bool, np.bool_)):
        return f'"bool {name}" ["{"true" if v else "false"}"]'
    if slot in ("string", "file", "image", "material", "object"):
        if isinstance(v, (list, tuple)):
            return f'"string {name}" [{" ".join(_string(x) for x in v)}]'
        return f'"string {name}" [{_string(v)}]'
    if slot == "texture":
        return f'"texture {name}" [{_string(v)}]'
    if slot in ("spectrum", "rgb", "blackbody_color", "spectrum_color"):
        a = np.asarray(v, dtype=np.float64).reshape(-1)
        if a.size == 1:
            a = np.repeat(a, 3)
        return f'"color {name}" [{nums(a)}]'
    if slot in ("integer", "integers"):
        return f'"integer {name}" [{nums(v, integer=True)}]'
    if slot in ("float_texture", "float", "floats"):
        return f'"float {name}" [{num(v) if np.ndim(v) == 0 else nums(v)}]'
    if slot in ("point", "vector", "normal"):
        return f'"{slot} {name}" [{nums(v)}]'
    if isinstance(v, (int, np.integer)):
        return f'"integer {name}" [{int(v)}]'
    if isinstance(v, (float, np.floating)):
        return f'"float {name}" [{num(v)}]'
    raise ConversionError(f"parameter {name!r}: no LuxRender syntax for slot {slot!r}")


def params(node: Node, skip: tuple[str, ...] = ()) -> str:
    floats = node.kind == "texture" and node.extra.get("datatype") == "float"
    return "\n    ".join(param(k, _float_of(p) if floats else p) for k, p in node.params.items() if k not in skip)


def _float_of(p: Param) -> Param:
    """A colour slot of a float texture (band tex1.., mix tex1/tex2) in Lux's float syntax: the colour's mean
    (Lux reads a float texture's operands as floats, core/context.cpp Context::Texture)."""
    v = p.value
    if p.type == "spectrum" and isinstance(v, dict) and "rgb" in v:
        return Param("float", float(np.mean(v["rgb"])), p.loc)
    if p.type == "spectrum" and isinstance(v, (int, float)) and not isinstance(v, bool):
        return Param("float", float(v), p.loc)
    return p


def camera_transform(ctm: Any) -> str:
    """The camera CTM (world-to-camera) as Lux's `LookAt` (camera x = cross(dir, up): CTM = Scale(-1,1,1) x
    pbrt's look-at matrix, core/context.cpp Context::LookAt), or `Scale -1 1 1` + `LookAt` for a mirrored (pbrt-style) frame,
    else as a `Transform` matrix."""
    ctm = np.asarray(ctm, dtype=np.float64)
    flip = np.diag([-1.0, 1.0, 1.0, 1.0])
    for prefix, pre in (("", flip), ("Scale -1 1 1\n", np.eye(4))):
        look = _pbrt._as_look_at(pre @ ctm)
        if look is not None:
            return prefix + look
    return f"Transform {_pbrt.matrix(ctm)}"


def write(native: NativeScene, source: str, stem: str | None = None) -> list[tuple[str, str]]:
    """The three files as (suffix, text) pairs, the .lxs first (api.save() prefixes the scene's stem)."""
    stem = stem or Path(source).stem
    env = environment(False)
    scene = _pbrt.layout(native)
    ctx = dict(scene=scene, source=comment_text(source), params=params, matrix=_pbrt.matrix, string=_string,
               camera_transform=camera_transform, num=num,
               is_identity=lambda m: m is None or np.allclose(m, np.eye(4), rtol=0, atol=0),
               materials_file=stem + MATERIALS_SUFFIX, geometry_file=stem + GEOMETRY_SUFFIX)
    out = []
    for part, suffix in (("main", ".lxs"), ("materials", MATERIALS_SUFFIX), ("geometry", GEOMETRY_SUFFIX)):
        out.append((suffix, env.get_template("luxrender.lxs.j2").render(part=part, **ctx)))
    return out
