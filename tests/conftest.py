"""Shared test helpers: where the project and the shared corpus are."""
from __future__ import annotations

import csv
from pathlib import Path

import pytest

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
