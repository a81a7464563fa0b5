"""PLY meshes read and written with numpy: no Python loop runs per vertex or per face.

`read_ply(path) -> Mesh` reads ascii, binary_little_endian and binary_big_endian files;
`write_ply(mesh, path)` writes binary_little_endian; `ply_header(path)` reads the header only.

Reading, binary: the file is memory-mapped and an element whose rows have a fixed size is one
`np.frombuffer` with a structured dtype; each attribute (x y z, nx ny nz, ...) is then copied
out as one opaque item per row. A list element (faces) is read the same way on the guess that
every row has the list lengths of its first row (all triangles, all quads), and the guess is
checked on the count fields. Copies and checks of big elements run in parallel row ranges on a
small thread pool (numpy releases the GIL), all of a row's attributes copied in one pass. When
the counts are mixed, the row starts are found without a loop over rows: the offset of the next row is computed for every candidate offset at once, and the
chain from the element's first byte is followed by pointer doubling (log2(rows) numpy gathers).
For faces the candidates are first narrowed to offsets where a row of >= 3 in-range indices
could start. Values are then gathered at the row offsets.

Reading, ascii: the body is parsed by one `numtext.fromstring` call (compiled, or numpy); the rows are the non-empty
lines, found from the token and newline positions; lists are walked property by property over
all rows at once. Numbers go through float64 on the way, so float32 data written in ascii with
up to 9 significant digits comes back as the nearest float32 (binary is bit-exact).

Polygons are triangulated as fans (v0, vi, vi+1), grouped by vertex count, in file order; rows
with fewer than 3 indices give no triangle. Any element other than vertex and face, and any
property that is not read, is skipped. A malformed file raises ValueError with a one-line
message naming the file.

Writing: the vertex and face rows are packed into a reused structured array (one vectorised copy
per attribute, a few MB at a time) whose buffer is written as is; the next chunk is packed on a
worker thread while one is written.
"""
from __future__ import annotations

import mmap
import os
import re
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from .. import numtext
from .mesh import Mesh, MeshError

__all__ = ["read_ply", "write_ply", "ply_header", "nonfinite_normals"]

# PLY scalar types (both the original names and the sized aliases) as numpy type codes.
_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}
_FORMATS = {"ascii": None, "binary_little_endian": "<", "binary_big_endian": ">"}
_UV_NAMES = (("u", "v"), ("s", "t"), ("texture_u", "texture_v"), ("texture_s", "texture_t"))
_COLOR_NAMES = (("red", "green", "blue"), ("diffuse_red", "diffuse_green", "diffuse_blue"))
_FACE_LISTS = ("vertex_indices", "vertex_index")
_END_HEADER = re.compile(rb"\nend_header[ \t\r]*\n")
_HEADER_CHUNK = 1 << 16
_WRITE_CHUNK = 4 << 20  # bytes of rows packed per write
_MAX_HEADER = 1 << 26


# ----------------------------------------------------------------------------------- header

@dataclass
class _Prop:
    name: str
    type: str                      # scalar type, or the item type of a list
    count_type: str | None = None  # set for a list property

    @property
    def is_list(self) -> bool:
        return self.count_type is not None


@dataclass
class _Element:
    name: str
    count: int
    props: list[_Prop] = field(default_factory=list)

    @property
    def has_lists(self) -> bool:
        return any(p.is_list for p in self.props)

    def prop(self, name: str) -> _Prop | None:
        for p in self.props:
            if p.name == name:
                return p
        return None


@dataclass
class _Header:
    format: str
    version: str
    elements: list[_Element]
    comments: list[str]
    obj_info: list[str]
    size: int    # bytes up to and including the end_header line
    lines: int   # header lines (to report ascii body line numbers)


_LINE_OF = re.compile(r"(?:header )?line (\d+): ")


def _bad(path, msg: str) -> MeshError:
    m = _LINE_OF.match(msg)
    return MeshError(f"{path}: {msg}", path, int(m.group(1)) if m else 0)


def _read_header(f, path) -> _Header:
    head = f.read(_HEADER_CHUNK)
    if head[:3] != b"ply" or head[3:4] not in (b"\n", b"\r"):
        raise _bad(path, "not a PLY file (bad magic, expected 'ply')")
    while True:
        m = _END_HEADER.search(head)
        if m:
            j = m.end() - 1
            break
        chunk = f.read(_HEADER_CHUNK)
        if not chunk:
            m = re.search(rb"\nend_header[ \t\r]*$", head)
            if m:  # end_header is the last line and has no newline: an empty body
                j = len(head) - 1
                break
            raise _bad(path, "truncated header (no end_header line)")
        head += chunk
        if len(head) > _MAX_HEADER:
            raise _bad(path, "header too long (no end_header line)")
    text = head[: j + 1].decode("latin-1")
    fmt = version = None
    elements: list[_Element] = []
    comments: list[str] = []
    obj_info: list[str] = []
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    for lineno, raw in enumerate(lines, 1):
        line = raw.rstrip("\r")
        words = line.split()
        if not words:
            continue
        key = words[0]
        if lineno == 1:
            if line.strip() != "ply":
                raise _bad(path, "not a PLY file (bad magic, expected 'ply')")
            continue
        if key == "format":
            if len(words) != 3 or words[1] not in _FORMATS:
                raise _bad(path, f"header line {lineno}: unknown format {' '.join(words[1:])!r}")
            fmt, version = words[1], words[2]
        elif key == "comment":
            comments.append(line[len("comment"):].strip())
        elif key == "obj_info":
            obj_info.append(line[len("obj_info"):].strip())
        elif key == "element":
            if len(words) != 3:
                raise _bad(path, f"header line {lineno}: expected 'element NAME COUNT'")
            try:
                count = int(words[2])
            except ValueError:
                count = -1
            if count < 0:
                raise _bad(path, f"header line {lineno}: bad element count {words[2]!r}")
            elements.append(_Element(words[1], count))
        elif key == "property":
            if not elements:
                raise _bad(path, f"header line {lineno}: property before any element")
            if len(words) >= 2 and words[1] == "list":
                if len(words) != 5:
                    raise _bad(path, f"header line {lineno}: expected 'property list COUNT_TYPE ITEM_TYPE NAME'")
                for t in words[2:4]:
                    if t not in _TYPES:
                        raise _bad(path, f"header line {lineno}: unknown property type {t!r}")
                if _TYPES[words[2]][0] == "f":
                    raise _bad(path, f"header line {lineno}: list count type {words[2]!r} is not an integer type")
                elements[-1].props.append(_Prop(words[4], words[3], words[2]))
            else:
                if len(words) != 3:
                    raise _bad(path, f"header line {lineno}: expected 'property TYPE NAME'")
                if words[1] not in _TYPES:
                    raise _bad(path, f"header line {lineno}: unknown property type {words[1]!r}")
                elements[-1].props.append(_Prop(words[2], words[1]))
        elif key == "end_header":
            break
        else:
            raise _bad(path, f"header line {lineno}: unknown keyword {key!r}")
    if fmt is None:
        raise _bad(path, "header has no format line")
    return _Header(fmt, version, elements, comments, obj_info, j + 1, len(lines))


def ply_header(path) -> dict:
    """The header of a PLY file, read without its body.

    {"format": "binary_little_endian", "version": "1.0", "comments": [...], "obj_info": [...],
     "header_bytes": N, "elements": [{"name": "vertex", "count": 8, "properties": [
        {"name": "x", "type": "float"},
        {"name": "vertex_indices", "type": "list", "count_type": "uchar", "item_type": "int"}]}]}
    Types are spelled as in the file.
    """
    with open(path, "rb") as f:
        h = _read_header(f, path)
    return {
        "format": h.format,
        "version": h.version,
        "comments": list(h.comments),
        "obj_info": list(h.obj_info),
        "header_bytes": h.size,
        "elements": [
            {"name": e.name, "count": e.count, "properties": [
                {"name": p.name, "type": "list", "count_type": p.count_type, "item_type": p.type}
                if p.is_list else {"name": p.name, "type": p.type} for p in e.props]}
            for e in h.elements],
    }


def triangles_only(path) -> bool | None:
    """Whether every face of a binary PLY is a triangle, read from the face counts alone (a strided view of the
    mapped file, no mesh built): True or False when the layout allows the test, None when it does not (an ascii
    file, a list property before the faces, a face element with other lists, a file too short for triangles);
    the caller then reads the mesh. Exact: if face 0 starts at its offset and every count at the offsets that
    triangles give reads 3, each face is a triangle, and a count other than 3 there means some face is not one."""
    with open(path, "rb") as f:
        h = _read_header(f, path)
        endian = _FORMATS.get(h.format)
        if endian is None:
            return None
        off = h.size
        for e in h.elements:
            if e.name == "face":
                break
            if e.has_lists:
                return None
            off += e.count * _binary_row_dtype(e, endian).itemsize
        else:
            return True  # no faces at all
        lists = [i for i, p in enumerate(e.props) if p.is_list]
        if len(lists) != 1 or e.props[lists[0]].name not in _FACE_LISTS:
            return None
        if e.count == 0:
            return True
        li = lists[0]
        count_t = _scalar(e.props[li].count_type, endian)
        before = sum(_scalar(p.type, endian).itemsize for p in e.props[:li])
        row = _binary_row_dtype(e, endian, [3]).itemsize
        buf = _map_file(f)
        if len(buf) < off + e.count * row:
            return None
        counts = np.ndarray((e.count,), dtype=count_t, buffer=buf, offset=off + before, strides=(row,))
        return bool((counts == 3).all())


# ------------------------------------------------------------------------------ element data

class _Table:
    """The fixed-size properties of one element: a structured array (binary), a 2-D float64
    token block (ascii), or separate columns; `lists` holds the list properties."""

    def __init__(self, elem: _Element, struct=None, block=None, columns=None):
        self.elem = elem
        self.n = elem.count
        self.struct = struct                      # structured ndarray, fields named as props
        self.block = block                        # (n, n_props) float64, ascii rows of fixed props
        self.columns = columns or {}              # name -> 1-D ndarray
        self.lists: dict[str, _List] = {}
        self.types: dict[str, np.dtype] = {}
        self.fields: dict[str, str] = {}  # property name -> struct field (the first of that name)
        for i, p in enumerate(elem.props):
            if not p.is_list and p.name not in self.types:
                self.types[p.name] = np.dtype(_TYPES[p.type])
                self.fields[p.name] = f"p{i}"

    def has(self, *names: str) -> bool:
        return all(n in self.types for n in names)

    def col(self, name: str) -> np.ndarray:
        if self.struct is not None:
            return self.struct[self.fields[name]]
        if self.block is not None:
            return self.block[:, int(self.fields[name][1:])]
        return self.columns[name]

    def _run(self, names) -> tuple | None:
        """(offset, dtype) of the named fixed properties when they lie side by side in each
        binary row with one type, else None."""
        if self.struct is None:
            return None
        fields = self.struct.dtype.fields
        first, off0 = fields[self.fields[names[0]]][:2]
        if all(fields[self.fields[nm]][0] == first and fields[self.fields[nm]][1] == off0 + i * first.itemsize
               for i, nm in enumerate(names)):
            return off0, first
        return None

    def stack_many(self, groups) -> list[np.ndarray]:
        """[self.stack(names, dtype) for names, dtype in groups], binary runs copied in one pass."""
        runs = [self._run(names) for names, _ in groups]
        if len(groups) > 1 and all(runs):
            specs = [(off, dt, len(names)) for (off, dt), (names, _) in zip(runs, groups)]
            blocks = _rows_blocks(self.struct, self.n, self.struct.dtype.itemsize, specs)
            return [b if b.dtype == np.dtype(dtype) else b.astype(dtype) for b, (_, dtype) in zip(blocks, groups)]
        return [self.stack(names, dtype) for names, dtype in groups]

    def stack(self, names, dtype) -> np.ndarray:
        """(n, len(names)) C-contiguous array of the named properties, converted to dtype."""
        dtype = np.dtype(dtype)
        run = self._run(names)
        if run is not None:
            return _rows_block(self.struct, self.n, run[0], self.struct.dtype.itemsize, run[1], len(names), dtype)
        if self.block is not None:
            idx = [int(self.fields[nm][1:]) for nm in names]
            if idx == list(range(idx[0], idx[0] + len(idx))):
                return np.ascontiguousarray(self.block[:, idx[0]: idx[0] + len(idx)], dtype=dtype)
            return np.ascontiguousarray(self.block[:, idx], dtype=dtype)
        out = np.empty((self.n, len(names)), dtype=dtype)
        for i, nm in enumerate(names):
            out[:, i] = self.col(nm)
        return out


@dataclass
class _List:
    """One list property over all rows: per-row counts and a way to gather the items.

    Items of row r are source[start[r] + stride * j] for j < counts[r]; `uniform` is the
    (n, k) item array when every row has k items and it is already at hand."""

    counts: np.ndarray
    source: np.ndarray | None = None
    start: np.ndarray | None = None
    stride: int = 1
    uniform: np.ndarray | None = None

    def rows(self, sel: np.ndarray, k: int) -> np.ndarray:
        if self.uniform is not None:
            return self.uniform[sel]
        return self.source[self.start[sel, None] + self.stride * np.arange(k)]


# ------------------------------------------------------------------------------------ binary

# Copies and reductions over more rows than this are split across threads: numpy releases the
# GIL for plain copies and integer reductions, and one core alone cannot de-interleave rows as
# fast as the file comes out of the page cache (2 cores: 2x on a 2M-triangle read).
_PARALLEL_ROWS = 1 << 18
_POOL: ThreadPoolExecutor | None = None


def _forget_pool() -> None:
    """A forked child has none of its parent's threads: it starts a pool of its own."""
    global _POOL
    _POOL = None


os.register_at_fork(after_in_child=_forget_pool)


def _pool() -> ThreadPoolExecutor:
    """The module's worker threads, started on first use."""
    global _POOL
    if _POOL is None:
        _POOL = ThreadPoolExecutor(max_workers=max(2, os.cpu_count() or 1), thread_name_prefix="ply")
    return _POOL


def _row_ranges(n: int) -> list[tuple[int, int]]:
    """[lo, hi) row ranges, one per worker thread, or a single range for a small n."""
    workers = os.cpu_count() or 1
    if n < _PARALLEL_ROWS or workers == 1:
        return [(0, n)]
    step = -(-n // workers)
    return [(lo, min(n, lo + step)) for lo in range(0, n, step)]


def _in_parallel(fn, n: int) -> list:
    """[fn(lo, hi) for each row range of n], the ranges run on the module's thread pool."""
    ranges = _row_ranges(n)
    if len(ranges) == 1:
        return [fn(0, n)]
    return list(_pool().map(lambda r: fn(*r), ranges))


def _min_max(a: np.ndarray) -> tuple:
    """(a.min(), a.max()) over the first axis' row ranges in parallel; a is not empty."""
    parts = _in_parallel(lambda lo, hi: (a[lo:hi].min(), a[lo:hi].max()), len(a))
    return min(p[0] for p in parts), max(p[1] for p in parts)


_COPY_ROWS = 1 << 15  # rows per step of a fused copy: the source bytes stay in cache across attributes


def _rows_blocks(buf, n: int, stride: int, specs) -> list[np.ndarray]:
    """For each (offset, dt, k) of specs, the (n, k) C-contiguous copy of k consecutive `dt` values
    found every `stride` bytes from `offset` in buf. Each is copied as one opaque k-value item per
    row (much faster than a strided (n, k) copy); the attributes are copied together, a few
    thousand rows at a time, so the rows are read from memory once, in parallel row ranges."""
    raws, blocks = [], []
    for offset, dt, k in specs:
        item = np.dtype(f"V{dt.itemsize * k}")
        raws.append(np.ndarray((n,), dtype=item, buffer=buf, offset=offset, strides=(stride,)))
        blocks.append(np.empty(n, dtype=item))  # always a copy: buf may be a read-only file map

    def copy(lo: int, hi: int) -> None:
        for a in range(lo, hi, _COPY_ROWS):
            b = min(hi, a + _COPY_ROWS)
            for raw, block in zip(raws, blocks):
                block[a:b] = raw[a:b]
    if n:
        _in_parallel(copy, n)
    return [block.view(dt).reshape(n, k) for block, (_, dt, k) in zip(blocks, specs)]


def _rows_block(buf, n: int, offset: int, stride: int, dt: np.dtype, k: int, out_dtype=None) -> np.ndarray:
    """_rows_blocks for one attribute, then byte-swapped or converted if `out_dtype` asks for it."""
    out_dtype = np.dtype(out_dtype if out_dtype is not None else dt.newbyteorder("="))
    if n == 0 or k == 0:
        return np.empty((n, k), dtype=out_dtype)
    block = _rows_blocks(buf, n, stride, [(offset, dt, k)])[0]
    return block if block.dtype == out_dtype else block.astype(out_dtype)


def _put_rows(struct: np.ndarray, name: str, values: np.ndarray) -> None:
    """struct[name] = values for an (n, k) subarray field, copied as one opaque item per row."""
    dt, offset = struct.dtype.fields[name][:2]
    base, k = dt.base, dt.shape[0]
    values = np.ascontiguousarray(values, dtype=base)
    n = len(struct)
    if n == 0:
        return
    raw = np.ndarray((n,), dtype=np.dtype(f"V{base.itemsize * k}"), buffer=struct, offset=offset,
                     strides=(struct.dtype.itemsize,))
    raw[...] = values.view(np.dtype(f"V{base.itemsize * k}")).reshape(n)


def _scalar(t: str, endian: str) -> np.dtype:
    return np.dtype(endian + _TYPES[t])


def _binary_row_dtype(elem: _Element, endian: str, counts: list[int] | None = None) -> np.dtype:
    """Structured dtype of one row: field p{i} for property i, n{i} for the count of list i,
    whose items take the given lengths (those of the first row)."""
    names, formats = [], []
    li = 0
    for i, p in enumerate(elem.props):
        if p.is_list:
            names += [f"n{i}", f"p{i}"]
            formats += [_scalar(p.count_type, endian), (_scalar(p.type, endian), (counts[li],))]
            li += 1
        else:
            names.append(f"p{i}")
            formats.append(_scalar(p.type, endian))
    return np.dtype({"names": names, "formats": formats})


def _at(buf: np.ndarray, dtype: np.dtype) -> np.ndarray:
    """A view of buf as `dtype` values starting at every byte offset (unaligned, stride 1)."""
    n = len(buf) - dtype.itemsize + 1
    if n <= 0:
        return np.empty(0, dtype)
    return np.ndarray((n,), dtype=dtype, buffer=buf, offset=0, strides=(1,))


def _first_row_counts(buf: np.ndarray, off: int, elem: _Element, endian: str) -> list[int] | None:
    """The list lengths of the row at byte `off` of buf; None if it runs past the end."""
    counts = []
    for p in elem.props:
        if p.is_list:
            dt = _scalar(p.count_type, endian)
            if off + dt.itemsize > len(buf):
                return None
            c = int(np.frombuffer(buf, dt, count=1, offset=off)[0])
            if c < 0:
                return None
            counts.append(c)
            off += dt.itemsize + c * _scalar(p.type, endian).itemsize
        else:
            off += _scalar(p.type, endian).itemsize
    return counts


def _advance(buf: np.ndarray, pos: np.ndarray, props: list[_Prop], endian: str, it) -> np.ndarray:
    """For rows starting at byte offsets `pos`, the offset just after the given properties;
    len(buf) + 1 (a sink) where a row would run past the end or has a negative list count."""
    sink = len(buf) + 1
    pos = pos.astype(it, copy=True)
    for p in props:
        if p.is_list:
            cdt = _scalar(p.count_type, endian)
            counts_all = _at(buf, cdt)
            if len(counts_all) == 0:
                pos[:] = sink
                break
            c = counts_all[np.minimum(pos, len(counts_all) - 1)].astype(it)
            bad = (pos >= len(counts_all)) | (c < 0)
            pos += cdt.itemsize
            pos += c * it(_scalar(p.type, endian).itemsize)
            pos[bad] = sink
        else:
            pos += _scalar(p.type, endian).itemsize
        np.minimum(pos, sink, out=pos)
    return pos


def _chain(jump: np.ndarray, start: int, n: int) -> np.ndarray:
    """start, jump[start], jump[jump[start]], ... (n + 1 values), by pointer doubling:
    log2(n) gathers over jump instead of n steps."""
    chain = np.array([start], dtype=jump.dtype)
    while len(chain) < n + 1:
        chain = np.concatenate([chain, jump[chain]])
        if len(chain) < n + 1:
            jump = jump[jump]
    return chain[: n + 1]


def _face_candidates(buf: np.ndarray, elem: _Element, li: int, endian: str, n_vertices: int, it) -> np.ndarray | None:
    """Byte offsets where a face row could start: its vertex_indices count is at least 3 and every
    index it announces is in [0, n_vertices). The row starts of a file with no degenerate face
    are all among them, and few other offsets pass, so the chain is followed over far fewer
    positions. None when this does not apply (float indices)."""
    p = elem.props[li]
    idt = _scalar(p.type, endian)
    if idt.kind not in "iu":
        return None
    items = _at(buf, np.dtype(endian + "u" + str(idt.itemsize)))  # as unsigned: negatives fail < n
    cdt = _scalar(p.count_type, endian)
    counts_all = _at(buf, cdt)
    if li == 0:  # the list opens the row: the first test runs over shifted views, no gather
        m = min(len(counts_all), len(items) - cdt.itemsize)
        if m <= 0:
            return np.empty(0, dtype=it)
        ok = counts_all[:m] >= 3
        ok &= items[cdt.itemsize: cdt.itemsize + m] < n_vertices
        cand = np.flatnonzero(ok).astype(it)
        del ok
        q = cand + it(cdt.itemsize)
    else:
        pre = _advance(buf, np.arange(len(buf), dtype=it), elem.props[:li], endian, it)
        cand = np.flatnonzero(pre < len(counts_all)).astype(it)
        q = pre[cand] + it(cdt.itemsize)
        del pre
    c = counts_all[q - it(cdt.itemsize)].astype(np.int64)
    valid = c >= 3
    active = np.flatnonzero(valid)
    j = 0 if li else 1
    active = active[c[active] > j]
    while len(active):
        at = q[active] + it(j * idt.itemsize)
        ok = at < len(items)
        ok[ok] = items[at[ok]] < n_vertices
        valid[active[~ok]] = False
        active = active[ok]
        j += 1
        active = active[c[active] > j]
    return cand[valid]


def _row_starts(buf: np.ndarray, n: int, elem: _Element, endian: str, path,
                face_list: int | None = None, n_vertices: int = 0) -> np.ndarray:
    """Byte offsets of the n rows of a list element at the start of buf, plus its end offset.

    next[p] (the start of the row after a row starting at p) is computed for every byte p at once
    and the starts are the chain 0, next[0], next[next[0]], ..., collected by pointer doubling.
    For faces, the positions are first narrowed to those where a row with valid indices could start.
    """
    B = len(buf)
    bound = B + 2  # int32 offsets when every intermediate value fits
    for p in elem.props:
        if p.is_list:
            counts_all = _at(buf, _scalar(p.count_type, endian))
            cmax = int(counts_all.max()) if len(counts_all) else 0
            bound += _scalar(p.count_type, endian).itemsize + max(cmax, 0) * _scalar(p.type, endian).itemsize
        else:
            bound += _scalar(p.type, endian).itemsize
    it = np.int32 if bound < 2**31 - 1 else np.int64
    if face_list is not None and n_vertices > 0:
        cand = _face_candidates(buf, elem, face_list, endian, n_vertices, it)
        if cand is not None and len(cand) and cand[0] == 0:
            nxt = _advance(buf, cand, elem.props, endian, it)
            exit_ = len(cand)
            lut = np.full(B + 2, exit_, dtype=it)
            lut[cand] = np.arange(len(cand), dtype=it)
            jump = np.append(lut[nxt], it(exit_))
            del lut
            rows = _chain(jump, 0, n - 1)
            if rows[-1] != exit_ and nxt[rows[-1]] <= B:
                return np.append(cand[rows], nxt[rows[-1]]).astype(np.int64)
        # not found among the candidates: the file is malformed; the full search says where
    nxt = _advance(buf, np.arange(B + 2, dtype=it), elem.props, endian, it)
    starts = _chain(nxt, 0, n)
    if starts[-1] > B:
        raise _bad(path, f"element {elem.name!r}: truncated body (or bad list counts)")
    return starts.astype(np.int64)


def _read_binary_list_element(buf: np.ndarray, off: int, elem: _Element, endian: str, path,
                              keep: bool, n_vertices: int = 0) -> tuple[_Table | None, int]:
    """An element with list properties at byte `off` of buf: its table (if kept) and byte size."""
    n = elem.count
    counts = _first_row_counts(buf, off, elem, endian)
    if counts is not None:
        # the guess: every row has the list lengths of the first (all triangles, all quads, ...)
        dt = _binary_row_dtype(elem, endian, counts)
        if off + n * dt.itemsize <= len(buf):
            arr = np.frombuffer(buf, dtype=dt, count=n, offset=off)
            ok = True
            for li, i in enumerate(i for i, p in enumerate(elem.props) if p.is_list):
                lo, hi = _min_max(arr[f"n{i}"])
                ok = ok and lo == counts[li] == hi
            if ok:
                if not keep:
                    return None, n * dt.itemsize
                table = _Table(elem, struct=arr)
                li = 0
                for i, p in enumerate(elem.props):
                    if p.is_list:
                        k = counts[li]
                        li += 1
                        if p.name not in table.lists:
                            items = _rows_block(arr, n, dt.fields[f"p{i}"][1], dt.itemsize,
                                                _scalar(p.type, endian), k)
                            table.lists[p.name] = _List(counts=np.broadcast_to(np.int64(k), (n,)), uniform=items)
                return table, n * dt.itemsize
    # mixed list lengths: find every row start with vectorised pointer doubling
    sub = buf[off:]
    face_list = next((i for i, p in enumerate(elem.props) if p.is_list and p.name in _FACE_LISTS), None) \
        if elem.name == "face" else None
    starts = _row_starts(sub, n, elem, endian, path, face_list, n_vertices)
    if not keep:
        return None, int(starts[-1])
    pos = starts[:-1]
    columns, lists = {}, {}
    for p in elem.props:
        if p.is_list:
            cdt, idt = _scalar(p.count_type, endian), _scalar(p.type, endian)
            c = _at(sub, cdt)[pos].astype(np.int64)
            lists.setdefault(p.name, _List(counts=c, source=_at(sub, idt), start=pos + cdt.itemsize,
                                           stride=idt.itemsize))
            pos = pos + cdt.itemsize + c * idt.itemsize
        else:
            dt = _scalar(p.type, endian)
            columns.setdefault(p.name, _at(sub, dt)[pos])
            pos = pos + dt.itemsize
    table = _Table(elem, columns=columns)
    table.lists = lists
    return table, int(starts[-1])


def _map_file(f) -> np.ndarray:
    """The whole file as a read-only uint8 array: memory-mapped (no copy; the bytes are paged in
    as the rows are copied out), or read when the file cannot be mapped."""
    size = os.fstat(f.fileno()).st_size
    if size == 0:
        return np.empty(0, np.uint8)
    try:
        return np.frombuffer(mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ), dtype=np.uint8)
    except (OSError, ValueError):
        f.seek(0)
        return np.fromfile(f, dtype=np.uint8)


def _read_binary(f, h: _Header, path, wanted: set[str]) -> dict[str, _Table]:
    endian = _FORMATS[h.format]
    buf = _map_file(f)
    off = h.size
    n_vertices = next((e.count for e in h.elements if e.name == "vertex"), 0)
    tables: dict[str, _Table] = {}
    for elem in h.elements:
        keep = elem.name in wanted and elem.name not in tables
        if elem.count == 0:
            if keep:
                tables[elem.name] = _Table(elem, columns={p.name: np.empty(0, _scalar(p.type, endian))
                                                          for p in elem.props if not p.is_list})
                for p in elem.props:
                    if p.is_list:
                        tables[elem.name].lists.setdefault(
                            p.name, _List(counts=np.empty(0, np.int64),
                                          uniform=np.empty((0, 0), _scalar(p.type, endian))))
            continue
        left = len(buf) - off
        if not elem.has_lists:
            dt = _binary_row_dtype(elem, endian)
            need = elem.count * dt.itemsize
            if need > left:
                raise _bad(path, f"element {elem.name!r}: truncated body "
                                 f"({elem.count} rows of {dt.itemsize} bytes need {need}, {left} left)")
            if keep:
                struct = (np.frombuffer(buf, dtype=dt, count=elem.count, offset=off) if dt.itemsize
                          else np.zeros(elem.count, dt))
                tables[elem.name] = _Table(elem, struct=struct)
            off += need
        else:
            if elem.count > left:
                raise _bad(path, f"element {elem.name!r}: truncated body ({elem.count} rows, {left} bytes left)")
            t, size = _read_binary_list_element(buf, off, elem, endian, path, keep, n_vertices)
            if keep:
                tables[elem.name] = t
            off += size
    return tables


# ------------------------------------------------------------------------------------- ascii

def _tokenize(body: bytes, path):
    """Every number of the body (float64), and per row (non-empty line) its first token and count."""
    b = np.frombuffer(body, dtype=np.uint8)
    if len(b) == 0:
        return np.empty(0), np.empty(0, np.int64), np.empty(0, np.int64), np.empty(0, np.int64)
    space = b <= 32
    first = ~space
    first[1:] &= space[:-1]
    tok = np.flatnonzero(first)
    del first, space
    try:
        values = numtext.fromstring(body, np.float64)
    except ValueError:
        values = None
    if values is None or len(values) != len(tok):
        raise _bad(path, "ascii body has a token that is not a number")
    if len(tok) == 0:
        return values, np.empty(0, np.int64), np.empty(0, np.int64), np.empty(0, np.int64)
    # a row begins at the first token after a newline: L searches among the T token starts
    nl = np.flatnonzero(b == 10)
    after = np.searchsorted(tok, nl)          # index of the first token after each newline
    last = np.ones(len(nl), dtype=bool)       # the last newline before that token gives its line
    last[:-1] = after[1:] != after[:-1]
    last &= after < len(tok)
    firsts, lines = after[last], np.flatnonzero(last) + 1
    if len(firsts) == 0 or firsts[0] != 0:    # the first row has no newline before it
        firsts, lines = np.append(0, firsts), np.append(0, lines)
    row_first = firsts
    row_count = np.diff(np.append(row_first, len(tok)))
    return values, row_first, row_count, lines


def _integral(values: np.ndarray, what: str, path) -> np.ndarray:
    if values.size and not np.all(np.isfinite(values) & (values == np.round(values)) & (np.abs(values) < 2.0**63)):
        raise _bad(path, f"{what} is not an integer")
    return values.astype(np.int64)


def _read_ascii(f, h: _Header, path, wanted: set[str]) -> dict[str, _Table]:
    f.seek(h.size)
    body = f.read()
    values, row_first, row_count, row_line = _tokenize(body, path)
    nrows = len(row_first)
    tables: dict[str, _Table] = {}
    r = 0

    def line(i):  # 1-based file line of body row i
        return h.lines + 1 + int(row_line[i])

    for elem in h.elements:
        n = elem.count
        if r + n > nrows:
            raise _bad(path, f"element {elem.name!r}: truncated body ({n} rows declared, {nrows - r} left)")
        keep = elem.name in wanted and elem.name not in tables
        first, count = row_first[r: r + n], row_count[r: r + n]
        if not elem.has_lists:
            k = len(elem.props)
            bad = np.flatnonzero(count != k)
            if len(bad):
                i = r + int(bad[0])
                raise _bad(path, f"line {line(i)}: element {elem.name!r} row has {int(row_count[i])} values, expected {k}")
            if keep:
                t0 = int(first[0]) if n else 0
                tables[elem.name] = _Table(elem, block=values[t0: t0 + n * k].reshape(n, k))
        else:
            pos = first.astype(np.int64)
            columns, lists = {}, {}
            last = max(len(values) - 1, 0)
            for p in elem.props:
                idx = np.minimum(pos, last)
                if p.is_list:
                    c = values[idx]
                    c = np.where(pos <= last, c, 0)
                    bad = ~(np.isfinite(c) & (c >= 0) & (c == np.round(c)) & (c < 2.0**31))
                    if bad.any():
                        i = r + int(np.flatnonzero(bad)[0])
                        raise _bad(path, f"line {line(i)}: bad list count in element {elem.name!r}")
                    c = c.astype(np.int64)
                    lists.setdefault(p.name, _List(counts=c, source=values, start=pos + 1))
                    pos = pos + 1 + c
                else:
                    columns.setdefault(p.name, values[idx])
                    pos = pos + 1
            bad = np.flatnonzero(pos != first + count)
            if len(bad):
                i = r + int(bad[0])
                raise _bad(path, f"line {line(i)}: element {elem.name!r} row has {int(row_count[i])} values, "
                                 f"its lists need {int(pos[bad[0]] - first[bad[0]])}")
            if keep:
                t = _Table(elem, columns=columns)
                t.lists = lists
                tables[elem.name] = t
        r += n
    return tables


# ------------------------------------------------------------------------------------- mesh

def _float_type(types) -> np.dtype:
    """float64 if any property is double or a 32-bit integer, else float32."""
    return np.dtype(np.float64) if any(t.itemsize >= 4 and t.kind != "f" or t == np.float64 for t in types) \
        else np.dtype(np.float32)


def _triangulate(lst: _List) -> np.ndarray:
    counts = lst.counts
    if lst.uniform is not None and lst.uniform.ndim == 2 and len(counts):
        k = lst.uniform.shape[1]
        idx = lst.uniform
        if k < 3:
            return np.empty((0, 3), dtype=np.int64)
        if k == 3:
            return np.ascontiguousarray(idx)
        tris = np.empty((len(idx), k - 2, 3), dtype=idx.dtype.newbyteorder("="))
        tris[:, :, 0] = idx[:, :1]
        tris[:, :, 1] = idx[:, 1:-1]
        tris[:, :, 2] = idx[:, 2:]
        return tris.reshape(-1, 3)
    ntri = np.maximum(counts - 2, 0)
    total = int(ntri.sum())
    offset = np.cumsum(ntri) - ntri
    src = lst.source if lst.source is not None else lst.uniform
    out = np.empty((total, 3), dtype=src.dtype.newbyteorder("="))
    for k in np.unique(counts):
        k = int(k)
        if k < 3:
            continue
        sel = np.flatnonzero(counts == k)
        idx = lst.rows(sel, k)
        tris = np.empty((len(sel), k - 2, 3), dtype=out.dtype)
        tris[:, :, 0] = idx[:, :1]
        tris[:, :, 1] = idx[:, 1:-1]
        tris[:, :, 2] = idx[:, 2:]
        where = offset[sel, None] + np.arange(k - 2)
        out[where.ravel()] = tris.reshape(-1, 3)
    return out


def _mesh_from_tables(tables: dict[str, _Table], path, ascii_: bool) -> Mesh:
    v = tables.get("vertex")
    if v is None:
        raise _bad(path, "no 'vertex' element")
    if not v.has("x", "y", "z"):
        raise _bad(path, "the vertex element has no x, y, z properties")
    n = v.n
    groups = [("x", "y", "z")]
    if v.has("nx", "ny", "nz"):
        groups.append(("nx", "ny", "nz"))
    uv_names = next((names for names in _UV_NAMES if v.has(*names)), None)
    if uv_names is not None:
        groups.append(uv_names)
    arrays = v.stack_many([(names, _float_type([v.types[c] for c in names])) for names in groups])
    positions = arrays[0]
    normals = arrays[1] if len(groups) > 1 and groups[1][0] == "nx" else None
    uvs = arrays[-1] if uv_names is not None else None
    colors = None
    for names in _COLOR_NAMES:
        if v.has(*names):
            types = [v.types[c] for c in names]
            colors = v.stack(names, np.float32 if all(t.kind == "f" for t in types) else np.float64)
            for i, t in enumerate(types):
                if t.kind in "iu":
                    colors[:, i] /= np.iinfo(t).max
            colors = colors.astype(np.float32, copy=False)
            break
    idx_type = np.int32 if n <= np.iinfo(np.int32).max else np.int64
    indices = np.empty((0, 3), dtype=idx_type)
    faces = tables.get("face")
    if faces is not None and faces.n:
        lst = next((faces.lists[nm] for nm in _FACE_LISTS if nm in faces.lists), None)
        if lst is None:
            raise _bad(path, "the face element has no vertex_indices list")
        tris = _triangulate(lst)
        if ascii_:
            tris = _integral(tris, "a face index", path)
        if tris.size:
            # one pass: seen as unsigned, a negative index is larger than any vertex count
            as_unsigned = tris.view(tris.dtype.str.replace("i", "u")) if tris.dtype.kind == "i" else tris
            if _min_max(as_unsigned.reshape(-1))[1] >= n:
                lo, hi = int(tris.min()), int(tris.max())
                raise _bad(path, f"face index {lo if lo < 0 else hi} out of range for {n} vertices")
        indices = tris.astype(idx_type, copy=False)
    return Mesh(positions=positions, indices=indices, normals=normals, uvs=uvs, colors=colors)


def nonfinite_normals(path) -> int:
    """How many vertices of a PLY file have a normal (nx, ny, nz) with a NaN or infinite component; 0 when it has
    no normals. A binary file whose first element is the vertex list is checked in place (memory-mapped normal
    columns only); other files are read whole."""
    with open(path, "rb") as f:
        h = _read_header(f, path)
        vertex = next((e for e in h.elements if e.name == "vertex"), None)
        if vertex is None or not {"nx", "ny", "nz"} <= {pr.name for pr in vertex.props}:
            return 0
        if h.format != "ascii" and h.elements[0] is vertex and not vertex.has_lists:
            dt = _binary_row_dtype(vertex, _FORMATS[h.format])
            buf = _map_file(f)
            if vertex.count * dt.itemsize > len(buf) - h.size:
                raise _bad(path, f"element 'vertex': truncated body ({vertex.count} rows of {dt.itemsize} bytes)")
            rows = np.frombuffer(buf, dtype=dt, count=vertex.count, offset=h.size)
            ok = np.ones(vertex.count, dtype=bool)
            for i, pr in enumerate(vertex.props):
                if pr.name in ("nx", "ny", "nz"):
                    ok &= np.isfinite(rows[f"p{i}"])
            return int(vertex.count - np.count_nonzero(ok))
    mesh = read_ply(path)
    return 0 if mesh.normals is None else int(np.count_nonzero(~np.isfinite(mesh.normals).all(axis=1)))


def read_ply(path) -> Mesh:
    """Read a PLY file (ascii or binary) as a triangle mesh; polygons become triangle fans."""
    # A value beyond the float32 range of its property (1e39 in an ascii `float x`) becomes inf, as a C reader's
    # cast does, without numpy's overflow warning; what is not finite is for the caller to judge (Mesh docs).
    with open(path, "rb") as f, np.errstate(over="ignore"):
        h = _read_header(f, path)
        wanted = {"vertex", "face"}
        try:
            if h.format == "ascii":
                tables = _read_ascii(f, h, path, wanted)
            else:
                tables = _read_binary(f, h, path, wanted)
            return _mesh_from_tables(tables, path, h.format == "ascii")
        except (IndexError, OverflowError) as e:  # a safety net: malformed input, never a crash
            raise _bad(path, f"malformed PLY body ({e})") from None


# ------------------------------------------------------------------------------------ writer

def _write_rows(f, dtype: np.dtype, n: int, fill, preset=None) -> None:
    """Write n rows of a structured dtype. The rows are packed into one of two reused structured
    arrays of about _WRITE_CHUNK bytes by fill(rows, start, stop) (one vectorised copy per
    attribute), and each buffer is written as is: the bytes of tobytes(), without the copy and
    without a second copy of the whole element. The next chunk is packed on a worker thread
    while this one is written (numpy and file writes release the GIL)."""
    if n == 0:
        return
    per = max(1, _WRITE_CHUNK // max(dtype.itemsize, 1))
    starts = range(0, n, per)
    buffers = [np.empty(min(n, per), dtype=dtype) for _ in range(min(2, len(starts)))]
    if preset is not None:
        for rows in buffers:
            preset(rows)

    def pack(j: int) -> np.ndarray:
        start = starts[j]
        stop = min(n, start + per)
        chunk = buffers[j % 2][: stop - start]
        fill(chunk, start, stop)
        return chunk
    if len(starts) == 1:
        f.write(pack(0).view(np.uint8).data)
        return
    pool = _pool()
    pending = pool.submit(pack, 0)
    try:
        for j in range(len(starts)):
            chunk = pending.result()
            if j + 1 < len(starts):
                pending = pool.submit(pack, j + 1)  # packs the other buffer, written last round
            f.write(chunk.view(np.uint8).data)
    finally:
        pending.cancel() or pending.exception()  # never leave a packer running on a failure


def write_ply(mesh: Mesh, path) -> None:
    """Write a binary little-endian PLY: float (or double for float64 arrays) x y z [nx ny nz] [u v],
    uchar red green blue when the mesh has colours, and faces as `list uchar int vertex_indices`."""
    mesh.validate()
    if mesh.indices.dtype.kind not in "iu":
        raise ValueError(f"indices must be integers, got {mesh.indices.dtype}")
    n, nf = mesh.n_vertices, mesh.n_triangles

    fields, header_props, data = [], [], []
    for key, arr, names in (("p", mesh.positions, ("x", "y", "z")), ("n", mesh.normals, ("nx", "ny", "nz")),
                            ("t", mesh.uvs, ("u", "v"))):
        if arr is None:
            continue
        arr = np.asarray(arr)
        t = np.dtype("<f8") if arr.dtype == np.float64 else np.dtype("<f4")
        fields.append((key, t, (len(names),)))
        header_props += [f"property {'double' if t.itemsize == 8 else 'float'} {nm}" for nm in names]
        data.append((key, arr))
    colors = None if mesh.colors is None else np.asarray(mesh.colors)
    if colors is not None:
        fields.append(("c", np.dtype("u1"), (3,)))
        header_props += ["property uchar red", "property uchar green", "property uchar blue"]
    vertex_dtype = np.dtype(fields)

    def fill_vertices(rows, start, stop):
        for key, arr in data:
            _put_rows(rows, key, arr[start:stop])
        if colors is not None:
            c = np.clip(colors[start:stop].astype(np.float64), 0.0, 1.0) * 255.0
            rows["c"] = np.rint(c)

    itype = "<i4" if n <= np.iinfo(np.int32).max else "<u4"
    face_dtype = np.dtype([("n", "u1"), ("i", itype, (3,))])

    def set_counts(rows):
        rows["n"] = 3

    def fill_faces(rows, start, stop):
        _put_rows(rows, "i", mesh.indices[start:stop])

    header = ["ply", "format binary_little_endian 1.0", "comment written by transpiler",
              f"element vertex {n}", *header_props,
              f"element face {nf}", f"property list uchar {'int' if itype == '<i4' else 'uint'} vertex_indices",
              "end_header"]
    with open(path, "wb") as f:
        f.write(("\n".join(header) + "\n").encode("ascii"))
        _write_rows(f, vertex_dtype, n, fill_vertices)
        _write_rows(f, face_dtype, nf, fill_faces, preset=set_counts)
