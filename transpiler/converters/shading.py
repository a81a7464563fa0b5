"""Flat or smooth shading of a mesh without normals: pbrt shades it flat, Mitsuba computes smooth normals.

pbrt-v3 and v4 shade a triangle mesh that has no `N` with its geometric (flat) normals (pbrt-v3
src/shapes/triangle.cpp Triangle::Intersect; pbrt-v4 src/pbrt/shapes.h); Mitsuba 0.6 and 3 compute
area-weighted vertex normals for a mesh without normals unless `face_normals` is set (mitsuba3
src/render/mesh.cpp recompute_vertex_normals; 0.6 `faceNormals`). The canonical `face_normals` (true:
flat) therefore comes in as true from a pbrt mesh without N, and a Mitsuba mesh with smooth normals
that pbrt would shade flat is reported on export.
"""
from __future__ import annotations

from typing import Any

from . import Approx, converter


@converter("shape.pbrt_flat_shading", inverse="shape.pbrt_shading_out")
def pbrt_flat_shading(_: Any, normals: Any = None) -> bool:
    """Import: a pbrt mesh is flat-shaded exactly when it has no N.

    Domain: any value (ignored) and the mesh's N (None or an array): true exactly when N is None; exact."""
    return normals is None


@converter("shape.pbrt_shading_out", inverse="shape.pbrt_flat_shading")
def pbrt_shading_out(face_normals: Any, *args: Any) -> Any:
    """Export: nothing to write (pbrt's shading follows N), approximated when smooth normals that Mitsuba
    would compute are lost (the canonical normals, the last argument, are absent and face_normals false).

    Domain: face_normals (truthy or not) and the canonical normals (last argument): writes nothing (None); reported
    when face_normals is false and there are no normals (pbrt shades flat)."""
    normals = args[-1] if args else None
    if not face_normals and normals is None:
        return Approx(None, "Mitsuba shades a mesh without normals smoothly (computed vertex normals); "
                            "pbrt shades it flat")
    return None


def _ply_has_normals(filename: Any) -> bool | None:
    """Whether a PLY file's vertices carry nx, ny, nz; None when the file cannot be read (then nothing is said)."""
    from ..meshio import ply

    path = filename.get("file") if isinstance(filename, dict) else filename
    if not isinstance(path, str):
        return None
    try:
        header = ply.ply_header(path)
    except (OSError, ValueError):
        return None
    vertex = next((e for e in header["elements"] if e["name"] == "vertex"), None)
    names = {p["name"] for p in (vertex or {}).get("properties", [])}
    return {"nx", "ny", "nz"} <= names


@converter("shape.ply_flat_shading", inverse="shape.ply_shading_out")
def ply_flat_shading(_: Any, filename: Any = None) -> Any:
    """Import of a PLY mesh by a renderer that shades a mesh without normals flat (LuxCore: luxrays
    ExtTriangleMesh uses the geometric normal when the file has none; pbrt plymesh): face_normals is true
    exactly when the file has no vertex normals. An unreadable file says nothing (None: Mitsuba's default).

    Domain: a PLY file name (or {file}): true when its header has no nx, ny, nz, false when it has, None when the
    file cannot be read; exact."""
    has = _ply_has_normals(filename)
    return None if has is None else not has


@converter("shape.ply_shading_out", inverse="shape.ply_flat_shading")
def ply_shading_out(face_normals: Any, *args: Any) -> Any:
    """Export to such a renderer: nothing to write (its shading follows the file), approximated when the
    canonical mesh is to be smooth but its file (the last argument) has no normals for the target to use.

    Domain: face_normals and the PLY file (last argument): writes nothing (None); reported when face_normals is
    false and the file has no vertex normals."""
    if not face_normals and _ply_has_normals(args[-1] if args else None) is False:
        return Approx(None, "Mitsuba shades a mesh without normals smoothly (computed vertex normals); "
                            "this renderer shades it flat")
    return None
