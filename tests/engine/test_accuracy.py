"""Accuracy knobs (issue 7, item 1; transpiler/accuracy.py): levels, per-knob overrides, the rules that
name them, and the report that records them."""
from __future__ import annotations

import json
import re
import subprocess
import sys

import pytest
import yaml

from conftest import ROOT

import transpiler
from transpiler import accuracy


def test_levels_and_overrides():
    assert accuracy.resolve("fast")["tessellation.segments"] == 32
    assert accuracy.resolve()["tessellation.segments"] == 64 and accuracy.resolve()["envmap.supersample"] == 4
    high = accuracy.resolve("high", {"envmap.supersample": "3"})
    assert high["tessellation.segments"] == 256 and high["envmap.supersample"] == 3
    assert accuracy.resolve()["envmap.resolution"] is None  # the source's texel count


@pytest.mark.parametrize("level, sets, message", [
    ("best", {}, "--accuracy must be one of fast, default, high"),
    ("default", {"tessellation.segmnts": "3"}, "no such accuracy knob"),
    ("default", {"tessellation.segments": "many"}, "expected int"),
    ("default", {"tessellation.segments": "2"}, "outside [3, 65536]"),
    ("default", {"envmap.supersample": "0"}, "outside [1, 64]")])
def test_bad_settings_are_one_line_errors(level, sets, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        accuracy.resolve(level, sets)


def test_set_arguments_parse():
    assert accuracy.parse_sets(["a.b=1", " c.d = x "]) == {"a.b": "1", "c.d": "x"}
    for bad in ("a.b", "=1", "a.b="):
        with pytest.raises(ValueError, match="NAME=VALUE"):
            accuracy.parse_sets([bad])


def test_every_knob_is_named_by_a_rule():
    named = set()
    for path in (ROOT / "rules").glob("*.yaml"):
        doc = yaml.safe_load(path.read_text())
        for section in (doc.get("classes") or {}).values():
            for fb in (section.get("fallbacks") or {}).values():
                named.update(fb.get("accuracy", []))
        for value_rule in (doc.get("values") or {}).values():
            named.update(value_rule.get("accuracy", []))
    assert named == set(accuracy.KNOBS)


CONE = 'WorldBegin\nShape "cone" "float radius" 1 "float height" 2\nWorldEnd\n'


@pytest.mark.parametrize("level, segments", [("fast", 32), ("default", 64), ("high", 256)])
def test_the_level_sets_the_tessellation_and_the_report_says_so(level, segments, tmp_path):
    (tmp_path / "cone.pbrt").write_text(CONE)
    _, report = transpiler.convert(tmp_path / "cone.pbrt", tmp_path / "o", "mitsuba-3", accuracy=level)
    entry = next(e for e in report.entries if e.converter == "fallbacks.shapes.tessellate_shape")
    assert f"{segments} segments per circle; tessellation.segments={segments}" in entry.reason
    assert report.to_dict()["accuracy"] == {"level": level, "knobs": accuracy.resolve(level)}


def test_set_overrides_one_knob_from_the_command_line(tmp_path):
    (tmp_path / "cone.pbrt").write_text(CONE)
    proc = subprocess.run([sys.executable, "-m", "transpiler", "convert", str(tmp_path / "cone.pbrt"), "--to",
                           "mitsuba-3", "-o", str(tmp_path / "o"), "--accuracy", "fast", "--set",
                           "tessellation.segments=12", "--report", str(tmp_path / "r.json")],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert "12 triangles" in proc.stderr and "tessellation.segments=12" in proc.stderr
    knobs = json.loads((tmp_path / "r.json").read_text())["accuracy"]
    assert knobs["level"] == "fast" and knobs["knobs"]["tessellation.segments"] == 12
    assert knobs["knobs"]["envmap.supersample"] == 2


def test_a_bad_knob_is_wrong_usage(tmp_path):
    (tmp_path / "cone.pbrt").write_text(CONE)
    proc = subprocess.run([sys.executable, "-m", "transpiler", "convert", str(tmp_path / "cone.pbrt"), "--to",
                           "mitsuba-3", "-o", str(tmp_path / "o"), "--set", "tessellation.segmnts=12"],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "no such accuracy knob" in proc.stderr and not (tmp_path / "o").exists()


def test_the_spectrum_step_reaches_the_reduction(tmp_path):
    """spectrum.step_nm is read by the spectral reductions through the running conversion's knobs: the
    gold written at a 5 nm step differs from the one at 0.5 nm, and each report records its step."""
    from conftest import SCENES

    gold = {}
    for step in ("5", "0.5"):
        out, report = transpiler.convert(SCENES / "cornell-box.xml", tmp_path / step, "pbrt-v3",
                                         settings={"spectrum.step_nm": step})
        text = out.read_text()
        gold[step] = text[text.index('MakeNamedMaterial "gold"'):].split("MakeNamedMaterial", 2)[1]
        assert report.accuracy["knobs"]["spectrum.step_nm"] == float(step)
    assert gold["5"] != gold["0.5"]
    assert accuracy.value("spectrum.step_nm") == 1.0  # outside a conversion: the default level


@pytest.mark.slow
def test_the_fit_quadrature_knob_converges_and_is_reported():
    """fit.quadrature scales the plastic albedo fit's node counts: the rough interface's transmittance
    converges as it rises, and the fallback's report entry names the value used."""
    from transpiler.converters.common import plastic_fit

    tbar = {q: plastic_fit.interface(1.49, 0.3, "beckmann", q)[0] for q in (0.25, 1.0, 4.0)}
    assert abs(tbar[1.0] - tbar[4.0]) < abs(tbar[0.25] - tbar[4.0]) and abs(tbar[1.0] - tbar[4.0]) < 1e-4
    with accuracy.using({"fit.quadrature": 0.25}):
        low = plastic_fit.plastic_albedo(0.5, 1.49, 0.3, "beckmann")
    assert float(low) == pytest.approx(float(plastic_fit.plastic_albedo(0.5, 1.49, 0.3, "beckmann")), rel=1e-2)
    assert float(low) != float(plastic_fit.plastic_albedo(0.5, 1.49, 0.3, "beckmann"))


def test_the_fit_knob_value_is_in_the_plastic_entry(tmp_path):
    from conftest import SCENES

    _, report = transpiler.convert(SCENES / "cornell-box.xml", tmp_path / "o", "pbrt-v3", accuracy="fast")
    entry = next(e for e in report.entries if e.converter == "fallbacks.materials.plastic_to_substrate")
    assert "fit.quadrature=0.25" in entry.reason
