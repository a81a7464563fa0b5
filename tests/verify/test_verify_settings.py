"""`transpiler verify` without rendering: settings chosen from the scene, the pbrt-v4 patch, the
not-verifiable path, scene discovery in folders and usage errors (issue 6)."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT, SCENES
from snippets import mitsuba, v3
from transpiler.verify.adapters import PbrtV4, not_verifiable, patch_pbrt_v4
from transpiler.verify.run import find_scenes
from transpiler.verify.settings import RenderSettings, choose, parse_size

import transpiler


def test_the_sample_gets_depth_for_its_glass_and_keeps_the_film_aspect():
    s = choose(transpiler.load(SCENES / "cornell-box.xml").tree, width=80)
    # diffuse walls 5, + 4 for the smooth glass sphere; the gold is rough, so no conductor chain
    # 4 x 32 samples per pixel for the caustics under the glass sphere, 8 seeds per side
    assert (s.width, s.height, s.integrator, s.max_bounces, s.spp, s.seeds) == (80, 80, "path", 9, 128, 8)
    assert any("dielectric" in r for r in s.reasons)


def test_a_diffuse_scene_renders_with_the_base_depth_and_a_wide_film_keeps_its_ratio(tmp_path):
    scene = mitsuba(tmp_path, '<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="300"/>'
                              '<integer name="height" value="100"/></film></sensor>'
                              '<shape type="sphere"><bsdf type="diffuse"/></shape>')
    s = choose(scene.tree)
    assert (s.width, s.height, s.integrator, s.max_bounces, s.spp) == (64, 21, "path", 5, 32)
    assert choose(scene.tree, width=30, height=7).height == 7


def test_media_ask_for_volumetric_transport_and_mirrors_for_more_depth(tmp_path):
    scene = v3(tmp_path, 'MakeNamedMedium "fog" "string type" "homogeneous"\n'
                         'AttributeBegin\nMediumInterface "fog" ""\nMaterial "mirror"\nShape "sphere"\nAttributeEnd')
    s = choose(scene.tree)
    assert s.integrator == "volpath"
    assert s.max_bounces == 5 + 2 + 4  # base, a smooth conductor (the mirror), media
    assert s.spp == 64


def test_an_unused_medium_does_not_switch_to_volumetric_transport(tmp_path):
    scene = v3(tmp_path, 'MakeNamedMedium "fog" "string type" "homogeneous"\nShape "sphere"')
    assert choose(scene.tree).integrator == "path"


@pytest.mark.parametrize("text, expected", [("64", (64, None)), ("64x48", (64, 48)), ("8X4", (8, 4))])
def test_size_parses(text, expected):
    assert parse_size(text) == expected


@pytest.mark.parametrize("text", ["", "x", "0", "64x", "-3", "5000", "4x4x4"])
def test_a_bad_size_is_a_clear_error(text):
    with pytest.raises(ValueError, match="--size"):
        parse_size(text)


def test_pbrt_v4_patch_sets_size_and_integrator_and_keeps_the_film_settings():
    text = ('LookAt 0 0 5  0 0 0  0 1 0\nCamera "perspective" "float fov" 45\n'
            'Film "rgb" "integer xresolution" [ 1280 ] "integer yresolution" 720\n'
            '    "float iso" 200 "string filename" "out.exr" "float cropwindow" [ 0 0.5 0 0.5 ]\n'
            'Integrator "bdpt" "integer maxdepth" [ 12 ]\nWorldBegin\nShape "sphere"\n')
    out = patch_pbrt_v4(text, RenderSettings(64, 36, 16, 2, "volpath", 7))
    assert 'Integrator "volpath" "integer maxdepth" [ 7 ]' in out and "bdpt" not in out
    assert 'Film "rgb" "integer xresolution" [ 64 ] "integer yresolution" [ 36 ]' in out
    assert '"float iso" 200' in out and '"string filename" "out.exr"' in out
    assert "1280" not in out and "720" not in out and "cropwindow" not in out
    assert out.count("xresolution") == 1 and out.endswith('WorldBegin\nShape "sphere"\n')
    assert out.startswith('PixelFilter "box"\n')


def test_pbrt_v4_patch_adds_what_the_file_leaves_to_defaults():
    out = patch_pbrt_v4('Camera "perspective"\nWorldBegin\n', RenderSettings(32, 32, 16, 2, "path", 5))
    assert out.startswith('Film "rgb" "integer xresolution" [ 32 ] "integer yresolution" [ 32 ]\n'
                          'PixelFilter "box"\nIntegrator "path" "integer maxdepth" [ 5 ]\n')


def test_formats_without_a_renderer_here_are_not_verifiable():
    assert "mitsuba-0.6" in not_verifiable("mitsuba-0.6") and "--reference" in not_verifiable("luxrender")
    why = PbrtV4().unavailable()
    assert why is None if shutil.which("pbrt") else "no pbrt executable" in why
    assert "not found" in not_verifiable("pbrt-v4", pbrt="/nonexistent/pbrt")


def test_a_source_no_renderer_reads_is_reported_not_faked(tmp_path):
    """Mitsuba 0.6 has no renderer here: exit 4, the converted scene is still written, no picture."""
    proc = subprocess.run([sys.executable, "-m", "transpiler", "verify", str(SCENES / "cornell-box.xml"),
                           "--to", "mitsuba-3", "-o", str(tmp_path / "v"), "-q"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 4, proc.stderr
    assert proc.stdout.startswith("not verifiable: the source (mitsuba-0.6): no renderer")
    report = json.loads((tmp_path / "v" / "verify.json").read_text())
    assert report["verdict"] == "not verifiable" and report["comparison"] is None
    assert (tmp_path / "v" / "converted" / "cornell-box.xml").is_file()
    assert not (tmp_path / "v" / "verify.png").exists()


@pytest.mark.parametrize("args, message", [
    (["--size", "0"], "--size"), (["--seeds", "1"], "--seeds must be at least 2"),
    (["--tolerance", "2"], "--tolerance"), (["--rules", "/nonexistent"], "not a directory")])
def test_usage_errors_exit_2_with_one_line(args, message, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "transpiler", "verify", str(SCENES / "cornell-box.xml"),
                           "--to", "luxcore", "-o", str(tmp_path / "v"), *args], capture_output=True, text=True)
    assert proc.returncode == 2 and message in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


def test_folder_mode_finds_whole_scenes_only(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "scene.pbrt").write_text('Camera "perspective"\nWorldBegin\n')
    (tmp_path / "a" / "geometry.pbrt").write_text('Shape "sphere"\n')  # an include
    (tmp_path / "b.xml").write_text('<scene version="3.0.0"/>')
    (tmp_path / "notes.xml").write_text("<notes/>")
    (tmp_path / "c.cfg").write_text('scene.file = "c.scn"\n')
    (tmp_path / "c.scn").write_text("")
    assert [p.relative_to(tmp_path).as_posix() for p in find_scenes(tmp_path)] == ["a/scene.pbrt", "b.xml", "c.cfg"]


FAKE_PBRT = r'''#!PYTHON
"""A stand-in for the pbrt-v4 executable that records its command line and writes an image whose pixels
say what it was given: the resolution of the patched Film, R = seed, G = spp, B = maxdepth."""
import re, sys, json
from pathlib import Path
import numpy as np
from transpiler.images import Image, write_image
args = sys.argv[1:]
Path(LOG).open("a").write(json.dumps(args) + "\n")
opt = {args[i]: args[i + 1] for i in range(len(args) - 1) if args[i] in ("--spp", "--seed", "--outfile")}
text = Path(args[-1]).read_text()
w = int(re.search(r'"integer xresolution" \[ (\d+) \]', text).group(1))
h = int(re.search(r'"integer yresolution" \[ (\d+) \]', text).group(1))
depth = int(re.search(r'Integrator "\w+" "integer maxdepth" \[ (\d+) \]', text).group(1))
assert Path(args[-1]).with_name("mesh.ply").read_text() == "ply"  # the scene's own files resolve beside it
px = np.empty((h, w, 3), np.float32)
px[...] = (int(opt["--seed"]), int(opt["--spp"]), depth)
write_image(Image(px), opt["--outfile"])
'''


def test_the_pbrt_adapter_runs_the_executable_with_the_settings(tmp_path):
    """The pbrt-v4 adapter's contract with a stand-in executable (no pbrt is installed here): --spp, --seed and
    --outfile on its command line, the verification size and integrator in a patched copy of the scene that
    still finds the scene's own files, the input untouched, K images back."""
    import os

    import numpy as np

    log = tmp_path / "calls.jsonl"
    exe = tmp_path / "pbrt"
    exe.write_text(FAKE_PBRT.replace("#!PYTHON", "#!" + sys.executable).replace("LOG", repr(str(log))))
    exe.chmod(0o755)
    scene_dir = tmp_path / "scene"
    scene_dir.mkdir()
    (scene_dir / "mesh.ply").write_text("ply")
    text = 'Film "rgb" "integer xresolution" [ 400 ] "integer yresolution" [ 300 ]\nCamera "perspective"\nWorldBegin\n'
    (scene_dir / "s.pbrt").write_text(text)
    env_path = os.environ.get("PYTHONPATH", "")
    os.environ["PYTHONPATH"] = os.pathsep.join([str(Path(transpiler.__file__).parents[1]), env_path])
    try:
        images = PbrtV4(str(exe)).render(scene_dir / "s.pbrt", RenderSettings(8, 6, 16, 3, "path", 5), [0, 1, 2],
                                         tmp_path / "work")
    finally:
        os.environ["PYTHONPATH"] = env_path
    assert images.shape == (3, 6, 8, 3)
    assert [tuple(im[0, 0]) for im in images] == [(0, 16, 5), (1, 16, 5), (2, 16, 5)]
    calls = [json.loads(line) for line in log.read_text().splitlines()]
    assert [c[:5] for c in calls] == [["--quiet", "--spp", "16", "--seed", str(k)] for k in range(3)]
    assert (scene_dir / "s.pbrt").read_text() == text and sorted(p.name for p in scene_dir.iterdir()) == ["mesh.ply", "s.pbrt"]
    assert not any((tmp_path / "work").iterdir())  # the patched copy is gone
    assert np.isfinite(images).all()


def test_pbrt_v4_patch_removes_the_samplers_own_seed():
    """A sampler's `seed` wins over pbrt-v4's --seed (src/pbrt/samplers.cpp GetOneInt("seed", Options->seed)), so a
    file that states one would render every verification seed alike."""
    out = patch_pbrt_v4('Sampler "independent" "integer pixelsamples" [ 64 ] "integer seed" [ 0 ]\n'
                        'Camera "perspective"\nWorldBegin\n', RenderSettings(32, 32, 16, 2, "path", 5))
    assert '"integer seed"' not in out and 'Sampler "independent" "integer pixelsamples" [ 64 ]' in out


def test_verify_help_states_the_defaults_the_code_uses():
    """`verify --help` said spp 64 and seeds 4 where settings.py uses 32 (x4 with glass, x2 with media) and 8."""
    import subprocess
    import sys

    from transpiler.verify.settings import DEFAULT_SEEDS, DEFAULT_SPP

    res = subprocess.run([sys.executable, "-m", "transpiler", "verify", "--help"], capture_output=True, text=True,
                         env={"PYTHONPATH": str(ROOT), "COLUMNS": "200"})
    text = " ".join(res.stdout.split())
    assert (DEFAULT_SPP, DEFAULT_SEEDS) == (32, 8)
    assert "--spp N samples per pixel of each render (default 32, x4 with smooth glass, x2 with media)" in text
    assert "--seeds K renders per side, with seeds 0..K-1 (default 8, at least 2)" in text
