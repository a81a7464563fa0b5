"""Mesh data the converters generate: Mitsuba's rectangle and cube as triangle meshes,
merged OBJ groups, v-flipped uvs, all numpy; and the generated files (PLY and OBJ written by meshio, for the
importer, the passes and the requests of transpiler/generated.py)."""
from __future__ import annotations

import atexit
import hashlib
import os
import shutil
import tempfile
import threading
from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Iterator, TypeVar

import numpy as np

T = TypeVar("T")

if TYPE_CHECKING:
    from .meshio.mesh import Mesh

_GENERATED = threading.local()


_SHARED_READS: ContextVar[dict | None] = ContextVar("transpiler_shared_mesh_reads", default=None)


@contextmanager
def shared_reads() -> Iterator[None]:
    """Inside the block (one export), a mesh file read through `read_once` is parsed once: a Mitsuba scene whose
    thousands of shapes name a dozen OBJ files would otherwise read each file once per shape."""
    token = _SHARED_READS.set({})
    try:
        yield
    finally:
        _SHARED_READS.reset(token)


def read_once(path: str | Path, part: object, load: Callable[[], T]) -> T:
    """`load()`, or what it gave for the same file (device and inode, size, mtime) and `part` (a shape index) earlier
    in the same `shared_reads` block; outside one, always `load()`. Callers must not change what it returns
    (meshes are replaced, not edited: `flip_v`, `dataclasses.replace`)."""
    cache = _SHARED_READS.get()
    if cache is None:
        return load()
    try:
        st = os.stat(path)
        key = (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, part)
    except OSError:
        return load()
    if key not in cache:
        cache[key] = load()
    return cache[key]


def generated_dir() -> Path:
    """A folder for the files a conversion generates (put into OUTDIR by assets), one per thread and process so
    that conversions running side by side (`verify --jobs`, or worker processes forked from one that has
    converted already) never write, read or move each other's files."""
    path = getattr(_GENERATED, "path", None)
    if path is None or _GENERATED.pid != os.getpid():  # a forked child has its parent's thread-locals
        from .outdir import GENERATED_PREFIX, make_dir, remove_leftovers

        tmp = Path(tempfile.gettempdir())
        remove_leftovers(tmp)  # the folders of runs killed before their atexit ran
        path = _GENERATED.path = make_dir(tmp, GENERATED_PREFIX, 0o700)  # its pid tells a later run it is live
        _GENERATED.pid = os.getpid()
        _GENERATED.meshes, _GENERATED.written = {}, set()  # what the parent wrote is not in this folder
        atexit.register(_remove_own, path, os.getpid())
    return path


def _remove_own(path: Path, pid: int) -> None:
    """At exit, remove the generated folder `path` if this process made it (a forked child that exits normally
    runs its parent's exit handlers too, and must leave the parent's folder alone)."""
    if os.getpid() == pid:
        shutil.rmtree(path, ignore_errors=True)


def rectangle() -> dict:
    """Mitsuba `rectangle`: [-1,1]^2 in z=0, normal +z, uv = ((x+1)/2, (y+1)/2) (Mitsuba src/shapes/rectangle.cpp).

    Mitsuba's v = 0 is the image's top row; canonical uvs put v = 0 at the bottom (pbrt's
    convention), so v is returned as 1 - (y+1)/2."""
    p = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float64)
    uv = (p[:, :2] + 1) / 2
    uv[:, 1] = 1.0 - uv[:, 1]
    return {"positions": p, "indices": np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int64),
            "normals": np.tile([0.0, 0.0, 1.0], (4, 1)), "uvs": uv}


def cube() -> dict:
    """Mitsuba `cube`: [-1,1]^3, 24 vertices with per-face normals and [0,1]^2 uv per face."""
    faces = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            u_axis, v_axis = [(1, 2), (2, 0), (0, 1)][axis]
            corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=np.float64)
            p = np.zeros((4, 3))
            p[:, axis] = sign
            p[:, u_axis] = corners[:, 0]
            p[:, v_axis] = corners[:, 1] * sign  # keeps counter-clockwise winding seen from outside
            faces.append((p, n))
    positions = np.concatenate([f[0] for f in faces])
    normals = np.concatenate([np.tile(f[1], (4, 1)) for f in faces])
    base = (np.arange(6) * 4)[:, None]
    indices = (base + np.array([0, 1, 2, 0, 2, 3])).reshape(-1, 3).astype(np.int64)
    # Mitsuba's per-face uv with v flipped into the canonical bottom-left convention.
    uvs = np.tile(np.array([[0, 1], [1, 1], [1, 0], [0, 0]], dtype=np.float64), (6, 1))
    return {"positions": positions, "indices": indices, "normals": normals, "uvs": uvs}


def merge(parts: list) -> "Mesh":
    """Several meshes (OBJ groups) as one; an attribute missing from any part is dropped from all."""
    from .meshio import Mesh

    if len(parts) == 1:
        return parts[0]
    offsets = np.cumsum([0] + [m.n_vertices for m in parts[:-1]])
    idx = np.concatenate([m.indices.astype(np.int64) + o for m, o in zip(parts, offsets)])

    def cat(name: str):
        arrays = [getattr(m, name) for m in parts]
        return None if any(a is None for a in arrays) else np.concatenate(arrays)

    return Mesh(np.concatenate([m.positions for m in parts]), idx, cat("normals"), cat("uvs"), cat("colors"),
                name=parts[0].name)


def flip_v(mesh: "Mesh") -> "Mesh":
    """The same mesh with v -> 1 - v (between the top-left and bottom-left image origins)."""
    from dataclasses import replace

    if mesh.uvs is None:
        return mesh
    uv = np.array(mesh.uvs, copy=True)
    uv[:, 1] = 1.0 - uv[:, 1]
    return replace(mesh, uvs=uv.astype(mesh.uvs.dtype, copy=False))


def generated_path(mesh: "Mesh", stem: str, suffix: str = "ply") -> Path:
    """Where `write_generated` writes `mesh`: the generated folder's `meshes/<stem>-<content hash>.<suffix>`
    (deterministic: the same mesh and stem give the same name)."""
    h = hashlib.sha1()
    for arr in (mesh.positions, mesh.indices, mesh.normals, mesh.uvs, mesh.colors):
        if arr is not None:
            h.update(np.ascontiguousarray(arr).data)  # the buffer itself: no copy of the bytes
    safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in stem) or "mesh"
    return generated_dir() / "meshes" / f"{safe}-{h.hexdigest()[:8]}.{suffix}"


def write_generated(mesh: "Mesh", stem: str, suffix: str = "ply") -> Path:
    """Write a Mesh as binary PLY (or, `suffix` "obj", as OBJ) into the generated folder, named by its content
    (generated_path); for the importer, the passes and generated.MeshFile (converters ask for files, they write
    none)."""
    return ensure_generated(mesh, stem, suffix)[0]


def ensure_generated(mesh: "Mesh", stem: str, suffix: str = "ply") -> tuple[Path, bool]:
    """`write_generated`, and whether this call wrote the file (False: it was there already)."""
    from .meshio.obj import write_obj
    from .meshio.ply import write_ply

    write = write_obj if suffix == "obj" else write_ply
    path = generated_path(mesh, stem, suffix)
    path.parent.mkdir(parents=True, exist_ok=True)
    fresh = not path.exists()
    if fresh:
        write(mesh, path)
    _remember(path, mesh)
    return path, fresh


#: How many of the meshes last written by `write_generated` stay in memory (per thread): the converter that
#: looks at a generated file runs right after it is written, so a few suffice and a large scene's meshes are
#: not all held.
_KEPT_MESHES = 4


def _remember(path: Path, mesh: "Mesh") -> None:
    """Keep `mesh` as the content of the generated file `path` (see `generated_mesh`)."""
    kept = getattr(_GENERATED, "meshes", None)
    if kept is None:
        kept = _GENERATED.meshes = {}
    kept.pop(str(path), None)
    kept[str(path)] = mesh
    while len(kept) > _KEPT_MESHES:
        del kept[next(iter(kept))]
    written = getattr(_GENERATED, "written", None)
    if written is None:
        written = _GENERATED.written = set()
    written.add(str(path))


def is_generated_triangles(path: str | Path) -> bool:
    """Whether `path` is a PLY that `write_generated` wrote in this thread: triangles only, so a reader of the
    file need not open it to learn that."""
    return str(path) in getattr(_GENERATED, "written", ())


def generated_mesh(path: str | Path) -> "Mesh | None":
    """The mesh `write_generated` wrote to `path` when it is one of the last few, else None (read the file).
    Its arrays are as given to `write_generated`: a caller that needs the values as stored checks the dtypes
    (the file holds float32 for anything but float64)."""
    return getattr(_GENERATED, "meshes", {}).get(str(path))


# -- areas (the power normalisation of Lux and LuxCore area lights divides by the emitter's world area) --
def world_area(positions, indices, to_world=None) -> float:
    """Total area of triangles `indices` (F x 3) over `positions` (N x 3) mapped by the 4x4 `to_world`
    (object to world; exact under any affine map, uneven scales and shears included).

    Domain: any finite positions and affine to_world; zero-area (degenerate) triangles add 0, an empty or
    all-degenerate mesh has area 0. The edges are taken in object space and mapped by the linear part
    only: a translation does not change an area, and adding one first (1e8 to a 1e-8 triangle) would
    round the edges away."""
    p = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    tri = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    if tri.size == 0:
        return 0.0
    a, b, c = p[tri[:, 0]], p[tri[:, 1]], p[tri[:, 2]]
    e1, e2 = b - a, c - a
    if to_world is not None:
        lin = np.asarray(to_world, dtype=np.float64).reshape(4, 4)[:3, :3]
        e1, e2 = e1 @ lin.T, e2 @ lin.T
    return float(0.5 * np.linalg.norm(np.cross(e1, e2), axis=1).sum())


def mesh_file_area(path, to_world=None) -> float:
    """World area of the triangles of a PLY file (polygons as fans: the area of a planar polygon)."""
    from .meshio import ply

    mesh = generated_mesh(path)
    if mesh is None or np.asarray(mesh.positions).dtype not in (np.float32, np.float64):
        mesh = ply.read_ply(Path(path))
    return world_area(mesh.positions, mesh.indices, to_world)


def shape_world_area(shape: dict) -> tuple[float | None, str | None]:
    """World area of a canonical mesh shape (trianglemesh, plymesh, rectangle, cube): (area, None), or
    (None, reason) when it cannot be computed (another type, an unreadable file)."""
    params = shape.get("params") or {}
    t = shape.get("type")
    m = params.get("to_world")
    if t == "trianglemesh" and params.get("positions") is not None and params.get("indices") is not None:
        return world_area(params["positions"], params["indices"], m), None
    if t in ("rectangle", "cube"):
        mesh = rectangle() if t == "rectangle" else cube()
        return world_area(mesh["positions"], mesh["indices"], m), None
    if t == "plymesh":
        f = params.get("filename")
        name = f.get("file") if isinstance(f, dict) else f
        try:
            return mesh_file_area(name, m), None
        except (OSError, ValueError, TypeError):
            return None, f"the mesh file {name!r} could not be read for its area"
    return None, f"the area of a {t} shape is not computed"


# -- non-finite normals ------------------------------------------------------------------------------
_FALLBACK_NORMAL = (1.0, 0.0, 0.0)  # Mitsuba 3's value for a vertex no valid face touches (mesh.cpp compute_normals)


def repair_normals(positions, indices, normals) -> tuple[np.ndarray, int, int]:
    """Normals with every non-finite row recomputed as Mitsuba 3 computes a vertex normal (src/render/mesh.cpp
    Mesh::compute_normals, after Thuermer and Wuethrich 1998): the unit normals of the faces around the vertex,
    each weighted by the face's interior angle at it; a vertex that no non-degenerate face touches gets Mitsuba's
    fallback (1, 0, 0). Returns (normals in their dtype, rows recomputed, rows given the fallback)."""
    n = np.array(normals, copy=True)
    bad = ~np.isfinite(n).all(axis=1)
    count = int(np.count_nonzero(bad))
    if not count:
        return n, 0, 0
    p = np.asarray(positions, dtype=np.float64)
    idx = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    faces = idx[bad[idx].any(axis=1)]
    acc = np.zeros((len(n), 3))
    if len(faces):
        v = p[faces]  # F x 3 corners x 3
        fn = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        length = np.linalg.norm(fn, axis=1)
        valid = length > 0
        fn = fn[valid] / length[valid, None]
        v, faces = v[valid], faces[valid]
        for k in range(3):
            e1, e2 = v[:, (k + 1) % 3] - v[:, k], v[:, (k + 2) % 3] - v[:, k]
            l1, l2 = np.linalg.norm(e1, axis=1), np.linalg.norm(e2, axis=1)
            ok = (l1 > 0) & (l2 > 0)
            cos = np.zeros(len(v))
            cos[ok] = np.einsum("ij,ij->i", e1[ok], e2[ok]) / (l1[ok] * l2[ok])
            angle = np.where(ok, np.arccos(np.clip(cos, -1.0, 1.0)), 0.0)
            np.add.at(acc, faces[:, k], fn * angle[:, None])
    rows = np.flatnonzero(bad)
    got = acc[rows]
    length = np.linalg.norm(got, axis=1)
    fallback = ~(length > 0) | ~np.isfinite(length)
    got[~fallback] /= length[~fallback, None]
    got[fallback] = _FALLBACK_NORMAL
    n[rows] = got.astype(n.dtype)
    return n, count, int(np.count_nonzero(fallback))


# -- mesh files a scene references: read once on import, so that no malformed mesh is converted and no non-finite
# -- vertex is copied into an output (README: no NaN or inf reaches an output file) --
_CHECKED: dict[tuple, object] = {}


def read_file(kind: str, path: str | Path, shape_index: int = 0) -> "Mesh":
    """The mesh of a `plymesh`, `objmesh` (its groups merged), `wo3mesh` or `serialized` (mesh `shape_index`) file; meshio's
    MeshError when it is malformed or holds no faces (an OBJ)."""
    from .meshio import obj, ply, serialized, wo3
    from .meshio.mesh import MeshError

    if kind == "wo3mesh":
        return wo3.read_wo3(path)
    if kind == "objmesh":
        parts = obj.read_obj(path)
        if not parts:
            raise MeshError(f"{path}: the file holds no faces", path)
        return merge(parts)
    if kind == "serialized":
        return serialized.read_serialized(path, int(shape_index))
    return ply.read_ply(path)


def check_file(kind: str, path: str | Path, shape_index: int = 0) -> str | None:
    """Read the mesh file a shape references: raise meshio's MeshError when it is malformed; return what in its
    positions, uvs or colours is not finite (`vertex 7 has a non-finite position`), or None. Non-finite normals are
    not a problem here: they are recomputed (nonfinite_normals, transpiler.passes.finite_normals). Each file is read
    once per process while it is unchanged."""
    from .meshio.mesh import MeshError, non_finite

    key = _check_key(kind, path, shape_index)
    p = Path(path)
    if key not in _CHECKED:
        if len(_CHECKED) > 4096:
            _CHECKED.clear()
        try:
            mesh = read_file(kind, p, shape_index)
        except MeshError as exc:
            _CHECKED[key] = exc
        except (OSError, IndexError, OverflowError, MemoryError) as exc:
            _CHECKED[key] = MeshError(f"{p}: cannot be read ({type(exc).__name__}: {exc})", p)
        else:
            problem = non_finite(mesh, normals=False)
            if problem is None and mesh.colors is not None and not np.isfinite(mesh.colors).all():
                problem = "a vertex colour is not finite"
            bad_normals = mesh.normals is not None and mesh.normals.dtype.kind == "f" \
                and not np.isfinite(mesh.normals).all()
            _CHECKED[key] = (problem, bad_normals)
    found = _CHECKED[key]
    if isinstance(found, MeshError):
        raise found
    return found[0]


def nonfinite_normals(kind: str, path: str | Path, shape_index: int = 0) -> bool:
    """Whether the mesh file has a vertex normal with a NaN or infinite component (read once, as check_file)."""
    check_file(kind, path, shape_index)
    return _CHECKED[_check_key(kind, path, shape_index)][1]


def _check_key(kind: str, path: str | Path, shape_index: int) -> tuple:
    """A file's identity while it is unchanged, with the input bound it was read under (a refusal depends on it)."""
    from .inputs import current

    st = os.stat(path)  # the device and inode name the file through any symlink, without resolving its path
    return (st.st_dev, st.st_ino, st.st_mtime_ns, st.st_size, kind, int(shape_index), current().max_input_size)


def finite_part(mesh: "Mesh") -> tuple["Mesh", int, int]:
    """The mesh without its vertices whose position, uv or colour is not finite and without the triangles that use
    them (non-finite normals are recomputed instead, repair_normals); and how many triangles and vertices went."""
    from dataclasses import replace

    bad = np.zeros(mesh.n_vertices, dtype=bool)
    for a in (mesh.positions, mesh.uvs, mesh.colors):
        if a is not None and a.dtype.kind == "f":
            bad |= ~np.isfinite(a).all(axis=1)
    drop = bad[mesh.indices].any(axis=1) if mesh.n_triangles else np.zeros(0, dtype=bool)
    keep = ~bad
    remap = np.cumsum(keep) - 1
    indices = remap[mesh.indices[~drop]].astype(mesh.indices.dtype, copy=False)

    def part(a):
        return None if a is None else np.ascontiguousarray(a[keep])

    return (replace(mesh, positions=part(mesh.positions), indices=indices, normals=part(mesh.normals),
                    uvs=part(mesh.uvs), colors=part(mesh.colors)), int(drop.sum()), int(bad.sum()))
