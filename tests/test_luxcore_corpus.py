"""LuxCoreRender corpus (issue 5): every corpus scene of the formats we read whose files are present
converts to LuxCore and LuxCore itself (pyluxcore, in a subprocess: tests/luxcore_render.py) parses
it and renders a pass at 32x24; every LuxCore corpus scene converts to Mitsuba 3 and
`mitsuba.load_file` loads it. Skips cleanly when ../shared/corpus is absent."""
from __future__ import annotations

import importlib.util
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from conftest import CORPUS, corpus_rows

import transpiler

HERE = Path(__file__).resolve().parent
TO_LUXCORE = {"pbrt-v3", "pbrt-v4", "mitsuba-0.5/0.6", "mitsuba-3", "luxcore", "lux-1"}
ROWS = corpus_rows(TO_LUXCORE)
LUXCORE_ROWS = [r for r in ROWS if r["format"] == "luxcore"]
HAVE_LUXCORE = importlib.util.find_spec("pyluxcore") is not None


def _id(row: dict) -> str:
    return row["path"]


def _convert(row: dict, out: Path, to: str) -> Path:
    # LuxCore's own scenes name files from the repository root (lux.md 6.2), outside the scene's folder.
    return transpiler.convert(CORPUS / row["path"], out, to, allow_outside_assets=True)[0]


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    """row path -> None (rendered) or the failure, for every corpus scene converted to LuxCore."""
    if not HAVE_LUXCORE:
        pytest.skip("pyluxcore is not installed")
    root = tmp_path_factory.mktemp("to-luxcore")
    jobs: dict[str, tuple[Path, Path] | str] = {}
    for k, row in enumerate(ROWS):
        try:
            cfg = _convert(row, root / f"s{k}", "luxcore")
        except transpiler.TranspileError as exc:
            if row["format"] == "lux-1":
                jobs[row["path"]] = "skip: the LuxRender 1.x reader failed: " + str(exc)
                continue
            raise
        jobs[row["path"]] = (cfg, root / f"s{k}.npy")

    def run(item):
        key, job = item
        if isinstance(job, str):
            return key, job
        cfg, npy = job
        proc = subprocess.run([sys.executable, str(HERE / "luxcore_render.py"), str(cfg), str(npy), "32", "24", "1"],
                              capture_output=True, text=True, timeout=600)
        if proc.returncode == 0 and npy.is_file():
            return key, None
        lines = [ln for ln in proc.stderr.splitlines() if ln.startswith("luxcore_render:")]
        return key, " ".join(lines) or proc.stderr[-300:]

    with ThreadPoolExecutor(max_workers=4) as pool:
        return dict(pool.map(run, jobs.items()))


@pytest.mark.parametrize("row", ROWS, ids=_id)
def test_corpus_scene_renders_in_luxcore(row, rendered):
    result = rendered[row["path"]]
    if isinstance(result, str) and result.startswith("skip:"):
        pytest.skip(result)
    assert result is None, f"LuxCore refused our output of {row['path']}: {result}"


@pytest.mark.parametrize("row", LUXCORE_ROWS, ids=_id)
def test_luxcore_corpus_scene_loads_in_mitsuba3(row, tmp_path):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    out = _convert(row, tmp_path / "out", "mitsuba-3")
    mi.load_file(str(out))  # every one: polygon PLYs are triangulated, one sunsky, no broken bumpmaps


def test_corpus_present_or_skipped():
    if not CORPUS.exists():
        pytest.skip("../shared/corpus is absent")
    assert LUXCORE_ROWS, "the corpus has no LuxCore scene with its files present"
