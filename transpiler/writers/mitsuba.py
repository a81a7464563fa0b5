"""Mitsuba XML writer: nests the exported native tree the way Mitsuba expects
(film and sampler inside the sensor, rfilter inside the film, emitters inside
shapes) and renders templates/mitsuba-0.6.xml.j2 with XML autoescaping."""
from __future__ import annotations

from typing import Any

import numpy as np
from markupsafe import Markup, escape

from ..errors import ConversionError
from ..native import NativeScene, Node, Param
from .common import environment, num, nums, value_kind

_TAGS = {"camera": "sensor", "film": "film", "sampler": "sampler", "filter": "rfilter", "integrator": "integrator",
         "material": "bsdf", "texture": "texture", "medium": "medium", "light": "emitter", "shape": "shape"}


def _attr(s: Any) -> Markup:
    return escape(str(s))


def _name(name: str) -> str:
    return "" if name.startswith("@") else f' name="{_attr(name)}"'


def _triple(v: Any) -> str:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.size == 1:
        a = np.repeat(a, 3)
    return ", ".join(nums(a).split(" "))


def _spectrum_pairs(v: dict) -> str:
    pairs = np.asarray(v["spectrum"], dtype=np.float64).reshape(-1, 2)
    return _attr(", ".join(f"{num(a)}:{num(b)}" for a, b in pairs))


# Mitsuba XML for each canonical typed value (n is the ` name="..."` attribute or nothing).
_TYPED = {
    "texture": lambda n, v: f'<ref{n} id="{_attr(v["texture"])}"/>',
    "ref": lambda n, v: f'<ref{n} id="{_attr(v["ref"])}"/>',
    "medium": lambda n, v: f'<ref{n} id="{_attr(v["medium"])}"/>',
    "rgb": lambda n, v: f'<rgb{n} value="{_triple(v["rgb"])}"/>',
    "spectrum": lambda n, v: f'<spectrum{n} value="{_spectrum_pairs(v)}"/>',
    "spectrum_file": lambda n, v: f'<spectrum{n} filename="{_attr(v["spectrum_file"])}"/>',
    "file": lambda n, v: f'<string{n} value="{_attr(v["file"])}"/>',
    "blackbody": lambda n, v: f'<blackbody{n} temperature="{num(v["blackbody"])}" scale="{num(v.get("scale", 1.0))}"/>',
}


def prop(name: str, p: Param, indent: str) -> str:
    """One property element."""
    slot, v = p.type, p.value
    n = _name(name)
    if isinstance(v, dict) and "native" in v:
        slot, v = v["native"], v["value"]
    if isinstance(v, Node):
        return str(element(v, indent, with_id=False))
    if isinstance(v, dict):
        kind = value_kind(v)
        if kind not in _TYPED:
            raise ConversionError(f"property {name!r}: cannot write a {kind} value in Mitsuba XML")
        return indent + _TYPED[kind](n, v)
    if slot == "object":
        return f'{indent}<ref id="{_attr(v)}"/>'
    if slot == "bool":
        return f'{indent}<boolean{n} value="{"true" if v else "false"}"/>'
    if slot in ("string", "file", "image", "material"):
        return f'{indent}<string{n} value="{_attr(v)}"/>'
    if slot == "integer":
        return f'{indent}<integer{n} value="{num(int(v))}"/>'
    if slot in ("float", "float_texture"):
        return f'{indent}<float{n} value="{num(v)}"/>'
    if slot in ("spectrum", "rgb"):
        return f'{indent}<rgb{n} value="{_triple(v)}"/>'
    if slot in ("point", "vector"):
        x, y, z = (num(c) for c in np.asarray(v, dtype=np.float64).reshape(3))
        return f'{indent}<{slot}{n} x="{x}" y="{y}" z="{z}"/>'
    if slot == "matrix":
        return f'{indent}<transform{n}>\n{indent}\t<matrix value="{nums(np.asarray(v, dtype=np.float64).reshape(16))}"/>\n{indent}</transform>'
    if slot == "texture":
        return f'{indent}<ref{n} id="{_attr(v)}"/>'
    raise ConversionError(f"property {name!r}: no Mitsuba syntax for slot {slot!r}")


def element(node: Node, indent: str = "\t", nested: dict[str, list[Node]] | None = None, with_id: bool = True) -> Markup:
    """One object element with its properties and nested objects."""
    tag = _TAGS.get(node.kind, node.kind)
    if node.kind == "instance":
        tag = "shape"
    head = f'{indent}<{tag} type="{_attr(node.type)}"'
    if with_id and node.id:
        head += f' id="{_attr(node.id)}"'
    lines = [head + ">"]
    inner = indent + "\t"
    for k, p in node.params.items():
        lines.append(prop(k, p, inner))
    if node.transform is not None:
        lines.append(prop("toWorld", Param("matrix", node.transform), inner))
    for child in (nested or {}).get(node.kind, []):
        lines.append(str(element(child, inner, nested, with_id=False)))
    if "bsdf" in node.children:
        lines.append(f'{inner}<ref id="{_attr(node.children["bsdf"])}"/>')
    for role in ("interior", "exterior"):
        if role in node.children:
            lines.append(f'{inner}<ref name="{role}" id="{_attr(node.children[role])}"/>')
    if "object" in node.children:
        lines.append(f'{inner}<ref id="{_attr(node.children["object"])}"/>')
    if "emitter" in node.children:
        lines.append(str(element(node.children["emitter"], inner, with_id=False)))
    lines.append(f"{indent}</{tag}>")
    return Markup("\n".join(lines))


def layout(native: NativeScene) -> dict:
    by_kind: dict[str, list[Node]] = {}
    for n in native.nodes:
        by_kind.setdefault(n.kind, []).append(n)
    first = {k: v[0] for k, v in by_kind.items() if k in ("camera", "film", "sampler", "filter", "integrator")}
    shapes = by_kind.get("shape", [])
    groups: dict[str, list[Node]] = {}
    for s in shapes:
        if "object" in s.extra:
            groups.setdefault(s.extra["object"], []).append(s)
    return {
        **first,
        "defs": by_kind.get("texture", []) + by_kind.get("material", []) + by_kind.get("medium", []),
        "lights": by_kind.get("light", []),
        "shapes": [s for s in shapes if "object" not in s.extra],
        "groups": groups,
        "instances": by_kind.get("instance", []),
    }


def write(native: NativeScene, source: str, version: str = "0.6.0") -> str:
    env = environment(True)
    template = env.get_template("mitsuba-0.6.xml.j2")
    scene = layout(native)
    # The sensor holds the sampler and film; the film holds the rfilter.
    film = scene.get("film")
    sensor_nested: dict[str, list[Node]] = {}
    if scene.get("camera") is not None:
        kids = [n for n in (scene.get("sampler"), film) if n is not None]
        sensor_nested["camera"] = kids
        if film is not None and scene.get("filter") is not None:
            sensor_nested["film"] = [scene["filter"]]
    return template.render(scene=scene, source=source, version=version, element=element, nested=sensor_nested,
                           Markup=Markup)
