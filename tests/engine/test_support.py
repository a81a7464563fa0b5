"""The support table (issue 17, item 2): what maps between two formats, generated from the rule tables by
transpiler/support.py, printed by `transpiler support` and kept in docs/support.md."""
from __future__ import annotations

import subprocess
import sys

import pytest

import transpiler
from conftest import ROOT, SCENES
from transpiler import support


def _row(source: str, target: str, cls: str, native: str) -> support.Row:
    [row] = [r for r in support.rows(source, target) if r.cls == cls and r.native == native and not r.when]
    return row


def test_docs_support_md_is_the_generated_table():
    """Regenerate with `transpiler support --markdown > docs/support.md` after editing a rule table."""
    assert (ROOT / "docs" / "support.md").read_text(encoding="utf-8") == support.markdown()


def test_rows_follow_the_import_rule_then_the_targets_export_rule():
    disney = _row("luxcore", "pbrt-v3", "material", "disney")
    assert (disney.canonical, disney.target, disney.status) == ("diffuse", "matte", "approximated")
    assert disney.reason == "the Disney BRDF has no canonical counterpart yet; a diffuse of its base colour"
    plastic = _row("mitsuba-0.6", "pbrt-v3", "material", "plastic")
    assert (plastic.status, plastic.target) == ("approximated", "(fallback)")
    assert "fallbacks.materials.plastic_to_substrate" in plastic.converters
    assert plastic.reason.startswith("pbrt-v3's plastic is not energy-conserving")
    dropped = _row("pbrt-v3", "mitsuba-3", "material", "disney")
    assert (dropped.status, dropped.reason, dropped.canonical) == ("dropped", "the Disney material has no counterpart "
                                                                   "yet", None)
    curve = _row("mitsuba-3", "pbrt-v4", "shape", "bsplinecurve")
    assert (curve.status, curve.reason) == ("dropped", "pbrt-v4 has no shape of this kind and no fallback for it")
    assert _row("pbrt-v3", "mitsuba-3", "filter", "mitchell").status == "exact"
    metal = _row("pbrt-v3", "mitsuba-3", "material", "metal")
    assert metal.status == "converted" and "common.roughness.pbrt3_to_alpha" in metal.converters
    # an approximation that depends on a value, and a parameter the target has no place for
    assert any(c.startswith("ext_ior differs: ") for c in metal.conditional)
    assert _row("mitsuba-3", "pbrt-v4", "material", "twosided").unexported == ["bsdf_back"]
    # a parameter the source never reads is listed, with its rule's reason
    assert _row("pbrt-v3", "mitsuba-3", "shape", "trianglemesh").lost == [
        "discarddegenerateUVs (a v3 loader option with no counterpart)"]


def test_the_table_agrees_with_a_conversion_report(tmp_path):
    """Every element the report of the sample Cornell box to pbrt-v3 approximates through a fallback is an
    approximated row of mitsuba-0.6 -> pbrt-v3."""
    scene = transpiler.load(SCENES / "cornell-box.xml")
    _, report = transpiler.convert(SCENES / "cornell-box.xml", tmp_path / "o", "pbrt-v3")
    fallbacks = {e.element for e in report.entries if e.converter and e.converter.startswith("fallbacks.")
                 and e.param is None and e.status == "approximated"}
    assert fallbacks == {"material 'plastic' (plastic)"}
    native = {m["id"]: m["native"]["type"] for m in scene.tree["materials"].values() if m.get("native")}
    assert _row("mitsuba-0.6", "pbrt-v3", "material", native["plastic"]).status == "approximated"


def test_the_command_prints_a_pair_every_pair_from_a_format_or_the_summary():
    def run(*args: str) -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "transpiler", "support", *args], capture_output=True, text=True,
                              env={"PYTHONPATH": str(ROOT)})

    pair = run("--from", "pbrt-v3", "--to", "mitsuba-3")
    c = support.counts(support.rows("pbrt-v3", "mitsuba-3"))
    assert pair.returncode == 0 and pair.stdout.splitlines()[0] == (
        f"pbrt-v3 -> mitsuba-3: {c['exact']} exact, {c['converted']} converted, {c['approximated']} approximated, "
        f"{c['dropped']} dropped")
    assert "    mitchell         exact        mitchell -> mitchell" in pair.stdout.splitlines()
    fan = run("--from", "luxcore")
    assert [ln.split(":")[0] for ln in fan.stdout.splitlines() if " -> " in ln and ln[0] != " "] == [
        f"luxcore -> {t}" for t in transpiler.formats.FORMATS]
    summary = run()
    v3 = support.counts(support.rows("pbrt-v3", "pbrt-v3"))
    assert summary.stdout.splitlines()[2].split()[:8] == ["pbrt-v3", str(v3["exact"]), "/", str(v3["converted"]), "/",
                                                          str(v3["approximated"]), "/", str(v3["dropped"])]
    assert len(summary.stdout.splitlines()) == 2 + len(transpiler.formats.FORMATS)
    assert run("--from", "blender").returncode == 2


@pytest.mark.parametrize("source", list(transpiler.formats.FORMATS))
def test_every_type_of_every_table_gets_one_status(source):
    for target in transpiler.formats.FORMATS:
        rs = support.rows(source, target)
        assert rs and all(r.status in ("exact", "converted", "approximated", "dropped") for r in rs)
        assert all(r.reason for r in rs if r.status in ("approximated", "dropped"))


def test_the_readme_shows_the_current_summary_and_links_the_table():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "[docs/support.md](docs/support.md)" in readme
    formats = list(transpiler.formats.FORMATS)
    for s in formats:
        cells = " | ".join(" / ".join(str(support.counts(support.rows(s, t)).get(k, 0))
                                      for k in ("exact", "converted", "approximated", "dropped")) for t in formats)
        assert f"| {s} | {cells} |" in readme, s
    # and the other things issue 17 puts there: the quick test run beside the full one, batch and Dask
    assert 'python -m pytest tests -m "not slow"' in readme and "pip install '.[test]' && python -m pytest tests" in readme
    assert "transpiler convert DIR --to FORMAT -o OUTDIR --jobs N" in readme and "client.get_executor()" in readme
