"""pbrt-v4 `bilinearmesh` patches as triangles (indices p00, p10, p01, p11 per patch: pbrt-v4 src/pbrt/shapes.cpp BilinearPatch::CreateMesh)."""
from __future__ import annotations

import numpy as np


def bilinear_to_triangles(indices: np.ndarray) -> np.ndarray:
    """(F, 4) patch indices in pbrt-v4's order p00, p10, p01, p11 -> (2F, 3) triangles
    (p00, p10, p11) and (p00, p11, p01), counter-clockwise like the patch's dpdu x dpdv."""
    q = np.asarray(indices).reshape(-1, 4)
    tris = np.empty((len(q), 2, 3), dtype=q.dtype)
    tris[:, 0] = q[:, [0, 1, 3]]
    tris[:, 1] = q[:, [0, 3, 2]]
    return tris.reshape(-1, 3)
