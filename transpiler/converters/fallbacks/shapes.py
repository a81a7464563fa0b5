"""Shape fallbacks: analytic shapes tessellated or meshed, subdivision surfaces refined, and meshes rewritten as
the files a target reads (binary PLY, OBJ, LuxCore's PLY)."""
from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Callable

import numpy as np

from ... import meshes
from ...errors import ConversionError, Loc, MissingAsset
from ...generated import MeshFile
from ...meshio import Mesh
from ...tessellate import tessellate
from .. import converter


# -- LuxCore's PLY -------------------------------------------------------------------------------
def _ply_uv_names(path: Path) -> set[str]:
    with open(path, "rb") as f:
        head = f.read(8192)
    end = head.find(b"end_header")
    names = set()
    for line in head[: end if end >= 0 else len(head)].decode("ascii", "replace").splitlines():
        parts = line.split()
        if len(parts) >= 3 and parts[0] == "property" and parts[1] != "list":
            names.add(parts[-1])
    return names


@converter
def mesh_to_luxcore_ply(e: dict, scene: dict) -> tuple[dict, str]:
    """Any mesh -> a PLY LuxCore reads: uvs as `s t` with v = 0 at the image's top row (src/slg/imagemap/imagemap.cpp GetTexel,
    src/luxrays/core/exttrianglemeshfile.cpp reads only s/t). A PLY that already has that form is kept.

    Domain: element fallback: a plymesh (kept when its uvs are already s/t with v = 0 at the top, or absent), a
    trianglemesh, or any mesh _read reads (obj, serialized, ...), written as a PLY with s/t uvs; a
    missing mesh file raises MissingAsset."""
    p = e["params"]
    if e["type"] == "plymesh":
        f = Path(p["filename"]["file"])
        if not f.is_file():
            raise MissingAsset(f"referenced mesh file not found: {f}")
        names = _ply_uv_names(f)
        has_uv = bool(names & {"u", "v", "s", "t", "texture_u", "texture_v", "texture_s", "texture_t"})
        if not has_uv or (p.get("uv_origin", "bottom") == "top" and {"s", "t"} <= names):
            p["st_uvs"] = True
            p.pop("uv_origin", None) if not has_uv else None
            return e, "kept as it is"
    if e["type"] == "trianglemesh":
        new, detail = _to_ply(e, _inline_mesh(p), "bottom", "top")
    else:
        new, detail = _to_ply(e, _read(e), p.get("uv_origin", "bottom"), "top")
    base = new["params"]["filename"]["file"]
    # The shared generated PLY stays as other writers want it; LuxCore's is a variant of it beside it, its uv
    # properties renamed u -> s and v -> t (the same length, so the header stays valid).
    new["params"]["filename"] = {"file": MeshFile(base.mesh, base.stem, base.suffix, variant="-st",
                                                  renamed=((b" u\n", b" s\n"), (b" v\n", b" t\n")))}
    new["params"]["st_uvs"] = True
    return new, detail


# -- meshes -------------------------------------------------------------------------------------
@converter
def rectangle_to_mesh(e: dict, scene: dict) -> dict:
    """Mitsuba rectangle -> the same two triangles as an inline mesh (exact).

    Domain: a Mitsuba rectangle: the same two triangles, exact; every other parameter (to_world, flip_normals,
    emitters) kept."""
    e["type"] = "trianglemesh"
    e["params"].update(meshes.rectangle())
    return e


@converter
def cube_to_mesh(e: dict, scene: dict) -> dict:
    """Mitsuba cube -> its 12 triangles with per-face normals and uv (exact).

    Domain: a Mitsuba cube: its 12 triangles with normals and uv, exact; every other parameter kept."""
    e["type"] = "trianglemesh"
    e["params"].update(meshes.cube())
    return e


@converter
def loopsubdiv_to_mesh(e: dict, scene: dict) -> dict:
    """Loop subdivision surface -> its control mesh (subdivision is not applied).

    Domain: a loop subdivision surface (positions, indices): its control mesh as a trianglemesh, `levels` dropped
    (subdivision not applied, the smooth limit surface lost)."""
    e["type"] = "trianglemesh"
    e["params"].pop("levels", None)
    return e


def _inline_mesh(p: dict):
    pos = np.asarray(p["positions"], dtype=np.float64).reshape(-1, 3)
    idx = p.get("indices")
    idx = np.arange(3).reshape(1, 3) if idx is None and len(pos) == 3 else np.asarray(idx).reshape(-1, 3)

    def opt(name: str, k: int):
        a = p.get(name)
        return None if a is None or np.size(a) != len(pos) * k else np.asarray(a, dtype=np.float64).reshape(-1, k)

    return Mesh(pos, idx.astype(np.int64), opt("normals", 3), opt("uvs", 2))


_FILE_KEYS = ("positions", "indices", "normals", "uvs", "tangents", "face_indices")


def _to_ply(e: dict, mesh, origin_now: str, origin: str) -> tuple:
    """Point e at a generated PLY of `mesh` (a generated.MeshFile request), with uvs in the `origin` convention;
    non-finite normals are recomputed (meshes.repair_normals; said in the detail), so no NaN reaches the target."""
    if origin != origin_now:
        mesh = meshes.flip_v(mesh)
    repaired = ""
    if mesh.normals is not None and not np.isfinite(mesh.normals).all():
        fixed, count, fallback = meshes.repair_normals(mesh.positions, mesh.indices, mesh.normals)
        mesh = replace(mesh, normals=fixed)
        repaired = (f"; {count} non-finite vertex normals recomputed from the faces around them"
                    + (f" ({fallback} touched by no face: (1, 0, 0))" if fallback else ""))
    stem = e.get("id") or Path(str(e["params"].get("filename", {}).get("file", "mesh"))).stem
    params = {k: v for k, v in e["params"].items() if k not in _FILE_KEYS}
    params["filename"] = {"file": MeshFile(mesh, stem)}  # written by the exporter (generated.fulfil)
    params["uv_origin"] = origin
    e["type"] = "plymesh"
    e["params"] = params
    if repaired:  # no longer exact: the fallback is reported approximated (exporter: a third element)
        return e, f"{mesh.n_triangles} triangles{repaired}", False
    return e, f"{mesh.n_triangles} triangles"


def _read(e: dict):
    f = e["params"]["filename"]["file"]
    if not Path(f).is_file():
        raise MissingAsset(f"referenced mesh file not found: {f}")
    kind = e["type"]
    index = int(e["params"].get("shape_index", 0)) if kind == "serialized" else 0
    try:
        return meshes.read_once(f, (kind, index), lambda: meshes.read_file(kind, f, index))
    except ValueError as exc:  # a malformed mesh file, or one beyond --max-input-size: located at its shape

        raise ConversionError(str(exc), Loc.of_element(e)) from None


def _inline_to_ply(origin: str) -> Callable[[dict, dict], tuple]:
    """The fallback that writes an inline triangle mesh as a binary PLY with uvs at the image `origin`."""
    def inline(e: dict, scene: dict) -> tuple:
        # Canonical inline uvs use the bottom-left image origin.
        return _to_ply(e, _inline_mesh(e["params"]), "bottom", origin)

    inline.__name__ = inline.__qualname__ = f"mesh_to_ply_{origin}"
    inline.__doc__ = (f"Inline triangle mesh -> a binary PLY next to the scene, uvs with v = 0 at the image {origin} "
                      "(exact).\n\nDomain: a trianglemesh (positions, indices; normals and uvs kept when one per "
                      "vertex, else dropped): a plymesh, exact; other parameters kept.")
    return inline


def _file_to_ply(origin: str) -> Callable[[dict, dict], tuple]:
    """The fallback that rewrites a mesh file as a binary PLY with uvs at the image `origin`."""
    def from_file(e: dict, scene: dict) -> tuple:
        return _to_ply(e, _read(e), e["params"].get("uv_origin", "bottom"), origin)

    from_file.__name__ = from_file.__qualname__ = f"file_to_ply_{origin}"
    from_file.__doc__ = (f"A mesh file (OBJ, serialized, PLY) -> a binary PLY, uvs with v = 0 at the image {origin} "
                         "(exact).\n\nDomain: objmesh, serialized (shape_index) or plymesh elements whose file "
                         "exists: a plymesh, exact; other parameters kept; a missing file raises MissingAsset.")
    return from_file


mesh_to_ply_bottom = converter(_inline_to_ply("bottom"))


mesh_to_ply_top = converter(_inline_to_ply("top"))


file_to_ply_bottom = converter(_file_to_ply("bottom"))


file_to_ply_top = converter(_file_to_ply("top"))


def _to_obj(e: dict, mesh) -> tuple:
    """Point e at a generated OBJ of `mesh` (a generated.MeshFile request; uvs with v = 0 at the image bottom, as
    OBJ keeps them)."""
    params = {k: v for k, v in e["params"].items() if k not in _FILE_KEYS}
    params["filename"] = {"file": MeshFile(mesh, e.get("id") or "mesh", "obj")}
    params["uv_origin"] = "bottom"
    e["type"] = "objmesh"
    e["params"] = params
    return e, f"{mesh.n_triangles} triangles"


@converter
def mesh_to_obj(e: dict, scene: dict) -> tuple:
    """Inline triangle mesh -> an OBJ file next to the scene (exact), for a renderer that reads OBJ meshes only.

    Domain: a trianglemesh (positions, indices; normals and uvs kept when one per vertex): an objmesh, exact;
    other parameters kept."""
    return _to_obj(e, _inline_mesh(e["params"]))


@converter
def file_to_obj(e: dict, scene: dict) -> tuple:
    """A mesh file (PLY, serialized) -> an OBJ file (exact; uvs moved to v = 0 at the image bottom).

    Domain: plymesh or serialized elements whose file exists: an objmesh, exact; other parameters kept; a
    missing file raises MissingAsset."""
    mesh = _read(e)
    if e["params"].get("uv_origin", "bottom") != "bottom":
        mesh = meshes.flip_v(mesh)
    return _to_obj(e, mesh)


_ANALYTIC = ("radius", "z_min", "z_max", "phi_max", "inner_radius", "height", "p1", "p2")


def _unit_shape(kind: str, params: dict) -> tuple[dict, list[float] | None]:
    """A full sphere (no z clipping) or a disk without a hole as the unit one and the scale that makes it this one
    (diag(r, r, r, 1); a disk's height stays: diag(r, r, 1, 1)), so scenes of many small spheres or disks share one
    tessellated mesh (the mesh of radius r is r times the unit mesh: the same rings and segments); others as they
    are, with None."""
    r = params.get("radius", 1.0)
    if not isinstance(r, (int, float)) or isinstance(r, bool) or not math.isfinite(r) or r <= 0.0 or r == 1.0:
        return params, None
    r = float(r)
    if kind == "sphere" and params.get("z_min") in (None, -r) and params.get("z_max") in (None, r):
        unit = {k: v for k, v in params.items() if k not in ("z_min", "z_max")}
        return {**unit, "radius": 1.0}, [r, r, r, 1.0]
    if kind == "disk" and not params.get("inner_radius"):
        return {**params, "radius": 1.0}, [r, r, 1.0, 1.0]
    return params, None


@converter
def tessellate_shape(e: dict, scene: dict) -> tuple[dict, str]:
    """An analytic shape the target lacks -> a triangle mesh (resolution from --tessellation, default 64 segments
    around a full circle), with the maximum distance from the exact surface stated in the report.

    Domain: an analytic shape of tessellate.SHAPES (sphere, cylinder, disk, cone, paraboloid, hyperboloid, rectangle,
    cube; parameters radius, z_min, z_max, phi_max, inner_radius, height, p1, p2): a trianglemesh, the max deviation
    reported; other parameters (material, to_world, emitters) kept; a full sphere or a disk without a hole becomes the
    unit one's mesh under to_world x diag(r, r, r | 1, 1) (`_unit_shape`). Another type raises ValueError."""
    resolution = (scene.get("options") or {}).get("tessellation")
    shape_params, scale = _unit_shape(e["type"], e["params"])
    mesh, deviation = tessellate(e["type"], shape_params, resolution=resolution)
    size = max(float(np.abs(mesh.positions).max()), 1e-30)
    params = {k: v for k, v in e["params"].items() if k not in _ANALYTIC}
    params.update(positions=mesh.positions, indices=mesh.indices, normals=mesh.normals, uvs=mesh.uvs)
    if scale is not None:  # the unit shape's mesh, scaled by the transform: one mesh file for every radius
        to_world = np.asarray(params.get("to_world", np.eye(4)), dtype=np.float64)
        params["to_world"] = to_world @ np.diag(scale)
        deviation *= scale[0]
        size *= scale[0]
    e["type"] = "trianglemesh"
    e["params"] = params
    return e, (f"{mesh.n_triangles} triangles, max deviation {deviation:.3g} "
               f"({deviation / size:.2%} of its size), {resolution or 64} segments per circle")
