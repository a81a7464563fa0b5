"""The Python API's gaps (issue 17, item 5): typed errors that name the file and no CLI flag, one report per
save, the rules folder as a parameter, py.typed, and the canonical tree's documentation in the package."""
from __future__ import annotations

import shutil
import zipfile

import pytest

import transpiler
from conftest import ROOT, SCENES
from transpiler.errors import ParseError, StrictError, TranspileError, UnknownFormat
from transpiler.formats import FORMATS

KNOWN = ", ".join(FORMATS)


@pytest.mark.parametrize("call", [
    lambda tmp: transpiler.convert(SCENES / "cornell-box.xml", tmp / "o", "blender"),
    lambda tmp: transpiler.load(SCENES / "cornell-box.xml", "blender"),
    lambda tmp: transpiler.save(transpiler.load(SCENES / "cornell-box.xml"), tmp / "o", "blender"),
])
def test_an_unknown_format_is_a_transpile_error_listing_the_formats(tmp_path, call):
    with pytest.raises(UnknownFormat) as info:
        call(tmp_path)
    assert isinstance(info.value, TranspileError) and isinstance(info.value, KeyError)
    assert str(info.value) == f"unknown format 'blender' (known: {KNOWN})"
    assert not (tmp_path / "o").exists()


def test_a_parse_error_names_the_file(tmp_path):
    missing = tmp_path / "gone.pbrt"
    with pytest.raises(ParseError) as info:
        transpiler.load(missing)
    assert str(info.value) == f"{missing}: input file not found"
    odd = tmp_path / "scene.txt"
    odd.write_text("x")
    with pytest.raises(ParseError) as info:
        transpiler.load(odd)
    assert str(info.value).startswith(f"{odd}: cannot tell the format of scene.txt")


def test_the_strict_error_names_no_command_line_flag(tmp_path):
    with pytest.raises(StrictError) as info:
        transpiler.convert(SCENES / "cornell-box.xml", tmp_path / "o", "pbrt-v3", strict=True)
    text = str(info.value)
    assert "--strict" not in text
    assert text == (f"{SCENES / 'cornell-box.xml'}:33:1: strict: approximated material 'gold' (conductor): pbrt-v3 "
                    "metal is always twosided; the source material was not (4 more)")
    assert [e.param for e in info.value.entries] == [None, "eta", "k", None, None]
    assert not (tmp_path / "o").exists()


def test_each_save_gets_its_own_report(tmp_path):
    scene = transpiler.load(SCENES / "cornell-box.xml")
    imported = scene.report.counts()
    transpiler.save(scene, tmp_path / "v3", "pbrt-v3")
    first = scene.report
    assert first.counts()["approximated"] == 5 and first.target_format == "pbrt-v3"
    transpiler.save(scene, tmp_path / "m3", "mitsuba-3")
    second = scene.report
    assert second is not first and second.target_format == "mitsuba-3"
    assert second.counts()["approximated"] == 0
    assert first.counts()["approximated"] == 5  # the first save's report is left as it was
    # both start from the load's entries
    assert [e for e in second.entries if e.stage == "import"] == [e for e in first.entries if e.stage == "import"]
    assert sum(1 for e in second.entries if e.stage == "import") == sum(imported.values())


def test_rules_is_a_parameter_of_load_save_and_convert(tmp_path):
    rules = tmp_path / "rules"
    shutil.copytree(ROOT / "rules", rules)
    table = rules / "pbrt-v3.materials.yaml"
    table.write_text(table.read_text().replace("      - native: metal\n", "      - native: metalx\n", 1))
    # the edited tables write pbrt-v3's metal under another name
    path, report = transpiler.convert(SCENES / "cornell-box.xml", tmp_path / "o", "pbrt-v3", rules=rules)
    assert "metalx" in path.read_text()
    path2, report2 = transpiler.convert(SCENES / "cornell-box.xml", tmp_path / "o2", "pbrt-v3")
    assert "metalx" not in path2.read_text()  # the bundled tables are untouched by the other call
    scene = transpiler.load(SCENES / "cornell-box.xml", rules=rules)
    assert scene.rules == rules.resolve()
    assert "metalx" in transpiler.save(scene, tmp_path / "o3", "pbrt-v3").read_text()  # save uses the scene's
    with pytest.raises(TranspileError) as info:
        transpiler.load(SCENES / "cornell-box.xml", rules=tmp_path / "nowhere")
    assert str(info.value) == f"{tmp_path / 'nowhere'}: rules: not a folder of rule tables"


def test_the_package_is_typed_and_documents_the_canonical_tree():
    from transpiler import resources

    assert (ROOT / "transpiler" / "py.typed").is_file()
    doc = resources.docs_dir() / "canonical.md"
    assert doc.read_text(encoding="utf-8").startswith("# The canonical scene tree")
    assert "docs/canonical.md" in transpiler.Scene.__doc__ and "docs_dir" in transpiler.api.__doc__


@pytest.mark.slow
def test_the_wheel_carries_py_typed_and_the_canonical_docs(tmp_path):
    import subprocess
    import sys

    src = tmp_path / "src"  # a copy, so that the build leaves no build/ or egg-info in the checkout
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(".git", "build", "*.egg-info", "__pycache__", "tests",
                                                             "benchmarks", "out", ".hypothesis", ".pytest_cache"))
    res = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(src)],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    [wheel] = tmp_path.glob("transpiler-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    assert {"transpiler/py.typed", "transpiler/data/docs/canonical.md"} <= names


def test_a_tree_changed_after_load_is_validated_again_by_save(tmp_path):
    scene = transpiler.load(SCENES / "cornell-box.pbrt")
    scene.tree["shapes"][0]["params"]["radius"] = float("nan")
    with pytest.raises(transpiler.TranspileError, match="is not finite .*before export"):
        transpiler.save(scene, tmp_path / "o", "mitsuba-3")
    assert not (tmp_path / "o").exists()


def test_convert_validates_the_tree_once_since_nothing_changes_it_between_load_and_save(tmp_path, monkeypatch):
    from transpiler import canonical

    stages = []
    real = canonical.validate
    monkeypatch.setattr(canonical, "validate", lambda tree, stage: (stages.append(stage), real(tree, stage))[1])
    transpiler.convert(SCENES / "cornell-box.pbrt", tmp_path / "a", "mitsuba-3")
    assert stages == ["after import"]
    transpiler.save(transpiler.load(SCENES / "cornell-box.pbrt"), tmp_path / "b", "mitsuba-3")
    assert stages == ["after import", "after import", "before export"]
    assert (tmp_path / "a" / "cornell-box.xml").read_bytes() == (tmp_path / "b" / "cornell-box.xml").read_bytes()
