"""Every corpus scene whose files are present, converted to Tungsten, loads and renders in Tungsten itself (16 x 16
pixels, 1 sample per pixel): the corpus sweep of the Tungsten writer (slow: a conversion and a render each)."""
from __future__ import annotations

import shutil

import numpy as np
import pytest

from conftest import CORPUS, corpus_rows, or_skip
from transpiler import api
from transpiler.errors import TranspileError
from transpiler.verify.adapters import Tungsten
from transpiler.verify.settings import RenderSettings

ROWS = [r["path"] for r in corpus_rows({"mitsuba-3", "mitsuba-0.6", "pbrt-v3", "pbrt-v4", "luxcore", "luxrender",
                                        "tungsten"})]


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("tungsten") is None, reason="no tungsten executable on PATH")
@pytest.mark.parametrize("rel", or_skip(ROWS))
def test_corpus_output_renders_in_tungsten(rel, tmp_path):
    try:
        # LuxCore's scenes name files of their neighbours' folders (scenes/simple-mat/sky.exr): accepted, as the
        # acceptance matrix accepts them (tests/support/acceptance_matrix.py)
        out, _ = api.convert(CORPUS / rel, tmp_path / "out", "tungsten", allow_outside_assets=True)
    except TranspileError as exc:  # a scene the transpiler refuses for every target is not this test's concern
        pytest.skip(f"not converted: {exc}")
    images = Tungsten().render(out, RenderSettings(16, 16, 1, 1, "path", 4), [0], tmp_path / "work")
    assert images.shape == (1, 16, 16, 3) and np.isfinite(images).all()
