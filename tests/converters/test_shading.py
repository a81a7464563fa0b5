"""A mesh without normals: pbrt shades it flat, Mitsuba smooths it unless face_normals (converters/common/shading.py).
Found by `transpiler verify`: the pbrt sample's box rendered with smooth shading in Mitsuba 3."""
from __future__ import annotations

from snippets import v3

import transpiler

BOX_FACE = ('Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ] "point P" [ 0 0 0  1 0 0  1 1 0  0 1 0 ]')


def test_a_pbrt_mesh_without_normals_is_flat_in_mitsuba(tmp_path):
    scene = v3(tmp_path, BOX_FACE)
    assert scene.tree["shapes"][0]["params"]["face_normals"] is True
    out = transpiler.save(scene, tmp_path / "m3", "mitsuba-3")
    assert '<boolean name="face_normals" value="true"/>' in out.read_text()


def test_a_pbrt_mesh_with_normals_stays_smooth(tmp_path):
    scene = v3(tmp_path, BOX_FACE + ' "normal N" [ 0 0 1  0 0 1  0 0 1  0 0 1 ]')
    assert scene.tree["shapes"][0]["params"]["face_normals"] is False
    out = transpiler.save(scene, tmp_path / "m3", "mitsuba-3")
    assert 'face_normals" value="true"' not in out.read_text()


def test_smooth_shading_pbrt_cannot_give_is_reported(tmp_path):
    scene = v3(tmp_path, BOX_FACE)
    scene.tree["shapes"][0]["params"]["face_normals"] = False  # as a Mitsuba mesh without normals
    transpiler.save(scene, tmp_path / "p", "pbrt-v3")
    entry = next(e for e in scene.report.entries if e.converter == "common.shading.pbrt_shading_out")
    assert entry.status == "approximated" and "pbrt shades it flat" in entry.reason


def test_flat_survives_the_round_trip_to_pbrt_exactly(tmp_path):
    scene = v3(tmp_path, BOX_FACE)
    m3 = transpiler.save(scene, tmp_path / "m3", "mitsuba-3")
    back = transpiler.load(m3)
    transpiler.save(back, tmp_path / "p", "pbrt-v3")
    assert not [e for e in back.report.entries if e.converter == "common.shading.pbrt_shading_out" and e.status != "converted"]


def test_a_luxcore_ply_without_normals_is_flat_in_mitsuba(tmp_path):
    """LuxCore shades a PLY without vertex normals flat: the pbrt sample's box, through LuxCore to Mitsuba 3."""
    from conftest import SCENES

    lux, _ = transpiler.convert(SCENES / "cornell-box.pbrt", tmp_path / "lc", "luxcore")
    scene = transpiler.load(lux)
    flat = [s["params"].get("face_normals") for s in scene.tree["shapes"]]
    assert flat.count(True) == 2 and flat.count(False) == len(flat) - 2  # the box and the light quad
    m3 = transpiler.save(scene, tmp_path / "m3", "mitsuba-3")
    assert m3.read_text().count('<boolean name="face_normals" value="true"/>') == 2
