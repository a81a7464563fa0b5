"""Expensive conversion steps: which fallbacks are costly, timing them, and running each distinct one once.

Resampling an environment map, tessellating a shape, fitting one material model to another and baking a
texture cost far more than a rename, so a user must see what they cost (issue 7, item 4): every run of one
of these fallbacks is timed and listed in the report, and a fallback is run once per distinct input (the
element's type and parameters and the conversion options): a hundred materials that are the same plastic
cost one fit. A step runs only when the exporter meets an element that needs it, so a scene without
environment maps, skies, procedural textures or approximated materials spends nothing in any of them.

Only fallbacks that are pure functions of their element are listed: merging fallbacks (a sun into the
sky's sunsky) look at other elements and are neither timed as a step nor cached.
"""
from __future__ import annotations

import copy
import hashlib
import json
import time
from collections.abc import Callable
from typing import Any

import numpy as np

#: Converter name -> the kind of expensive step it is (the report's `steps` and `step_totals`).
STEP_OF: dict[str, str] = {
    "fallbacks.lights.envmap_to_equal_area": "resampling",
    "fallbacks.lights.envmap_to_latlong": "resampling",
    "fallbacks.shapes.tessellate_shape": "tessellation",
    "fallbacks.shapes.loopsubdiv_to_mesh": "tessellation",
    "fallbacks.materials.plastic_to_substrate": "fitting",
    "fallbacks.materials.plastic_to_glossy2": "fitting",
    "fallbacks.materials.substrate_to_plastic": "fitting",
    "fallbacks.materials.phong_to_plastic": "fitting",
    "fallbacks.materials.ward_to_plastic": "fitting",
    "fallbacks.materials.uber_to_plastic": "fitting",
    "fallbacks.materials.substrate_to_coateddiffuse": "fitting",
    "fallbacks.materials.uber_to_coateddiffuse": "fitting",
    "fallbacks.textures.texture_to_constant": "baking",
}
KINDS = ("resampling", "tessellation", "fitting", "baking")


_SCALAR_TEXT = {float: repr, int: repr, bool: repr, str: repr, type(None): repr}  # distinct per type and value


def _digest(value: Any, h: "hashlib._Hash") -> None:
    """Feed a canonical value to the hash: arrays by dtype, shape and bytes, numbers and strings by their repr
    (exact, and distinct across types: 1, 1.0, True, '1'), the rest as sorted JSON."""
    text = _SCALAR_TEXT.get(type(value))
    if text is not None:
        h.update(text(value).encode())
    elif isinstance(value, np.ndarray):
        h.update(f"nd{value.dtype.str}{value.shape}".encode())
        h.update(np.ascontiguousarray(value).data)  # the buffer itself: no copy of the bytes
    elif isinstance(value, dict):
        h.update(b"{")
        for k in sorted(value):
            h.update(repr(k).encode())
            _digest(value[k], h)
        h.update(b"}")
    elif isinstance(value, (list, tuple)):
        h.update(b"[")
        for v in value:
            _digest(v, h)
        h.update(b"]")
    else:
        h.update(json.dumps(value, default=str).encode())


def key_of(converter: str, e: dict, options: dict) -> str:
    """What decides a step's result: the converter, the element's class, type and parameters, the options."""
    h = hashlib.sha256(converter.encode())
    _digest({"class": e.get("class"), "type": e.get("type"), "params": e.get("params", {})}, h)
    _digest({k: v for k, v in sorted(options.items()) if isinstance(v, (int, float, str, bool, type(None)))}, h)
    return h.hexdigest()


class Steps:
    """Runs fallbacks for one export: times the expensive ones, reuses the result of a repeated one."""

    def __init__(self) -> None:
        self._cache: dict[str, Any] = {}
        self.runs: list[dict[str, Any]] = []

    def run(self, name: str, func: Callable[[dict, dict], Any], e: dict, scene: dict, describe: str) -> Any:
        """`func(copy of e, scene)`, or a copy of the result of an earlier run on an equal element."""
        kind = STEP_OF.get(name)
        if kind is None:
            return func(clone(e), scene)
        key = key_of(name, e, scene.get("options", {}))
        t0 = time.perf_counter()
        cached = key in self._cache
        if cached:
            result = _rebind(clone(self._cache[key]), e)
        else:
            result = func(clone(e), scene)
            self._cache[key] = clone(result)
        self.runs.append({"step": kind, "converter": name, "element": describe, "cached": cached,
                          "seconds": time.perf_counter() - t0, "source": e.get("loc")})
        return result


def clone(value: Any) -> Any:
    """A deep copy of a canonical value (dicts, lists, tuples, scalars, arrays) that shares read-only arrays
    (a tessellated unit mesh: nothing may change them) instead of copying them; other objects by copy.deepcopy."""
    kind = type(value)
    if kind is dict:
        return {k: clone(v) for k, v in value.items()}
    if kind is list:
        return [clone(v) for v in value]
    if kind in (str, float, int, bool, type(None)):
        return value
    if kind is tuple:
        return tuple(clone(v) for v in value)
    if kind is np.ndarray:
        return value if not value.flags.writeable else value.copy()
    return copy.deepcopy(value)


def _rebind(result: Any, e: dict) -> Any:
    """A cached result given to element `e`: its own id, location and structure, the cached type and params."""
    new = result[0] if isinstance(result, tuple) else result
    if isinstance(new, dict):
        for k, v in e.items():
            if k not in ("type", "params", "class"):
                new[k] = clone(v)
    return result


def totals(runs: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per kind of step (all four listed): how many were computed, how many reused an equal element's
    result, and the seconds spent."""
    out = {k: {"computed": 0, "reused": 0, "seconds": 0.0} for k in KINDS}
    for r in runs:
        t = out.setdefault(r["step"], {"computed": 0, "reused": 0, "seconds": 0.0})
        t["reused" if r["cached"] else "computed"] += 1
        t["seconds"] += r["seconds"]
    return out
