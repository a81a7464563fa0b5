"""Referenced files: copied next to the output, converted when the target cannot read them,
refused outside the scene's folder unless allowed."""
from __future__ import annotations

from pathlib import Path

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


MESH = ('Shape "trianglemesh" "point P" [ 0 0 0  1 0 0  1 1 0  0 1 0 ] "integer indices" [ 0 1 2  0 2 3 ]'
        ' "normal N" [ 0 0 1  0 0 1  0 0 1  0 0 1 ]')


def test_a_scene_saved_twice_gets_its_generated_meshes_both_times(tmp_path):
    """The export's own files are moved into OUTDIR, not copied: a second save of the same loaded scene writes them
    again, with the same names and bytes, and the generated folder keeps none of them."""
    from transpiler import meshes

    src = _write(tmp_path / "m.pbrt", f"WorldBegin\n{MESH}\n")
    scene = transpiler.load(src)
    first = transpiler.save(scene, tmp_path / "a", "mitsuba-3")
    second = transpiler.save(scene, tmp_path / "b", "mitsuba-3")
    plys_a = sorted(p.relative_to(tmp_path / "a") for p in (tmp_path / "a").rglob("*.ply"))
    plys_b = sorted(p.relative_to(tmp_path / "b") for p in (tmp_path / "b").rglob("*.ply"))
    assert len(plys_a) == 1 and plys_a == plys_b
    assert (tmp_path / "a" / plys_a[0]).read_bytes() == (tmp_path / "b" / plys_b[0]).read_bytes()
    assert first.read_text() == second.read_text() and plys_a[0].as_posix() in first.read_text()
    assert not (meshes.generated_dir() / plys_a[0]).exists()
    assert (tmp_path / "a" / plys_a[0]).stat().st_mode & 0o777 == 0o644


def test_a_mesh_file_the_import_rewrote_is_copied_so_every_save_has_it(tmp_path):
    """A PLY with a non-finite vertex is rewritten into the generated folder at load and named by the scene itself:
    each save copies it, so it is still there for the next."""
    from transpiler.meshio import Mesh
    from transpiler.meshio.ply import write_ply

    p = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [np.nan, 0, 0]], dtype=np.float32)
    write_ply(Mesh(p, np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4]])), tmp_path / "m.ply")
    src = _write(tmp_path / "s.pbrt", 'WorldBegin\nShape "plymesh" "string filename" "m.ply"\n')
    scene = transpiler.load(src)
    rewritten = scene.tree["shapes"][0]["params"]["filename"]["file"]
    for out in ("a", "b", "c"):
        transpiler.save(scene, tmp_path / out, "mitsuba-3")
        plys = list((tmp_path / out).rglob("*.ply"))
        assert len(plys) == 1 and plys[0].read_bytes() == Path(rewritten).read_bytes()


def test_a_process_forked_after_a_conversion_generates_into_a_folder_of_its_own(tmp_path):
    """Worker processes forked from one that has converted (a process pool) inherit its thread-locals: each must
    still get its own generated folder, or one worker would move away a mesh another worker's scene names."""
    import multiprocessing
    import os

    from transpiler import meshes

    src = _write(tmp_path / "m.pbrt", f"WorldBegin\n{MESH}\n")
    transpiler.convert(src, tmp_path / "parent", "mitsuba-3")
    parent = meshes.generated_dir()
    ctx = multiprocessing.get_context("fork")
    with ctx.Pool(2) as pool:
        results = pool.starmap(_convert_in_child, [(str(src), str(tmp_path / f"child{i}")) for i in range(4)])
    assert all(folder != str(parent) for folder, _ in results)
    assert all(f"-{pid}-" in os.path.basename(folder) for folder, pid in results)
    assert parent.is_dir()  # the children's exits left the parent's folder alone
    for i in range(4):
        assert len(list((tmp_path / f"child{i}").rglob("*.ply"))) == 1


def _convert_in_child(src: str, out: str) -> tuple[str, int]:
    import os

    from transpiler import meshes

    transpiler.convert(src, out, "mitsuba-3")
    return str(meshes.generated_dir()), os.getpid()
