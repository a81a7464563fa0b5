"""Referenced files: copied next to the output, converted when the target cannot read them,
refused outside the scene's folder unless allowed."""
from __future__ import annotations

import numpy as np
import pytest

import transpiler

images = pytest.importorskip("transpiler.images")


def textured_scene(tmp_path, image_name: str, texture_dir: str = "textures") -> "Path":
    (tmp_path / "scene").mkdir(exist_ok=True)
    return _write(tmp_path / "scene" / "s.xml", f'''<scene version="0.6.0">
  <bsdf type="diffuse" id="d"><texture type="bitmap" name="reflectance">
    <string name="filename" value="{texture_dir}/{image_name}"/></texture></bsdf>
  <shape type="sphere"><ref id="d"/></shape>
</scene>''')


def _write(path, text):
    path.write_text(text)
    return path


def picture(h=4, w=6):
    rng = np.random.default_rng(3)
    return (rng.integers(0, 256, (h, w, 3)) / 255.0).astype(np.float32)


def test_jpeg_texture_becomes_png_for_pbrt_with_the_same_pixels(tmp_path):
    src = textured_scene(tmp_path, "wood.jpg")
    (tmp_path / "scene" / "textures").mkdir()
    images.write_image(images.Image(picture(), "srgb", 8, "jpeg"), tmp_path / "scene" / "textures" / "wood.jpg")
    decoded = images.read_image(tmp_path / "scene" / "textures" / "wood.jpg").pixels
    scene = transpiler.load(src)
    out = transpiler.save(scene, tmp_path / "out", "pbrt-v3")
    text = out.read_text()
    assert '"string filename" "textures/wood.png"' in text
    png = images.read_image(tmp_path / "out" / "textures" / "wood.png")
    assert np.array_equal(png.pixels, decoded)
    entry = [e for e in scene.report.entries if e.converter == "image.jpeg_to_png"][0]
    assert entry.status == "converted" and "kept exactly" in entry.reason


def test_png_texture_is_copied_unchanged_for_mitsuba(tmp_path):
    src = textured_scene(tmp_path, "a.png")
    (tmp_path / "scene" / "textures").mkdir()
    images.write_image(images.Image(picture(), "srgb", 8, "png"), tmp_path / "scene" / "textures" / "a.png")
    out = transpiler.save(transpiler.load(src), tmp_path / "out", "mitsuba-0.6")
    assert (tmp_path / "out" / "textures" / "a.png").read_bytes() == (tmp_path / "scene" / "textures" / "a.png").read_bytes()
    assert 'value="textures/a.png"' in out.read_text()


def test_hdr_environment_becomes_exr_for_pbrt(tmp_path):
    (tmp_path / "scene").mkdir()
    sky = np.linspace(0.1, 20, 8 * 16 * 3, dtype=np.float32).reshape(8, 16, 3)
    images.write_image(images.Image(sky, "linear", 32, "hdr"), tmp_path / "scene" / "sky.hdr")
    src = _write(tmp_path / "scene" / "e.xml", '<scene version="0.6.0"><emitter type="envmap">'
                 '<string name="filename" value="sky.hdr"/></emitter></scene>')
    out = transpiler.save(transpiler.load(src), tmp_path / "out", "pbrt-v3")
    assert '"string mapname" "sky.exr"' in out.read_text()
    exr = images.read_image(tmp_path / "out" / "sky.exr")
    assert np.array_equal(exr.pixels, images.read_image(tmp_path / "scene" / "sky.hdr").pixels)


def test_files_outside_the_scene_folder_are_refused_unless_allowed(tmp_path):
    src = textured_scene(tmp_path, "out.png", texture_dir="..")
    images.write_image(images.Image(picture(), "srgb", 8, "png"), tmp_path / "out.png")
    with pytest.raises(transpiler.TranspileError, match="outside the scene's folder"):
        transpiler.load(src)
    scene = transpiler.load(src, allow_outside_assets=True)
    transpiler.save(scene, tmp_path / "o", "pbrt-v3")
    assert (tmp_path / "o" / "assets" / "out.png").is_file()


def test_assets_are_found_relative_to_the_including_file(tmp_path):
    (tmp_path / "parts" / "tex").mkdir(parents=True)
    images.write_image(images.Image(picture(), "srgb", 8, "png"), tmp_path / "parts" / "tex" / "t.png")
    _write(tmp_path / "parts" / "mat.xml", '<scene version="0.6.0"><bsdf type="diffuse" id="d">'
           '<texture type="bitmap" name="reflectance"><string name="filename" value="tex/t.png"/></texture>'
           '</bsdf></scene>')
    src = _write(tmp_path / "main.xml", '<scene version="0.6.0"><include filename="parts/mat.xml"/>'
                 '<shape type="sphere"><ref id="d"/></shape></scene>')
    transpiler.save(transpiler.load(src), tmp_path / "o", "pbrt-v3")
    assert (tmp_path / "o" / "parts" / "tex" / "t.png").is_file()


def test_asset_paths_resolve_through_symlinked_folders_and_files(tmp_path):
    """assets._resolved resolves each folder once and a symlinked file whole: the same as Path.resolve."""
    from transpiler.assets import _resolved

    real = tmp_path / "real"
    (real / "sub").mkdir(parents=True)
    (real / "sub" / "m.ply").write_text("x")
    (real / "other.ply").write_text("y")
    (tmp_path / "linkdir").symlink_to(real / "sub")
    (real / "sub" / "alias.ply").symlink_to(real / "other.ply")
    folders: dict = {}
    for p in [tmp_path / "linkdir" / "m.ply", tmp_path / "linkdir" / "alias.ply", real / "sub" / ".." / "other.ply",
              tmp_path / "linkdir" / "missing.ply", tmp_path / "linkdir" / "m.ply"]:
        assert _resolved(p, folders) == p.resolve()
    assert _resolved(tmp_path / "linkdir" / "alias.ply", folders) == real / "other.ply"
