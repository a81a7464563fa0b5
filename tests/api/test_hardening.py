"""Hardening (issue 14): inputs that used to end in an internal error, an unlocated refusal, a NaN in the output or
a list of a million numbers where a colour belongs. Each input is written out here; each run goes through the
command line's main function in-process and must end in exit 0, or exit 1 with one located line."""
from __future__ import annotations

import contextlib
import io
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

from conftest import CORPUS, SCENES

from transpiler import cli

SPHERE_PLY = (SCENES / "probe" / "meshes" / "sphere.ply").read_bytes()
CAMERA_V3 = 'Camera "perspective"\nWorldBegin\n'
HEAD_V4 = 'Film "rgb"\nCamera "perspective"\nWorldBegin\n'
FILM_V3 = 'Film "image" "integer xresolution" [ 16 ] "integer yresolution" [ 16 ]\n' + CAMERA_V3


def run(tmp_path: Path, files: dict[str, str | bytes], main: str, to: str, *extra: str) -> tuple[int, str, Path]:
    """Write `files`, convert `main` to `to`; (exit status, stderr, output folder). No warning may be printed."""
    for name, text in files.items():
        p = tmp_path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(text.encode() if isinstance(text, str) else text)
    out = tmp_path / "out"
    err = io.StringIO()
    with contextlib.redirect_stderr(err), warnings.catch_warnings():
        warnings.simplefilter("error")
        rc = cli.main(["convert", str(tmp_path / main), "--to", to, "-o", str(out), "-q", *extra])
    return rc, err.getvalue(), out


def located(tmp_path: Path, files: dict[str, str | bytes], main: str, to: str, line: int | None = None,
            file: str | None = None, says: str = "") -> str:
    """Assert exit 1 with exactly one `transpiler: error: FILE:LINE:COL: message` line; return the message."""
    rc, err, out = run(tmp_path, files, main, to)
    lines = err.strip().split("\n")
    assert rc == 1 and len(lines) == 1 and "internal error" not in err, err
    m = re.match(r"transpiler: error: (.+?):(\d+):(\d+): (.*)$", lines[0])
    assert m, lines[0]
    assert Path(m.group(1)).name == (file or main), lines[0]
    if line is not None:
        assert int(m.group(2)) == line, lines[0]
    assert says in m.group(4), lines[0]
    assert not out.exists()
    return m.group(4)


# -- item 1: internal errors and refusals without a line -------------------------------------------------------
PBRT_CASES = {
    "empty P": (CAMERA_V3 + 'Shape "trianglemesh" "integer indices" [ 0 1 2 ] "point P" [ ]\nWorldEnd\n', 3, "'P'"),
    "no parameters": (CAMERA_V3 + 'Shape "trianglemesh"\nWorldEnd\n', 3, "no vertex positions"),
    "one number of P": (CAMERA_V3 + 'Shape "trianglemesh" "integer indices" [ 0 1 2 ] "point P" [ -400 ]\nWorldEnd\n',
                        3, "'P': no value"),
    "index out of range": (CAMERA_V3 + 'Shape "trianglemesh" "integer indices" [ 0 1 3 ] "point P" [ 0 0 0 1 0 0 0 1 0 ]'
                           '\nWorldEnd\n', 3, "vertex index 3 is out of range"),
    "normals of another count": (CAMERA_V3 + 'Shape "trianglemesh" "integer indices" [ 0 1 2 ] "point P" [ 0 0 0 1 0 0 '
                                 '0 1 0 ] "normal N" [ 0 0 1 ]\nWorldEnd\n', 3, "normals must be one per vertex"),
    "index beyond 64 bits": (CAMERA_V3 + 'Shape "trianglemesh" "integer indices" [ 0 1 99999999999999999999 ] '
                             '"point P" [ 0 0 0 1 0 0 0 1 0 ]\nWorldEnd\n', 3, "out of range"),
    "nan radius": (CAMERA_V3 + 'Shape "sphere" "float radius" [ nan ]\nWorldEnd\n', 3, "'nan' is not finite"),
    "v4 plymesh without a file": (HEAD_V4 + 'Shape "plymesh"\n', 4, "names no mesh file"),
    "v4 plymesh with an empty file list": (HEAD_V4 + 'Shape "plymesh" "string filename" [ ]\n', 4, "expected one name"),
    "rgb of two numbers": (CAMERA_V3 + 'Material "matte" "rgb Kd" [ 0.5 0.5 ]\nShape "sphere"\nWorldEnd\n', 3, "no value"),
    "two points": (CAMERA_V3 + 'LightSource "point" "point from" [ 0 0 0 1 1 1 ]\nWorldEnd\n', 3, "expected one point"),
}


@pytest.mark.parametrize("case", sorted(PBRT_CASES))
def test_bad_pbrt_input_is_one_located_line(case, tmp_path):
    text, line, says = PBRT_CASES[case]
    located(tmp_path, {"s.pbrt": text}, "s.pbrt", "mitsuba-3", line, says=says)


@pytest.mark.parametrize("suffix", [".lxs", ".pbrt"])
def test_lookat_beyond_the_float_range(suffix, tmp_path):
    text = 'LookAt 2.78 7.69 1e309 0 0 0 0 1 0\nCamera "perspective"\nWorldBegin\nWorldEnd\n'
    assert located(tmp_path, {"s" + suffix: text}, "s" + suffix, "pbrt-v4", 1) == "number '1e309' is not finite"


MESH = 'scene.materials.m.type = matte\nscene.objects.o.ply = "sphere.ply"\nscene.objects.o.material = m\n'
LUXCORE_CASES = {
    "empty depth": ("s.cfg", "path.pathdepth.total=\n", 1, "no value"),
    "depth after two =": ("s.cfg", "path.pathdepth.specular== 12\n", 1, "expected a number, got '= 12'"),
    "empty film width": ("s.cfg", "film.width=\n", 1, "no value"),
    "5000 digits": ("s.cfg", "film.height=1" + "0" * 5000 + "\n", 1, "is out of range"),
    "colour beyond 64 bits": ("s.scn", "scene.lights.l.color=10000 9223372036854775808\n", 1, "out of range"),
    "NUL in a colour": ("s.scn", "scene.volumes.v.type = homogeneous\nscene.volumes.v.absorption=0 0\x00 0\n"
                        "scene.materials.m.type = glass\nscene.materials.m.volume.interior = v\n"
                        'scene.objects.o.ply = "sphere.ply"\nscene.objects.o.material = m\n', 2, "expected numbers"),
    "NUL file name": ("s.scn", 'scene.materials.m.type = matte\nscene.objects.o.ply = "\x00"\n'
                      "scene.objects.o.material = m\n", 2, "NUL"),
    "a stray quote": ("s.scn", 'scene.textures.t.type = constfloat3\nscene.textures.t.value = "0.6"0.6 0.6 0.6"\n'
                      "scene.materials.m.type = matte\nscene.materials.m.kd = t\n" + MESH.split("\n", 1)[1], 2,
                      "expected numbers"),
    "asymmetry of two": ("s.scn", "scene.volumes.v.type = homogeneous\nscene.volumes.v.asymmetry=0.0 0.0\n"
                         "scene.materials.m.type = glass\nscene.materials.m.volume.interior = v\n"
                         'scene.objects.o.ply = "sphere.ply"\nscene.objects.o.material = m\n', 2, "1 or 3 numbers"),
    "empty index": ("s.scn", "scene.materials.m.type = glossy2\nscene.materials.m.index=\n"
                    'scene.objects.o.ply = "sphere.ply"\nscene.objects.o.material = m\n', 2, "no value"),
    "empty filter type": ("s.cfg", "film.filter.type =\n", 1, "has no value"),
    "a word for a number": ("s.scn", "scene.materials.m.type = matte\nscene.materials.m.kd = --1\n" +
                            MESH.split("\n", 1)[1], 2, "expected a number or a texture's name"),
}


@pytest.mark.parametrize("case", sorted(LUXCORE_CASES))
def test_bad_luxcore_input_is_one_located_line(case, tmp_path):
    main, text, line, says = LUXCORE_CASES[case]
    located(tmp_path, {main: text, "sphere.ply": SPHERE_PLY}, main, "pbrt-v4", line, says=says)


def test_mitsuba_integer_beyond_64_bits(tmp_path):
    text = ('<scene version="0.6.0">\n<sensor type="perspective">\n<film type="hdrfilm">\n'
            '<integer name="height" value="99999999999999999999999999"/>\n</film>\n</sensor>\n</scene>\n')
    located(tmp_path, {"s.xml": text}, "s.xml", "pbrt-v4", 4, says="out of range")


def test_a_point_beyond_the_float_range_in_mitsuba(tmp_path):
    text = '<scene version="3.0.0">\n<shape type="sphere">\n<point name="center" x="1e309" y="0" z="0"/>\n</shape>\n</scene>\n'
    located(tmp_path, {"s.xml": text}, "s.xml", "pbrt-v4", 3, says="not finite")


def test_a_film_size_beyond_64_bits_as_a_float(tmp_path):
    located(tmp_path, {"s.cfg": "film.height = 3.5e38\n"}, "s.cfg", "pbrt-v4", 1, says="expected an integer")


def test_an_undefined_medium_is_located(tmp_path):
    text = CAMERA_V3 + 'MediumInterface "fog" ""\nShape "sphere"\nWorldEnd\n'
    located(tmp_path, {"s.pbrt": text}, "s.pbrt", "mitsuba-3", 4, says="unknown medium 'fog'")


def test_a_sphere_of_radius_zero_tessellated(tmp_path):
    located(tmp_path, {"s.pbrt": CAMERA_V3 + 'Shape "sphere" "float radius" [ 0 ]\nWorldEnd\n'}, "s.pbrt", "luxcore",
            3, says="radius must be a positive number")


def test_a_far_eye_is_written_as_a_matrix(tmp_path):
    text = ('<scene version="3.0.0">\n<sensor type="perspective">\n<transform name="to_world">'
            '<lookat origin="99999999999999999999, 0, 0" target="0, 0, 0" up="0, 1, 0"/></transform>\n'
            '<film type="hdrfilm"/>\n</sensor>\n</scene>\n')
    rc, err, out = run(tmp_path, {"s.xml": text}, "s.xml", "pbrt-v3")
    assert rc == 0, err
    assert "Transform [" in (out / "s.pbrt").read_text()


# deep chains: a located refusal beyond transpiler.limits.MAX_NESTING, never Python's RecursionError
def _twosided(n: int) -> str:
    return ('<scene version="0.6.0">\n<shape type="sphere">' + '<bsdf type="twosided">' * n + '<bsdf type="diffuse"/>'
            + "</bsdf>" * n + "</shape>\n</scene>\n")


def _blend_chain(n: int) -> str:
    return ('<scene version="0.6.0">\n<bsdf type="diffuse" id="b0"/>\n' + "".join(
        f'<bsdf type="blendbsdf" id="b{k}"><ref id="b{k - 1}"/><bsdf type="diffuse"/></bsdf>\n' for k in range(1, n))
        + f'<shape type="sphere"><ref id="b{n - 1}"/></shape>\n</scene>\n')


def _mix_chain(n: int) -> str:
    return (HEAD_V4 + 'MakeNamedMaterial "m0" "string type" "diffuse"\nMakeNamedMaterial "m1" "string type" "diffuse"\n'
            + "".join(f'MakeNamedMaterial "m{k}" "string type" "mix" "string materials" [ "m{k - 1}" "m1" ]\n'
                      for k in range(2, n)) + f'NamedMaterial "m{n - 1}"\nShape "sphere"\n')


def _scale_chain(n: int) -> str:
    return ("scene.textures.t0.type = constfloat3\nscene.textures.t0.value = 0.5 0.5 0.5\n" + "".join(
        f"scene.textures.t{k}.type = scale\nscene.textures.t{k}.texture1 = t{k - 1}\nscene.textures.t{k}.texture2 = 0.9\n"
        for k in range(1, n)) + f"scene.materials.m.type = matte\nscene.materials.m.kd = t{n - 1}\n" +
        MESH.split("\n", 1)[1])


DEEP = {"twosided": ("s.xml", _twosided), "blendbsdf": ("s.xml", _blend_chain), "pbrt-v4 mix": ("s.pbrt", _mix_chain),
        "LuxCore scale": ("s.scn", _scale_chain)}


@pytest.mark.parametrize("case", sorted(DEEP))
def test_a_chain_of_1000_is_refused_where_it_passes_the_bound(case, tmp_path):
    main, make = DEEP[case]
    msg = located(tmp_path, {main: make(1000), "sphere.ply": SPHERE_PLY}, main, "pbrt-v4")
    assert "more than 100 deep" in msg


@pytest.mark.parametrize("case", sorted(DEEP))
def test_a_chain_of_90_converts(case, tmp_path):
    main, make = DEEP[case]
    rc, err, out = run(tmp_path, {main: make(90), "sphere.ply": SPHERE_PLY}, main, "pbrt-v4")
    assert rc == 0, err


def test_randomizedmapping_cube_converts_to_mitsuba_06(tmp_path):
    src = CORPUS / "LuxCoreRender__LuxCore" / "scenes" / "randomizedmapping" / "cube.cfg"
    if not src.exists():
        pytest.skip("the shared corpus is absent")
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        rc = cli.main(["convert", str(src), "--to", "mitsuba-0.6", "-o", str(tmp_path / "o"), "-q"])
    assert rc == 0, err.getvalue()


def test_an_error_message_is_one_line_whatever_the_name(tmp_path):
    text = 'Film "rgb"\nCamera "perspective"\nWorldBegin\nNamedMaterial "a\\nb"\nShape "sphere"\n'
    assert located(tmp_path, {"s.pbrt": text}, "s.pbrt", "mitsuba-3", 5) == "named material 'a\\nb' is not defined"


# -- item 7: value counts ---------------------------------------------------------------------------------------
def test_a_million_numbers_for_a_colour_are_refused(tmp_path):
    scn = ("scene.textures.t.type = constfloat3\nscene.textures.t.value =" + " 0.5" * 10**6 + "\n"
           "scene.materials.m.type = matte\nscene.materials.m.kd = t\n" + MESH.split("\n", 1)[1])
    located(tmp_path, {"s.scn": scn, "sphere.ply": SPHERE_PLY}, "s.scn", "pbrt-v4", 2,
            says="expected 1 or 3 numbers, got 1000000 values")


COUNT_CASES = {
    "pbrt-v3 six-number rgb": ("s.pbrt", CAMERA_V3 + 'Material "matte" "rgb Kd" [ 1 0 0 0 1 0 ]\nShape "sphere"\nWorldEnd\n',
                               3, "expected 3 values, got 6"),
    "pbrt-v3 empty spectrum": ("s.pbrt", CAMERA_V3 + 'Material "matte" "spectrum Kd" [ ]\nShape "sphere"\nWorldEnd\n',
                               3, "no value"),
    "LuxCore four-number colour": ("s.scn", "scene.materials.m.type = matte\nscene.materials.m.kd = 1 2 3 4\n" +
                                   MESH.split("\n", 1)[1], 2, "expected 1 or 3 numbers, got 4"),
    "LuxCore two-number point": ("s.scn", "scene.lights.l.type = point\nscene.lights.l.position = 1 2\n", 2,
                                 "expected one point (3 values), got 2"),
    "LuxCore 15-number transform": ("s.scn", MESH + "scene.objects.o.transformation = " + "1 " * 15 + "\n", 4,
                                    "16 finite numbers"),
}


@pytest.mark.parametrize("case", sorted(COUNT_CASES))
def test_a_wrong_value_count_is_one_located_line(case, tmp_path):
    main, text, line, says = COUNT_CASES[case]
    located(tmp_path, {main: text, "sphere.ply": SPHERE_PLY}, main, "pbrt-v4", line, says=says)


# -- item 6: no NaN reaches an output ---------------------------------------------------------------------------
OBJ_SCENE = '<scene version="0.6.0">\n<shape type="obj">\n<string name="filename" value="m.obj"/>\n</shape>\n</scene>\n'
OBJ_GOOD = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"


def _finite_outputs(out: Path) -> None:
    from transpiler.meshio.ply import read_ply

    plys = list(out.rglob("*.ply"))
    assert plys
    for p in plys:
        m = read_ply(p)
        for a in (m.positions, m.normals, m.uvs):
            assert a is None or np.isfinite(a).all(), p
    for p in out.rglob("*"):
        if p.suffix in (".pbrt", ".xml", ".cfg", ".scn", ".lxs", ".lxo"):
            assert not re.search(r"\b(nan|inf)\b", p.read_text(), re.I), p


@pytest.mark.parametrize("bad", ["nan", "inf", "1e309"])
def test_an_obj_vertex_that_is_not_finite_is_left_out(bad, tmp_path):
    obj = OBJ_GOOD + f"v {bad} 0 0\nf 1 2 3\nf 2 4 3\nf 1 2 5\n"
    rc, err, out = run(tmp_path, {"s.xml": OBJ_SCENE, "m.obj": obj}, "s.xml", "pbrt-v4", "--report",
                       str(tmp_path / "r.json"))
    assert rc == 0, err
    _finite_outputs(out)
    from transpiler.meshio.ply import read_ply

    (ply,) = out.rglob("*.ply")
    assert read_ply(ply).n_triangles == 2
    report = (tmp_path / "r.json").read_text()
    assert "non-finite position" in report and "1 triangles that use them are left out" in report


def test_an_obj_whose_every_triangle_is_not_finite_is_dropped(tmp_path):
    obj = "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
    rc, err, out = run(tmp_path, {"s.xml": OBJ_SCENE, "m.obj": obj}, "s.xml", "pbrt-v4")
    assert rc == 0, err
    assert "Shape" not in (out / "s.pbrt").read_text()


def test_a_ply_normal_that_is_not_finite_is_recomputed_for_every_target(tmp_path):
    """The vertex keeps its place; its normal is recomputed from the faces around it (passes.finite_normals)."""
    from transpiler.meshio import Mesh
    from transpiler.meshio.ply import read_ply, write_ply

    n = np.array([[0, 0, 1], [0, 0, 1], [np.nan, 0, 1], [0, 0, 1]], dtype=np.float32)
    write_ply(Mesh(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], np.float32),
                   np.array([[0, 1, 2], [1, 3, 0]]), n, None), tmp_path / "m.ply")
    scene = FILM_V3 + 'Shape "plymesh" "string filename" "m.ply"\nWorldEnd\n'
    for to in ("pbrt-v3", "pbrt-v4", "mitsuba-0.6", "mitsuba-3", "luxrender", "luxcore"):
        rc, err, out = run(tmp_path / to, {"s.pbrt": scene, "m.ply": (tmp_path / "m.ply").read_bytes()}, "s.pbrt", to)
        assert rc == 0, err
        _finite_outputs(out)
        (ply,) = out.rglob("*.ply")
        mesh = read_ply(ply)
        assert mesh.n_triangles == 2
        np.testing.assert_allclose(mesh.normals[2], [0, 0, 1], atol=1e-7)


def test_a_serialized_uv_that_is_not_finite_is_left_out(tmp_path):
    from transpiler.meshio import Mesh
    from transpiler.meshio.serialized import write_serialized

    uv = np.array([[0, 0], [1, np.inf], [0, 1]], dtype=np.float32)
    write_serialized([Mesh(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32), np.array([[0, 1, 2]]), None, uv)],
                     tmp_path / "m.serialized")
    scene = ('<scene version="0.6.0">\n<shape type="serialized">\n<string name="filename" value="m.serialized"/>\n'
             '</shape>\n<shape type="sphere"/>\n</scene>\n')
    rc, err, out = run(tmp_path, {"s.xml": scene}, "s.xml", "mitsuba-0.6")
    assert rc == 0, err
    assert "serialized" not in (out / "s.xml").read_text()


def test_a_malformed_ply_is_located_at_its_own_line(tmp_path):
    ply = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n" \
          b"end_header\n0 0 0\n1 0 0\n0 1\n"
    scene = CAMERA_V3 + 'Shape "plymesh" "string filename" "m.ply"\nWorldEnd\n'
    located(tmp_path, {"s.pbrt": scene, "m.ply": ply}, "s.pbrt", "pbrt-v4", file="m.ply")


def test_a_truncated_binary_ply_is_located_at_its_shape(tmp_path):
    scene = CAMERA_V3 + 'Shape "plymesh" "string filename" "m.ply"\nWorldEnd\n'
    located(tmp_path, {"s.pbrt": scene, "m.ply": SPHERE_PLY[:5000]}, "s.pbrt", "pbrt-v3", 3, says="truncated")


def test_an_obj_without_faces_is_located(tmp_path):
    located(tmp_path, {"s.xml": OBJ_SCENE, "m.obj": OBJ_GOOD}, "s.xml", "luxrender", 2, says="holds no faces")


def test_a_pbrt_roughness_of_many_numbers_is_refused(tmp_path):
    text = CAMERA_V3 + 'Material "plastic" "float roughness" [ 0.1 0.1 0.1 ]\nShape "sphere"\nWorldEnd\n'
    located(tmp_path, {"s.pbrt": text}, "s.pbrt", "mitsuba-3", 3, says="expected 1 number, got 3 values")


def test_a_luxrender_shape_before_any_element_is_skipped_not_a_crash(tmp_path):
    """A `Shape` before WorldBegin as a LuxRender file's first directive (a line swap of the fuzzer, seed 3 #466)
    ended in IndexError: the LuxRender reader looked at the last element read for the shape's emitter, and there
    was none. The shape is skipped with a warning, as pbrt-v3 skips it."""
    scene = ('Shape "trianglemesh" "point P" [0 0 0 1 0 0 1 1 0] "integer indices" [0 1 2]\n'
             'Film "fleximage" "integer xresolution" [8] "integer yresolution" [8]\n'
             'Camera "perspective" "float fov" [40]\nWorldBegin\nWorldEnd\n')
    rc, err, out = run(tmp_path, {"s.lxs": scene}, "s.lxs", "pbrt-v4")
    assert rc == 0, err
    assert "Shape" not in (out / "s.pbrt").read_text()


@pytest.mark.parametrize("to", ["pbrt-v3", "pbrt-v4", "mitsuba-0.6", "mitsuba-3", "luxrender", "luxcore", "tungsten"])
def test_a_subnormal_scale_converts_without_a_warning(to, tmp_path):
    """A light's `<scale value="1e-320"/>` (a number flip of the fuzzer, seed 21 #853) made LAPACK's determinant
    divide by a zero pivot and print `RuntimeWarning: divide by zero encountered in det`; every determinant now goes
    through transforms.det, which takes the value without numpy's floating-point warnings."""
    text = (SCENES / "cornell-box.xml").read_text()
    assert '<scale value="0.25"/><rotate x="1" angle="90"/>' in text
    text = text.replace('<scale value="0.25"/><rotate x="1" angle="90"/>', '<scale value="1e-320"/><rotate x="1" angle="90"/>')
    files = {"s.xml": text, **{f"meshes/{p.name}": p.read_bytes() for p in (SCENES / "meshes").glob("*")}}
    rc, err, out = run(tmp_path, files, "s.xml", to)
    assert rc in (0, 1) and "internal error" not in err, err
    assert rc == 0 or len(err.strip().split("\n")) == 1, err


@pytest.mark.parametrize("name,text,line", [
    ("s.pbrt", 'Film "rgb" "integer xresolution" 8 "integer yresolution" 8\n'
               'Camera "perspective" "float fov" [ 40 40 40 ]\nWorldBegin\n', 2),
    ("s.lxs", 'Camera "perspective" "float fov" [40 40 40 40 40 40]\n'
              'Film "fleximage" "integer xresolution" [32] "integer yresolution" [24]\nWorldBegin\nWorldEnd\n', 1),
])
def test_a_scalar_given_many_numbers_is_one_located_line(name, text, line, tmp_path):
    """A repeated number (the fuzzer, seed 22 #1534 and #2139) gave the camera's fov converter an array, and Mitsuba's
    writer an internal TypeError; a float or integer slot takes one number, as pbrt-v4 requires."""
    assert located(tmp_path, {name: text}, name, "mitsuba-0.6", line=line) == \
        "camera (perspective) parameter 'fov': expected 1 float value, got " + ("3" if name == "s.pbrt" else "6")
