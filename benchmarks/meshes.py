"""Mesh I/O benchmark: write and read a generated grid mesh in every format transpiler.meshio has.

    python benchmarks/meshes.py [--triangles N] [--repeat R] [--dir DIR]

Formats: binary PLY (transpiler.meshio.ply), and, when those modules exist, Wavefront OBJ
(transpiler.meshio.obj.read_obj/write_obj) and Mitsuba .serialized
(transpiler.meshio.serialized.read_serialized/write_serialized). The baselines are numpy's raw
`tofile`/`fromfile` of the same arrays and, when it is installed, the `plyfile` package.

MB/s is the mesh payload (positions, normals, uvs float32 and int32 indices, in memory) per second,
so text and binary formats compare on the same work; the best of R runs is shown (slow ones run
once). Each operation runs in a forked child, so one format's memory does not count against the
next: "py" is tracemalloc's peak of Python and numpy allocations in one call, "rss" the growth of
ru_maxrss (resident set) in the first call. A reader that memory-maps its file (ours, plyfile)
shows the mapped file pages under rss but not under py.
This is a measurement, not a test: it asserts nothing about speed.
"""
from __future__ import annotations

import argparse
import gc
import importlib
import math
import multiprocessing as mp
import resource
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from transpiler.meshio.mesh import Mesh  # noqa: E402

MB = 1e6


def grid_mesh(n_triangles: int) -> Mesh:
    """A w x h grid of quads (two triangles each) on a gentle wave: float32 positions, normals, uvs."""
    quads = max(1, (n_triangles + 1) // 2)
    w = max(1, int(math.sqrt(quads)))
    h = max(1, -(-quads // w))
    u = np.linspace(0.0, 1.0, w + 1, dtype=np.float32)
    v = np.linspace(0.0, 1.0, h + 1, dtype=np.float32)
    uu, vv = np.meshgrid(u, v)
    z = 0.05 * np.sin(6.0 * uu) * np.cos(4.0 * vv)
    positions = np.stack([uu, vv, z], axis=-1).reshape(-1, 3).astype(np.float32)
    dzdu = 0.3 * np.cos(6.0 * uu) * np.cos(4.0 * vv)
    dzdv = -0.2 * np.sin(6.0 * uu) * np.sin(4.0 * vv)
    normals = np.stack([-dzdu, -dzdv, np.ones_like(dzdu)], axis=-1).reshape(-1, 3)
    normals = (normals / np.linalg.norm(normals, axis=1, keepdims=True)).astype(np.float32)
    uvs = np.stack([uu, vv], axis=-1).reshape(-1, 2).astype(np.float32)
    i, j = np.meshgrid(np.arange(w, dtype=np.int32), np.arange(h, dtype=np.int32))
    a = (j * (w + 1) + i).ravel()
    b, c, d = a + 1, a + w + 2, a + w + 1
    indices = np.stack([np.stack([a, b, c], -1), np.stack([a, c, d], -1)], axis=1).reshape(-1, 3)
    return Mesh(positions=positions, indices=np.ascontiguousarray(indices), normals=normals, uvs=uvs, name="grid")


# ----------------------------------------------------------------------------- formats

def raw_write(mesh: Mesh, path) -> None:
    with open(path, "wb") as f:
        for a in (mesh.positions, mesh.normals, mesh.uvs, mesh.indices):
            a.tofile(f)


def raw_reader(mesh: Mesh):
    shapes = [(a.dtype, a.shape) for a in (mesh.positions, mesh.normals, mesh.uvs, mesh.indices)]

    def raw_read(path) -> Mesh:
        with open(path, "rb") as f:
            p, n, t, i = (np.fromfile(f, dtype=dt, count=math.prod(sh)).reshape(sh) for dt, sh in shapes)
        return Mesh(positions=p, indices=i, normals=n, uvs=t)
    return raw_read


def plyfile_write(mesh: Mesh, path) -> None:
    import plyfile
    vertex = np.empty(mesh.n_vertices, dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("nx", "<f4"),
                                                ("ny", "<f4"), ("nz", "<f4"), ("u", "<f4"), ("v", "<f4")])
    for k, name in enumerate("xyz"):
        vertex[name] = mesh.positions[:, k]
        vertex["n" + name] = mesh.normals[:, k]
    vertex["u"], vertex["v"] = mesh.uvs[:, 0], mesh.uvs[:, 1]
    face = np.empty(mesh.n_triangles, dtype=[("vertex_indices", "<i4", (3,))])
    face["vertex_indices"] = mesh.indices
    plyfile.PlyData([plyfile.PlyElement.describe(vertex, "vertex"),
                     plyfile.PlyElement.describe(face, "face", len_types={"vertex_indices": "u1"},
                                                 val_types={"vertex_indices": "i4"})],
                    text=False, byte_order="<", comments=["written by plyfile"]).write(str(path))


def _plyfile_mesh(data) -> Mesh:
    v = data["vertex"]
    positions = np.stack([v["x"], v["y"], v["z"]], axis=1)
    normals = np.stack([v["nx"], v["ny"], v["nz"]], axis=1)
    uvs = np.stack([v["u"], v["v"]], axis=1)
    f = data["face"]["vertex_indices"]
    indices = np.array(f) if f.dtype != object else np.vstack(f)
    return Mesh(positions=positions, indices=indices.astype(np.int32, copy=False), normals=normals, uvs=uvs)


def plyfile_read(path) -> Mesh:
    import plyfile
    return _plyfile_mesh(plyfile.PlyData.read(str(path)))


def plyfile_read_known(path) -> Mesh:
    import plyfile
    return _plyfile_mesh(plyfile.PlyData.read(str(path), known_list_len={"face": {"vertex_indices": 3}}))


def _first_mesh(result):
    if isinstance(result, (list, tuple)):
        result = result[0]
    if isinstance(result, dict):
        result = Mesh(**{k: result.get(k) for k in ("positions", "indices", "normals", "uvs", "colors")})
    return result


def _adapt(write, read):
    def w(mesh, path):
        try:
            write(mesh, path)
        except TypeError:
            write(path, mesh)

    def r(path):
        return _first_mesh(read(path))
    return w, r


def formats(mesh: Mesh) -> tuple[list[tuple], list[str]]:
    """(name, suffix, write, read) for each baseline and available format; notes on skipped ones."""
    out = [("numpy raw tofile/fromfile", ".bin", raw_write, raw_reader(mesh))]
    notes = []
    candidates = [("ply binary (transpiler)", ".ply", "transpiler.meshio.ply", "write_ply", "read_ply"),
                  ("obj (transpiler)", ".obj", "transpiler.meshio.obj", "write_obj", "read_obj"),
                  ("serialized (transpiler)", ".serialized", "transpiler.meshio.serialized",
                   "write_serialized", "read_serialized")]
    for name, suffix, module, wname, rname in candidates:
        try:
            mod = importlib.import_module(module)
        except ModuleNotFoundError as e:
            if e.name == module:
                notes.append(f"{name}: skipped, {module} does not exist yet")
                continue
            notes.append(f"{name}: skipped, import failed: {e}")
            continue
        except Exception as e:  # a module being written by someone else may not import yet
            notes.append(f"{name}: skipped, import failed: {type(e).__name__}: {e}")
            continue
        if not (hasattr(mod, wname) and hasattr(mod, rname)):
            notes.append(f"{name}: skipped, {module} has no {wname}/{rname}")
            continue
        out.append((name, suffix, *_adapt(getattr(mod, wname), getattr(mod, rname))))
    try:
        import plyfile
        out.append((f"plyfile {plyfile.__version__ if hasattr(plyfile, '__version__') else ''}".strip(),
                    ".plyfile.ply", plyfile_write, plyfile_read))
        out.append(("plyfile, known_list_len", ".plyfile.ply", None, plyfile_read_known))
    except ImportError:
        notes.append("plyfile: skipped, not installed (pip install plyfile)")
    return out, notes


# --------------------------------------------------------------------------- measuring

def _trim_heap() -> None:
    """Give freed heap memory back to the OS and restart the resident-set high-water mark (Linux),
    so that the RSS growth of the next call is its own and not hidden under an earlier peak."""
    try:
        import ctypes
        ctypes.CDLL("libc.so.6").malloc_trim(0)
    except (OSError, AttributeError):
        pass
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
    except OSError:
        pass


def _child(conn, fn, args, repeat):
    try:
        gc.collect()
        _trim_heap()
        rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        best = math.inf
        for k in range(repeat):
            t0 = time.perf_counter()
            result = fn(*args)
            dt = time.perf_counter() - t0
            del result
            best = min(best, dt)
            if k == 0:
                rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss0
            gc.collect()
            if dt > 5.0:  # slow ones run once
                break
        tracemalloc.start()
        fn(*args)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        conn.send((best, rss * 1024 / MB, peak / MB, None))  # ru_maxrss is in KiB on Linux
    except Exception as e:
        conn.send((None, None, None, f"{type(e).__name__}: {e}"))
    finally:
        conn.close()


def measure(fn, args, repeat: int):
    """(best time s, RSS growth MB of the first call, tracemalloc peak MB) of fn(*args), measured in
    a forked child so that one format's memory does not count against the next."""
    ctx = mp.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)
    p = ctx.Process(target=_child, args=(child, fn, args, repeat))
    p.start()
    child.close()
    try:
        result = parent.recv()
    except EOFError:
        result = (None, None, None, "the child died")
    p.join()
    if result[3]:
        raise RuntimeError(result[3])
    return result[:3]


def compare(a: Mesh, b: Mesh) -> str:
    worst = 0.0
    for key in ("positions", "normals", "uvs", "indices"):
        x, y = getattr(a, key), getattr(b, key)
        if y is None or np.shape(x) != np.shape(y):
            return f"differs ({key} {None if y is None else np.shape(y)})"
        if not np.array_equal(np.asarray(x), np.asarray(y)):
            if key == "indices":
                return "differs (indices)"
            worst = max(worst, float(np.max(np.abs(np.asarray(x, np.float64) - np.asarray(y, np.float64)))))
    return "bit-exact" if worst == 0 else f"max err {worst:.1e}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--triangles", type=int, default=2_000_000)
    ap.add_argument("--repeat", type=int, default=5, help="runs per operation, the best counts (default 5)")
    ap.add_argument("--dir", default=None, help="where the files go (default: a temporary directory)")
    ns = ap.parse_args(argv)

    mesh = grid_mesh(ns.triangles)
    payload = sum(a.nbytes for a in (mesh.positions, mesh.normals, mesh.uvs, mesh.indices))
    print(f"mesh: {mesh.n_triangles:,} triangles, {mesh.n_vertices:,} vertices, "
          f"payload {payload / MB:.1f} MB (float32 positions/normals/uvs, int32 indices)")
    fmts, notes = formats(mesh)
    rows = []
    with tempfile.TemporaryDirectory(dir=ns.dir) as tmp:
        raw_w = raw_r = None
        for name, suffix, write, read in fmts:
            path = Path(tmp) / ("mesh" + suffix)
            row = {"name": name}
            try:
                if write is not None:
                    row["write"], row["wrss"], row["wpeak"] = measure(write, (mesh, path), ns.repeat)
                row["size"] = path.stat().st_size
                row["read"], row["rrss"], row["rpeak"] = measure(read, (path,), ns.repeat)
                row["check"] = compare(mesh, read(path))
            except Exception as e:
                row["error"] = f"{type(e).__name__}: {e}"
            if name.startswith("numpy raw"):
                raw_w, raw_r = row.get("write"), row.get("read")
            rows.append(row)
            print(f"  measured: {name}", file=sys.stderr, flush=True)

    def f(x, spec):
        width = int(spec.split(".")[0] or 0)
        return "-".rjust(width) if x is None else format(x, spec)

    sys.stderr.flush()
    head = (f"{'format':<28} {'file MB':>8} {'write s':>8} {'W MB/s':>8} {'W/raw':>6} {'read s':>8} "
            f"{'R MB/s':>8} {'R/raw':>6} {'W py/rss MB':>12} {'R py/rss MB':>12}  round trip")
    print(head)
    print("-" * len(head))
    for r in rows:
        if "error" in r:
            print(f"{r['name']:<28} error: {r['error']}")
            continue
        w, rd = r.get("write"), r.get("read")
        print(f"{r['name']:<28} {f(r.get('size', 0) / MB, '8.1f')} {f(w, '8.3f')} "
              f"{f(w and payload / MB / w, '8.0f')} {f(w and raw_w and w / raw_w, '6.2f')} "
              f"{f(rd, '8.3f')} {f(payload / MB / rd, '8.0f')} {f(raw_r and rd / raw_r, '6.2f')} "
              f"{(f(r.get('wpeak'), '.0f') + '/' + f(r.get('wrss'), '.0f')) if w else '-':>12} "
              f"{f(r.get('rpeak'), '.0f') + '/' + f(r.get('rrss'), '.0f'):>12}  {r['check']}")
    for n in notes:
        print(n)
    ply = next((r for r in rows if r["name"].startswith("ply binary") and "error" not in r), None)
    if ply and raw_w and raw_r:
        ok = ply["write"] <= 2 * raw_w and ply["read"] <= 2 * raw_r
        print(f"binary PLY vs raw numpy: write x{ply['write'] / raw_w:.2f}, read x{ply['read'] / raw_r:.2f} "
              f"(target within 2x: {'met' if ok else 'NOT met'})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
