"""The canonical scene tree: one representation every format is read into and
written from. Conventions are stated in docs/canonical.md; the structure is
checked by schemas/canonical.schema.json after import and before export.

Elements are plain dicts (`class`, `type`, `params`, `loc`, ...) so that the
tree can be validated, diffed and dumped as JSON; bulk numeric data (meshes,
4x4 matrices) are numpy arrays.
"""
from __future__ import annotations

import json
from functools import lru_cache
from typing import Any, Iterator

import jsonschema
import numpy as np

from .errors import ConversionError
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


@lru_cache(maxsize=1)
def _validator() -> jsonschema.protocols.Validator:
    schema = json.loads((schemas_dir() / "canonical.schema.json").read_text(encoding="utf-8"))
    base = jsonschema.Draft202012Validator
    checker = base.TYPE_CHECKER.redefine_many({"ndarray": _is_ndarray, "array": _is_array, "number": _is_number})
    cls = jsonschema.validators.extend(base, type_checker=checker)
    return cls(schema)


def _kind(v: Any) -> Any:
    """A value's structural signature: what the schema can tell apart (not the numbers)."""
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
    err = jsonschema.exceptions.best_match(_validator().iter_errors(_representatives(scene)))
    if err is not None:
        # Locate the problem in the full tree (slow, but only on failure).
        err = jsonschema.exceptions.best_match(_validator().iter_errors(scene)) or err
        where = "/".join(map(str, err.absolute_path))
        raise ConversionError(f"canonical tree invalid {stage} at {where}: {err.message[:200]}")
    for e in iter_elements(scene):
        for name, value in e["params"].items():
            if not _finite(value):
                raise ConversionError(f"{describe(e)} parameter {name!r} is not finite {stage}")
        for role, key in (("material", "materials"), ("interior", "media"), ("exterior", "media")):
            ref = e.get(role)
            if ref is not None and ref not in scene[key]:
                raise ConversionError(f"{describe(e)} references unknown {role} {ref!r} {stage}")


def _finite(value: Any) -> bool:
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return True
    if isinstance(value, (int, float, np.number)):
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
