"""LuxCoreRender SDL output, judged by LuxCore itself (issue 5): the .cfg names the .scn and renders
on a CPU with a linear image; the sample scenes render in pyluxcore; and the probe, an asymmetric
scene of our own written as Mitsuba 3 XML, rendered by Mitsuba 3 and by LuxCore from our conversion,
lands every colour within 2 pixels and every image tile within 5%.

pyluxcore is run in a subprocess (tests/support/luxcore_render.py): importing it into the test process
before Mitsuba makes the interpreter abort at exit (free(): invalid pointer), and pyluxcore 2.11.2
aborts at exit after a render anyway. So availability is checked with find_spec, the
equivalent of pytest.importorskip without the import."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENES

import transpiler

from luxcore_render import needs_luxcore, render_luxcore


def test_cfg_names_the_scn_and_renders_on_cpu(tmp_path):
    out, _ = transpiler.convert(SCENES / "cornell-box.xml", tmp_path / "o", "luxcore")
    assert out.suffix == ".cfg"
    cfg = out.read_text()
    assert 'scene.file = "cornell-box.scn"' in cfg and (tmp_path / "o" / "cornell-box.scn").is_file()
    for line in ("renderengine.type = PATHCPU", "film.width = 400", "film.height = 400", "batch.haltspp = 64",
                 "film.imagepipelines.0.0.type = TONEMAP_LINEAR", "film.imagepipelines.0.0.scale = 1"):
        assert line in cfg
    assert "GAMMA_CORRECTION" not in cfg
    scn = (tmp_path / "o" / "cornell-box.scn").read_text()
    # not mirrored (a Mitsuba camera), one pixel lower than LuxCore's default (its raster y is one pixel off)
    assert "scene.camera.screenwindow = -1.0 1.0 -1.005 0.995" in scn
    assert "nan" not in scn.lower() and "inf" not in scn.replace("infinite", "").lower()
    plys = sorted((tmp_path / "o").rglob("*.ply"))
    assert plys and all(b"property float s" in p.read_bytes()[:400] or b"property double s" in p.read_bytes()[:400]
                        or b" s\n" not in p.read_bytes()[:400] for p in plys)


def test_pbrt_camera_is_mirrored_with_the_screen_window(tmp_path):
    out, _ = transpiler.convert(SCENES / "cornell-box.pbrt", tmp_path / "o", "luxcore")
    scn = out.with_suffix(".scn").read_text()
    assert "scene.camera.screenwindow = 1.0 -1.0 -1.005 0.995" in scn  # pbrt's LookAt is mirrored (docs/canonical.md section 4)
    back = transpiler.load(out).tree["camera"]["params"]["to_world"]
    orig = transpiler.load(SCENES / "cornell-box.pbrt").tree["camera"]["params"]["to_world"]
    assert np.allclose(back, orig, atol=1e-9)


def test_linear_exr_is_written_with_gamma_1(tmp_path):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    mi.Bitmap(np.full((4, 4, 3), 0.5, np.float32)).write(str(tmp_path / "lin.exr"))
    from conftest import write_png8
    write_png8(tmp_path / "srgb.png", np.full((4, 4, 3), 128, np.uint8))
    (tmp_path / "t.xml").write_text("""<scene version="3.0.0">
  <texture type="bitmap" id="lin"><string name="filename" value="lin.exr"/></texture>
  <texture type="bitmap" id="png"><string name="filename" value="srgb.png"/></texture>
  <bsdf type="diffuse" id="a"><ref name="reflectance" id="lin"/></bsdf>
  <bsdf type="diffuse" id="b"><ref name="reflectance" id="png"/></bsdf>
  <shape type="sphere"><ref id="a"/></shape>
  <shape type="sphere"><point name="center" x="3" y="0" z="0"/><ref id="b"/></shape>
</scene>""")
    out, report = transpiler.convert(tmp_path / "t.xml", tmp_path / "o", "luxcore")
    scn = out.with_suffix(".scn").read_text()
    assert "scene.textures.lin.gamma = 1" in scn.splitlines()
    assert "scene.textures.png.gamma = 2.2" in scn.splitlines()
    assert any(e.converter == "luxcore.values.gamma_out" and e.status == "approximated" for e in report.entries)


@needs_luxcore
@pytest.mark.parametrize("sample", ["cornell-box.pbrt", "cornell-box.xml"])
def test_sample_scene_renders_in_luxcore(sample, tmp_path):
    out, _ = transpiler.convert(SCENES / sample, tmp_path / "o", "luxcore")
    img = render_luxcore(out, tmp_path / "img.npy", 32, 24, 4)
    assert img.shape == (24, 32, 3) and np.isfinite(img).all() and img.mean() > 0.01


# The probe: distinctly coloured spheres at +x, +y and +z, a camera off every axis, a 64x40 film.
PROBE = """<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="4"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="50"/>
    <transform name="to_world"><lookat origin="5.5, 4, 7" target="0.3, 0.6, 0.2" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
    <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="40"/>
      <rfilter type="box"/></film>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="1, 1, 1"/></emitter>
  <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.9, 0.05, 0.05"/></bsdf>
  <bsdf type="diffuse" id="green"><rgb name="reflectance" value="0.05, 0.9, 0.05"/></bsdf>
  <bsdf type="diffuse" id="blue"><rgb name="reflectance" value="0.05, 0.05, 0.9"/></bsdf>
  <bsdf type="diffuse" id="grey"><rgb name="reflectance" value="0.4, 0.4, 0.4"/></bsdf>
  <shape type="sphere"><point name="center" x="2" y="0.5" z="0"/><float name="radius" value="0.6"/><ref id="red"/></shape>
  <shape type="sphere"><point name="center" x="0" y="2" z="0"/><float name="radius" value="0.6"/><ref id="green"/></shape>
  <shape type="sphere"><point name="center" x="0" y="0.5" z="2"/><float name="radius" value="0.6"/><ref id="blue"/></shape>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/><scale value="4"/>
    <translate y="-0.1"/></transform><ref id="grey"/></shape>
</scene>
"""


def _centroids(img: np.ndarray, ratio: dict | None = None) -> dict:
    """(x, y, pixel count) of the pixels where each primary beats the other two by its ratio."""
    ratio = {"red": 2.5, "green": 2.5, "blue": 2.5} if ratio is None else ratio
    rgb = {"red": img[..., 0], "green": img[..., 1], "blue": img[..., 2]}
    masks = {name: np.logical_and.reduce([rgb[name] > k * rgb[o] for o in rgb if o != name])
             for name, k in ratio.items()}
    out = {}
    for name, m in masks.items():
        ys, xs = np.nonzero(m)
        out[name] = (float(xs.mean()), float(ys.mean()), int(m.sum())) if len(xs) else None
    return out


@pytest.mark.slow
@needs_luxcore
def test_probe_luxcore_matches_mitsuba3(tmp_path):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    (tmp_path / "probe.xml").write_text(PROBE)
    ref = np.asarray(mi.render(mi.load_file(str(tmp_path / "probe.xml")), spp=256), dtype=np.float64)[..., :3]
    out, _ = transpiler.convert(tmp_path / "probe.xml", tmp_path / "lux", "luxcore")
    img = render_luxcore(out, tmp_path / "probe.npy", 64, 40, 256).astype(np.float64)
    assert img.shape == ref.shape == (40, 64, 3)
    cm, cl = _centroids(ref), _centroids(img)
    print("\nprobe centroids (x, y, pixels) Mitsuba 3 / LuxCore:")
    for name in ("red", "green", "blue"):
        assert cm[name] and cl[name], f"{name} not found: {cm[name]} {cl[name]}"
        dx, dy = cl[name][0] - cm[name][0], cl[name][1] - cm[name][1]
        print(f"  {name:5s} {cm[name]} / {cl[name]}  offset ({dx:+.2f}, {dy:+.2f}) px")
        assert abs(dx) <= 2 and abs(dy) <= 2
    assert cm["red"][0] > cm["blue"][0]  # +x on the right of +z from this camera: no mirror
    tiles = []
    for ty in range(4):
        for tx in range(4):
            sl = (slice(ty * 10, ty * 10 + 10), slice(tx * 16, tx * 16 + 16))
            a, b = ref[sl].mean(), img[sl].mean()
            tiles.append((b - a) / a)
    print("  tile differences (LuxCore - Mitsuba) / Mitsuba: " + " ".join(f"{t:+.1%}" for t in tiles))
    assert max(abs(t) for t in tiles) < 0.05


# Light units: a point light, a spot and a sun-like directional light over a grey floor, no environment.
LIGHTS = """<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="2"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="60"/>
    <transform name="to_world"><lookat origin="0.5, 6, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
    <film type="hdrfilm"><integer name="width" value="48"/><integer name="height" value="32"/><rfilter type="box"/></film>
  </sensor>
  <emitter type="point"><point name="position" x="-1.5" y="1.5" z="0"/><rgb name="intensity" value="4, 3, 2"/></emitter>
  <emitter type="spot"><transform name="to_world"><lookat origin="1.5, 2, 0" target="1.5, 0, 0" up="0, 0, 1"/></transform>
    <rgb name="intensity" value="6, 6, 6"/><float name="cutoff_angle" value="30"/><float name="beam_width" value="25"/></emitter>
  <emitter type="directional"><vector name="direction" x="0.3" y="-1" z="-0.2"/><rgb name="irradiance" value="0.2, 0.3, 0.4"/></emitter>
  <bsdf type="diffuse" id="grey"><rgb name="reflectance" value="0.5, 0.5, 0.5"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/><scale value="4"/></transform><ref id="grey"/></shape>
</scene>
"""


def test_light_units_are_written(tmp_path):
    (tmp_path / "lights.xml").write_text(LIGHTS)
    out, _ = transpiler.convert(tmp_path / "lights.xml", tmp_path / "lux", "luxcore")
    scn = out.with_suffix(".scn").read_text().splitlines()
    point = [ln for ln in scn if ln.startswith("scene.lights.") and ".color = " in ln]
    assert any(ln.endswith(" = " + " ".join(str(4 * np.pi * c) for c in (4.0, 3.0, 2.0))) for ln in point), point
    assert any(".type = sharpdistant" in ln for ln in scn) and any(".type = spot" in ln for ln in scn)


@pytest.mark.slow
@needs_luxcore
def test_light_units_render_as_in_mitsuba3(tmp_path):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    (tmp_path / "lights.xml").write_text(LIGHTS)
    ref = np.asarray(mi.render(mi.load_file(str(tmp_path / "lights.xml")), spp=256), dtype=np.float64)[..., :3]
    out, _ = transpiler.convert(tmp_path / "lights.xml", tmp_path / "lux", "luxcore")
    img = render_luxcore(out, tmp_path / "lights.npy", 48, 32, 256).astype(np.float64)
    ratio = img.mean(axis=(0, 1)) / ref.mean(axis=(0, 1))
    print(f"\nlights: mean RGB LuxCore / Mitsuba 3 = {np.round(ratio, 4).tolist()}")
    assert np.all(np.abs(ratio - 1) < 0.05)


@pytest.mark.slow
@needs_luxcore
@pytest.mark.parametrize("sample", ["cornell-box.xml", "cornell-box.pbrt"])
def test_sample_cornell_box_renders_alike_in_luxcore_and_mitsuba3(sample, tmp_path):
    """The sample Cornell box, written by us for LuxCore and for Mitsuba 3 at the same 48x48 film,
    rendered by each renderer: the red and green walls land on the same pixels (centroid within 2 px)
    and the mean of each of 16 tiles, without the image's outermost ring of pixels, agrees within 5%.

    The ring is left out because the two renderers filter it differently, and no parameter converts that
    (rules/luxcore.yaml, filter): LuxCore importance-samples the pixel filter around each pixel centre, so
    a border pixel averages rays up to the filter width (here a gaussian of width 2) beyond the frame,
    while Mitsuba 3 samples inside the film only. Measured at 1024 spp: the ring is 16.7% (xml) and 16.3%
    (pbrt) darker in LuxCore, which made the corner tiles -2% to -5.9% with the ring in them; the inner
    tiles agree within 3.2% and 2.4%; the same scenes with a box filter of width 0.5 agree on the ring
    within 0.8%. Pixel offsets, the depth convention and the light's sidedness were ruled out: the inner
    tiles agree and the box-filter ring does too."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    size = 48
    scene = transpiler.load(SCENES / sample)
    scene.tree["film"]["params"].update(width=size, height=size)
    scene.tree["film"]["params"].pop("crop_window", None)
    mts = transpiler.save(scene, tmp_path / "mts", "mitsuba-3")
    scene = transpiler.load(SCENES / sample)
    scene.tree["film"]["params"].update(width=size, height=size)
    scene.tree["film"]["params"].pop("crop_window", None)
    lux = transpiler.save(scene, tmp_path / "lux", "luxcore")
    ref = np.asarray(mi.render(mi.load_file(str(mts)), spp=256), dtype=np.float64)[..., :3]
    img = render_luxcore(lux, tmp_path / "cb.npy", size, size, 256).astype(np.float64)
    assert img.shape == ref.shape == (size, size, 3)
    # the walls under the box's warm light: red clearly red, green merely greenest
    cm, cl = _centroids(ref, {"red": 2.0, "green": 1.2}), _centroids(img, {"red": 2.0, "green": 1.2})
    print(f"\n{sample}: centroids (x, y, pixels) Mitsuba 3 / LuxCore:")
    for name in ("red", "green"):
        assert cm[name] and cl[name], f"{name} not found: {cm[name]} {cl[name]}"
        dx, dy = cl[name][0] - cm[name][0], cl[name][1] - cm[name][1]
        print(f"  {name:5s} {cm[name]} / {cl[name]}  offset ({dx:+.2f}, {dy:+.2f}) px")
        assert abs(dx) <= 2 and abs(dy) <= 2
    inner = np.zeros((size, size), dtype=bool)
    inner[1:-1, 1:-1] = True
    t = size // 4
    tiles = []
    for y in range(0, size, t):
        for x in range(0, size, t):
            m = inner[y:y + t, x:x + t]
            a, b = ref[y:y + t, x:x + t][m].mean(), img[y:y + t, x:x + t][m].mean()
            tiles.append((b - a) / a)
    ring = img[~inner].mean() / ref[~inner].mean() - 1
    print("  tile differences without the ring (LuxCore - Mitsuba) / Mitsuba: " + " ".join(f"{d:+.1%}" for d in tiles))
    print(f"  the outermost ring of pixels: {ring:+.1%} (the filters' border handling differs)")
    assert max(abs(d) for d in tiles) < 0.05
    assert -0.30 < ring < -0.05  # the documented renderer difference; a change here invalidates the docstring


@pytest.mark.parametrize("fmt, side_files", [("luxcore", ["box.scn"]),
                                             ("luxrender", ["box-Materials.lxm", "box-Geometry.lxo"])])
def test_a_renamed_output_names_its_own_side_files(fmt, side_files, tmp_path):
    """save(name=...) renames every file of a split scene, and the main file points at the renamed ones
    (a cfg naming cornell-box.scn next to box.scn would not load)."""
    scene = transpiler.load(SCENES / "cornell-box.xml")
    main = transpiler.save(scene, tmp_path / "o", fmt, name="box")
    text = main.read_text()
    assert main.name == "box" + main.suffix
    for f in side_files:
        assert (tmp_path / "o" / f).is_file() and f'"{f}"' in text
    assert "cornell-box" not in text.replace("cornell-box.xml", "")


def test_a_conductor_to_luxcore_reports_its_approximate_fresnel(tmp_path):
    """LuxCore evaluates a conductor's Fresnel with Lux's approximation (fresneltexture.cpp GeneralEvaluate):
    copper's green renders 0.714 at 60 degrees where the exact Fresnel is 0.626. Every metal2 conversion says so."""
    import transpiler

    src = tmp_path / "m.pbrt"
    src.write_text('LookAt 0 -5 2  0 0 0  0 0 1\nCamera "perspective"\nWorldBegin\n'
                   'Material "metal" "rgb eta" [ 0.200438 0.924033 1.102212 ] "rgb k" [ 3.912949 2.452848 2.142188 ]\n'
                   'Shape "trianglemesh" "point P" [ -1 -1 0  1 -1 0  1 1 0 ] "integer indices" [ 0 1 2 ]\nWorldEnd\n')
    scene = transpiler.load(src)
    transpiler.save(scene, tmp_path / "lux", "luxcore")
    hits = [e for e in scene.report.entries if e.status == "approximated" and "GeneralEvaluate" in (e.reason or "")]
    assert hits and hits[0].element.startswith("material")
