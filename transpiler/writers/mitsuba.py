"""Mitsuba XML writer: nests the exported native tree the way Mitsuba expects
(film and sampler inside the sensor, rfilter inside the film, emitters inside
shapes) and renders templates/mitsuba-0.6.xml.j2 with XML autoescaping.

One writer serves 0.6 and 3: what to write was decided by each version's rule table;
the only syntax that differs is the name of an object's transform and the blackbody
tag (0.6 `<blackbody>`, 3 a `<spectrum type="blackbody">` plugin; 0.6 src/librender/scenehandler.cpp, 3 src/spectra/blackbody.cpp)."""
from __future__ import annotations

from contextvars import ContextVar
from dataclasses import dataclass
from typing import Any

import numpy as np
from markupsafe import Markup, escape

from ..errors import ConversionError
from ..native import NativeScene, Node, Param
from .common import _C0, comment_text, environment, has_controls, num, nums, value_kind

_TAGS = {"camera": "sensor", "film": "film", "sampler": "sampler", "filter": "rfilter", "integrator": "integrator",
         "material": "bsdf", "texture": "texture", "medium": "medium", "light": "emitter", "shape": "shape"}


# How `$` is written in an attribute: Mitsuba substitutes `$name` in every attribute value; Mitsuba 3 reads `\$` as
# a plain `$` (src/core/xml.cpp), Mitsuba 0.6 has no escape and refuses any `$` left after substitution
# (src/librender/scenehandler.cpp), so there a `$` is written as `_`.
_DOLLAR: ContextVar[str] = ContextVar("dollar", default="_")
# XML 1.0 holds no C0 control character but tab, newline and return, and an attribute's newline, return or tab is
# read back as a space unless written as a character reference (XML 1.0 section 3.3.3, attribute-value
# normalisation).
_XML_CONTROLS = {"\t": "&#9;", "\n": "&#10;", "\r": "&#13;"}


def _attr(s: Any) -> Markup:
    """An attribute value: XML-escaped, `$` as the version reads it, a tab, newline or return as a character reference,
    another control character (none is XML) as `_`."""
    text = escape(str(s))
    if "$" in text:
        text = Markup(text.replace("$", _DOLLAR.get()))
    if has_controls(text):
        text = Markup("".join(_XML_CONTROLS.get(c) or ("_" if c in _C0 else c) for c in text))
    return text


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


def _blackbody_plugin(n: str, v: dict) -> str:
    """Mitsuba 3's blackbody: a spectrum plugin with a temperature and no scale (src/spectra/blackbody.cpp).
    A scaled blackbody was sampled into a spectrum by the rule table's value converter."""
    if float(v.get("scale", 1.0)) != 1.0:
        raise ConversionError("Mitsuba 3's blackbody has no scale; the rule table must sample it")
    return (f'<spectrum{n} type="blackbody"><float name="temperature" value="{num(v["blackbody"])}"/>'
            f'</spectrum>')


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
_TYPED_3 = {**_TYPED, "blackbody": _blackbody_plugin}


@dataclass(frozen=True)
class _Syntax:
    transform: str          # the property name of an object's transform
    typed: dict             # typed value kind -> XML


_SYNTAX = {"0": _Syntax("toWorld", _TYPED), "3": _Syntax("to_world", _TYPED_3)}


def _syntax(version: str) -> _Syntax:
    major = version.split(".")[0]
    return _SYNTAX["3" if int(major) >= 2 else "0"]


def prop(name: str, p: Param, indent: str, syntax: _Syntax = _SYNTAX["0"]) -> str:
    """One property element."""
    slot, v = p.type, p.value
    n = _name(name)
    if isinstance(v, dict) and "native" in v:
        slot, v = v["native"], v["value"]
    if isinstance(v, Node):
        return str(element(v, indent, with_id=False, syntax=syntax))
    if isinstance(v, dict):
        kind = value_kind(v)
        if kind not in syntax.typed:
            raise ConversionError(f"property {name!r}: cannot write a {kind} value in Mitsuba XML")
        return indent + syntax.typed[kind](n, v)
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


def element(node: Node, indent: str = "\t", nested: dict[str, list[Node]] | None = None, with_id: bool = True,
            syntax: _Syntax = _SYNTAX["0"]) -> Markup:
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
        lines.append(prop(k, p, inner, syntax))
    if node.transform is not None:
        lines.append(prop(syntax.transform, Param("matrix", node.transform), inner, syntax))
    for child in (nested or {}).get(node.kind, []):
        lines.append(str(element(child, inner, nested, with_id=False, syntax=syntax)))
    if "bsdf" in node.children:
        lines.append(f'{inner}<ref id="{_attr(node.children["bsdf"])}"/>')
    for role in ("interior", "exterior"):
        if role in node.children:
            lines.append(f'{inner}<ref name="{role}" id="{_attr(node.children[role])}"/>')
    if "object" in node.children:
        lines.append(f'{inner}<ref id="{_attr(node.children["object"])}"/>')
    if "emitter" in node.children:
        lines.append(str(element(node.children["emitter"], inner, with_id=False, syntax=syntax)))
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
    syntax = _syntax(version)

    def element_in(node: Node, indent: str = "\t", nested: dict | None = None, with_id: bool = True) -> Markup:
        return element(node, indent, nested, with_id, syntax)
    token = _DOLLAR.set("\\$" if syntax is _SYNTAX["3"] else "_")
    try:
        return template.render(scene=scene, source=comment_text(source), version=version, element=element_in,
                               nested=sensor_nested, Markup=Markup, attr=_attr)
    finally:
        _DOLLAR.reset(token)
