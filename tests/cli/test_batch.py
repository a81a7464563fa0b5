"""Batch conversion (issue 17, item 3): `transpiler convert DIR --to F -o OUT --jobs N` converts every scene of a
folder tree into one folder each, a row a scene and a final count; `transpiler.convert_many` does it on any
concurrent.futures.Executor, a Dask cluster's included."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

import transpiler
from conftest import ROOT, SCENES
from transpiler.batch import convert_many, plan
from transpiler.report import STATUSES

ENV = {"PYTHONPATH": str(ROOT)}


def _tree(tmp_path: Path) -> Path:
    """A folder of the samples, a broken scene and an include file that is no scene."""
    src = tmp_path / "in"
    shutil.copytree(SCENES, src / "scenes")
    (src / "broken").mkdir()
    (src / "broken" / "bad.pbrt").write_text("WorldBegin\nShape \"sphere\" \"float radius\" [\n")
    (src / "broken" / "geometry.pbrt").write_text('Shape "sphere"\n')  # an include: no WorldBegin
    return src


def test_plan_gives_each_scene_its_own_folder(tmp_path):
    src = _tree(tmp_path)
    got = [(s.relative_to(src).as_posix(), o.relative_to(tmp_path / "out").as_posix())
           for s, o in plan(src, tmp_path / "out")]
    assert got == [("broken/bad.pbrt", "broken__bad"),
                   ("scenes/cornell-box.pbrt", "scenes__cornell-box.pbrt"),  # two cornell-box: their suffixes kept
                   ("scenes/cornell-box.xml", "scenes__cornell-box.xml"),
                   ("scenes/probe/probe-v3.pbrt", "scenes__probe__probe-v3"),
                   ("scenes/probe/probe-v4.pbrt", "scenes__probe__probe-v4"),
                   ("scenes/probe/probe.cfg", "scenes__probe__probe.cfg"),
                   ("scenes/probe/probe.xml", "scenes__probe__probe.xml")]
    # an output folder inside the input is not searched (a second run does not convert the first's output)
    transpiler.convert(src / "scenes" / "cornell-box.xml", src / "out" / "x", "pbrt-v3")
    assert len(plan(src, src / "out")) == 7


def test_convert_a_folder_prints_a_row_a_scene_and_the_count(tmp_path):
    src = _tree(tmp_path)
    out = tmp_path / "out"
    res = subprocess.run([sys.executable, "-m", "transpiler", "convert", str(src), "--to", "mitsuba-3", "-o", str(out),
                          "--jobs", "2", "--report", str(tmp_path / "all.json")], capture_output=True, text=True,
                         env=ENV, cwd=tmp_path)
    assert res.returncode == 1, res.stderr  # one scene failed
    lines = res.stdout.splitlines()
    assert lines[0].split() == ["scene", "from", "->", "to", "exact/conv/approx/dropped", "time", "s", "output", "or",
                                "error"]
    assert lines[-1] == "converted 6 of 7 scenes, 1 failed"
    rows = {ln.split()[0]: ln for ln in lines[2:-1]}
    assert f"{src}/broken/bad.pbrt" in rows and "failed" in rows[f"{src}/broken/bad.pbrt"]
    assert rows[f"{src}/broken/bad.pbrt"].endswith(f"{src}/broken/bad.pbrt:2:31: missing ']' (end of file reached)")
    # the same counts as converting the scene alone
    _, alone = transpiler.convert(SCENES / "cornell-box.xml", tmp_path / "alone", "mitsuba-3")
    counts = "/".join(str(alone.counts().get(s, 0)) for s in STATUSES)
    assert rows[f"{src}/scenes/cornell-box.xml"].split()[1:5] == ["mitsuba-0.6", "->", "mitsuba-3", counts]
    assert (out / "scenes__cornell-box.xml" / "cornell-box.xml").read_bytes() == \
        (tmp_path / "alone" / "cornell-box.xml").read_bytes()
    report = json.loads((tmp_path / "all.json").read_text())
    assert len(report["scenes"]) == 7 and sum(1 for r in report["scenes"] if r["error"]) == 1


def test_convert_many_on_an_executor_gives_what_one_by_one_does(tmp_path):
    src = _tree(tmp_path)
    alone = convert_many(src / "scenes", "pbrt-v4", tmp_path / "a")
    with ThreadPoolExecutor(2) as pool:
        pooled = convert_many(src / "scenes", "pbrt-v4", tmp_path / "b", executor=pool)
    assert [(r.input, r.ok, r.counts) for r in alone] == [(r.input, r.ok, r.counts) for r in pooled]
    assert all(r.ok for r in alone) and len(alone) == 6
    for a, b in zip(alone, pooled):
        assert Path(a.output).read_bytes() == Path(b.output).read_bytes()
    with pytest.raises(transpiler.TranspileError):
        convert_many(src, "blender", tmp_path / "c")
    with pytest.raises(TypeError):
        convert_many(src, "pbrt-v4", tmp_path / "c", strictly=True)


@pytest.mark.slow
def test_convert_many_on_a_dask_cluster(tmp_path):
    """Users who outgrow one machine hand convert_many a distributed engine's executor (Dask's
    Client.get_executor()); here a LocalCluster of worker processes, so every task and row is pickled."""
    distributed = pytest.importorskip("distributed")
    src = _tree(tmp_path)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=50) as cluster, distributed.Client(cluster) as client:
        rows = convert_many([src / "scenes" / "cornell-box.xml", src / "broken" / "bad.pbrt"], "luxcore",
                            tmp_path / "out", executor=client.get_executor())
    assert [r.ok for r in rows] == [True, False]
    assert Path(rows[0].output) == tmp_path / "out" / "scenes__cornell-box" / "cornell-box.cfg"
    assert rows[0].output and Path(rows[0].output).is_file() and rows[0].report.target_format == "luxcore"
    assert rows[1].error == f"{src / 'broken' / 'bad.pbrt'}:2:31: missing ']' (end of file reached)"
