"""Canonical parameter domains (`rules/canonical.domains.yaml`): the importer clamps a value outside its
domain into it and reports why (issue 7 item 3), whichever rule or converter produced the value."""
from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

import numpy as np

from ..resources import rules_dir
from .tables import load_yaml

DOMAINS_FILE = "canonical.domains.yaml"


@functools.lru_cache(maxsize=4)
def _table(directory: str) -> dict:
    """The domain table of a rules folder (`--rules DIR` may name another); none there is no domains."""
    path = Path(directory) / DOMAINS_FILE
    if not path.is_file():
        return {}
    from ..cache import cached, source_files

    return cached("domains", [path, *source_files("engine/tables.py")], lambda: load_yaml(path) or {})


def current_table() -> dict:
    """The domain table of the rules folder in use; an importer looks it up once, not per value."""
    return _table(str(rules_dir()))


def bounds(cls: str, ctype: str, param: str, table: dict | None = None) -> dict | None:
    """The bounds of `param` of a canonical element of class `cls` and type `ctype` in `table` (by default
    the current one), or None."""
    if table is None:
        table = current_table()
    by_type = table.get(cls) or {}
    for key in (ctype, "*"):
        b = (by_type.get(key) or {}).get(param)
        if b is not None:
            return b
    return None


def bounded(cls: str, ctype: str, table: dict) -> dict:
    """Every bounded parameter of a canonical element of class `cls` and type `ctype` in `table`, with its bounds:
    the type's own entries over the class's `*` ones, as `bounds` looks them up. A caller that meets many
    elements of few types keeps this per type and skips `clamp` for a parameter it does not name."""
    by_type = table.get(cls) or {}
    return {**(by_type.get("*") or {}), **(by_type.get(ctype) or {})}


def _clamp_numbers(a: np.ndarray, b: dict) -> np.ndarray:
    if "above" in b:
        a = np.where(a <= float(b["above"]), float(b["otherwise"]), a)
    if "min" in b or "max" in b:
        a = np.clip(a, float(b.get("min", -np.inf)), float(b.get("max", np.inf)))
    return a


def clamp(cls: str, ctype: str, param: str, value: Any, table: dict | None = None) -> tuple[Any, str | None]:
    """(value, None) when `value` lies in its domain or has none; else (the clamped value, the reason)."""
    b = bounds(cls, ctype, param, table)
    if b is None or value is None or isinstance(value, (str, bool)):
        return value, None
    if isinstance(value, dict):
        if set(value) != {"rgb"}:
            return value, None  # a texture, a named or sampled spectrum: not known here
        inner, why = clamp(cls, ctype, param, value["rgb"], table)
        return ({"rgb": inner} if why else value), why
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        return value, None
    if a.dtype.kind != "f" or not np.all(np.isfinite(a)):
        return value, None
    fixed = _clamp_numbers(a, b)
    if np.array_equal(fixed, a):
        return value, None
    out: Any = fixed.tolist() if isinstance(value, (list, tuple, np.ndarray)) else (
        int(fixed) if isinstance(value, (int, np.integer)) and float(fixed).is_integer() else float(fixed))
    lo = f"<= {b['above']} becomes {b['otherwise']}" if "above" in b else ""
    rng = f"[{b.get('min', '-inf')}, {b.get('max', 'inf')}]" if ("min" in b or "max" in b) else ""
    return out, f"{value!r} outside the domain of {param} ({lo or rng}), clamped: {b.get('why', '')}".rstrip(": ")


_BOUNDS_SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "required": ["why"],
    "properties": {"min": {"type": "number"}, "max": {"type": "number"}, "above": {"type": "number"},
                   "otherwise": {"type": "number"}, "why": {"type": "string", "minLength": 10}},
    "dependentRequired": {"above": ["otherwise"], "otherwise": ["above"]},
    "anyOf": [{"required": ["min"]}, {"required": ["max"]}, {"required": ["above"]}],
}
SCHEMA = {
    "type": "object",
    "propertyNames": {"enum": ["camera", "film", "sampler", "filter", "integrator", "material", "texture",
                               "medium", "light", "shape"]},
    "additionalProperties": {"type": "object",
                             "additionalProperties": {"type": "object", "additionalProperties": _BOUNDS_SCHEMA}},
}


def validate_file(path: Path) -> list[tuple[Any, str]]:
    """Problems of a domain table as (location, message): schema errors, and a min above its max."""
    import jsonschema

    from .tables import _line_of

    doc = load_yaml(path)
    problems: list[tuple[Any, str]] = []
    for err in jsonschema.Draft202012Validator(SCHEMA).iter_errors(doc):
        where = list(err.absolute_path)
        problems.append((_line_of(doc, where), f"{'.'.join(map(str, where)) or '(top)'}: {err.message}"))
    if problems:
        return problems
    for cls, types in (doc or {}).items():
        for ctype, params in types.items():
            for param, b in params.items():
                if "min" in b and "max" in b and b["min"] > b["max"]:
                    problems.append((_line_of(doc, [cls, ctype, param]), f"{cls}.{ctype}.{param}: min above max"))
    return problems
