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

from .. import Approx, converter


@converter(inverse="common.shading.pbrt_shading_out")
def pbrt_flat_shading(_: Any, normals: Any = None) -> bool:
    """Import: a pbrt mesh is flat-shaded exactly when it has no N.

    Domain: any value (ignored) and the mesh's N (None or an array): true exactly when N is None; exact."""
    return normals is None


@converter(inverse=pbrt_flat_shading)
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
