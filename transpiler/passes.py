"""Passes over the canonical tree that a target's rule table calls for.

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


def finite_normals(scene: dict, report: Report) -> None:
    """No NaN or infinite normal reaches any target: a mesh whose normals have non-finite rows (a PLY file, or
    inline normals, an OBJ or serialized file) gets those rows recomputed from the faces around each vertex (meshes.repair_normals), so it
    keeps its smooth shading (converters/shading.py: a mesh with normals is smooth on every target); a file is
    rewritten as a generated PLY. Reported per mesh at its source line."""
    from pathlib import Path

    from . import meshes

    for shape in scene["shapes"]:
        p = shape["params"]
        if shape["type"] == "trianglemesh" and p.get("normals") is not None and p.get("positions") is not None:
            normals = np.asarray(p["normals"], dtype=np.float64)
            if normals.ndim != 2 or np.isfinite(normals).all():
                continue
            fixed, count, fallback = meshes.repair_normals(p["positions"], p.get("indices", np.arange(len(normals))),
                                                           normals)
            p["normals"] = fixed
            where = "inline normals"
        elif shape["type"] in ("plymesh", "objmesh", "serialized", "wo3mesh") and isinstance(p.get("filename"), dict):
            path = Path(str(p["filename"].get("file", "")))
            index = p.get("shape_index", 0) if isinstance(p.get("shape_index", 0), int) else 0
            try:
                if not path.is_file() or not meshes.nonfinite_normals(shape["type"], path, index):
                    continue
                mesh = meshes.read_file(shape["type"], path, index)
            except (OSError, ValueError):
                continue  # an unreadable mesh is reported where it is read
            fixed, count, fallback = meshes.repair_normals(mesh.positions, mesh.indices, mesh.normals)
            from dataclasses import replace

            # The rewritten file keeps the data as stored (uv_origin stays), so an OBJ or a serialized mesh
            # becomes a PLY of the same vertices.
            p["filename"] = {"file": str(meshes.write_generated(replace(mesh, normals=fixed), path.stem))}
            p.pop("shape_index", None)
            where = f"{path.name}: rewritten" + ("" if shape["type"] == "plymesh" else " as a PLY")
            shape["type"] = "plymesh"
        else:
            continue
        more = f", {fallback} of them touched by no face (given Mitsuba's fallback (1, 0, 0))" if fallback else ""
        report.add("pass", canonical.describe(shape), "approximated", param="normals", converter="pass.finite_normals",
                   reason=f"{count} vertex normals with NaN or infinite components recomputed from the faces around "
                          f"them (angle-weighted, as Mitsuba 3 computes normals){more}; {where}",
                   source=shape.get("loc"))
