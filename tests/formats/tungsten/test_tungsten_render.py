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
