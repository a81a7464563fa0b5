"""The speed benchmark's generators (benchmarks/speed.py, issue 15): at tiny sizes they write the same bytes every
time, and what they write parses and loads. Its report code turns measurements into the goal table. Nothing here
times anything."""
from __future__ import annotations

import hashlib
import importlib.util
import sys
from pathlib import Path

import pytest

from conftest import ROOT

import transpiler


def _speed():
    spec = importlib.util.spec_from_file_location("speed_bench", ROOT / "benchmarks" / "speed.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


speed = _speed()
TINY = {"mesh": 0.05, "small": 40, "mitsuba": 0.02}


def _digests(folder: Path) -> dict[str, str]:
    """Every generated file's SHA-256 (not the stamp, which names the folder it was generated in)."""
    return {p.relative_to(folder).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file() and not p.name.startswith("generated-v")}


@pytest.mark.parametrize("kind", sorted(TINY))
def test_generators_are_deterministic(kind, tmp_path):
    a = speed.generate(kind, TINY[kind], tmp_path / "a")
    b = speed.generate(kind, TINY[kind], tmp_path / "b")
    assert (a.bytes, a.shapes, a.vertices, a.triangles) == (b.bytes, b.shapes, b.vertices, b.triangles)
    da, db = _digests(tmp_path / "a"), _digests(tmp_path / "b")
    assert da == db and da


@pytest.mark.parametrize("kind", sorted(TINY))
def test_generated_inputs_load(kind, tmp_path):
    g = speed.generate(kind, TINY[kind], tmp_path)
    assert g.bytes == Path(g.path).stat().st_size
    if kind == "small":
        assert g.shapes == TINY[kind]
    else:
        assert g.bytes >= TINY[kind] * speed.MB
    scene = transpiler.load(g.path, speed.SOURCE_FORMAT[kind])
    # every generated shape plus the three area-light spheres
    assert len(scene.tree["shapes"]) == g.shapes + 3
    assert not scene.report.lossy() or kind == "mitsuba"


def test_the_mitsuba_input_parses_with_lxml_and_names_existing_meshes(tmp_path):
    g = speed.generate("mitsuba", TINY["mitsuba"], tmp_path)
    info = speed._lxml_walk(g.path)
    assert info["shapes"] == g.shapes + 3 and info["matrices"] > 0
    assert {p.suffix for p in (Path(g.path).parent / "meshes").iterdir()} == {".obj", ".ply", ".serialized"}


def test_goal_table_from_measurements(tmp_path):
    g = speed.generate("mesh", TINY["mesh"], tmp_path)
    inputs = {g.name: g}

    def m(what, ours, cpu, region):
        out = speed.Measurement(g.name, "mesh", what, ours, [], "child")
        out.runs = [speed.Run(cpu, cpu, 200.0, region, region)]
        return out

    ms = [m("read", True, 1.0, 0.5), m("load", True, 1.5, 0.7), m("convert -> pbrt-v4", True, 2.0, 1.0),
          m("pbrt --upgrade", False, 0.5, 0.5), m("minipbrt", False, 0.1, 0.1)]
    rows = "\n".join(speed.goals(ms, inputs))
    assert "| faster than pbrt --upgrade | mesh_0.05MB.pbrt | 4.00x" in rows
    assert "| pbrt read vs minipbrt | mesh_0.05MB.pbrt | 0.200x" in rows
    assert "| load / read | mesh_0.05MB.pbrt | 1.40" in rows
    out = tmp_path / "speed.md"
    speed.write_markdown(out, ms, inputs, ["a note"], "python benchmarks/speed.py", 60.0,
                         {"nproc": "2", "cpu": "a CPU", "load": "1.0"}, None, 3)
    text = out.read_text()
    assert "## Goals" in text and "a note" in text and "mesh_0.05MB.pbrt" in text


def test_sizes_and_max_mb_choose_the_inputs():
    args = speed.argparse.Namespace(sizes=["mesh=1,10", "small=1000,100000"], quick=False, max_mb=5.0,
                                    convert_max=["mitsuba=1"], kinds="mesh,small,mitsuba")
    assert speed.plan(args) == [("mesh", 1.0, True), ("small", 1000.0, True), ("mitsuba", 1.0, True)]


def test_the_report_measurement_writes_every_entry_and_a_summary(tmp_path):
    import json

    report = speed._report_of(1100)
    statuses = {e.status for e in report.entries}
    assert len(report.entries) == 1100 and statuses == {"exact", "converted", "approximated", "dropped"}
    info = speed._report_run(report, str(tmp_path / "r.json"))
    data = json.loads((tmp_path / "r.json").read_text())
    assert info["entries"] == len(data["entries"]) == 1100 and info["summary_lines"] > 2
    assert data["entries"][1] == {"stage": "import", "element": "shape _shape0 (sphere)", "status": "exact",
                                  "param": "radius", "converter": None, "reason": None,
                                  "source": "/scenes/big.pbrt:7:10"}
    m = speed.Measurement("1,100 entries", "report", "report: write_json + summary", True, [], "child")
    m.runs = [speed.Run(1.0, 1.0, 80.0, 0.25, 0.25)]
    assert "| report of 1M entries, streamed | 1,100 entries: JSON written and summarised | 0.25 s CPU" in \
        "\n".join(speed.goals([m], {}))
