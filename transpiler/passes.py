"""Passes: named canonical -> canonical steps between import and export (docs/architecture.md, "passes").

`PIPELINE` is the ordered registry. Each `Pass` says what it needs in the tree and what it produces, and when it
applies: a target-independent pass (`target=False`) completes the import, since the canonical tree holds finite
values only and is validated right after import (canonical.validate); a target pass applies when the target's
rule table calls for it (`applies(table)`: "has no instancing" is a table with no `instance` rule). `run` runs
the passes of one stage in order; the API calls it once when a scene is loaded (`run(tree, None, ...)`) and once
per save, between the validated tree and the exporter (`run(tree, format, ...)`); the exporter runs no pass.

A pass reports what it did under stage `pass`, converter `pass.<name>`, at the element's source line. The fallback
passes (tessellation, mesh files, environment map resampling, texture baking) carry out what the target's rule
table declares in its `fallbacks:` (engine/fallbacks.py, shared with the exporter) and report under the fallback's
converter name; the exporter carries out the fallbacks left (material fits, a texture one data type of the target
takes, merged suns and skies).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import canonical, progress
from .engine import fallbacks
from .engine.steps import Steps
from .engine.tables import RuleTable, load_table
from .report import Report


@dataclass(frozen=True)
class Pass:
    """One named pass of the pipeline.

    `needs`: what it works on in the canonical tree; `produces`: what the tree holds after it; `target`: whether it
    depends on the target (False: it runs after every import); `applies`: for a target pass, whether the target's
    rule table calls for it; `func(tree, report, options, table)`: the pass (table: the target's rule table, None
    for a target-independent pass), returning the tree (a new one when it
    changes the tree's structure; the caller's tree is never modified by a target pass)."""

    name: str
    needs: str
    produces: str
    func: Callable[[dict, Report, dict, RuleTable | None], dict]
    target: bool = True
    applies: Callable[[RuleTable], bool] = lambda table: True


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


def finite_normals(scene: dict, report: Report) -> dict:
    """No NaN or infinite normal reaches any target: a mesh whose normals have non-finite rows (a PLY file, or
    inline normals, an OBJ or serialized file) gets those rows recomputed from the faces around each vertex (meshes.repair_normals), so it
    keeps its smooth shading (converters/common/shading.py: a mesh with normals is smooth on every target); a file is
    rewritten as a generated PLY. Reported per mesh at its source line."""
    from pathlib import Path

    from . import meshes

    sound: set[tuple[str, str, int]] = set()  # (kind, file, index) whose normals are finite: shapes share files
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
            file = str(p["filename"].get("file", ""))
            index = p.get("shape_index", 0) if isinstance(p.get("shape_index", 0), int) else 0
            if (shape["type"], file, index) in sound:
                continue
            path = Path(file)
            try:
                if not path.is_file() or not meshes.nonfinite_normals(shape["type"], path, index):
                    sound.add((shape["type"], file, index))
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
    return scene


def has_no_instancing(table: RuleTable) -> bool:
    """Whether the target's rule table writes no instance (no rule of class `instance`)."""
    return not table.cls("instance").rules


#: The fallbacks each fallback pass runs: a target's `fallbacks:` entry naming one of these converters is carried
#: out by that pass, before export; the exporter carries out the others (material fits, merged suns and skies),
#: whose rule depends on how the element is used (a wrapper's marks) or on another element.
TESSELLATION = frozenset({"fallbacks.shapes.tessellate_shape", "fallbacks.shapes.rectangle_to_mesh",
                          "fallbacks.shapes.cube_to_mesh", "fallbacks.shapes.loopsubdiv_to_mesh"})
MESH_FILES = frozenset({"fallbacks.shapes.mesh_to_luxcore_ply", "fallbacks.shapes.mesh_to_ply_top",
                        "fallbacks.shapes.mesh_to_ply_bottom", "fallbacks.shapes.mesh_to_obj",
                        "fallbacks.shapes.file_to_ply_top", "fallbacks.shapes.file_to_ply_bottom",
                        "fallbacks.shapes.file_to_obj"})
ENVMAP_RESAMPLING = frozenset({"fallbacks.lights.envmap_to_latlong", "fallbacks.lights.envmap_to_equal_area"})


def _declares(cls: str, names: frozenset) -> Callable[[RuleTable], bool]:
    """Whether a target's table names one of `names` as a fallback of class `cls`."""
    return lambda table: any(fb["converter"] in names for fb in table.cls(cls).fallbacks.values())


def _fallback_pass(cls: str, key: str, names: frozenset, label: str) -> Callable[[dict, Report, dict, RuleTable], dict]:
    """A pass that carries out the target's fallbacks in `names` for the elements of `tree[key]` (class `cls`)
    that the target has no rule for, as the exporter would (engine/fallbacks.py), reported under stage `pass`."""

    def run(tree: dict, report: Report, options: dict, table: RuleTable) -> dict:
        declared = table.cls(cls).fallbacks
        scene = dict(tree)
        for k in ("materials", "textures", "media"):  # a fallback may add helper elements: into copies
            scene[k] = dict(tree[k])
        scene["options"] = dict(options)
        steps = Steps()
        out, changed = [], False
        total = len(tree[key])
        for i, e in enumerate(tree[key]):
            if not i & 63:
                progress.advance(label, i, total)
            for _ in range(_MAX_FALLBACKS):
                fb = declared.get(e["type"])
                if fb is None or fb["converter"] not in names:
                    break
                where = dict(e["params"])
                where.update(fallbacks.ref_types(e, scene["materials"]))
                if table.export_rule(cls, e["type"], where) is not None:
                    break
                e, changed = fallbacks.apply(fb, e, scene, report, steps, stage="pass"), True
                if e is None:
                    break
            if e is not None:
                out.append(e)
        report.steps.extend(steps.runs)
        if not changed:
            return tree
        del scene["options"]
        scene[key] = out
        return scene

    return run


BAKING = frozenset({"fallbacks.textures.texture_to_constant"})


def _texture_refs(value, found: set) -> None:
    """The texture ids `value` names ({"texture": id}), looking into dicts and lists."""
    if isinstance(value, dict):
        if isinstance(value.get("texture"), str):
            found.add(value["texture"])
        for v in value.values():
            if isinstance(v, (dict, list)):
                _texture_refs(v, found)
    elif isinstance(value, list):
        for v in value:
            if isinstance(v, (dict, list)):
                _texture_refs(v, found)


def _referenced_textures(tree: dict) -> set[str]:
    """The ids of the textures some element's parameter names."""
    found: set[str] = set()
    groups = [tree["materials"].values(), tree["textures"].values(), tree["media"].values(), tree["lights"],
              tree["shapes"]]
    for group in groups:
        for e in group:
            _texture_refs(e["params"], found)
    for key in canonical.SINGLE:
        if tree.get(key):
            _texture_refs(tree[key]["params"], found)
    return found


def _bake_textures(tree: dict, report: Report, options: dict, table: RuleTable) -> dict:
    """Bake the textures the target has no rule for, as a float or as a spectrum, and whose table names a baking
    fallback: each a constant (engine/fallbacks.py). A texture one data type of the target takes (pbrt-v4's
    float-only fbm) is left to the exporter, which knows the type it is used as; an anonymous texture nothing
    names is left out, as the exporter leaves it."""
    declared = table.cls("texture").fallbacks
    todo = [tid for tid, t in tree["textures"].items()
            if (declared.get(t["type"]) or {}).get("converter") in BAKING]
    if not todo:
        return tree
    used = _referenced_textures(tree)
    scene = dict(tree)
    for k in ("materials", "textures", "media"):
        scene[k] = dict(tree[k])
    scene["options"] = dict(options)
    steps, changed = Steps(), False
    for tid in todo:
        e = tree["textures"][tid]
        if tid.startswith("_") and tid not in used:
            continue
        where = dict(e["params"])
        where.update(fallbacks.ref_types(e, scene["materials"]))
        if any(table.export_rule("texture", e["type"], {**where, "datatype": d}) is not None
               for d in ("float", "spectrum")):
            continue
        new = fallbacks.apply(declared[e["type"]], e, scene, report, steps, stage="pass")
        if new is not None:
            scene["textures"][tid] = new
            changed = True
    report.steps.extend(steps.runs)
    if not changed:
        return tree
    del scene["options"]
    return scene


#: Fallbacks that chain (a partial sphere tessellated, then written as a PLY) stop after this many.
_MAX_FALLBACKS = 8


#: The passes in the order they run (target-independent ones run at load, the others per save, in this order).
PIPELINE: tuple[Pass, ...] = (
    Pass("finite_normals", needs="meshes whose vertex normals may hold NaN or infinite components (inline or in "
                                 "a mesh file)",
         produces="the same meshes with those normals recomputed from the faces; a file with them rewritten as a "
                  "generated PLY (plymesh)",
         func=lambda tree, report, options, table: finite_normals(tree, report), target=False),
    Pass("flatten_instances", needs="instances of objects (shapes with `object`)",
         produces="no instance and no object: each instance's shapes copied with composed to_world",
         func=lambda tree, report, options, table: flatten_instances(tree, report), applies=has_no_instancing),
    Pass("tessellation", needs="analytic shapes the target has no rule for (a cone, a partial sphere, a subdivision "
                               "surface, a LuxCore-bound sphere) whose table names a tessellating fallback",
         produces="those shapes as inline triangle meshes (trianglemesh), the deviation reported",
         func=_fallback_pass("shape", "shapes", TESSELLATION, "tessellation"), applies=_declares("shape", TESSELLATION)),
    Pass("mesh_files", needs="meshes the target cannot hold as they are (inline meshes for a target that reads mesh "
                             "files only, a mesh file of a format it does not read)",
         produces="plymesh or objmesh shapes naming generated files (transpiler/generated.py), written into the "
                  "output's generated folder",
         func=_fallback_pass("shape", "shapes", MESH_FILES, "mesh files"), applies=_declares("shape", MESH_FILES)),
    Pass("envmap_resampling", needs="environment maps in a mapping the target does not read (latitude-longitude "
                                    "for pbrt-v4, equal-area for the others)",
         produces="envmap lights naming a resampled image file in the target's mapping",
         func=_fallback_pass("light", "lights", ENVMAP_RESAMPLING, "envmap resampling"),
         applies=_declares("light", ENVMAP_RESAMPLING)),
    Pass("texture_baking", needs="textures the target has no rule for as a float or as a spectrum (procedural "
                                 "noise, bands) whose table names a baking fallback",
         produces="constant textures of each one's representative value, under the same id",
         func=_bake_textures, applies=_declares("texture", BAKING)),
)


def by_name(name: str) -> Pass:
    """The pass of PIPELINE called `name` (KeyError when there is none)."""
    for p in PIPELINE:
        if p.name == name:
            return p
    raise KeyError(name)


def planned(target: str | None) -> list[str]:
    """The names of the passes `run` would run for `target` (None: the target-independent ones), in order."""
    if target is None:
        return [p.name for p in PIPELINE if not p.target]
    table = load_table(target)
    return [p.name for p in PIPELINE if p.target and p.applies(table)]


def run(tree: dict, target: str | None, report: Report, options: dict | None = None) -> dict:
    """Run the pipeline's passes for `target` on `tree`, in PIPELINE order, and return the resulting tree.

    `target` None runs the target-independent passes (completing an import); a format id runs the passes its rule
    table calls for (rules/<target>*.yaml, loaded with the rules folder in use). `options` are the export options
    (api.export_options), for passes with knobs."""
    opts = options or {}
    table = load_table(target) if target is not None else None
    for name in planned(target):
        progress.stage(f"pass: {name}")
        tree = by_name(name).func(tree, report, opts, table)
    return tree
