"""Wavefront OBJ reading and writing (transpiler.meshio.obj)."""
from __future__ import annotations

import random
from pathlib import Path

import numpy as np
import pytest

from transpiler.meshio.mesh import Mesh
from transpiler.meshio.obj import read_obj, write_obj

SHARED = Path(__file__).resolve().parents[3] / "shared"
TUTORIALS = SHARED / "corpus" / "mitsuba-renderer__mitsuba-tutorials"

V = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 1.5, 0], [2, 0, 0.25]]
VT = [[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 1], [0.25, 0.75]]
VN = [[0, 0, 1], [0, 0, -1], [1, 0, 0]]

GROUPS_OBJ = """\
# three materials, four index forms, negative indices
mtllib scene.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0.5 1.5 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vt 0.5 1
vn 0 0 1
vn 0 0 -1
o quadobj
usemtl red
f 1 2 3 4
usemtl green
s 1
f -5/-5 -4/-4 -3/-3 -1/-1 -2/-2
usemtl blue
f 1//1 2//1 3//1
v 2 0 0.25
vt 0.25 0.75
vn 1 0 0
l 1 2
p 3
g second
f -1/-1/-1 1/1/1 2/2/2 3/3/3
"""


def write(tmp_path: Path, text: str, name: str = "m.obj", newline: str = "\n") -> Path:
    p = tmp_path / name
    p.write_bytes(text.replace("\n", newline).encode("utf-8"))
    return p


def f32(rows) -> np.ndarray:
    return np.asarray(rows, dtype=np.float32)


# -- exact results -------------------------------------------------------------

def test_groups_forms_negative_indices_exact(tmp_path):
    meshes = read_obj(write(tmp_path, GROUPS_OBJ))
    assert [(m.name, m.material) for m in meshes] == [
        ("quadobj", "red"), ("quadobj", "green"), ("quadobj", "blue"), ("second", "blue")]
    red, green, blue, second = meshes
    for m in meshes:
        m.validate()
        assert m.positions.dtype == np.float32 and m.indices.dtype == np.int32
        assert m.colors is None

    # f 1 2 3 4: a quad, positions only
    np.testing.assert_array_equal(red.positions, f32(V[:4]))
    np.testing.assert_array_equal(red.indices, [[0, 1, 2], [0, 2, 3]])
    assert red.uvs is None and red.normals is None

    # f -5/-5 -4/-4 -3/-3 -1/-1 -2/-2 with 5 vertices so far: corners (v, vt) 0 1 2 4 3
    np.testing.assert_array_equal(green.positions, f32(V[:5]))
    np.testing.assert_array_equal(green.uvs, f32(VT[:5]))
    np.testing.assert_array_equal(green.indices, [[0, 1, 2], [0, 2, 4], [0, 4, 3]])
    assert green.normals is None

    # f 1//1 2//1 3//1
    np.testing.assert_array_equal(blue.positions, f32(V[:3]))
    np.testing.assert_array_equal(blue.normals, f32([VN[0]] * 3))
    np.testing.assert_array_equal(blue.indices, [[0, 1, 2]])
    assert blue.uvs is None

    # f -1/-1/-1 1/1/1 2/2/2 3/3/3 with 6 v, 6 vt, 3 vn: (5,5,2) then (0,0,0) (1,1,1) (2,2,2)
    np.testing.assert_array_equal(second.positions, f32([V[0], V[1], V[2], V[5]]))
    np.testing.assert_array_equal(second.uvs, f32([VT[0], VT[1], VT[2], VT[5]]))
    np.testing.assert_array_equal(second.normals, f32([VN[0], VN[1], VN[2], VN[2]]))
    np.testing.assert_array_equal(second.indices, [[3, 0, 1], [3, 1, 2]])


def test_pentagon_and_hexagon_are_fans(tmp_path):
    text = "".join(f"v {i} {i * i} 0\n" for i in range(11)) + "f 1 2 3 4 5\nf 6 7 8 9 10 11\n"
    (m,) = read_obj(write(tmp_path, text))
    np.testing.assert_array_equal(m.indices, [[0, 1, 2], [0, 2, 3], [0, 3, 4],
                                              [5, 6, 7], [5, 7, 8], [5, 8, 9], [5, 9, 10]])
    np.testing.assert_array_equal(m.positions[:, 1], np.arange(11) ** 2)


def test_shared_corners_become_one_vertex(tmp_path):
    text = ("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 9 9\n"
            "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\nf 3/5 4/4 1/1\n")
    (m,) = read_obj(write(tmp_path, text))
    # 5 distinct (v, vt) pairs: (0,0) (1,1) (2,2) (2,4) (3,3)
    np.testing.assert_array_equal(m.positions, f32([[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 0], [0, 1, 0]]))
    np.testing.assert_array_equal(m.uvs, f32([[0, 0], [1, 0], [1, 1], [9, 9], [0, 1]]))
    np.testing.assert_array_equal(m.indices, [[0, 1, 2], [0, 2, 4], [3, 4, 0]])


def test_each_mesh_has_only_its_vertices(tmp_path):
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nv 6 5 5\nv 5 6 5\ng a\nf 4 5 6\ng b\nf 1 2 3\n"
    a, b = read_obj(write(tmp_path, text))
    np.testing.assert_array_equal(a.positions, f32([[5, 5, 5], [6, 5, 5], [5, 6, 5]]))
    np.testing.assert_array_equal(b.positions, f32([[0, 0, 0], [1, 0, 0], [0, 1, 0]]))
    assert (a.name, b.name) == ("a", "b")
    assert a.material is None


def test_vertex_colours_kept_only_when_every_v_line_has_them(tmp_path):
    text = "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 0.5\nf 1 2 3\n"
    (m,) = read_obj(write(tmp_path, text))
    assert m.colors.dtype == np.float32
    np.testing.assert_array_equal(m.colors, f32([[1, 0, 0], [0, 1, 0], [0, 0, 0.5]]))
    np.testing.assert_array_equal(m.positions, f32([[0, 0, 0], [1, 0, 0], [0, 1, 0]]))
    mixed = "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0.5\nf 1 2 3\n"
    (m,) = read_obj(write(tmp_path, mixed, "mixed.obj"))
    assert m.colors is None
    np.testing.assert_array_equal(m.positions, f32([[0, 0, 0], [1, 0, 0], [0, 1, 0]]))


def test_w_components_and_short_vt(tmp_path):
    text = "v 0 0 0 1\nv 1 0 0 1\nv 0 1 0 1\nvt 0.5\nvt 0.25 0.75 0\nvt 1 1\nf 1/1 2/2 3/3\n"
    (m,) = read_obj(write(tmp_path, text))
    assert m.colors is None
    np.testing.assert_array_equal(m.uvs, f32([[0.5, 0], [0.25, 0.75], [1, 1]]))


def test_uvs_are_not_flipped(tmp_path):
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.1 0.2\nvt 0.3 0.9\nvt 0 1\nf 1/1 2/2 3/3\n"
    (m,) = read_obj(write(tmp_path, text))
    np.testing.assert_array_equal(m.uvs, f32([[0.1, 0.2], [0.3, 0.9], [0, 1]]))


def test_attribute_missing_on_some_corners_is_dropped(tmp_path):
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\nf 1//1 3//1 2//1\n"
    (m,) = read_obj(write(tmp_path, text))
    assert m.uvs is None
    np.testing.assert_array_equal(m.normals, f32([[0, 0, 1]] * 3))
    np.testing.assert_array_equal(m.indices, [[0, 1, 2], [0, 2, 1]])


def test_ignored_statements_comments_continuation_crlf_tabs(tmp_path):
    text = ("# header\n"
            "mtllib a.mtl\n"
            "   v 0 0 0   # inline comment\n"
            "v\t1 0 0\n"
            "v 0 \\\n"
            "  1 0\n"
            "vp 0.5 0.5\n"
            "s off\n"
            "l 1 2\n"
            "p 1\n"
            "\n"
            "cstype bezier\n"
            "f 1 2 \\\n"
            "3\n")
    for newline in ("\n", "\r\n"):
        (m,) = read_obj(write(tmp_path, text, newline=newline))
        np.testing.assert_array_equal(m.positions, f32([[0, 0, 0], [1, 0, 0], [0, 1, 0]]))
        np.testing.assert_array_equal(m.indices, [[0, 1, 2]])
        assert m.name == "" and m.material is None


def test_empty_groups_dropped_and_no_faces(tmp_path):
    text = "o a\ng b\nusemtl m\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl n\nf 1 2 3\ng c\nusemtl m\n"
    (m,) = read_obj(write(tmp_path, text))
    assert (m.name, m.material) == ("b", "n")
    assert read_obj(write(tmp_path, "v 0 0 0\nv 1 0 0\n", "nofaces.obj")) == []
    assert read_obj(write(tmp_path, "", "empty.obj")) == []


def test_float64_on_request(tmp_path):
    text = "v 0.1 0.2 0.3\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
    (m,) = read_obj(write(tmp_path, text), dtype=np.float64)
    assert m.positions.dtype == np.float64
    assert m.positions[0].tolist() == [0.1, 0.2, 0.3]


# -- errors --------------------------------------------------------------------

@pytest.mark.parametrize("text, line, fragment", [
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", 4, "out of range"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", 4, "out of range"),
    ("v 0 0 0\nv 1 0 0\nf -3 -2 -1\nv 0 1 0\n", 3, "out of range"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n", 5, "texture coordinate index 2"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n", 4, "normal index 1"),
    ("v 0 0 0\nv 1 0x 0\nv 0 1 0\nf 1 2 3\n", 2, "bad number '0x'"),
    ("v 0 0 0\nv 1 0 0\nvn 0 0\nf 1 2 3\n", 3, "`vn` needs 3 numbers"),
    ("v 0 0 0\nv 1 0\nf 1 2 3\n", 2, "`v` needs 3"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", 4, "at least 3 corners"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1/1/1/1 2 3\n", 5, "bad face corner '1/1/1/1'"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3.5\n", 5, "bad face corner '3.5'"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1/ 2/1/ 3/1/\n", 5, "bad face corner '1/1/'"),
    ("v 0 0 0\nv 1 0 \\\n 0\nv 0 1 0\n# c\nf 1 2 5\n", 6, "out of range"),
])
def test_malformed_input_names_the_line(tmp_path, text, line, fragment):
    with pytest.raises(ValueError) as info:
        read_obj(write(tmp_path, text))
    assert f"line {line}:" in str(info.value)
    assert fragment in str(info.value)


# -- against a plain Python reading of random files ------------------------------

def reference_corners(text: str):
    """Per group (name, material): the (position, uv, normal) of each triangle corner."""
    v, vt, vn = [], [], []
    groups = [["", None, []]]
    for raw in text.splitlines():
        tok = raw.split()
        if not tok:
            continue
        if tok[0] == "v":
            v.append([float(x) for x in tok[1:4]])
        elif tok[0] == "vt":
            vt.append([float(x) for x in tok[1:3]])
        elif tok[0] == "vn":
            vn.append([float(x) for x in tok[1:4]])
        elif tok[0] in ("o", "g", "usemtl"):
            name, mat = groups[-1][0], groups[-1][1]
            if tok[0] == "usemtl":
                mat = tok[1]
            else:
                name = tok[1]
            groups.append([name, mat, []])
        elif tok[0] == "f":
            corners = []
            for c in tok[1:]:
                parts = c.split("/") + ["", ""]
                ref = []
                for arr, s in zip((v, vt, vn), parts[:3]):
                    ref.append(None if s == "" else arr[int(s) - 1 if int(s) > 0 else len(arr) + int(s)])
                corners.append(ref)
            for k in range(1, len(corners) - 1):
                groups[-1][2].append((corners[0], corners[k], corners[k + 1]))
    return [g for g in groups if g[2]]


def random_obj(rng: random.Random) -> str:
    lines = []
    nv = nt = nn = 0
    forms = ["{v}", "{v}/{t}", "{v}//{n}", "{v}/{t}/{n}"]
    for g in range(rng.randint(1, 5)):
        for _ in range(rng.randint(3, 12)):
            lines.append("v %.9g %.9g %.9g" % tuple(np.float32(rng.uniform(-10, 10)) for _ in range(3)))
            nv += 1
        for _ in range(rng.randint(1, 6)):
            lines.append("vt %.9g %.9g" % tuple(np.float32(rng.random()) for _ in range(2)))
            nt += 1
        for _ in range(rng.randint(1, 6)):
            lines.append("vn %.9g %.9g %.9g" % tuple(np.float32(rng.uniform(-1, 1)) for _ in range(3)))
            nn += 1
        lines.append(rng.choice([f"o obj{g}", f"g grp{g}", f"usemtl mat{g}"]))
        form = rng.choice(forms)

        def index(n):
            i = rng.randint(1, n)
            return str(i) if rng.random() < 0.5 else str(i - n - 1)

        for _ in range(rng.randint(1, 20)):
            corners = [form.format(v=index(nv), t=index(nt), n=index(nn)) for _ in range(rng.randint(3, 7))]
            lines.append("f " + " ".join(corners))
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("seed", range(12))
def test_random_files_match_a_plain_reading(tmp_path, seed):
    text = random_obj(random.Random(seed))
    meshes = read_obj(write(tmp_path, text))
    expected = reference_corners(text)
    assert len(meshes) == len(expected)
    for m, (name, mat, tris) in zip(meshes, expected):
        m.validate()
        assert (m.name, m.material) == (name, mat)
        assert m.n_triangles == len(tris)
        want_pos = f32([[c[0] for c in t] for t in tris])
        np.testing.assert_array_equal(m.positions[m.indices], want_pos)
        has_uv, has_n = tris[0][0][1] is not None, tris[0][0][2] is not None
        assert (m.uvs is not None, m.normals is not None) == (has_uv, has_n)
        if has_uv:
            np.testing.assert_array_equal(m.uvs[m.indices], f32([[c[1] for c in t] for t in tris]))
        if has_n:
            np.testing.assert_array_equal(m.normals[m.indices], f32([[c[2] for c in t] for t in tris]))
        # one vertex per distinct corner: no two vertices carry the same attributes
        rows = np.concatenate([a for a in (m.positions, m.uvs, m.normals) if a is not None], axis=1)
        assert len(np.unique(rows, axis=0)) == m.n_vertices


def test_many_interleaved_blocks(tmp_path):
    """Hundreds of alternating v/vt/f runs (the byte-mask gathering rather than slicing)."""
    lines = []
    for i in range(400):
        lines += [f"v {i} 0 0", f"v {i} 1 0", f"v {i} 0 1", f"vt {i / 400} 0.5"]
        lines += [f"usemtl m{i % 3}", "f -3/-1 -2/-1 -1/-1"]
    text = "\n".join(lines) + "\n"
    meshes = read_obj(write(tmp_path, text))
    assert len(meshes) == 400
    for i, m in enumerate(meshes):
        assert m.material == f"m{i % 3}"
        np.testing.assert_array_equal(m.positions, f32([[i, 0, 0], [i, 1, 0], [i, 0, 1]]))
        np.testing.assert_array_equal(m.uvs, f32([[i / 400, 0.5]] * 3))
        np.testing.assert_array_equal(m.indices, [[0, 1, 2]])
    bad = text.replace("f -3/-1 -2/-1 -1/-1\nv 300 0 0", "f -3/-1 -2/-1 -1/-301\nv 300 0 0")
    with pytest.raises(ValueError, match="line 1800: texture coordinate index -301 out of range"):
        read_obj(write(tmp_path, bad, "bad.obj"))


# -- round trips -----------------------------------------------------------------

def random_mesh(rng: np.random.Generator, n: int, dtype, colors: bool) -> Mesh:
    pos = (rng.standard_normal((n, 3)) * 10.0 ** rng.integers(-30, 30, (n, 1))).astype(dtype)
    pos[0] = [0.0, -0.0, np.finfo(dtype).tiny]
    idx = np.concatenate([np.arange(n), rng.integers(0, n, 3 * n)]).astype(np.int32)
    idx = idx[: len(idx) // 3 * 3].reshape(-1, 3)
    return Mesh(pos, idx, normals=rng.standard_normal((n, 3)).astype(dtype), uvs=rng.random((n, 2)).astype(dtype),
                colors=rng.random((n, 3)).astype(np.float32) if colors else None, name="thing", material="steel")


@pytest.mark.parametrize("colors", [False, True])
def test_round_trip_float32_bit_exact(tmp_path, colors):
    mesh = random_mesh(np.random.default_rng(3), 500, np.float32, colors)
    write_obj(mesh, tmp_path / "rt.obj")
    (back,) = read_obj(tmp_path / "rt.obj")
    assert (back.name, back.material) == ("thing", "steel")
    for attr in ("positions", "normals", "uvs", "indices") + (("colors",) if colors else ()):
        a, b = getattr(mesh, attr), getattr(back, attr)
        assert a.dtype == b.dtype and a.shape == b.shape
        assert a.tobytes() == b.tobytes(), attr
    assert colors or back.colors is None


def test_round_trip_float64(tmp_path):
    mesh = random_mesh(np.random.default_rng(4), 200, np.float64, False)
    write_obj(mesh, tmp_path / "rt.obj")
    (back,) = read_obj(tmp_path / "rt.obj", dtype=np.float64)
    assert back.positions.tobytes() == mesh.positions.tobytes()
    assert back.uvs.tobytes() == mesh.uvs.tobytes()


@pytest.mark.parametrize("uvs, normals, form", [
    (False, False, "f 1 2 3"), (True, False, "f 1/1 2/2 3/3"),
    (False, True, "f 1//1 2//2 3//3"), (True, True, "f 1/1/1 2/2/2 3/3/3")])
def test_writer_face_forms(tmp_path, uvs, normals, form):
    pos = f32([[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    mesh = Mesh(pos, np.array([[0, 1, 2]], np.int32), normals=pos if normals else None,
                uvs=pos[:, :2] if uvs else None)
    write_obj(mesh, tmp_path / "w.obj")
    text = (tmp_path / "w.obj").read_text()
    assert form + "\n" in text
    (back,) = read_obj(tmp_path / "w.obj")
    assert (back.uvs is not None, back.normals is not None) == (uvs, normals)


# -- the shared corpus ---------------------------------------------------------------

def test_tutorial_corpus_meshes():
    if not TUTORIALS.exists():
        pytest.skip("the mitsuba-tutorials corpus is absent")
    files = sorted(TUTORIALS.rglob("*.obj"))
    if not files:
        pytest.skip("no .obj file in the mitsuba-tutorials corpus")
    for f in files:
        meshes = read_obj(f)
        assert sum(m.n_triangles for m in meshes) > 0, f
        for m in meshes:
            m.validate()
