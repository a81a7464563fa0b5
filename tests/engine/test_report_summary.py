"""The summary a user reads on stderr (issue 17, items 1 and 8): approximated and dropped entries grouped by
(status, reason), what changes the image first, with counts and the first locations relative to the input's
folder; `-v` lists every entry; the convert options say what they take."""
from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import CORPUS, ROOT, SCENES
from transpiler.report import Report

ENV = {"PYTHONPATH": str(ROOT)}


def _report(folder: str) -> Report:
    r = Report(source=f"{folder}/scene.xml", source_format="mitsuba-3", target_format="pbrt-v4")
    for line in (2, 9, 14, 20):
        r.add("import", "shape (obj)", "dropped", reason=f"referenced mesh file not found: {folder}/models/m{line}.obj; "
              "shape dropped", source=f"{folder}/scene.xml:{line}:1")
    r.add("import", "material 'a' (glass)", "dropped", param="id", reason="no rule for this glass parameter",
          source=f"{folder}/scene.xml:3:5")
    r.add("import", "material 'a' (glass)", "dropped", param="tint", reason="no rule for this glass parameter",
          source=f"{folder}/scene.xml:4:5")
    r.add("import", "sampler (sobol)", "approximated", reason="no Sobol sampler", source=f"{folder}/scene.xml:1:1")
    r.add("import", "material 'b' (disney)", "approximated", reason="a diffuse of its base colour",
          source=f"{folder}/scene.xml:30:1")
    r.add("import", "light (sky)", "approximated", param="gain", converter="luxcore.sky.sky2_gain",
          reason="sky2 is 55000 times as bright", source=f"{folder}/scene.xml:31:2")
    r.add("import", "material 'c' (matte)", "exact", source=f"{folder}/scene.xml:40:1")
    return r


def test_groups_put_what_changes_the_image_first_with_counts_and_relative_locations(tmp_path):
    folder = str(tmp_path / "in")
    assert _report(folder).summary() == "\n".join([
        f"{folder}/scene.xml (mitsuba-3 -> pbrt-v4): 1 exact, 0 converted, 3 approximated, 6 dropped",
        # tier 0 (the picture), whole elements: approximations, then drops
        "  scene.xml:30:1: approximated: material 'b' (disney): a diffuse of its base colour",
        "  dropped x4: shape (obj): referenced mesh file not found: ...; shape dropped",
        "      at scene.xml:2:1 models/m2.obj; scene.xml:9:1 models/m9.obj; scene.xml:14:1 models/m14.obj; ... 1 more",
        # tier 0, parameters
        "  scene.xml:31:2: approximated by luxcore.sky.sky2_gain: light (sky) parameter 'gain': sky2 is 55000 times as "
        "bright",
        "  scene.xml:4:5: dropped: material 'a' (glass) parameter 'tint': no rule for this glass parameter",
        # tier 1, render settings; tier 2, what no pixel shows (an id)
        "  scene.xml:1:1: approximated: sampler (sobol): no Sobol sampler",
        "  scene.xml:3:5: dropped: material 'a' (glass) parameter 'id': no rule for this glass parameter",
    ])


def test_groups_beyond_the_limit_are_counted_and_every_entry_is_one_line_in_verbose(tmp_path):
    r = _report(str(tmp_path / "in"))
    assert r.summary(max_groups=2).splitlines()[-1] == (
        "  ... 4 more kinds (4 entries) approximated or dropped (--report FILE or -v lists every entry)")
    assert r.entry_lines()[:2] == ["scene.xml:2:1: dropped: shape (obj): referenced mesh file not found: "
                                   "models/m2.obj; shape dropped",
                                   "scene.xml:9:1: dropped: shape (obj): referenced mesh file not found: "
                                   "models/m9.obj; shape dropped"]
    assert len(r.entry_lines()) == len(r.entries) == 10


def test_the_cli_summary_is_relative_and_verbose_lists_every_entry(tmp_path):
    res = subprocess.run([sys.executable, "-m", "transpiler", "convert", str(SCENES / "cornell-box.xml"), "--to",
                          "pbrt-v3", "-o", str(tmp_path / "o"), "-v", "--report", str(tmp_path / "r.json")],
                         capture_output=True, text=True, env=ENV)
    assert res.returncode == 0, res.stderr
    import json

    entries = json.loads((tmp_path / "r.json").read_text())["entries"]
    lines = res.stderr.splitlines()
    assert str(SCENES) + "/cornell-box.xml:" not in res.stderr  # locations are relative to the input's folder
    assert lines[2] == ("  cornell-box.xml:33:1: approximated: material 'gold' (conductor): pbrt-v3 metal is always "
                        "twosided; the source material was not")
    # the summary (a head, one line of expensive steps, 5 single-entry groups), every entry, the `wrote` line
    assert len(lines) == 1 + 1 + 5 + len(entries) + 1
    assert lines[7].startswith("cornell-box.xml:") and lines[-1].startswith("wrote ")


def test_juice_prints_the_disney_and_sky_approximations_first():
    scene = CORPUS / "LuxCoreRender__LuxCore/scenes/juice/render.cfg"
    if not scene.exists():
        pytest.skip("../shared/corpus is absent (LuxCore's juice scene)")
    from transpiler import api

    loaded = api.load(scene, allow_outside_assets=True)
    from transpiler.engine.exporter import Exporter
    from transpiler.engine.tables import load_table

    loaded.report.target_format = "pbrt-v3"
    Exporter(load_table("pbrt-v3"), loaded.tree, loaded.report, api.export_options()[0]).run()
    lines = loaded.report.summary().splitlines()
    assert lines[1] == ("  scene.scn:133:1: approximated: material 'Material140242585264008' (disney): the Disney BRDF "
                        "has no canonical counterpart yet; a diffuse of its base colour")
    assert lines[2].startswith("  scene.scn:22:1: approximated: light (sky2): LuxCore's Hosek-Wilkie sky2")
    sky = [i for i, ln in enumerate(lines) if "55000 times as bright" in ln]
    assert sky and sky[0] <= 8  # the sky's x55,000 within the first lines, above every drop
    assert not any("dropped" in ln for ln in lines[1:sky[0]])
    assert not any(str(scene.parent) in ln for ln in lines[1:])  # only the head names the input as given


def test_convert_help_says_what_each_argument_takes():
    res = subprocess.run([sys.executable, "-m", "transpiler", "convert", "--help"], capture_output=True, text=True,
                         env={**ENV, "COLUMNS": "200"})
    text = " ".join(res.stdout.split())
    assert "input the scene file to convert" in text
    assert "--to FORMAT the format to write: pbrt-v3, pbrt-v4, mitsuba-0.6, mitsuba-3, luxrender, luxcore" in text
    assert "--from FORMAT the input's format (default: detected" in text
    assert "-v, --verbose after the summary, every report entry on stderr" in text
