"""End-to-end conversions: the corpus scenes of both formats convert both ways
with a report, output is deterministic and self-contained, inputs are never touched."""
from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import CORPUS, SCENES, corpus_rows, need_corpus, or_skip

import transpiler

TARGET = {"pbrt-v3": "mitsuba-0.6", "mitsuba-0.5/0.6": "pbrt-v3"}
ROWS = corpus_rows(set(TARGET))


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "transpiler", *args], capture_output=True, text=True, cwd=cwd)


def test_corpus_has_scenes_of_both_formats():
    need_corpus()
    formats = {r["format"] for r in ROWS}
    assert formats == set(TARGET), formats
    assert len(ROWS) >= 12


@pytest.mark.slow
@pytest.mark.parametrize("row", or_skip([pytest.param(r, id=r["path"]) for r in ROWS]))
def test_corpus_scene_converts(row, tmp_path):
    src = CORPUS / row["path"]
    before = hashlib.sha256(src.read_bytes()).hexdigest()
    out = tmp_path / "out"
    report = tmp_path / "report.json"
    res = run_cli("convert", str(src), "--to", TARGET[row["format"]], "-o", str(out), "--report", str(report))
    assert res.returncode == 0, res.stderr
    data = json.loads(report.read_text())
    assert data["to"] == TARGET[row["format"]]
    assert data["entries"], "a conversion always reports"
    assert all(e["status"] in ("exact", "converted", "approximated", "dropped") for e in data["entries"])
    assert (out / data["outputs"][0]).is_file()
    for rel in data["outputs"][1:]:
        assert (out / rel).is_file(), f"asset {rel} missing from OUTDIR"
    assert hashlib.sha256(src.read_bytes()).hexdigest() == before, "the input was modified"
    # The output reads back in its own format.
    back = transpiler.load(out / data["outputs"][0])
    assert len(back.tree["shapes"]) == len(transpiler.load(src).tree["shapes"])


@pytest.mark.parametrize("scene,target", [("cornell-box.pbrt", "mitsuba-0.6"), ("cornell-box.xml", "pbrt-v3")])
def test_output_is_deterministic(scene, target, tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    for d in (a, b):
        assert run_cli("convert", str(SCENES / scene), "--to", target, "-o", str(d), "-q").returncode == 0
    files_a = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    files_b = sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    assert files_a == files_b
    for rel in files_a:
        assert (a / rel).read_bytes() == (b / rel).read_bytes(), rel


def test_pbrt_meshes_become_ply_files_next_to_the_mitsuba_scene(tmp_path):
    path, report = transpiler.convert(SCENES / "cornell-box.pbrt", tmp_path / "o", "mitsuba-0.6")
    text = path.read_text()
    plys = sorted((tmp_path / "o" / "meshes").glob("*.ply"))
    assert len(plys) == 7  # five walls, the block and the light
    assert text.count('type="ply"') == 7
    assert 'value="meshes/' in text
    assert plys[0].read_bytes().startswith(b"ply\nformat binary_little_endian 1.0\n")


def test_strict_fails_on_a_lossy_conversion_and_writes_nothing(tmp_path):
    out = tmp_path / "strict"
    res = run_cli("convert", str(SCENES / "cornell-box.xml"), "--to", "pbrt-v3", "-o", str(out), "--strict")
    assert res.returncode == 1
    assert "--strict" in res.stderr and res.stderr.count("\n") == 1
    assert not out.exists()


def test_refuses_to_overwrite_the_input(tmp_path):
    src = tmp_path / "scene.pbrt"
    src.write_text((SCENES / "cornell-box.pbrt").read_text())
    before = src.read_bytes()
    res = run_cli("convert", str(src), "--to", "pbrt-v3", "-o", str(tmp_path))
    assert res.returncode == 1 and "overwrite the input" in res.stderr
    assert src.read_bytes() == before


def test_formats_and_usage():
    res = run_cli("formats")
    assert res.returncode == 0
    assert res.stdout.split("\n")[0].startswith("pbrt-v3")
    assert run_cli("convert", "x.pbrt").returncode == 2  # --to and -o missing
    assert run_cli("convert", "x.pbrt", "--to", "nope", "-o", "o").returncode == 2
