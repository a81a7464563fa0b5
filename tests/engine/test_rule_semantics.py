"""What the rule tables say, checked on small scenes with exact expected values
(each fact cites the reference sheet it comes from)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from lxml import etree

import transpiler


def pbrt_scene(tmp_path, world: str, options: str = "") -> transpiler.Scene:
    p = tmp_path / "in.pbrt"
    p.write_text(options + "\nWorldBegin\n" + world + "\nWorldEnd\n")
    return transpiler.load(p)


def mitsuba_scene(tmp_path, body: str) -> transpiler.Scene:
    p = tmp_path / "in.xml"
    p.write_text(f'<scene version="0.6.0">\n{body}\n</scene>\n')
    return transpiler.load(p)


def to_mitsuba(scene, tmp_path) -> etree._Element:
    return etree.parse(str(transpiler.save(scene, tmp_path / "mts", "mitsuba-0.6"))).getroot()


def to_pbrt(scene, tmp_path) -> str:
    return transpiler.save(scene, tmp_path / "pbrt", "pbrt-v3").read_text()


def inner(tree, mid):
    m = tree["materials"][mid]
    while m["type"] in ("twosided", "bumpmap", "mask"):
        m = tree["materials"][m["params"]["bsdf"]["ref"]]
    return m


def test_smooth_pbrt_glass_stays_specular(tmp_path):
    s = pbrt_scene(tmp_path, 'Material "glass"\nShape "sphere"')
    m = inner(s.tree, s.tree["shapes"][0]["material"])
    assert m["params"]["alpha_u"] == 0.0 and m["params"]["int_ior"] == 1.5
    root = to_mitsuba(s, tmp_path)
    assert [b.get("type") for b in root.iter("bsdf")] == ["dielectric"]


def test_pbrt_metal_roughness_becomes_the_v3_alpha(tmp_path):
    s = pbrt_scene(tmp_path, 'Material "metal" "float roughness" [ 0.1 ]\nShape "sphere"')
    m = inner(s.tree, s.tree["shapes"][0]["material"])
    assert m["params"]["alpha_u"] == pytest.approx(0.4621, abs=1e-3)  # pbrt-v3 RoughnessToAlpha
    root = to_mitsuba(s, tmp_path)
    rough = [b for b in root.iter("bsdf") if b.get("type") == "roughconductor"][0]
    vals = {c.get("name"): c.get("value") for c in rough}
    assert vals["distribution"] == "ggx" and float(vals["alpha"]) == pytest.approx(m["params"]["alpha_u"])
    assert vals["material"] == "Cu"  # pbrt-v3 metal defaults to copper


def test_mitsuba_copper_becomes_rgb_eta_k_with_a_report_entry(tmp_path):
    s = mitsuba_scene(tmp_path, '<bsdf type="conductor" id="c"/><shape type="sphere"><ref id="c"/></shape>')
    m = s.tree["materials"]["c"]
    assert m["params"]["eta"] == {"named": "metal-Cu-eta"}
    text = to_pbrt(s, tmp_path)
    assert '"string type" "mirror"' not in text and '"rgb eta" [ 0.1044' in text
    assert any(e.converter == "common.spectrum.conductor_spectrum_rgb" and e.status == "approximated" for e in s.report.entries)


def test_depth_counts_one_more_in_mitsuba(tmp_path):
    s = pbrt_scene(tmp_path, "", 'Integrator "path" "integer maxdepth" [ 5 ]')
    assert s.tree["integrator"]["params"]["max_bounces"] == 5
    root = to_mitsuba(s, tmp_path)
    assert root.find("integrator/integer[@name='maxDepth']").get("value") == "6"
    m = mitsuba_scene(tmp_path, '<integrator type="path"><integer name="maxDepth" value="65"/></integrator>')
    assert '"integer maxdepth" [ 64 ]' in to_pbrt(m, tmp_path)


def test_spot_cone_angles(tmp_path):
    s = pbrt_scene(tmp_path, 'LightSource "spot" "float coneangle" [ 30 ] "float conedeltaangle" [ 5 ]')
    light = s.tree["lights"][0]
    assert light["params"]["cutoff_angle"] == 30 and light["params"]["beam_width"] == 25
    root = to_mitsuba(s, tmp_path)
    e = root.find("emitter")
    assert e.find("float[@name='cutoffAngle']").get("value") == "30"
    assert e.find("float[@name='beamWidth']").get("value") == "25"


def test_pbrt_mix_amount_weights_the_first_material(tmp_path):
    s = pbrt_scene(tmp_path, 'MakeNamedMaterial "a" "string type" "matte"\nMakeNamedMaterial "b" "string type" "glass"\n'
                             'MakeNamedMaterial "m" "string type" "mix" "rgb amount" [ 0.3 0.3 0.3 ] '
                             '"string namedmaterial1" "a" "string namedmaterial2" "b"\nNamedMaterial "m"\nShape "sphere"')
    blend = s.tree["materials"]["m"]
    # v3: 0.3 a + 0.7 b; canonical blend weight is the weight of bsdf_b (pbrt-v3 src/materials/mixmat.cpp, Mitsuba src/bsdfs/blendbsdf.cpp).
    assert blend["params"]["weight"] == pytest.approx(0.3)
    assert blend["params"]["bsdf_b"] == {"ref": "a"} and blend["params"]["bsdf_a"] == {"ref": "b"}
    root = to_mitsuba(s, tmp_path)
    b = [x for x in root.iter("bsdf") if x.get("type") == "blendbsdf"][0]
    refs = [r.get("id") for r in b.findall("ref")]
    assert refs == ["b", "a"] and b.find("float[@name='weight']").get("value") == "0.3"


def test_checkerboard_scale_and_offset(tmp_path):
    s = pbrt_scene(tmp_path, 'Texture "c" "spectrum" "checkerboard" "float uscale" [ 4 ] "float udelta" [ 1 ]\n'
                             'Material "matte" "texture Kd" "c"\nShape "sphere"')
    t = s.tree["textures"]["c"]
    assert t["params"]["uscale"] == 2.0 and t["params"]["uoffset"] == 0.5  # Mitsuba checks are 0.5 uv wide


def test_field_of_view_spans_the_shorter_side_in_pbrt(tmp_path):
    s = mitsuba_scene(tmp_path, '<sensor type="perspective"><float name="fov" value="45"/>'
                                '<transform name="toWorld"><lookat origin="5, 3.5, 6" target="0, 0.6, 0" up="0, 1, 0"/>'
                                '</transform><film type="hdrfilm"><integer name="width" value="160"/>'
                                '<integer name="height" value="80"/></film></sensor>')
    text = to_pbrt(s, tmp_path)
    fov = float(text.split('"float fov" [ ')[1].split()[0])
    assert fov == pytest.approx(23.4018, abs=1e-4)  # docs/canonical.md section 4: 2 atan(tan(22.5 deg) * 80/160)
    # The flip goes before the LookAt (docs/canonical.md section 4), and reading it back gives the same camera.
    assert "Scale -1 1 1\nLookAt 5.0 3.5 6.0  " in text
    back = transpiler.load(tmp_path / "pbrt" / "in.pbrt").tree["camera"]["params"]["to_world"]
    assert np.allclose(back, s.tree["camera"]["params"]["to_world"], atol=1e-12)


def test_pbrt_envmap_frame_is_rotated_into_mitsubas(tmp_path):
    (tmp_path / "sky.exr").write_bytes(b"not really an image")
    s = pbrt_scene(tmp_path, 'AttributeBegin\nRotate -90 1 0 0\nLightSource "infinite" "string mapname" "sky.exr"\nAttributeEnd')
    light = s.tree["lights"][0]
    r = np.array([[0, 0, -1, 0], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 1]], dtype=float)
    rot = np.eye(4)
    rot[1:3, 1:3] = [[0, 1], [-1, 0]]  # Rotate -90 about x
    assert np.allclose(light["params"]["to_world"], rot @ r, atol=1e-12)
    assert light["params"]["filename"]["file"].endswith("sky.exr")
    root = to_mitsuba(s, tmp_path)
    assert root.find("emitter/string[@name='filename']").get("value") == "sky.exr"
    assert (tmp_path / "mts" / "sky.exr").is_file()


def test_srgb_is_linearised(tmp_path):
    s = mitsuba_scene(tmp_path, '<bsdf type="diffuse" id="d"><srgb name="reflectance" value="0.5, 0.5, 0.5"/></bsdf>')
    r = s.tree["materials"]["d"]["params"]["reflectance"]["rgb"]
    assert r == pytest.approx([((0.5 + 0.055) / 1.055) ** 2.4] * 3)


def test_pbrt_blackbody_is_peak_normalised(tmp_path):
    s = pbrt_scene(tmp_path, 'AttributeBegin\nAreaLightSource "diffuse" "blackbody L" [ 6500 1 ]\nShape "sphere"\nAttributeEnd')
    L = s.tree["shapes"][0]["emitter"]["params"]["radiance"]
    h, c, k = 6.62607004e-34, 2.99792458e8, 1.38064852e-23
    lam = 2.8977721e-3 / 6500
    peak = 2 * h * c * c / lam ** 5 / math.expm1(h * c / (lam * k * 6500)) * 1e-9
    assert L["blackbody"] == 6500 and L["scale"] == pytest.approx(1 / peak, rel=1e-9)
    root = to_mitsuba(s, tmp_path)
    bb = root.find("shape/emitter/blackbody")
    assert float(bb.get("temperature")) == 6500 and float(bb.get("scale")) == pytest.approx(1 / peak, rel=1e-9)


def test_light_scale_multiplies_the_emission(tmp_path):
    s = pbrt_scene(tmp_path, 'LightSource "point" "rgb I" [ 1 2 3 ] "rgb scale" [ 2 2 2 ] "point from" [ 0 1 0 ]')
    light = s.tree["lights"][0]
    assert light["params"]["intensity"] == {"rgb": [2.0, 4.0, 6.0]}
    assert light["params"]["position"] == [0.0, 1.0, 0.0]


def test_dropped_parameters_are_reported_with_their_line(tmp_path):
    s = mitsuba_scene(tmp_path, '<integrator type="path">\n<boolean name="strictNormals" value="true"/>\n</integrator>')
    drops = [e for e in s.report.entries if e.param == "strictNormals"]
    assert len(drops) == 1 and drops[0].status == "dropped" and drops[0].source.endswith("in.xml:3:1")


def test_mitsuba_sphere_centre_becomes_the_transform(tmp_path):
    s = mitsuba_scene(tmp_path, '<shape type="sphere"><point name="center" x="1" y="2" z="3"/><float name="radius" value="2"/></shape>')
    sh = s.tree["shapes"][0]["params"]
    assert np.allclose(sh["to_world"][:3, 3], [1, 2, 3]) and sh["z_min"] == -2 and sh["z_max"] == 2
    assert "Transform [ 1.0 0.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 0.0 1.0 0.0 1.0 2.0 3.0 1.0 ]" in to_pbrt(s, tmp_path)


def test_inline_meshes_are_n_by_3_arrays(tmp_path):
    s = pbrt_scene(tmp_path, 'Shape "trianglemesh" "integer indices" [ 0 1 2 ] "point P" [ 0 0 0 1 0 0 0 1 0 ]')
    p = s.tree["shapes"][0]["params"]
    assert p["positions"].shape == (3, 3) and p["indices"].shape == (1, 3)


def test_pbrt_xyz_colour_becomes_linear_srgb(tmp_path):
    s = pbrt_scene(tmp_path, 'Material "matte" "xyz Kd" [ 0.9505 1.0 1.089 ]\nShape "sphere"')
    rgb = inner(s.tree, s.tree["shapes"][0]["material"])["params"]["reflectance"]["rgb"]
    assert rgb == pytest.approx([1.0, 1.0, 1.0], abs=2e-3)  # D65 white
    assert any(e.converter == "pbrt_v3.xyz_to_rgb" for e in s.report.entries)


def test_mirrored_mesh_without_normals_keeps_its_facing(tmp_path):
    # pbrt flips the winding normal under a mirroring transform; Mitsuba does not, so the
    # converted mesh gets flipNormals (pbrt-v3 src/shapes/triangle.cpp).
    s = pbrt_scene(tmp_path, 'Scale -1 1 1\nShape "trianglemesh" "integer indices" [ 0 1 2 ] "point P" [ 0 0 0 1 0 0 0 1 0 ]')
    assert s.tree["shapes"][0]["params"]["flip_normals"] is True
    root = to_mitsuba(s, tmp_path)
    assert root.find("shape/boolean[@name='flipNormals']").get("value") == "true"
    back = transpiler.load(transpiler.save(transpiler.load(tmp_path / "mts" / "in.xml"), tmp_path / "p2", "pbrt-v3"))
    assert back.tree["shapes"][0]["params"]["flip_normals"] is True
    text = (tmp_path / "p2" / "in.pbrt").read_text()
    assert "ReverseOrientation" not in text  # the mirror alone reproduces pbrt's facing


@pytest.mark.parametrize("with_normals", [False, True])
def test_mirrored_ply_orientation_depends_on_its_normals(tmp_path, with_normals):
    from transpiler.meshio import Mesh
    from transpiler.meshio.ply import write_ply

    mesh = Mesh(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float32), np.array([[0, 1, 2]], dtype=np.int32),
                np.tile(np.float32([0, 0, 1]), (3, 1)) if with_normals else None)
    write_ply(mesh, tmp_path / "tri.ply")
    s = pbrt_scene(tmp_path, 'Scale 1 1 -1\nShape "plymesh" "string filename" "tri.ply"')
    # Without N pbrt flips the mirrored winding normal; with N, N decides (pbrt-v3 triangle.cpp).
    assert s.tree["shapes"][0]["params"]["flip_normals"] is (not with_normals)
