"""Where the project, the sample scenes and the shared corpus are, and helpers for tests that use the corpus.

Imported by name (`from corpus import CORPUS`) by the helpers beside it and re-exported by tests/conftest.py, so
that tests keep writing `from conftest import CORPUS, need_corpus`."""
from __future__ import annotations

import csv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared"
CORPUS = SHARED / "corpus"
SCENES = ROOT / "scenes"


def corpus_rows(formats: set[str]) -> list[dict]:
    """INDEX.tsv rows of the given formats whose referenced files are present."""
    index = CORPUS / "INDEX.tsv"
    if not index.exists():
        return []
    with open(index, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    return [r for r in rows if r["format"] in formats and r["refs_present"] in ("yes", "none-needed")
            and r["role"] == "main"]


def need_corpus() -> None:
    if not CORPUS.exists():
        pytest.skip("../shared/corpus is absent")


def write_png8(path: Path, codes) -> None:
    """An 8-bit PNG of the given uint8 code values (H, W, C), written by transpiler.images."""
    import numpy as np

    from transpiler.images import Image, write_image

    write_image(Image(np.asarray(codes, dtype=np.float64) / 255.0, "srgb", 8, "png"), path)


def or_skip(params: list, arity: int = 1, why: str = "../shared/corpus is absent") -> list:
    """`params` for a parametrize, or one parameter set that skips saying why when there are none, so that a clean
    clone without ../shared shows the reason (`-rs`) instead of pytest's "got empty parameter set"."""
    if params:
        return params
    return [pytest.param(*([None] * arity), marks=pytest.mark.skip(reason=why), id="no-corpus")]
