"""Wavefront OBJ meshes read and written with numpy.

Reading is vectorised: the file is read once, lines are classified by their
first token with numpy, the numbers of all `v`, `vt` and `vn` lines are
converted by one numpy call per kind, and all face lines are tokenised and
converted together. Only the split into meshes (one per `o`, `g` or `usemtl`
statement) loops, once per group.

What the reader keeps and how:
- `v x y z [w]`: positions; `w` is ignored. `v x y z r g b` on *every* v line
  gives vertex colours; a file mixing 3- and 6-number v lines has none.
- `vt u [v [w]]`: uvs (u, v), **as stored in the file**. Mitsuba's obj plugin
  flips v on load by default (`flipTexCoords`/`flip_tex_coords` true), the
  reader does not: the Mesh keeps the file's uv and whoever writes a scene for a
  renderer that flips must account for it.
- `vn x y z`: normals, as stored (not normalised).
- `f` with `v`, `v/vt`, `v//vn` or `v/vt/vn` corners, 1-based or negative
  (relative to the vertices defined so far) indices; a positive index may name
  any vertex of the file. Polygons are triangulated as fans (0, i, i+1).
- Each mesh has its own vertices: every distinct (v, vt, vn) triple used by its
  faces becomes one vertex, so that one index addresses position, uv and normal
  together. An attribute that only some corners of a mesh have is dropped for
  that mesh.
- `o name`, `g name` and `usemtl name` each start a new mesh; the name comes
  from the last `o`/`g`, the material from the last `usemtl`. Meshes without
  faces are dropped.
- `#` comments, `s`, `mtllib`, `l`, `p`, `vp` and other statements are ignored;
  a backslash at the end of a line continues it on the next line.

Malformed input (a bad number, an index out of range or 0, a face with fewer
than three corners, a corner that is not one of the four forms) raises
ValueError naming the file and "line N".
"""
from __future__ import annotations

import io
import re
import warnings
from pathlib import Path

import numpy as np

from .. import numtext
from .mesh import Mesh, MeshError

__all__ = ["read_obj", "write_obj"]

_OTHER, _V, _VT, _VN, _F, _O, _G, _USEMTL = range(8)
_SPACE, _NL, _SLASH = 32, 10, 47

_WS_TABLE = bytes.maketrans(b"\t\r\v\f", b"    ")
_COMMENT = re.compile(rb"#[^\n]*")
_LEADING = re.compile(rb"(?m)^ +")
_CONTINUATION = re.compile(rb"\\ *\n")
_CORNER = re.compile(rb"^[+-]?\d+(?:/[+-]?\d+|//[+-]?\d+|/[+-]?\d+/[+-]?\d+)?$")


def read_obj(path, *, dtype=np.float32) -> list[Mesh]:
    """The meshes of an OBJ file, one per `o`/`g`/`usemtl` group that has faces.

    Positions, normals and uvs are `dtype` (float32 by default, float64 on
    request); colours are float32; indices are int32 (int64 beyond 2**31 vertices).
    uvs are the file's: v is not flipped (Mitsuba's obj plugin flips it by default).
    """
    path = Path(path)
    # A number beyond the float32 range becomes inf, as a C reader's cast does, without numpy's overflow warning;
    # what is not finite is for the caller to judge (meshio.mesh.non_finite).
    with np.errstate(over="ignore"):
        return _Parser(path.read_bytes(), str(path), np.dtype(dtype)).meshes()


class _Parser:
    def __init__(self, raw: bytes, source: str, dtype: np.dtype):
        self.source = source
        self.dtype = dtype
        data = raw
        if any(c in data for c in (b"\t", b"\r", b"\v", b"\f")):
            data = data.translate(_WS_TABLE)
        if b"#" in data:
            data = _COMMENT.sub(b"", data)
        if not data.endswith(b"\n"):
            data += b"\n"
        self._lines(data)
        if (self.arr[self.starts] == _SPACE).any():
            data = _LEADING.sub(b"", data)
            self._lines(data)
        # Newlines are kept by every rewrite above, and the continuation rewrite
        # below keeps offsets: `self.physical` numbers the lines as in the file.
        self.physical = data
        if b"\\" in data:
            cont = _CONTINUATION.sub(lambda m: b" " * len(m.group()), data)
            if cont != data:
                self._lines(cont)
        self.kinds = self._classify()

    def _lines(self, data: bytes) -> None:
        self.data = data
        self.arr = np.frombuffer(data, np.uint8)
        nl = np.flatnonzero(self.arr == _NL)
        self.starts = np.concatenate(([0], nl[:-1] + 1))
        self.lens = nl + 1 - self.starts  # including the newline

    # -- lines ---------------------------------------------------------------
    def _classify(self) -> np.ndarray:
        """The kind of each line, from its first bytes (every line ends with a newline)."""
        arr, starts = self.arr, self.starts
        last = len(arr) - 1

        def byte(lines, k):
            return arr[np.minimum(starts[lines] + k, last)]

        def sep(x):
            return (x == _SPACE) | (x == _NL)

        kinds = np.zeros(len(starts), np.uint8)
        b0 = arr[starts]
        b1 = arr[np.minimum(starts + 1, last)]
        s1 = sep(b1)
        for kind, c in ((_V, "v"), (_F, "f"), (_O, "o"), (_G, "g")):
            kinds[(b0 == ord(c)) & s1] = kind
        two = np.flatnonzero((b0 == ord("v")) & ((b1 == ord("t")) | (b1 == ord("n"))))
        if two.size:
            s2 = sep(byte(two, 2))
            kinds[two[s2 & (b1[two] == ord("t"))]] = _VT
            kinds[two[s2 & (b1[two] == ord("n"))]] = _VN
        u = np.flatnonzero(b0 == ord("u"))
        if u.size:
            usemtl = sep(byte(u, 6))
            for k, c in enumerate(b"usemtl"):
                usemtl &= byte(u, k) == c
            kinds[u[usemtl]] = _USEMTL
        return kinds

    def lineno(self, line: int) -> int:
        return self.physical.count(b"\n", 0, int(self.starts[line])) + 1

    def error(self, line: int, what: str) -> MeshError:
        n = self.lineno(line)
        return MeshError(f"{self.source}: line {n}: {what}", self.source, n)

    def text(self, line: int) -> str:
        s = int(self.starts[line])
        return self.data[s:s + int(self.lens[line]) - 1].decode("utf-8", "replace")

    def gather(self, kind: int, keyword: int):
        """(payload, line index in the file of each payload line, payload start of each line).

        The payload is a writable uint8 copy of the lines of `kind`, each ending with a
        newline, with the keyword blanked."""
        sel = np.flatnonzero(self.kinds == kind)
        if sel.size == 0:
            return np.zeros(0, np.uint8), sel, sel
        lens = self.lens[sel]
        breaks = np.flatnonzero(np.diff(sel) != 1) + 1
        if len(breaks) < 256:  # few runs of consecutive lines: slice them
            first = np.concatenate(([0], breaks))
            stop = np.concatenate((breaks, [len(sel)])) - 1
            pieces = [self.arr[self.starts[sel[a]]:self.starts[sel[z]] + self.lens[sel[z]]]
                      for a, z in zip(first, stop)]
            payload = np.concatenate(pieces)
        else:
            chosen = np.zeros(len(self.starts), bool)
            chosen[sel] = True
            payload = self.arr[np.repeat(chosen, self.lens)]
        pstart = np.concatenate(([0], np.cumsum(lens[:-1])))
        for k in range(keyword):
            payload[pstart + k] = _SPACE
        return payload, sel, pstart

    @staticmethod
    def tokens(payload: np.ndarray, pstart: np.ndarray):
        """Start offsets of the whitespace-separated tokens and the count per line."""
        ws = payload <= _SPACE  # blanks and newlines (tabs and CRs are blanks by now)
        tokpos = np.flatnonzero(ws[:-1] & ~ws[1:]) + 1  # the first byte of a payload is a blank
        return tokpos, _per_segment(tokpos, pstart, len(payload))

    # -- numbers -------------------------------------------------------------
    def numbers(self, buf: bytes, counts: np.ndarray, dtype, on_error) -> np.ndarray:
        """All numbers of `buf`, converted by numpy in one call; `on_error()` raises."""
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                if len(counts) and counts.min() == counts.max():  # a table: numpy's C reader is faster
                    vals = np.loadtxt(io.BytesIO(buf), dtype=dtype, comments=None, ndmin=2).ravel()
                else:
                    vals = numtext.fromstring(buf, dtype)
        except (ValueError, DeprecationWarning):
            vals = None
        if vals is None or len(vals) != int(counts.sum()):
            on_error()
            raise MeshError(f"{self.source}: numbers could not be read", self.source)
        return vals

    def _bad_number(self, buf: bytes, sel, counts) -> None:
        """Error path: find the first line the fast conversion did not accept."""
        for i, line in enumerate(buf.split(b"\n")[:len(sel)]):
            if _count_numbers(line, np.float64) != counts[i]:
                bad = next((t for t in line.split() if _count_numbers(t, np.float64) != 1), line.strip())
                raise self.error(sel[i], f"bad number {bad.decode('utf-8', 'replace')!r}")

    def _bad_corner(self, payload: np.ndarray, sel) -> None:
        """Error path: find the first face corner that is not one of the four forms."""
        for i, line in enumerate(payload.tobytes().split(b"\n")[:len(sel)]):
            bad = next((t for t in line.split() if not _CORNER.match(t)), None)
            if bad is not None:
                raise self.error(sel[i], f"bad face corner {bad.decode('utf-8', 'replace')!r}")
            if _count_numbers(line.replace(b"/", b" "), np.int64) < 0:
                raise self.error(sel[i], f"bad face index in {line.strip().decode('utf-8', 'replace')!r}")

    def vectors(self, kind: int, keyword: int, allowed: tuple[int, ...], name: str):
        """(values per line as rows of the first max(allowed) columns, counts, line indices)."""
        payload, sel, pstart = self.gather(kind, keyword)
        if sel.size == 0:
            return np.zeros((0, max(allowed))), np.zeros(0, np.int64), sel
        _, counts = self.tokens(payload, pstart)
        ok = np.isin(counts, allowed)
        if not ok.all():
            i = int(np.argmin(ok))
            raise self.error(sel[i], f"`{name}` needs {' or '.join(map(str, allowed))} numbers, got {counts[i]}")
        buf = payload.tobytes()
        vals = self.numbers(buf, counts, np.float64, lambda: self._bad_number(buf, sel, counts))
        width = max(allowed)
        if counts.min() == counts.max():
            rows = vals.reshape(len(sel), -1)
            if rows.shape[1] < width:
                rows = np.concatenate([rows, np.zeros((len(rows), width - rows.shape[1]))], axis=1)
            return rows[:, :width], counts, sel
        off = np.cumsum(counts) - counts
        rows = np.zeros((len(sel), width))
        for k in range(width):
            has = counts > k
            rows[has, k] = vals[off[has] + k]
        return rows, counts, sel

    # -- faces ---------------------------------------------------------------
    def faces(self, nv: int, nt: int, nn: int):
        """Per corner (v, vt, vn) 0-based indices (-1 when absent), corners per face, face lines."""
        payload, sel, pstart = self.gather(_F, 1)
        if sel.size == 0:
            z = np.zeros(0, np.int64)
            return z, z, z, z, sel
        tokpos, counts = self.tokens(payload, pstart)
        if counts.min() < 3:
            i = int(np.argmax(counts < 3))
            raise self.error(sel[i], f"a face needs at least 3 corners, got {counts[i]}")
        slash = np.flatnonzero(payload == _SLASH)
        form = _uniform_form(slash, tokpos, len(payload))
        if form is None:
            nslash = _per_segment(slash, tokpos, len(payload))
            double = slash[:-1][np.diff(slash) == 1]
            ndouble = _per_segment(double, tokpos, len(payload))
            form = np.full(len(tokpos), -1, np.int64)
            form[nslash == 0] = 0
            form[(nslash == 1) & (ndouble == 0)] = 1
            form[(nslash == 2) & (ndouble == 1)] = 2
            form[(nslash == 2) & (ndouble == 0)] = 3
            if (form < 0).any():
                self._bad_corner(payload, sel)
            nnum = np.array([1, 2, 2, 3])[form]  # numbers per corner
            per_line = np.diff(np.cumsum(nnum)[np.cumsum(counts) - 1], prepend=0)
        else:  # every corner has the same form: the numbers are a table
            per_line = counts * (1, 2, 2, 3)[form]
        payload[slash] = _SPACE
        vals = self.numbers(payload.tobytes(), per_line, np.int64,
                            lambda: self._bad_corner(self.gather(_F, 1)[0], sel))
        if np.ndim(form) == 0:
            table = vals.reshape(len(tokpos), -1)
            raw_v = table[:, 0]
            raw_t = table[:, 1] if form in (1, 3) else None
            raw_n = table[:, -1] if form in (2, 3) else None
            has_t = has_n = None
        else:
            off = np.cumsum(nnum) - nnum
            last = len(vals) - 1
            has_t = (form == 1) | (form == 3)
            has_n = form >= 2
            raw_v = vals[off]
            raw_t = np.where(has_t, vals[np.minimum(off + 1, last)], 0)
            raw_n = np.where(form == 2, vals[np.minimum(off + 1, last)], vals[np.minimum(off + 2, last)])
        v = self._resolve(raw_v, None, _V, counts, nv, sel, "vertex")
        t = self._resolve(raw_t, has_t, _VT, counts, nt, sel, "texture coordinate")
        n = self._resolve(raw_n, has_n, _VN, counts, nn, sel, "normal")
        return v, t, n, counts, sel

    def _resolve(self, raw, present, kind, counts, total, sel, what) -> np.ndarray:
        """0-based indices from the file's 1-based or negative ones; -1 where `present` is False."""
        ncorner = int(counts.sum())
        if raw is None:
            return np.full(ncorner, -1, np.int64)
        if present is None and raw.size and raw.min() > 0 and raw.max() <= total:
            return raw - 1
        before = np.repeat(np.cumsum(self.kinds == kind)[sel], counts)
        idx = np.where(raw > 0, raw - 1, raw + before)
        bad = (raw == 0) | (idx < 0) | (idx >= total)
        if present is not None:
            bad &= present
        if bad.any():
            c = int(np.argmax(bad))
            face = int(np.searchsorted(np.cumsum(counts), c, side="right"))
            raise self.error(sel[face], f"{what} index {raw[c]} out of range ({total} defined)")
        return idx if present is None else np.where(present, idx, -1)

    # -- meshes --------------------------------------------------------------
    def meshes(self) -> list[Mesh]:
        pos, vcounts, _ = self.vectors(_V, 1, (3, 4, 6, 7), "v")
        uv, _, _ = self.vectors(_VT, 2, (1, 2, 3), "vt")
        nor, _, _ = self.vectors(_VN, 2, (3,), "vn")
        colors = pos[:, 3:6].astype(np.float32) if len(pos) and (vcounts == 6).all() else None
        pos = pos[:, :3]
        v, t, n, counts, flines = self.faces(len(pos), len(uv), len(nor))
        if flines.size == 0:
            return []
        # fan triangulation, as corner numbers
        corner0 = np.cumsum(counts) - counts
        if (counts == 3).all():
            tris = np.arange(len(v)).reshape(-1, 3)
            tri0 = np.arange(len(counts)) * 1
        else:
            ntri = counts - 2
            tri0 = np.cumsum(ntri) - ntri
            face = np.repeat(np.arange(len(counts)), ntri)
            k = np.arange(len(face)) - tri0[face]
            base = corner0[face]
            tris = np.stack([base, base + k + 1, base + k + 2], axis=1)
        ntris = len(tris)
        # grouping: each o/g/usemtl line starts a group
        bounds = np.flatnonzero((self.kinds == _O) | (self.kinds == _G) | (self.kinds == _USEMTL))
        group = np.searchsorted(bounds, flines)  # faces are in file order, so groups are contiguous
        firsts = np.searchsorted(group, np.arange(len(bounds) + 2))
        names = [""]
        materials: list[str | None] = [None]
        for line in bounds:
            kind, rest = self.kinds[line], self.text(line).split(None, 1)
            value = rest[1].strip() if len(rest) > 1 else ""
            names.append(value if kind != _USEMTL else names[-1])
            materials.append((value or None) if kind == _USEMTL else materials[-1])
        out = []
        for g in range(len(bounds) + 1):
            f0, f1 = int(firsts[g]), int(firsts[g + 1])
            if f0 == f1:
                continue
            c0 = int(corner0[f0])
            c1 = int(corner0[f1]) if f1 < len(counts) else len(v)
            t0 = int(tri0[f0])
            t1 = int(tri0[f1]) if f1 < len(counts) else ntris
            out.append(self._mesh(pos, uv, nor, colors, v[c0:c1], t[c0:c1], n[c0:c1],
                                  tris[t0:t1] - c0, names[g], materials[g]))
        return out

    def _mesh(self, pos, uv, nor, colors, v, t, n, tris, name, material) -> Mesh:
        has_t = bool((t >= 0).all())
        has_n = bool((n >= 0).all())
        cols = [v] + ([t] if has_t else []) + ([n] if has_n else [])
        uniq, inv = _unique_rows(cols)
        vi = uniq[0]
        ti = uniq[1] if has_t else None
        ni = uniq[-1] if has_n else None
        index_type = np.int32 if len(vi) < 2**31 else np.int64
        return Mesh(
            positions=pos[vi].astype(self.dtype),
            indices=inv[tris].astype(index_type),
            normals=nor[ni].astype(self.dtype) if ni is not None else None,
            uvs=uv[ti, :2].astype(self.dtype) if ti is not None else None,
            colors=colors[vi] if colors is not None else None,
            name=name,
            material=material,
        )


def _uniform_form(slash: np.ndarray, tokpos: np.ndarray, end: int):
    """0 (v), 1 (v/vt), 2 (v//vn) or 3 (v/vt/vn) when every token has that form, else None.

    `slash` holds the offsets of the slashes, `tokpos` those of the tokens (sorted)."""
    n = len(tokpos)
    if len(slash) == 0:
        return 0
    nxt = np.append(tokpos[1:], end)
    if len(slash) == n and (slash > tokpos).all() and (slash < nxt).all():
        return 1
    if len(slash) == 2 * n:
        a, b = slash[0::2], slash[1::2]
        if (a > tokpos).all() and (b < nxt).all():
            adjacent = b == a + 1
            if adjacent.all():
                return 2
            if not adjacent.any():
                return 3
    return None


def _per_segment(positions: np.ndarray, starts: np.ndarray, end: int) -> np.ndarray:
    """How many of the sorted `positions` fall in each segment [starts[i], starts[i + 1]) (the last ends at `end`)."""
    cut = np.searchsorted(positions, np.append(starts, end))
    return np.diff(cut)


def _unique_rows(cols: list[np.ndarray]) -> tuple[list[np.ndarray], np.ndarray]:
    """The distinct rows of the columns (sorted) and, per row, the number of its distinct row."""
    lo = [int(c.min()) for c in cols]
    width = [int(c.max()) - m + 1 for c, m in zip(cols, lo)]
    if float(np.prod([float(w) for w in width])) < 2.0**62:
        key = np.zeros(len(cols[0]), np.int64)
        for c, m, w in zip(cols, lo, width):
            key = key * w + (c - m)
        ukey, inv = np.unique(key, return_inverse=True)
        uniq = []
        for m, w in zip(reversed(lo), reversed(width)):
            uniq.append(ukey % w + m)
            ukey = ukey // w
        return uniq[::-1], inv.ravel()
    rows, inv = np.unique(np.stack(cols, axis=1), axis=0, return_inverse=True)
    return [rows[:, k] for k in range(len(cols))], inv.ravel()


def _count_numbers(text: bytes, dtype) -> int:
    """How many numbers `text` holds (numtext.fromstring), -1 when it does not read all of it."""
    try:
        return len(numtext.fromstring(text, dtype))
    except ValueError:
        return -1


def write_obj(mesh: Mesh, path) -> None:
    """Write one mesh as OBJ: `v` (with rgb when the mesh has colours), `vt`, `vn`, and
    triangles `f v/vt/vn` (or the form the present attributes allow), 1-based.

    float32 arrays are written with 9 significant digits and float64 with 17, so that
    reading the file back gives the same values bit for bit."""
    mesh.validate()

    def fmt(arr: np.ndarray) -> str:
        return "%.17g" if arr.dtype == np.float64 else "%.9g"

    parts = []
    if mesh.name:
        parts.append(f"o {mesh.name}\n")
    nv = mesh.n_vertices
    if nv:
        cols = [np.asarray(mesh.positions, dtype=np.float64)]
        f = fmt(mesh.positions)
        line = "v " + " ".join([f] * 3)
        if mesh.colors is not None:
            cols.append(np.asarray(mesh.colors, dtype=np.float64))
            line += " " + " ".join([fmt(mesh.colors)] * 3)
        parts.append(((line + "\n") * nv) % tuple(np.concatenate(cols, axis=1).ravel().tolist()))
        if mesh.uvs is not None:
            f = fmt(mesh.uvs)
            parts.append((f"vt {f} {f}\n" * nv) % tuple(np.asarray(mesh.uvs, np.float64).ravel().tolist()))
        if mesh.normals is not None:
            f = fmt(mesh.normals)
            parts.append((f"vn {f} {f} {f}\n" * nv) % tuple(np.asarray(mesh.normals, np.float64).ravel().tolist()))
    if mesh.material:
        parts.append(f"usemtl {mesh.material}\n")
    nf = mesh.n_triangles
    if nf:
        corner = {(False, False): "%d", (True, False): "%d/%d", (False, True): "%d//%d",
                  (True, True): "%d/%d/%d"}[(mesh.uvs is not None, mesh.normals is not None)]
        reps = corner.count("%d")
        idx = np.asarray(mesh.indices, np.int64).ravel() + 1
        parts.append((f"f {corner} {corner} {corner}\n" * nf) % tuple(np.repeat(idx, reps).tolist()))
    Path(path).write_text("".join(parts), encoding="utf-8", newline="\n")
