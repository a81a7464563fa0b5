"""Mitsuba 3 output, judged by Mitsuba 3 itself (issue 4): every plugin 3 removed gets its
replacement with a report entry, changed defaults are written out, and `mi.load_file` loads the
output of every sample scene and every corpus scene (of the formats we read) whose files are
present, with Mitsuba 3's default strictness (an unused property is an error)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from lxml import etree

from conftest import CORPUS, SCENES, corpus_rows

import transpiler

mi = pytest.importorskip("mitsuba")
mi.set_variant("scalar_rgb")

# Mitsuba 0.6 plugins and options that Mitsuba 3 removed (no longer under mitsuba3 src/), one of each.
REMOVED = """<?xml version="1.0"?>
<scene version="0.6.0">
	<integrator type="bdpt"><integer name="maxDepth" value="8"/><boolean name="strictNormals" value="true"/></integrator>
	<sensor type="perspective">
		<float name="fov" value="40"/><string name="fovAxis" value="smaller"/>
		<transform name="toWorld"><lookAt origin="0, 1, 6" target="0, 1, 0" up="0, 1, 0"/></transform>
		<sampler type="halton"><integer name="sampleCount" value="8"/></sampler>
		<film type="ldrfilm"><integer name="width" value="32"/><integer name="height" value="24"/>
			<boolean name="banner" value="false"/><rfilter type="tent"/></film>
	</sensor>
	<texture type="bitmap" id="tex"><string name="filename" value="tex.png"/>
		<float name="uscale" value="2"/><float name="uoffset" value="0.25"/></texture>
	<bsdf type="roughdiffuse" id="rd"><rgb name="reflectance" value="0.5 0.4 0.3"/><float name="alpha" value="0.3"/></bsdf>
	<bsdf type="phong" id="ph"><float name="exponent" value="40"/></bsdf>
	<bsdf type="ward" id="wa"><float name="alphaU" value="0.2"/><float name="alphaV" value="0.2"/></bsdf>
	<bsdf type="coating" id="co"><bsdf type="diffuse"><ref name="reflectance" id="tex"/></bsdf></bsdf>
	<bsdf type="mixturebsdf" id="mix"><string name="weights" value="0.2, 0.3, 0.5"/>
		<bsdf type="diffuse"/><bsdf type="conductor"><string name="material" value="Au"/></bsdf><bsdf type="plastic"/></bsdf>
	<bsdf type="difftrans" id="dt"><rgb name="transmittance" value="0.6"/></bsdf>
	<bsdf type="diffuse" id="bright"><rgb name="reflectance" value="1.5 0.5 0.2"/></bsdf>
	<bsdf type="conductor" id="cu"/>
	<medium type="homogeneous" id="fog">
		<rgb name="sigmaA" value="0.5 1 2"/><rgb name="sigmaS" value="2 2 2"/>
		<phase type="hg"><float name="g" value="0.3"/></phase>
	</medium>
	<emitter type="sky"><float name="turbidity" value="4"/></emitter>
	<emitter type="sun"><float name="turbidity" value="4"/><float name="scale" value="2"/></emitter>
	<shape type="sphere"><point name="center" x="-2" y="1" z="0"/><ref id="rd"/></shape>
	<shape type="sphere"><point name="center" x="-1" y="1" z="0"/><float name="radius" value="0.4"/><ref id="ph"/></shape>
	<shape type="sphere"><point name="center" x="0" y="1" z="0"/><float name="radius" value="0.4"/><ref id="wa"/></shape>
	<shape type="sphere"><point name="center" x="1" y="1" z="0"/><float name="radius" value="0.4"/><ref id="co"/></shape>
	<shape type="sphere"><point name="center" x="-1" y="2" z="0"/><float name="radius" value="0.4"/><ref id="mix"/></shape>
	<shape type="sphere"><point name="center" x="0" y="2" z="0"/><float name="radius" value="0.4"/><ref id="dt"/></shape>
	<shape type="sphere"><point name="center" x="1" y="2" z="0"/><float name="radius" value="0.4"/><ref id="bright"/></shape>
	<shape type="sphere"><point name="center" x="2" y="2" z="0"/><float name="radius" value="0.4"/><ref id="cu"/></shape>
	<shape type="cube"><transform name="toWorld"><scale value="0.3"/><translate y="3"/></transform>
		<bsdf type="dielectric"/><ref name="interior" id="fog"/></shape>
	<shape type="rectangle"><transform name="toWorld"><rotate x="1" angle="90"/><scale value="5"/></transform>
		<emitter type="area"><spectrum name="radiance" value="3"/></emitter></shape>
	<shape type="sphere"><point name="center" x="0" y="4" z="0"/><float name="radius" value="0.2"/>
		<emitter type="area"><blackbody name="radiance" temperature="3000K"/></emitter></shape>
</scene>
"""


@pytest.fixture(scope="module")
def removed(tmp_path_factory):
    """The scene above converted to Mitsuba 3: (parsed output, report entries, output path)."""
    from conftest import write_png8

    d = tmp_path_factory.mktemp("removed")
    write_png8(d / "tex.png", np.full((4, 8, 3), 128, np.uint8))
    (d / "removed.xml").write_text(REMOVED)
    out, report = transpiler.convert(d / "removed.xml", d / "out", "mitsuba-3")
    return etree.parse(str(out)).getroot(), report.entries, out


def _by_id(root, oid):
    (el,) = root.xpath(f"//*[@id='{oid}'][not(self::ref)]")
    return el


def _value(el, tag, name):
    (p,) = el.xpath(f"{tag}[@name='{name}']")
    return p.get("value")


def _entry(entries, converter):
    hits = [e for e in entries if e.converter == converter]
    assert hits, f"no report entry by {converter}"
    return hits


def test_removed_plugins_load_in_mitsuba3(removed):
    root, entries, out = removed
    assert root.get("version") == "3.0.0"
    mi.load_file(str(out))  # default strictness: any unused property would be an error


def test_removed_integrator_and_sampler_are_replaced_and_reported(removed):
    root, entries, _ = removed
    (integ,) = root.xpath("/scene/integrator")
    assert integ.get("type") == "volpath"  # the scene has a medium: only volpath renders it
    assert _value(integ, "integer", "max_depth") == "8"
    assert not integ.xpath("*[@name='strict_normals' or @name='strictNormals']")
    (sampler,) = root.xpath("//sensor/sampler")
    assert sampler.get("type") == "independent" and _value(sampler, "integer", "sample_count") == "8"
    assert _entry(entries, "fallbacks.settings.integrator_to_mitsuba3")[0].status == "approximated"
    assert "8 samples per pixel kept" in _entry(entries, "fallbacks.settings.sampler_to_mitsuba3")[0].reason
    (film,) = root.xpath("//film")
    assert film.get("type") == "hdrfilm" and _value(film, "string", "file_format") == "openexr"
    assert _entry(entries, "mitsuba_3.format_to_mitsuba3")[0].status == "approximated"


def test_removed_bsdfs_become_their_nearest_replacements(removed):
    root, entries, _ = removed
    rd = _by_id(root, "rd")
    assert rd.get("type") == "diffuse" and not rd.xpath("*[@name='alpha']")
    ph = _by_id(root, "ph")
    assert ph.get("type") == "roughplastic"
    assert float(_value(ph, "float", "alpha")) == pytest.approx(math.sqrt(2 / 42), abs=1e-12)
    assert _by_id(root, "wa").get("type") == "roughplastic"
    co = _by_id(root, "co")
    assert co.get("type") == "plastic" and co.xpath("ref[@name='diffuse_reflectance']/@id") == ["tex"]
    dt = _by_id(root, "dt")
    assert dt.get("type") == "principledthin" and _value(dt, "float", "diff_trans") == "2"
    for conv in ("fallbacks.materials.phong_to_plastic", "fallbacks.materials.ward_to_plastic", "fallbacks.materials.coating_to_base",
                 "fallbacks.materials.mixture_to_blend"):
        assert _entry(entries, conv)[0].status == "approximated"


def test_mixture_becomes_nested_blends_with_weights_that_multiply_out(removed):
    root, _, _ = removed
    outer = _by_id(root, "mix")
    assert outer.get("type") == "blendbsdf"
    w_outer = float(_value(outer, "float", "weight"))
    inner = _by_id(root, outer.xpath("ref/@id")[0])
    w_inner = float(_value(inner, "float", "weight"))
    # diffuse 0.2, gold 0.3, plastic 0.5
    assert (1 - w_outer) * (1 - w_inner) == pytest.approx(0.2)
    assert (1 - w_outer) * w_inner == pytest.approx(0.3)
    assert w_outer == pytest.approx(0.5)


def test_changed_defaults_and_limits_are_written_explicitly(removed):
    root, entries, _ = removed
    cu = _by_id(root, "cu")  # 0.6's default conductor is copper, 3's a perfect mirror
    assert cu.get("type") == "conductor" and _value(cu, "string", "material") == "Cu"
    bright = _by_id(root, "bright")  # Mitsuba 3 refuses an RGB reflectance above 1
    assert _value(bright, "rgb", "reflectance") == "1.0, 0.5, 0.2"
    assert any(e.converter == "mitsuba_3.to_mitsuba3_reflectance" and e.status == "approximated" for e in entries)
    # 0.6 uscale/uoffset compute uv * s + o: to_uv = Translate(o) Scale(s) (not Mitsuba 3's own upgrade)
    (m,) = _by_id(root, "tex").xpath("transform[@name='to_uv']/matrix/@value")
    assert [float(x) for x in m.split()][:4] == [2.0, 0.0, 0.0, 0.25]
    # a single-valued 0.6 emitter spectrum is white (D65 x v); in 3 it would be equal-energy, so rgb
    (rad,) = root.xpath("//shape[@type='rectangle']/emitter/*[@name='radiance']")
    assert rad.tag == "rgb" and rad.get("value") == "3.0, 3.0, 3.0"
    (bb,) = root.xpath("//shape[@type='sphere']/emitter/spectrum[@type='blackbody']")
    assert bb.xpath("float[@name='temperature']/@value") == ["3000"]


def test_homogeneous_medium_is_written_as_sigma_t_albedo_within_rgb_limits(removed):
    root, _, _ = removed
    fog = _by_id(root, "fog")
    t = [float(x) for x in _value(fog, "rgb", "sigma_t").split(",")]
    albedo = [float(x) for x in _value(fog, "rgb", "albedo").split(",")]
    scale = float(_value(fog, "float", "scale"))
    assert max(t) <= 1.0
    # sigma_t = sigma_a + sigma_s = (2.5, 3, 4); albedo = sigma_s / sigma_t
    assert np.allclose(np.array(t) * scale, [2.5, 3.0, 4.0])
    assert np.allclose(albedo, [0.8, 2 / 3, 0.5])
    assert fog.xpath("phase/@type") == ["hg"] and fog.xpath("phase/float[@name='g']/@value") == ["0.3"]


def test_sky_and_sun_become_one_sunsky_in_mitsuba3s_frame(removed):
    root, entries, _ = removed
    (env,) = root.xpath("/scene/emitter[@type='sunsky']")  # Mitsuba 3 takes one environment emitter
    assert not root.xpath("//emitter[@type='sky' or @type='sun']")
    assert float(_value(env, "float", "sun_scale")) == 2.0 and float(_value(env, "float", "sky_scale")) == 1.0
    assert _value(env, "rgb", "albedo") == "0.15, 0.15, 0.15"  # 0.6's default; 3's would be 0.3
    (m,) = env.xpath("transform[@name='to_world']/matrix/@value")
    # 3's local frame is Z-up with X north; 0.6's Y-up: 0.6 x = -3 y, y = 3 z, z = 3 x
    assert np.array_equal(np.array(m.split(), float).reshape(4, 4)[:3, :3], [[0, -1, 0], [0, 0, 1], [1, 0, 0]])
    assert "merged" in _entry(entries, "fallbacks.lights.sun_to_sunsky")[0].reason


def test_sunsky_frame_round_trips_through_mitsuba3(tmp_path):
    src = tmp_path / "sky3.xml"
    src.write_text('<scene version="3.0.0"><emitter type="sunsky"><transform name="to_world">'
                   '<rotate x="1" angle="-90"/></transform><float name="turbidity" value="5"/></emitter></scene>')
    out, _ = transpiler.convert(src, tmp_path / "out", "mitsuba-3")
    (m,) = etree.parse(str(out)).xpath("//emitter/transform/matrix/@value")
    rot = np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]], float)  # rotate x by -90 degrees
    assert np.allclose(np.array(m.split(), float).reshape(4, 4)[:3, :3], rot, atol=1e-12)
    mi.load_file(str(out))


def test_mitsuba3_blackbody_reads_back_as_a_blackbody(removed, tmp_path):
    _, _, out = removed
    scene = transpiler.load(out)
    radiances = [s["emitter"]["params"]["radiance"] for s in scene.tree["shapes"] if s.get("emitter")]
    assert {"blackbody": 3000.0, "scale": 1.0} in radiances


def _inputs():
    """The sample scenes and every corpus scene of a format we read whose files are present."""
    out = [pytest.param(SCENES / name, id=f"sample:{name}") for name in ("cornell-box.pbrt", "cornell-box.xml")]
    for row in corpus_rows({"mitsuba-0.5/0.6", "mitsuba-3", "pbrt-v3", "pbrt-v4"}):
        out.append(pytest.param(CORPUS / row["path"], id=f"{row['format']}:{row['path']}"))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("src", _inputs())
def test_mitsuba3_loads_our_output(src, tmp_path):
    out, report = transpiler.convert(src, tmp_path / "out", "mitsuba-3", missing_assets="error")
    scene = mi.load_file(str(out))
    if transpiler.load(src).tree.get("camera") is not None:
        assert scene.sensors(), "the source's camera is in the converted scene"
    lost = [e for e in report.entries if e.status == "dropped" and e.param is None and e.element.startswith("shape")]
    assert not lost, f"shapes lost: {lost[:3]}"


def test_corpus_coverage_is_what_the_acceptance_lists():
    """The scenes the load test covers (printed; at least the 15 Mitsuba and pbrt-v3 ones known here)."""
    ids = [p.id for p in _inputs()]
    print("\n".join(ids))
    if CORPUS.exists():
        assert sum(not i.startswith("sample:") for i in ids) >= 15


def _render_constant(xml_path) -> np.ndarray:
    img = np.asarray(mi.render(mi.load_file(str(xml_path)), spp=4))
    return img.reshape(-1, img.shape[-1]).mean(axis=0)


_CONSTANT = ('<scene version="{v}"><integrator type="path"/><emitter type="constant"><spectrum name="radiance" value="5"/></emitter>'
             '<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="4"/>'
             '<integer name="height" value="4"/></film></sensor></scene>')


@pytest.mark.parametrize("version", ["0.6.0", "3.0.0"])
def test_a_one_number_emitter_spectrum_keeps_its_colour(version, tmp_path):
    """0.6: `<spectrum value="5">` on an emitter is D65 x 5, white (5, 5, 5) in RGB builds; 3: it is
    equal-energy, (6.02, 4.74, 4.54) in RGB (Mitsuba 3 src/core/properties.cpp). Mitsuba 3 renders our output of
    each with the colour its source version gives it."""
    src = tmp_path / "c.xml"
    src.write_text(_CONSTANT.format(v=version))
    out, _ = transpiler.convert(src, tmp_path / "out", "mitsuba-3")
    got = _render_constant(out)
    if version == "0.6.0":
        assert np.allclose(got, [5.0, 5.0, 5.0], rtol=1e-4)
    else:
        assert np.allclose(got, _render_constant(src), rtol=2e-3)
        assert np.allclose(got, 5 * np.array([1.2048, 0.9483, 0.9089]), rtol=5e-3)


HAIR = """Camera "perspective" "float fov" [ 30 ]
Film "rgb" "integer xresolution" [ 8 ] "integer yresolution" [ 8 ]
WorldBegin
MakeNamedMaterial "a" "string type" "hair" "rgb sigma_a" [ 0.2 0.3 0.4 ] "float eumelanin" [ 5 ]
MakeNamedMaterial "b" "string type" "hair" "float eumelanin" [ 4 ]
MakeNamedMaterial "c" "string type" "hair" "rgb reflectance" [ 0.5 0.4 0.3 ] "float beta_n" [ 0.5 ]
MakeNamedMaterial "d" "string type" "hair" "float beta_m" [ 0.2 ]
NamedMaterial "a"
Shape "sphere"
NamedMaterial "b"
Shape "sphere"
NamedMaterial "c"
Shape "sphere"
NamedMaterial "d"
Shape "sphere"
"""


def test_pbrt_v4_hair_becomes_mitsuba3_hair_with_one_absorption(tmp_path):
    """pbrt-v4 takes sigma_a before reflectance before melanin (materials.cpp); Mitsuba 3 refuses
    two at once, and defaults pheomelanin to 0.2 where pbrt has 0."""
    (tmp_path / "hair.pbrt").write_text(HAIR)
    out, report = transpiler.convert(tmp_path / "hair.pbrt", tmp_path / "out", "mitsuba-3", from_format="pbrt-v4")
    root = etree.parse(str(out)).getroot()
    hair = {h.get("id"): h for h in root.xpath("//bsdf[@type='hair']")}
    inner = {k: v for k, v in hair.items()}
    assert len(inner) == 4, list(inner)

    def props(h):
        return {c.get("name"): c.get("value") for c in h}
    a, b, c, d = (props(inner[k]) for k in sorted(inner))
    assert "sigma_a" in a and "eumelanin" not in a
    assert b["eumelanin"] == "4" and b["pheomelanin"] == "0" and "sigma_a" not in b
    sig = [float(x) for x in c["sigma_a"].split(",")]
    denom = 5.969 - 0.215 * 0.5 + 2.532 * 0.25 - 10.73 * 0.125 + 5.574 * 0.0625 + 0.245 * 0.03125
    assert sig == pytest.approx([(math.log(x) / denom) ** 2 for x in (0.5, 0.4, 0.3)])
    assert d["eumelanin"] == "1.3" and d["pheomelanin"] == "0" and d["longitudinal_roughness"] == "0.2"
    assert all(p["int_ior"] == "1.55" and p["ext_ior"] == "1" for p in (a, b, c, d))
    mi.load_file(str(out))


def test_a_scale_texture_becomes_its_texture_with_the_factor_reported(tmp_path):
    """Mitsuba 3 has no scale texture: a bump map scaled by 0.05 keeps its bitmap, and the lost
    factor is in the report (Mitsuba 3's bitmap has no value multiplier either)."""
    from conftest import write_png8

    write_png8(tmp_path / "bump.png", np.full((4, 4, 3), 100, np.uint8))
    (tmp_path / "s.pbrt").write_text(
        'Camera "perspective"\nFilm "image" "integer xresolution" [ 8 ] "integer yresolution" [ 8 ]\nWorldBegin\n'
        'Texture "img" "float" "imagemap" "string filename" "bump.png"\n'
        'Texture "bump" "float" "scale" "texture tex1" "img" "float tex2" [ 0.05 ]\n'
        'Material "matte" "texture bumpmap" "bump"\nShape "sphere"\nWorldEnd\n')
    out, report = transpiler.convert(tmp_path / "s.pbrt", tmp_path / "out", "mitsuba-3")
    (fb,) = [e for e in report.entries if e.converter == "fallbacks.textures.scale_texture_to_inner"]
    assert fb.status == "approximated" and "scale x 0.05" in fb.reason
    assert any(e.param == "scale" and e.status == "approximated" and "bump" in e.element for e in report.entries)
    root = etree.parse(str(out)).getroot()
    (bump,) = root.xpath("//bsdf[@type='bumpmap']")
    assert root.xpath(f"//texture[@id='{bump.xpath('ref/@id')[0]}']/@type") == ["bitmap"]
    mi.load_file(str(out))


def test_a_polygon_ply_is_triangulated_for_mitsuba3(tmp_path):
    """Mitsuba 3's PLY loader takes triangles only; pbrt, Lux and LuxCore read quads. A quad file
    is rewritten as two triangles over the same vertices; a triangle file is passed through."""
    from transpiler.meshio.ply import read_ply

    (tmp_path / "quad.ply").write_text(
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")
    (tmp_path / "q.xml").write_text(
        '<scene version="3.0.0"><shape type="ply"><string name="filename" value="quad.ply"/></shape></scene>')
    out, _ = transpiler.convert(tmp_path / "q.xml", tmp_path / "out", "mitsuba-3")
    (name,) = etree.parse(str(out)).xpath("//shape[@type='ply']/string[@name='filename']/@value")
    mesh = read_ply(out.parent / name)
    assert mesh.indices.tolist() == [[0, 1, 2], [0, 2, 3]]
    assert mesh.positions.tolist() == [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
    mi.load_file(str(out))
    again, _ = transpiler.convert(out, tmp_path / "again", "mitsuba-3")  # now triangles: kept as they are
    (name2,) = etree.parse(str(again)).xpath("//shape[@type='ply']/string[@name='filename']/@value")
    assert (again.parent / name2).read_bytes() == (out.parent / name).read_bytes()


def test_skies_with_different_suns_still_make_one_sunsky(tmp_path):
    """Mitsuba 3 takes one environment emitter: a sky and a sun whose sun positions differ (as
    LuxCore's sky2 and sun may) merge anyway, on the sun's position, and the report says so."""
    (tmp_path / "s.xml").write_text(
        '<scene version="0.6.0"><emitter type="sky"><vector name="sunDirection" x="0" y="1" z="0"/></emitter>'
        '<emitter type="sun"><vector name="sunDirection" x="0.6" y="0.8" z="0"/><float name="scale" value="3"/>'
        '</emitter></scene>')
    out, report = transpiler.convert(tmp_path / "s.xml", tmp_path / "out", "mitsuba-3")
    (env,) = etree.parse(str(out)).xpath("/scene/emitter[@type='sunsky']")
    (d,) = env.xpath("vector[@name='sun_direction']")
    assert [float(d.get(c)) for c in "xyz"] == [0.6, 0.8, 0.0]
    assert float(_value(env, "float", "sun_scale")) == 3.0 and float(_value(env, "float", "sky_scale")) == 1.0
    assert any("positions differ" in (e.reason or "") for e in report.entries)
    mi.load_file(str(out))


def test_a_bumpmap_whose_texture_cannot_be_written_is_left_out(tmp_path):
    """Mitsuba 3 refuses a bumpmap without its texture: when the map has no Mitsuba 3 counterpart
    (a procedural texture), the wrapper is dropped, reported, and its material stands alone."""
    (tmp_path / "b.pbrt").write_text(
        'Camera "perspective"\nFilm "rgb" "integer xresolution" [ 8 ] "integer yresolution" [ 8 ]\nWorldBegin\n'
        'Texture "w" "float" "wrinkled"\n'
        'Material "diffuse" "texture displacement" "w" "rgb reflectance" [ 0.2 0.4 0.6 ]\nShape "sphere"\n')
    out, report = transpiler.convert(tmp_path / "b.pbrt", tmp_path / "out", "mitsuba-3", from_format="pbrt-v4")
    root = etree.parse(str(out)).getroot()
    assert not root.xpath("//bsdf[@type='bumpmap']")
    assert root.xpath("//bsdf[@type='diffuse']/rgb[@name='reflectance']/@value") == ["0.2, 0.4, 0.6"]
    assert any(e.status == "dropped" and "wrapper is left out" in (e.reason or "") for e in report.entries)
    mi.load_file(str(out))
