"""Every Tungsten output of the sample scenes and a few corpus scenes loads and renders in Tungsten itself (a
32 x 32 render of 1 sample per pixel through the verify adapter), so a syntax or structure Tungsten refuses fails
here."""
from __future__ import annotations

import shutil

import numpy as np
import pytest

from conftest import CORPUS, SCENES
from transpiler import api
from transpiler.verify.adapters import Tungsten
from transpiler.verify.settings import RenderSettings

SOURCES = [SCENES / "cornell-box.pbrt", SCENES / "cornell-box.xml", SCENES / "probe" / "probe.xml",
           SCENES / "probe" / "probe-v4.pbrt", SCENES / "probe" / "probe.cfg",
           CORPUS / "gonsolo__bitterli" / "cornell-box" / "mitsuba" / "scene_v3.xml",
           CORPUS / "gonsolo__bitterli" / "cornell-box" / "tungsten" / "scene.json"]


@pytest.mark.skipif(shutil.which("tungsten") is None, reason="no tungsten executable on PATH")
@pytest.mark.parametrize("src", SOURCES, ids=lambda p: p.name)
def test_output_renders_in_tungsten(src, tmp_path):
    if not src.is_file():
        pytest.skip(f"{src.name} is absent")
    out, _ = api.convert(src, tmp_path / "out", "tungsten")
    images = Tungsten().render(out, RenderSettings(32, 32, 1, 1, "path", 4), [0], tmp_path / "work")
    assert images.shape == (1, 32, 32, 3)
    assert np.isfinite(images).all() and images.mean() > 0


STAND_IN = """#!{python}
import pathlib, sys
args = sys.argv[1:]
count = pathlib.Path({count!r})
n = int(count.read_text()) if count.exists() else 0
count.write_text(str(n + 1))
if n == 0:
    sys.stderr.write("terminate called after throwing an instance of 'std::system_error'\\n"
                     "  what():  pthread_mutex_destroy failed\\n")
    sys.exit(134)
out = pathlib.Path(args[args.index("--output-directory") + 1]) / args[args.index("--hdr-output-file") + 1]
out.write_bytes(b"PF\\n1 1\\n-1.0\\n" + bytes(12))
"""


def test_a_render_aborted_at_tungstens_exit_is_rendered_again(tmp_path):
    """Tungsten's thread pool now and then aborts at exit ("pthread_mutex_destroy failed"): the adapter renders
    that seed once more; any other failure is reported at once."""
    import sys

    exe = tmp_path / "tungsten"
    exe.write_text(STAND_IN.format(python=sys.executable, count=str(tmp_path / "count")))
    exe.chmod(0o755)
    scene = tmp_path / "s" / "scene.json"
    scene.parent.mkdir()
    scene.write_text('{"camera": {"resolution": [1, 1]}, "renderer": {}, "integrator": {}, "primitives": []}')
    images = Tungsten(str(exe)).render(scene, RenderSettings(1, 1, 1, 1, "path", 4), [0], tmp_path / "work")
    assert images.shape == (1, 1, 1, 3) and (tmp_path / "count").read_text() == "2"
