"""The structure Mitsuba 0.6's XML schema requires of a scene, as a table, and a validator for it.

Mitsuba 0.6 validates every scene file against its XML Schema before it loads it (mitsuba-renderer/mitsuba
src/librender/scenehandler.cpp, `setDoSchema(true)` with `data/schema/scene.xsd`), so a file that breaks the
schema is refused whatever its plugins. No Mitsuba 0.6 renderer runs here, so this table, written from that
schema, judges our Mitsuba 0.6 output: which children each element may have, which attributes it has (an
attribute the schema does not declare is an error, as in any XSD without `anyAttribute`), which are required,
and the lexical form of numbers (`xsd:double`, `xsd:integer`), booleans (`true`/`false`) and `$name`
parameters.
"""
from __future__ import annotations

import re
from pathlib import Path

from lxml import etree

# Property elements every object may hold (the schema's `objectGroup`).
_PROPS = ("integer", "float", "point", "vector", "boolean", "transform", "animation", "string", "spectrum",
          "rgb", "srgb", "blackbody", "default")

#: element -> the children it may have. Object elements also carry `type` (required), `name`, `id`.
CHILDREN: dict[str, tuple[str, ...]] = {
    "scene": ("sensor", "texture", "bsdf", "subsurface", "integrator", "emitter", "shape", "medium", "phase",
              "include", "null", "integer", "float", "boolean", "transform", "string", "spectrum", "rgb",
              "srgb", "blackbody", "alias", "default"),
    "sensor": _PROPS + ("sampler", "film", "ref", "medium"),
    "integrator": _PROPS + ("integrator", "sampler"),
    "emitter": _PROPS + ("texture", "emitter", "medium", "ref"),
    "shape": _PROPS + ("bsdf", "subsurface", "ref", "sensor", "emitter", "shape", "medium", "texture", "rfilter"),
    "subsurface": _PROPS + ("phase", "bsdf"),
    "medium": _PROPS + ("shape", "volume", "phase"),
    "volume": _PROPS + ("volume",),
    "bsdf": _PROPS + ("phase", "texture", "bsdf", "ref"),
    "texture": _PROPS + ("texture", "ref", "rfilter"),
    "phase": _PROPS + ("phase",),
    "film": _PROPS + ("rfilter",),
    # `sampler` and `rfilter` are the schema's generic `object`: properties only
    "sampler": _PROPS,
    "rfilter": _PROPS,
    "transform": ("translate", "rotate", "lookAt", "lookat", "scale", "matrix"),
    "animation": ("transform",),
}
_OBJECTS = {"sensor", "integrator", "emitter", "shape", "subsurface", "medium", "volume", "bsdf", "texture",
            "phase", "film", "sampler", "rfilter"}

# attribute kinds: "string", "double", "integer", "boolean"
_D, _I, _B, _S = "double", "integer", "boolean", "string"
#: element -> {attribute: (kind, required)}. Inside `animation`, `transform` takes `time` instead of `name`.
ATTRIBUTES: dict[str, dict[str, tuple[str, bool]]] = {
    **{k: {"type": (_S, True), "name": (_S, False), "id": (_S, False)} for k in _OBJECTS},
    "scene": {"version": (_S, False)},
    "ref": {"id": (_S, True), "name": (_S, False)},
    "null": {"id": (_S, True)},
    "float": {"name": (_S, True), "value": (_D, True)},
    "integer": {"name": (_S, True), "value": (_I, True)},
    "boolean": {"name": (_S, True), "value": (_B, True)},
    "string": {"name": (_S, True), "value": (_S, True)},
    "srgb": {"name": (_S, True), "value": (_S, True)},
    "default": {"name": (_S, True), "value": (_S, True)},
    "rgb": {"name": (_S, True), "value": (_S, True), "intent": (_S, False)},
    "spectrum": {"name": (_S, True), "filename": (_S, False), "value": (_S, False), "intent": (_S, False)},
    "blackbody": {"name": (_S, True), "temperature": (_S, True), "scale": (_D, False)},
    "point": {"name": (_S, True), "x": (_D, True), "y": (_D, True), "z": (_D, True)},
    "vector": {"name": (_S, True), "x": (_D, True), "y": (_D, True), "z": (_D, True)},
    "include": {"filename": (_S, True)},
    "alias": {"id": (_S, True), "as": (_S, True)},
    "transform": {"name": (_S, True)},
    "animation": {"name": (_S, True)},
    "translate": {"x": (_D, False), "y": (_D, False), "z": (_D, False)},
    "scale": {"x": (_D, False), "y": (_D, False), "z": (_D, False), "value": (_D, False)},
    "rotate": {"x": (_D, False), "y": (_D, False), "z": (_D, False), "angle": (_D, True)},
    "lookAt": {"origin": (_S, True), "target": (_S, True), "up": (_S, False)},
    "lookat": {"origin": (_S, True), "target": (_S, True), "up": (_S, False)},
    "matrix": {"value": (_S, True)},
}
_ANIMATION_TRANSFORM = {"time": (_D, True)}

# XML Schema 1.0 lexical spaces (after whitespace collapsing) and the schema's `$.+` parameter pattern.
_DOUBLE = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?|-?INF|NaN")
_INTEGER = re.compile(r"[+-]?\d+")
_PARAM = re.compile(r"\$.+", re.S)


def _value_ok(kind: str, value: str) -> bool:
    if kind == _S:
        return True
    if _PARAM.fullmatch(value):
        return True
    if kind == _B:  # a restriction of xsd:string: no whitespace is collapsed
        return value in ("true", "false")
    collapsed = " ".join(value.split())
    return bool((_DOUBLE if kind == _D else _INTEGER).fullmatch(collapsed))


def validate_tree(root: etree._Element, source: str = "") -> list[str]:
    """Every way the tree breaks the schema's structure, as `source:line: message` strings (empty: valid)."""
    problems: list[str] = []

    def say(el: etree._Element, message: str) -> None:
        problems.append(f"{source}:{el.sourceline}: {message}")

    if root.tag != "scene":
        say(root, f"the root element is <{root.tag}>, not <scene>")
        return problems

    def walk(el: etree._Element, parent: str | None) -> None:
        tag = el.tag
        attributes = _ANIMATION_TRANSFORM if (tag == "transform" and parent == "animation") else ATTRIBUTES[tag]
        for name, value in el.attrib.items():
            spec = attributes.get(name)
            if spec is None:
                say(el, f"<{tag}> has no attribute {name!r}")
            elif not _value_ok(spec[0], value):
                say(el, f"<{tag}> attribute {name}={value!r} is not an xsd:{spec[0]}")
        for name, (_, required) in attributes.items():
            if required and name not in el.attrib:
                say(el, f"<{tag}> lacks its required attribute {name!r}")
        if el.text and el.text.strip():
            say(el, f"<{tag}> holds text {el.text.strip()[:20]!r}")
        allowed = CHILDREN.get(tag, ())
        for child in el:
            if not isinstance(child.tag, str):  # comments and processing instructions
                if child.tail and child.tail.strip():
                    say(el, f"<{tag}> holds text {child.tail.strip()[:20]!r}")
                continue
            if child.tag not in allowed:
                say(child, f"<{child.tag}> is not allowed inside <{tag}>")
            elif child.tag in ATTRIBUTES:
                walk(child, tag)
            if child.tail and child.tail.strip():
                say(el, f"<{tag}> holds text {child.tail.strip()[:20]!r}")

    walk(root, None)
    return problems


def validate_file(path: str | Path) -> list[str]:
    """Validate a Mitsuba 0.6 scene file and the files it includes (resolved from the main file's folder, as
    Mitsuba 0.6's file resolver does); a file that is not well-formed XML is one problem."""
    path = Path(path)
    parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=True)
    problems: list[str] = []
    todo, seen = [path], set()
    while todo:
        p = todo.pop(0)
        if p.resolve() in seen:
            continue
        seen.add(p.resolve())
        try:
            root = etree.parse(str(p), parser).getroot()
        except (OSError, etree.XMLSyntaxError) as exc:
            problems.append(f"{p}: {' '.join(str(exc).split())}")
            continue
        problems += validate_tree(root, str(p))
        for inc in root.iter("include"):
            name = inc.get("filename")
            if name:
                todo.append(path.parent / name)
    return problems
