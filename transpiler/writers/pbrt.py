"""pbrt writer: lays the exported native tree out as pbrt's options block and
world block, and renders templates/<dialect>.pbrt.j2 (pbrt-v3 or pbrt-v4). Syntax lives in the
template and in `param()`; what to write was decided by the rule table."""
from __future__ import annotations

from typing import Any

import numpy as np

from .. import transforms
from ..errors import ConversionError
from ..native import NativeScene, Node, Param
from .common import _C0, comment_text, environment, has_controls, num, nums, value_kind

_INT_SLOTS = {"integer", "integers"}


# pbrt's escapes: pbrt-v3 src/core/parser.cpp decodeEscaped, pbrt-v4 src/pbrt/parser.cpp (the same set).
_ESCAPES = {"\\": "\\\\", '"': '\\"', "\n": "\\n", "\r": "\\r", "\t": "\\t", "\b": "\\b", "\f": "\\f"}


def _string(s: str) -> str:
    """A quoted pbrt string: a backslash, quote, newline, return, tab, backspace or form feed escaped as pbrt's
    parsers decode them; another control character, which pbrt cannot read in a string, as `_`."""
    s = str(s)
    if "\\" not in s and '"' not in s and not has_controls(s):
        return '"' + s + '"'
    return '"' + "".join(_ESCAPES.get(c) or ("_" if c in _C0 else c) for c in s) + '"'


# pbrt syntax for each canonical typed value (blackbody and named spectra are converted by rules first).
_TYPED = {
    "texture": lambda n, x: f'"texture {n}" {_string(x)}',
    "ref": lambda n, x: f'"string {n}" {_string(x)}',
    "rgb": lambda n, x: f'"rgb {n}" [ {nums(x)} ]',
    "spectrum": lambda n, x: f'"spectrum {n}" [ {nums(x)} ]',
    "spectrum_file": lambda n, x: f'"spectrum {n}" {_string(x)}',
    "file": lambda n, x: f'"string {n}" {_string(x)}',
}


# Type names of geometric slots per dialect: pbrt-v4 knows only point3/vector3 (paramdict.cpp ParameterTypeTraits).
_GEOMETRIC = {
    "pbrt-v3": {"point": "point", "vector": "vector", "normal": "normal", "point2": "point2", "float": "float"},
    "pbrt-v4": {"point": "point3", "vector": "vector3", "normal": "normal", "point2": "point2", "float": "float"},
}


def param(name: str, p: Param, dialect: str = "pbrt-v3") -> str:
    """One `"type name" [ values ]` pair of a pbrt parameter list."""
    slot, v = p.type, p.value
    if isinstance(v, dict) and "native" in v:
        slot, v = v["native"], v["value"]
    if isinstance(v, dict):
        kind = value_kind(v)
        if kind not in _TYPED:
            raise ConversionError(f"parameter {name!r}: a {kind} value needs a rule converter for {dialect}")
        return _TYPED[kind](name, v[kind])
    if slot == "bool":
        return f'"bool {name}" "{"true" if v else "false"}"' if dialect == "pbrt-v3" else f'"bool {name}" {"true" if v else "false"}'
    if slot in ("string", "file", "image", "material", "object"):
        if isinstance(v, (list, tuple)):
            return f'"string {name}" [ {" ".join(_string(x) for x in v)} ]'
        return f'"string {name}" {_string(v)}'
    if slot == "texture":
        return f'"texture {name}" {_string(v)}'
    if slot in ("spectrum", "rgb"):
        a = np.asarray(v, dtype=np.float64).reshape(-1)
        if a.size == 1:
            a = np.repeat(a, 3)
        return f'"rgb {name}" [ {nums(a)} ]'
    if slot == "float_texture":
        return f'"float {name}" [ {num(v)} ]'
    if slot == "blackbody":
        return f'"blackbody {name}" [ {nums(v)} ]'
    if slot in _INT_SLOTS:
        return f'"integer {name}" [ {nums(v, integer=True)} ]'
    if slot == "floats":
        return f'"float {name}" [ {nums(v)} ]'
    if slot == "named":
        return f'"spectrum {name}" {_string(v)}'
    if slot in ("point", "vector", "normal", "point2", "float"):
        tname = _GEOMETRIC.get(dialect, _GEOMETRIC["pbrt-v3"])[slot]
        if np.ndim(v) == 0:
            return f'"{tname} {name}" [ {num(v)} ]'
        return f'"{tname} {name}" [ {nums(v)} ]'
    raise ConversionError(f"parameter {name!r}: no pbrt syntax for slot {slot!r}")


def params(node: Node, dialect: str = "pbrt-v3") -> str:
    return " ".join(param(k, p, dialect) for k, p in node.params.items())


def matrix(m: Any) -> str:
    return "[ " + nums(transforms.to_column_major(np.asarray(m, dtype=np.float64))) + " ]"


def camera_transform(ctm: Any) -> str:
    """The camera's CTM as `LookAt`, or `Scale -1 1 1` + `LookAt` (the form checked by rendering against
    Mitsuba, docs/canonical.md section 4), when it is one of those; otherwise as a `Transform` matrix."""
    ctm = np.asarray(ctm, dtype=np.float64)
    flip = np.diag([-1.0, 1.0, 1.0, 1.0])
    for prefix, pre in (("", np.eye(4)), ("Scale -1 1 1\n", flip)):
        look = _as_look_at(pre @ ctm)
        if look is not None:
            return prefix + look
    return f"Transform {matrix(ctm)}"


def _as_look_at(camera_from_world: np.ndarray) -> str | None:
    try:
        world = transforms.inverse(camera_from_world)
    except ValueError:
        return None
    r = world[:3, :3]
    if not (transforms.is_rigid(world, 1e-9) and transforms.det(r) > 0 and np.allclose(world[3], [0, 0, 0, 1])):
        return None
    eye, d, up = world[:3, 3], r[:, 2], r[:, 1]
    # Two inversions leave ~1e-16 noise; 15 significant digits keep every real digit.
    tidy = [np.array([float(f"{x:.15g}") for x in v]) for v in (eye, eye + d, up)]
    try:
        rebuilt = transforms.inverse(transforms.look_at_to_world(*tidy))
    except ValueError:  # an eye so far out that eye + dir rounds to eye (1e20): the matrix form says it
        return None
    if not np.allclose(rebuilt, camera_from_world, rtol=1e-9, atol=1e-9):
        return None
    return "LookAt " + "  ".join(nums(v) for v in tidy)


def layout(native: NativeScene) -> dict:
    """Group nodes the way a pbrt file orders them."""
    by_kind: dict[str, list[Node]] = {}
    for n in native.nodes:
        by_kind.setdefault(n.kind, []).append(n)
    first = {k: v[0] for k, v in by_kind.items() if k in ("camera", "film", "sampler", "filter", "integrator", "accelerator")}
    shapes = by_kind.get("shape", [])
    objects: dict[str, list[Node]] = {}
    for s in shapes:
        if "object" in s.extra:
            objects.setdefault(s.extra["object"], []).append(s)
    media = by_kind.get("medium", [])
    camera = first.get("camera")
    # pbrt-v4 looks the camera's medium up when WorldBegin starts the scene (src/pbrt/scene.cpp BasicScene::SetOptions
    # -> GetMedium: "medium is not defined"), so a medium the camera sits in is defined before WorldBegin.
    used = {camera.children.get(r) for r in ("interior", "exterior")} if camera is not None else set()
    camera_media = [m for m in media if m.id in used]
    return {
        **first,
        "textures": by_kind.get("texture", []),
        "materials": by_kind.get("material", []),
        "media": media,
        "camera_media": camera_media,
        "world_media": [m for m in media if m not in camera_media],
        "lights": by_kind.get("light", []),
        "shapes": [s for s in shapes if "object" not in s.extra],
        "objects": objects,
        "instances": by_kind.get("instance", []),
    }


def write(native: NativeScene, source: str, dialect: str = "pbrt-v3") -> str:
    env = environment(False)
    template = env.get_template(f"{dialect}.pbrt.j2")
    return template.render(
        scene=layout(native), source=comment_text(source),
        params=lambda n: params(n, dialect), matrix=matrix, string=_string, camera_transform=camera_transform,
        is_identity=lambda m: m is None or np.allclose(m, np.eye(4), rtol=0, atol=0),
    )
