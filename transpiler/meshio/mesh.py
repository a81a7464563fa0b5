"""The in-memory triangle mesh every mesh reader returns and every writer takes."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class MeshError(ValueError):
    """A malformed mesh file. The message names the file; `path` is that file and `line` its line when the
    error has one (a PLY header or ascii body, an OBJ line; 0 for binary data)."""

    def __init__(self, message: str, path=None, line: int = 0):
        super().__init__(message)
        self.path = None if path is None else str(path)
        self.line = int(line)


def non_finite(mesh: "Mesh", normals: bool = True) -> str | None:
    """What is not finite in a mesh's vertex data (`vertex 7 has a non-finite position`), or None; `normals=False`
    leaves the normals out (a non-finite normal can be recomputed from the faces, transpiler.passes.finite_normals)."""
    kinds = (("positions", "position"), ("normals", "normal"), ("uvs", "uv"))
    for name, what in (kinds if normals else (kinds[0], kinds[2])):
        a = getattr(mesh, name)
        if a is None or a.dtype.kind != "f" or not a.size:
            continue
        ok = np.isfinite(a)
        if not ok.all():
            i = int(np.flatnonzero(~ok.all(axis=1))[0])
            return f"vertex {i} has a non-finite {what}"
    return None


@dataclass
class Mesh:
    """A triangle mesh. One index addresses position, normal, uv and colour together.

    positions: (N, 3) float32 or float64. indices: (F, 3) int32 or int64, counter-clockwise
    (right-hand winding normal is the outside). normals: (N, 3) or None. uvs: (N, 2) or None,
    as stored in the file (no v flip). colors: (N, 3) float32 in [0, 1] or None.
    name: the object/group name in the file; material: the OBJ `usemtl` name, if any.
    """

    positions: np.ndarray
    indices: np.ndarray
    normals: np.ndarray | None = None
    uvs: np.ndarray | None = None
    colors: np.ndarray | None = None
    name: str = ""
    material: str | None = None

    @property
    def n_vertices(self) -> int:
        return int(len(self.positions))

    @property
    def n_triangles(self) -> int:
        return int(len(self.indices))

    def validate(self) -> None:
        """Raise ValueError when shapes or index ranges are inconsistent."""
        n = self.n_vertices
        if self.positions.ndim != 2 or self.positions.shape[1] != 3:
            raise ValueError(f"positions must be (N, 3), got {self.positions.shape}")
        if self.indices.ndim != 2 or self.indices.shape[1] != 3:
            raise ValueError(f"indices must be (F, 3), got {self.indices.shape}")
        if self.indices.size and (self.indices.min() < 0 or self.indices.max() >= n):
            raise ValueError("a triangle index is out of range")
        for name, arr, k in (("normals", self.normals, 3), ("uvs", self.uvs, 2), ("colors", self.colors, 3)):
            if arr is not None and arr.shape != (n, k):
                raise ValueError(f"{name} must be ({n}, {k}), got {arr.shape}")
