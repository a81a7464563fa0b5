"""The canonical scene tree: one representation every format is read into and
written from. Conventions are stated in docs/canonical.md; the structure is
checked by schemas/canonical.schema.json after import and before export.

Elements are plain dicts (`class`, `type`, `params`, `loc`, ...) so that the
tree can be validated, diffed and dumped as JSON; bulk numeric data (meshes,
4x4 matrices) are numpy arrays.
"""
from __future__ import annotations

import json
import math
from functools import lru_cache
from typing import TYPE_CHECKING, Any, Callable, Iterator

import numpy as np

from .errors import ConversionError, Loc
from .resources import schemas_dir

SINGLE = ("camera", "film", "sampler", "filter", "integrator", "accelerator")
KEYED = {"material": "materials", "texture": "textures", "medium": "media"}
LISTED = {"light": "lights", "shape": "shapes", "instance": "instances"}


def new_scene(source: dict | None = None) -> dict:
    return {
        "version": 1,
        "source": source or {},
        "materials": {},
        "textures": {},
        "media": {},
        "lights": [],
        "shapes": [],
        "instances": [],
        "objects": [],
    }


def element(cls: str, type_: str, params: dict | None = None, loc: str | None = None, **extra: Any) -> dict:
    e = {"class": cls, "type": type_, "params": dict(params or {})}
    if loc:
        e["loc"] = loc
    e.update({k: v for k, v in extra.items() if v is not None})
    return e


def iter_elements(scene: dict) -> Iterator[dict]:
    """Every element of the scene, area emitters included."""
    for key in SINGLE:
        if scene.get(key):
            yield scene[key]
    for key in KEYED.values():
        yield from scene[key].values()
    for key in LISTED.values():
        for e in scene[key]:
            yield e
            if "emitter" in e:
                yield e["emitter"]


def describe(e: dict) -> str:
    """How the report names an element: `material 'Floor' (diffuse)`."""
    name = f" {e['id']!r}" if e.get("id") and not str(e["id"]).startswith("_") else ""
    return f"{e['class']}{name} ({e['type']})"


def _is_ndarray(_checker: Any, instance: Any) -> bool:
    return isinstance(instance, np.ndarray)


def _is_array(_checker: Any, instance: Any) -> bool:
    return isinstance(instance, (list, tuple))


def _is_number(_checker: Any, instance: Any) -> bool:
    return isinstance(instance, (int, float, np.integer, np.floating)) and not isinstance(instance, (bool, np.bool_))


if TYPE_CHECKING:
    import jsonschema


@lru_cache(maxsize=1)
def _schema() -> dict:
    return json.loads((schemas_dir() / "canonical.schema.json").read_text(encoding="utf-8"))


@lru_cache(maxsize=1)
def _validator() -> jsonschema.protocols.Validator:
    import jsonschema

    base = jsonschema.Draft202012Validator
    checker = base.TYPE_CHECKER.redefine_many({"ndarray": _is_ndarray, "array": _is_array, "number": _is_number})
    cls = jsonschema.validators.extend(base, type_checker=checker)
    return cls(_schema())


#: The instance tests of `_validator`'s types, for the compiled check (jsonschema's own for the JSON ones).
_TYPES = {"object": lambda v: isinstance(v, dict), "string": lambda v: isinstance(v, str),
          "boolean": lambda v: isinstance(v, bool), "null": lambda v: v is None,
          "integer": lambda v: (isinstance(v, int) and not isinstance(v, bool)) or (isinstance(v, float) and v.is_integer()),
          "number": lambda v: _is_number(None, v), "array": lambda v: _is_array(None, v),
          "ndarray": lambda v: _is_ndarray(None, v)}


@lru_cache(maxsize=1)
def _fast_check() -> Callable[[Any], bool] | None:
    """The schema as a compiled predicate (schema_check.py), or None when it uses a keyword that module lacks."""
    from .schema_check import Unsupported, compile_schema

    try:
        return compile_schema(_schema(), _TYPES)
    except Unsupported:
        return None


#: `_kind` of the exact types most values have, found by one dict look-up (bool is not among them: it is "b").
_PLAIN_KINDS = {float: "n", int: "n", str: "s"}


def _kind(v: Any) -> Any:
    """A value's structural signature: what the schema can tell apart (not the numbers). Dict keys keep their
    order: two dicts alike but for the order of their keys get two signatures, so both are validated (a little
    more work, never less checking), and elements built by one rule, which have one order, share one."""
    plain = _PLAIN_KINDS.get(type(v))
    if plain is not None:
        return plain
    if type(v) is dict:
        return ("d", tuple([(k, _kind(x)) for k, x in v.items()]))
    if isinstance(v, bool):
        return "b"
    if isinstance(v, (int, float, np.number)):
        return "n"
    if isinstance(v, str):
        return "s"
    if isinstance(v, np.ndarray):
        return ("a", v.ndim)
    if isinstance(v, (list, tuple)):
        return ("l", tuple(_kind(x) for x in v[:4]), len(v) if len(v) <= 4 else -1)
    if isinstance(v, dict):
        return ("d", tuple(sorted((k, _kind(x)) for k, x in v.items())))
    return type(v).__name__


def _representatives(scene: dict) -> dict:
    """The scene with one element per structural signature: the schema checks structure,
    so validating each signature once is the same check at a fraction of the cost."""
    reduced = {k: v for k, v in scene.items() if k not in KEYED.values() and k not in LISTED.values()}
    for key in KEYED.values():
        seen: dict = {}
        for eid, e in scene[key].items():
            seen.setdefault(_kind(e), (eid, e))
        reduced[key] = dict(seen.values())
    for key in LISTED.values():
        seen = {}
        for e in scene[key]:
            seen.setdefault(_kind(e), e)
        reduced[key] = list(seen.values())
    return reduced


def validate(scene: dict, stage: str) -> None:
    """Check the tree against the schema and the conventions no schema can state."""
    reduced = _representatives(scene)
    check = _fast_check()
    err = None
    if check is None or not check(reduced):  # only a tree the compiled check rejects pays for importing jsonschema
        import jsonschema

        err = jsonschema.exceptions.best_match(_validator().iter_errors(reduced))
    if err is not None:
        # Locate the problem in the full tree (slow, but only on failure).
        err = jsonschema.exceptions.best_match(_validator().iter_errors(scene)) or err
        path = list(err.absolute_path)
        where = "/".join(map(str, path))
        e, rest = _element_at(scene, path)
        what = f"{describe(e)} parameter {rest[1]!r}" if e is not None and len(rest) > 1 and rest[0] == "params" \
            else (describe(e) if e is not None else f"canonical tree at {where}")
        raise ConversionError(f"{what}: invalid value {stage} ({err.message[:200]})",
                              Loc.parse(e.get("loc")) if e is not None else None)
    for e in iter_elements(scene):
        if e["class"] == "shape":
            _check_shape(e, stage)
        for name, value in e["params"].items():
            if not _finite(value):
                raise ConversionError(f"{describe(e)} parameter {name!r} is not finite (or beyond 64 bits) {stage}",
                                      Loc.parse(e.get("loc")))
        for role, key in (("material", "materials"), ("interior", "media"), ("exterior", "media")):
            ref = e.get(role)
            if ref is not None and ref not in scene[key]:
                raise ConversionError(f"{describe(e)} references unknown {role} {ref!r} {stage}", Loc.parse(e.get("loc")))


_INLINE_MESHES = ("trianglemesh", "loopsubdiv")
_MESH_FILES = ("plymesh", "objmesh", "serialized", "wo3mesh")


def _check_shape(e: dict, stage: str) -> None:
    """A mesh shape's data as docs/canonical.md section 8.1 states it: `positions` N x 3 numbers, `indices` F x 3
    integers in [0, N) (omitted only for a single triangle), `normals`/`tangents` N x 3 and `uvs` N x 2; a mesh file
    shape names its file. Anything else is a located error here rather than a crash of a writer."""
    p = e["params"]
    loc = Loc.parse(e.get("loc"))
    what = describe(e)
    if e["type"] in _MESH_FILES:
        f = p.get("filename")
        if not (isinstance(f, dict) and isinstance(f.get("file"), str)):
            raise ConversionError(f"{what} names no mesh file {stage}", loc)
        return
    if e["type"] not in _INLINE_MESHES:
        return
    pos = _array(p.get("positions"))
    if pos is None or pos.ndim != 2 or pos.shape[1] != 3 or not len(pos):
        raise ConversionError(f"{what} has no vertex positions (N x 3 numbers) {stage}", loc)
    n = len(pos)
    idx = _array(p.get("indices"))
    if idx is None:
        if p.get("indices") is not None or n != 3:
            raise ConversionError(f"{what} has no triangle indices (F x 3 integers) {stage}", loc)
    else:
        if idx.dtype.kind not in "iu" or idx.ndim != 2 or idx.shape[1] != 3:
            raise ConversionError(f"{what}: triangle indices are not F x 3 integers {stage}", loc)
        if idx.size and (idx.min() < 0 or idx.max() >= n):
            bad = int(idx.min()) if idx.min() < 0 else int(idx.max())
            raise ConversionError(f"{what}: vertex index {bad} is out of range for {n} vertices {stage}", loc)
    for name, k in (("normals", 3), ("tangents", 3), ("uvs", 2)):
        if p.get(name) is None:
            continue
        a = _array(p[name])
        if a is None or a.shape != (n, k):
            count = "not numbers" if a is None else f"{a.size // k if a.ndim == 2 and a.shape[1] == k else a.size} " \
                f"{'rows' if a.ndim == 2 and a.shape[1] == k else 'values'}"
            raise ConversionError(f"{what}: {name} must be one per vertex ({n} x {k}), got {count} {stage}", loc)


def _array(v: Any) -> np.ndarray | None:
    """A numeric value as an array (None when it is not numbers)."""
    if v is None or isinstance(v, (str, dict, bool)):
        return None
    try:
        a = np.asarray(v)
    except (ValueError, TypeError):
        return None
    return a if a.dtype.kind in "iuf" else None


def _element_at(scene: dict, path: list) -> tuple[dict | None, list]:
    """The innermost element a schema error's path points into (`materials/<id>/...`, `shapes/<n>/emitter/...`)
    and the rest of the path inside it."""
    node: Any = scene
    found, rest = None, list(path)
    for i, step in enumerate(path):
        try:
            node = node[step]
        except (KeyError, IndexError, TypeError):
            break
        if isinstance(node, dict) and "class" in node and "params" in node:
            found, rest = node, list(path[i + 1:])
    return found, rest


def _finite(value: Any) -> bool:
    """Whether a parameter value holds no NaN, no infinity and no integer beyond 64 bits."""
    t = type(value)
    if t is float:
        return math.isfinite(value)
    if t is dict:
        return all(_finite(v) for v in value.values())
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return True
    if isinstance(value, int):
        return -2**63 <= value < 2**63  # an integer beyond 64 bits no writer can write
    if isinstance(value, (float, np.number)):
        return bool(np.isfinite(value))
    if isinstance(value, np.ndarray):
        return value.dtype.kind not in "fc" or bool(np.isfinite(value).all())
    if isinstance(value, dict):
        return all(_finite(v) for v in value.values())
    if isinstance(value, (list, tuple)):
        return all(_finite(v) for v in value)
    return True


def to_json(scene: dict) -> str:
    """A JSON dump of the tree (numpy arrays as lists) for debugging and diffs."""

    def default(o: Any) -> Any:
        if isinstance(o, np.ndarray):
            return o.tolist()
        if isinstance(o, np.generic):
            return o.item()
        raise TypeError(type(o))

    return json.dumps(scene, default=default, indent=1, sort_keys=True)
