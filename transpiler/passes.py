"""Passes over the canonical tree that a target's rule table calls for (DESIGN.md "Passes").

A pass runs only when the scene contains what it works on and the target needs it.
"""
from __future__ import annotations

import numpy as np

from . import canonical
from .report import Report


def triangle_count(shape: dict) -> int | None:
    """Triangles of a mesh shape (inline arrays, or a PLY header), None when unknown without reading."""
    p = shape["params"]
    if shape["type"] == "trianglemesh" and p.get("indices") is not None:
        return int(np.size(p["indices"]) // 3)
    if shape["type"] == "plymesh" and isinstance(p.get("filename"), dict):
        try:
            from .meshio.ply import ply_header

            header = ply_header(p["filename"]["file"])
            faces = [e for e in header.get("elements", []) if e.get("name") == "face"]
            return int(faces[0]["count"]) if faces else None
        except (OSError, ValueError, KeyError, IndexError, TypeError):
            return None
    return None


def flatten_instances(scene: dict, report: Report) -> dict:
    """Replace every instance by copies of its object's shapes with composed transforms, and drop the
    object definitions: for targets without instancing. Returns a new scene; reports what it created."""
    if not scene["instances"]:
        return scene
    out = dict(scene)
    members: dict[str, list[dict]] = {}
    for s in scene["shapes"]:
        if "object" in s:
            members.setdefault(s["object"], []).append(s)
    shapes = [s for s in scene["shapes"] if "object" not in s]
    for inst in scene["instances"]:
        name = inst["params"].get("object")
        parts = members.get(name, [])
        m = np.asarray(inst["params"].get("to_world", np.eye(4)), dtype=np.float64)
        triangles, unknown = 0, 0
        for s in parts:
            copy = {k: v for k, v in s.items() if k != "object"}
            copy["params"] = dict(s["params"])
            copy["params"]["to_world"] = m @ np.asarray(s["params"].get("to_world", np.eye(4)), dtype=np.float64)
            shapes.append(copy)
            n = triangle_count(s)
            triangles += n or 0
            unknown += n is None
        more = f" and {unknown} shapes of unknown size" if unknown else ""
        report.add("pass", canonical.describe(inst), "converted", converter="pass.flatten_instances",
                   reason=f"the target has no instancing: {len(parts)} shapes copied, {triangles} triangles created{more}",
                   source=inst.get("loc"))
    out["shapes"] = shapes
    out["instances"] = []
    out["objects"] = []
    return out
