"""Shared test helpers: where the project and the shared corpus are."""
from __future__ import annotations

import csv
import os
from pathlib import Path

import pytest
from hypothesis import settings

# Property-based tests (tests/test_properties*.py): CI runs a fixed seed and a bounded number of examples;
# TRANSPILER_HYPOTHESIS=thorough runs many more (still derandomized, so a failure reproduces).
settings.register_profile("ci", max_examples=60, derandomize=True, deadline=None, database=None,
                          print_blob=True)
settings.register_profile("thorough", max_examples=2000, derandomize=True, deadline=None, database=None,
                          print_blob=True)
settings.load_profile(os.environ.get("TRANSPILER_HYPOTHESIS", "ci"))

ROOT = Path(__file__).resolve().parents[1]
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
