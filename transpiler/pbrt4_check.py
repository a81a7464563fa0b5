"""Strict parameter check of a written pbrt-v4 file, as pbrt-v4 itself is strict.

pbrt-v4 stops with `"x": unused parameter.` for any parameter a directive does not
read, and with an error for a parameter of the wrong type (src/pbrt/paramdict.cpp
ReportUnused, checkParameterTypes). The set of parameters each
directive type reads is not written down twice: it is derived from the pbrt-v4
rule tables (every `rules/pbrt-v4*.yaml`), whose rules list each parameter pbrt-v4
reads, mapped, dropped or ignored on import. A parameter pbrt-v4 really reads but
the table omits is a gap in the table, to be fixed there.

`check_file(path)` parses the file with the pbrt-v4 reader and returns one line per
problem, located `file:line:col`; an empty list means pbrt-v4 would accept every
parameter.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from .engine.tables import load_table
from .errors import ParseError
from .native import Node, Param
from .readers.pbrt import read_pbrt

# Rule slot type -> the pbrt-v4 parameter types that may fill it.
_SLOT_TYPES: dict[str, frozenset[str]] = {
    "integer": frozenset({"integer"}), "integers": frozenset({"integer"}),
    "float": frozenset({"float"}), "floats": frozenset({"float"}),
    "bool": frozenset({"bool"}),
    "string": frozenset({"string"}), "strings": frozenset({"string"}),
    "file": frozenset({"string"}), "image": frozenset({"string"}),
    "material": frozenset({"string"}), "medium": frozenset({"string"}), "object": frozenset({"string"}),
    "spectrum": frozenset({"rgb", "spectrum", "blackbody", "texture"}),
    "rgb": frozenset({"rgb"}),
    "blackbody": frozenset({"blackbody"}),
    "float_texture": frozenset({"float", "texture"}),
    "texture": frozenset({"texture"}),
    "point": frozenset({"point3"}), "vector": frozenset({"vector3"}), "normal": frozenset({"normal"}),
    "point2": frozenset({"point2"}),
}
_ANY = frozenset({"integer", "float", "bool", "string", "rgb", "spectrum", "blackbody", "texture",
                  "point3", "vector3", "normal", "point2"})
# The reader's normalised Param.type -> the pbrt-v4 type name written in the file.
_PBRT_TYPE = {"point": "point3", "vector": "vector3", "named": "spectrum"}
# Reader node kind -> the directive that made it (for messages).
_DIRECTIVE = {"camera": "Camera", "film": "Film", "sampler": "Sampler", "filter": "PixelFilter",
              "integrator": "Integrator", "accelerator": "Accelerator", "light": "LightSource",
              "shape": "Shape", "material": "Material", "texture": "Texture", "medium": "MakeNamedMedium",
              "instance": "ObjectInstance"}


@lru_cache(maxsize=1)
def accepted() -> dict[tuple, dict[str, frozenset[str]]]:
    """(node kind, native type) -> parameter name -> the pbrt-v4 types it may have, from the rule tables; a float
    texture of a `typed` texture table under ("texture", type, "float"), its `spectrum` operands being float."""
    table = load_table("pbrt-v4")
    out: dict[tuple, dict[str, frozenset[str]]] = {}
    for kind, cr in table.classes.items():
        for rule in cr.rules:
            keys = [((kind, rule["native"]), False)]
            if kind == "texture" and cr.typed:
                keys.append(((kind, rule["native"], "float"), True))
            for key, float_operands in keys:
                params = out.setdefault(key, {})
                for pname, prule in (rule.get("params") or {}).items():
                    if pname.startswith("@"):
                        continue
                    slot = prule.get("type")
                    if float_operands and slot == "spectrum":
                        slot = "float_texture"
                    types = _SLOT_TYPES.get(slot, _ANY) if slot else _ANY
                    params[pname] = params.get(pname, frozenset()) | types
    return out


def _pbrt_type(p: Param) -> str:
    return _PBRT_TYPE.get(p.type, p.type)


def check_nodes(nodes: list[Node]) -> list[str]:
    """Problems of already-read pbrt-v4 nodes (area lights are checked with their shapes)."""
    table = accepted()
    problems: list[str] = []

    def check(node: Node, directive: str) -> None:
        float_texture = node.kind == "texture" and node.extra.get("datatype") == "float"
        known = table.get((node.kind, node.type, "float") if float_texture else (node.kind, node.type))
        if known is None:
            problems.append(f"{node.loc}: {directive} type '{node.type}' is not one the pbrt-v4 rules know")
            return
        for name, p in node.params.items():
            if p.extra.get("attribute"):
                continue  # pbrt-v4 exempts parameters that came from Attribute
            where = p.loc or node.loc
            types = known.get(name)
            if types is None:
                problems.append(f"{where}: {directive} '{node.type}': parameter '{name}' is not used by pbrt-v4 "
                                f"(\"{name}\": unused parameter)")
            elif _pbrt_type(p) not in types:
                problems.append(f"{where}: {directive} '{node.type}': parameter '{name}' has type "
                                f"'{_pbrt_type(p)}', pbrt-v4 expects {' or '.join(sorted(types))}")

    for node in nodes:
        if node.kind == "instance":
            continue
        check(node, _DIRECTIVE.get(node.kind, node.kind))
        emitter = node.children.get("emitter")
        if isinstance(emitter, Node):
            check(emitter, "AreaLightSource")
    return list(dict.fromkeys(problems))  # one AreaLightSource may light several shapes


def check_file(path: str | Path) -> list[str]:
    """Every parameter problem pbrt-v4 would stop on in the pbrt-v4 file at `path` (and its includes);
    a file the pbrt-v4 reader refuses gives its one located syntax error."""
    try:
        native = read_pbrt(path, "pbrt-v4")
    except ParseError as exc:
        return [str(exc)]
    return check_nodes(native.nodes)
