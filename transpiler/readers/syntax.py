"""The generic syntax reader: a scene file in a general syntax (JSON) -> native tree, shaped by the `read` entry
of the format's rule header (rules/<id>.yaml `declare.read`), so that a format written in such a syntax needs no
reader of its own.

The header says which top-level keys hold which node kinds (`sections`: a list makes one node per item, an
object one node; one key may give several nodes, each taking its `keys`, the first the rest), which key holds
an object's type (`type_key`) and name (`id_key`; the id of the kinds listed in `named`), which types of a section are another kind (`kinds`), which
keys of an object move into an emitter child (`emitter`), which keys name or hold another node (`children`: a
string is a reference by name, an object an inline node; `params`: the same, kept as a parameter), and which
keys may hold a texture (`textures`: a string is an image file, an object a texture of its type). Every other
value stays a parameter: numbers and arrays of numbers flagged `untyped` (the rules' types say whether three
numbers are a colour or a point, as for LuxCore), booleans, strings, and objects as dicts (for the rules'
expressions, `transform.position`). Locations are the line of each object's first key.
"""
from __future__ import annotations

import json
import re
from bisect import bisect_right
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import Loc, ParseError
from ..inputs import read_bytes
from ..native import NativeScene, Node, Param


class _Lines:
    """Line numbers of offsets in the text, for the location of each object (JSON keeps none)."""

    def __init__(self, text: str, file: str):
        self.starts = [0] + [m.end() for m in re.finditer("\n", text)]
        self.text, self.file, self.at = text, file, 0

    def find(self, key: str) -> Loc:
        """The location of the next occurrence of `"key"` after the last one found (document order)."""
        i = self.text.find(json.dumps(key), self.at)
        if i < 0:
            return Loc(self.file)
        self.at = i + 1
        line = bisect_right(self.starts, i)
        return Loc(self.file, line, i - self.starts[line - 1] + 1)


def read(path: str | Path, fmt: str, spec: dict) -> NativeScene:
    """Read `path` as the syntax `spec["syntax"]` (json) into a NativeScene of format `fmt`, shaped by `spec`."""
    path = Path(path)
    if not path.is_file():
        raise ParseError(f"cannot read scene file: {path} does not exist", Loc(str(path)))
    text = read_bytes(path).decode("utf-8", "replace")
    try:
        doc = json.loads(text, parse_constant=_refuse)
    except json.JSONDecodeError as exc:
        raise ParseError(f"JSON syntax: {exc.msg}", Loc(str(path), exc.lineno, exc.colno)) from None
    if not isinstance(doc, dict):
        raise ParseError("the scene is not a JSON object", Loc(str(path), 1, 1))
    native = NativeScene(format=fmt, source=path, files=[path])
    _Builder(native, spec, _Lines(text, str(path))).run(doc)
    return native


def _refuse(name: str) -> Any:
    raise ParseError(f"non-finite number {name} in the scene", None)


class _Builder:
    def __init__(self, native: NativeScene, spec: dict, lines: _Lines):
        self.native, self.spec, self.lines = native, spec, lines
        self.type_key = spec.get("type_key", "type")
        self.id_key = spec.get("id_key", "name")
        self.textures = set(spec.get("textures") or ())
        # type -> keys whose string is a file name, not an image texture (an environment light's map)
        self.files = {t: set(keys) for t, keys in (spec.get("files") or {}).items()}

    def run(self, doc: dict) -> None:
        for key, targets in (self.spec.get("sections") or {}).items():
            if key not in doc:
                continue
            value = doc[key]
            items = value if isinstance(value, list) else [value]
            for item in items:
                if not isinstance(item, dict):
                    raise ParseError(f"{key}: expected objects, got {type(item).__name__}", self.lines.find(key))
                loc = self.lines.find(next(iter(item))) if item else Loc(self.lines.file)
                for target in targets if isinstance(targets, list) else [targets]:
                    self.native.nodes.append(self.node(item, target, targets, loc))

    def node(self, obj: dict, target: dict, siblings: Any = None, loc: Loc | None = None) -> Node:
        """One node of `target["kind"]` from a JSON object (its `keys` only, or every key its siblings leave),
        located at `loc` (else at the object's first key, found after the last one located)."""
        if loc is None:
            loc = self.lines.find(next(iter(obj))) if obj else Loc(self.lines.file)
        kind = target["kind"]
        typ = target.get("type") or str(obj.get(self.type_key, target.get("default_type", "")))
        kind = (target.get("kinds") or {}).get(typ, kind)
        keys = target.get("keys")
        if keys is None and isinstance(siblings, list):
            taken = {k for s in siblings if s is not target for k in s.get("keys") or ()}
            keys = [k for k in obj if k not in taken]
        elif keys is None:
            keys = list(obj)
        node = Node(kind=kind, type=typ, loc=loc)
        if target.get("type") is None:
            keys = [k for k in keys if k != self.type_key]
        if self.id_key in obj and target.get("type") is None and isinstance(obj[self.id_key], str):
            # Only what other objects refer to by name (`named`) takes it as its id, so that a primitive named as
            # its bsdf is no second target of that name; another object's name is kept in `extra`.
            if kind in self.spec.get("named", ("material", "medium", "texture")):
                node.id = obj[self.id_key]
            else:
                node.extra["name"] = obj[self.id_key]
        keys = [k for k in keys if k != self.id_key or target.get("type") is not None]
        emitter = self.spec.get("emitter") or {}
        children = self.spec.get("children") or {}
        lit = {k: obj[k] for k in keys if k in emitter.get("keys", ()) and k in obj}
        if lit and kind == "shape":
            light = Node(kind="light", type=emitter.get("type", "area"), loc=loc)
            for k, v in lit.items():
                light.params[k] = self.param(k, v, loc)
            node.children["emitter"] = light
        for k in keys:
            if k not in obj or (k in lit and kind == "shape"):
                continue
            v = obj[k]
            if k in children and kind == "shape":
                role, ckind = children[k]["role"], children[k]["kind"]
                node.children[role] = self.node(v, {"kind": ckind}) if isinstance(v, dict) else str(v)
                continue
            node.params[k] = self.param(k, v, loc, typ)
        return node

    def param(self, key: str, v: Any, loc: Loc, typ: str = "") -> Param:
        refs = self.spec.get("params") or {}
        if isinstance(v, str) and key in self.files.get(typ, ()):
            return Param("string", v, loc)
        if key in refs and isinstance(v, str):
            return Param("ref", v, loc)
        if key in refs and isinstance(v, dict):
            return Param("node", self.node(v, {"kind": refs[key]}), loc)
        if key in self.textures and isinstance(v, str):
            tex = Node(kind="texture", type=self.spec.get("image_texture", "bitmap"), loc=loc)
            tex.params[self.spec.get("image_key", "file")] = Param("string", v, loc)
            return Param("node", tex, loc)
        if key in self.textures and isinstance(v, dict) and self.type_key in v:
            return Param("node", self.node(v, {"kind": "texture"}), loc)
        if isinstance(v, bool):
            return Param("bool", v, loc)
        if isinstance(v, int):
            return Param("integer", v, loc, {"untyped": True})
        if isinstance(v, float):
            return Param("float", v, loc, {"untyped": True})
        if isinstance(v, str):
            return Param("string", v, loc)
        if isinstance(v, list) and v and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            return Param("floats", np.asarray(v, dtype=np.float64), loc, {"untyped": True})
        if isinstance(v, list) and all(isinstance(x, str) for x in v):
            return Param("strings", list(v), loc)
        if isinstance(v, dict):
            return Param("dict", v, loc)
        return Param("json", v, loc)
