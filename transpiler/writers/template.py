"""The generic writer: a format's template plus the `syntax` table of its rule header.

A format declared with `write: {template: NAME}` (rules/<id>.yaml) is written by rendering templates/NAME with the
exported native tree; the template lays out the structure (which node goes where) and the Jinja filters below
write every value as the `syntax` table says: numbers (shortest text that reads back to the same double, never a
non-finite one), booleans, strings and their escaping, arrays, colours, matrices and their layout, references,
file paths, and textures inlined as objects. No Python here knows any format; a format whose syntax these kinds
cannot say keeps its own writer module.
"""
from __future__ import annotations

import json
from typing import Any, Iterator

import numpy as np

from ..errors import ConversionError
from ..native import NativeScene, Node, Param
from .common import comment_text, environment, num

_DEFAULTS: dict[str, Any] = {
    "bool": ["false", "true"],
    "string": {"quote": '"', "escape": "json"},
    "array": {"open": "[", "sep": ", ", "close": "]"},
    "object": {"open": "{", "sep": ", ", "close": "}", "pair": ": ", "type_key": "type"},
    "rgb": "array",
    "spectrum": "refuse",
    "matrix": {"layout": "row-major"},
    "reference": "string",
    "file": "string",
    "texture": "inline",
}


class Syntax:
    """How each value kind is written, from a rule header's `syntax` table over the defaults above."""

    def __init__(self, table: dict, scene: NativeScene):
        self.table = {**_DEFAULTS, **{k: v for k, v in table.items() if k != "note"}}
        self.by_id = {n.id: n for n in scene.nodes if n.id}

    def string(self, s: Any) -> str:
        spec = self.table["string"]
        text = str(s)
        if spec.get("escape", "json") == "json":
            return json.dumps(text, ensure_ascii=False)
        q = spec.get("quote", '"')
        return f"{q}{text}{q}"

    def number(self, v: Any) -> str:
        return num(v)

    def boolean(self, v: Any) -> str:
        return self.table["bool"][1 if v else 0]

    def array(self, items: list[str]) -> str:
        a = self.table["array"]
        return a["open"] + a["sep"].join(items) + a["close"]

    def numbers(self, v: Any) -> str:
        flat = np.asarray(v, dtype=np.float64).reshape(-1)
        return self.array([num(x) for x in flat.tolist()])

    def matrix(self, m: Any) -> str:
        """A 4x4 (column-vector convention, p' = M p) as 16 numbers, rows first or columns first."""
        a = np.asarray(m, dtype=np.float64).reshape(4, 4)
        if self.table["matrix"].get("layout") == "column-major":
            a = a.T
        return self.numbers(a)

    def rgb(self, c: Any) -> str:
        c = [float(x) for x in np.asarray(c, dtype=np.float64).reshape(-1)]
        if len(c) == 1:
            c = c * 3
        if self.table["rgb"] == "gray_or_array" and c[0] == c[1] == c[2]:
            return num(c[0])
        return self.numbers(c)

    def obj(self, pairs: list[tuple[str, str]]) -> str:
        o = self.table["object"]
        return o["open"] + o["sep"].join(f"{self.string(k)}{o['pair']}{v}" for k, v in pairs) + o["close"]

    def node(self, n: Node) -> str:
        """A node written inline as an object: its type, then its parameters."""
        return self.obj([(self.table["object"]["type_key"], self.string(n.type)), *self.params(n)])

    def params(self, n: Node) -> list[tuple[str, str]]:
        """The written parameters of `n`; one with no value (a reference the exporter could not write, reported
        there) is left out."""
        return [(k, self.value(p)) for k, p in n.params.items() if p.value is not None]

    def value(self, p: Any) -> str:
        """One parameter (a Param or a bare value) in the format's syntax."""
        slot, v = (p.type, p.value) if isinstance(p, Param) else (None, p)
        if isinstance(v, dict) and "native" in v:
            slot, v = v["native"], v["value"]
        if isinstance(v, Node):
            return self.node(v)
        if isinstance(v, dict):
            if "rgb" in v:
                return self.rgb(v["rgb"])
            if "texture" in v:
                target = self.by_id.get(v["texture"])
                if self.table["texture"] == "inline" and target is not None:
                    return self.node(target)
                return self.string(v["texture"])
            for key in ("ref", "medium"):
                if key in v:
                    return self.string(v[key])
            if "file" in v:
                return self.string(v["file"])
            raise ConversionError(f"cannot write a {next(iter(v), '?')} value in this format")
        if isinstance(v, (bool, np.bool_)):
            return self.boolean(v)
        if isinstance(v, str):
            return self.string(v)
        if isinstance(v, np.ndarray) and v.shape == (4, 4) or slot == "matrix":
            return self.matrix(v)
        if isinstance(v, (list, tuple, np.ndarray)):
            if len(v) and all(isinstance(x, str) for x in v):
                return self.array([self.string(x) for x in v])
            return self.numbers(v)
        if slot == "integer":
            return num(int(v))
        return self.number(v)


def write(native: NativeScene, source: str, stem: str, template: str, syntax: dict) -> str:
    """The scene text of `native` through templates/`template` and the header's `syntax` table."""
    s = Syntax(syntax, native)
    env = environment(False).overlay()
    env.filters.update(value=s.value, string=s.string, matrix=s.matrix, rgb=s.rgb, numbers=s.numbers,
                       node=s.node, comment=comment_text)

    def nodes(kind: str) -> list[Node]:
        return native.of_kind(kind)

    def single(kind: str) -> Node | None:
        found = native.of_kind(kind)
        return found[0] if found else None

    def pairs(*found: Node | None) -> Iterator[tuple[str, str]]:
        """The written parameters of one or more nodes, in order (a shape's and its emitter's)."""
        for n in found:
            if n is not None:
                yield from s.params(n)

    return env.get_template(template).render(scene=native, source=source, stem=stem, nodes=nodes, single=single,
                                             pairs=pairs, by_id=s.by_id, obj=s.obj)
