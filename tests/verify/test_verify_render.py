"""`transpiler verify` with real renderers (issue 6): the samples verify in both directions between
Mitsuba 3 and LuxCore, Bitterli's Mitsuba 0.6 scenes verify against the Mitsuba team's Mitsuba 3
versions, and the verifier fails a conversion made with a deliberately broken rule, naming the tile.

Each test runs the command line, as a user would, and prints the verdict line with its figures."""
from __future__ import annotations

import csv
import importlib.util
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import CORPUS, ROOT, SCENES

import transpiler

# Renders with Mitsuba 3 and LuxCore: slow, left out of the quick run (CONTRIBUTING.md).
pytestmark = [pytest.mark.slow, pytest.mark.skipif(
    any(importlib.util.find_spec(m) is None for m in ("mitsuba", "pyluxcore", "scipy")),
    reason="verify needs mitsuba, pyluxcore and scipy (pip install '.[verify]')")]


def verify(*args: str | Path) -> tuple[int, str, dict]:
    """Run `transpiler verify ARGS -q`; return the exit status, stdout and the JSON report."""
    argv = [str(a) for a in args]
    out = Path(argv[argv.index("-o") + 1])
    proc = subprocess.run([sys.executable, "-m", "transpiler", "verify", *argv, "-q"], capture_output=True,
                          text=True, timeout=1200)
    print(proc.stdout.strip())
    assert "Traceback" not in proc.stderr, proc.stderr
    report = json.loads((out / "verify.json").read_text()) if (out / "verify.json").exists() else {}
    return proc.returncode, proc.stdout, report


@pytest.fixture(scope="module")
def samples(tmp_path_factory) -> dict[tuple[str, str], Path]:
    """Both samples converted (with the bundled rules) to Mitsuba 3 and to LuxCore."""
    base = tmp_path_factory.mktemp("samples")
    out = {}
    for sample in ("cornell-box.xml", "cornell-box.pbrt"):
        for fmt in ("mitsuba-3", "luxcore"):
            path, _ = transpiler.convert(SCENES / sample, base / f"{sample}-{fmt}", fmt)
            out[sample, fmt] = path
    return out


@pytest.mark.parametrize("sample", ["cornell-box.xml", "cornell-box.pbrt"])
@pytest.mark.parametrize("source, target", [("mitsuba-3", "luxcore"), ("luxcore", "mitsuba-3")])
def test_the_samples_verify_between_mitsuba3_and_luxcore(samples, sample, source, target, tmp_path):
    # 16 seeds, not the default 8: the renders are not deterministic (LuxCore's threads), and with 8 the 90%
    # interval of a tile whose true difference is 2-3% (the plastic cube: glossy2 is not a layered plastic)
    # reached the +-5% band in about one run of four, an inconclusive verdict
    code, stdout, report = verify(samples[sample, source], "--to", target, "--seeds", "16", "-o", tmp_path / "v")
    assert code == 0 and report["verdict"] == "pass", stdout
    c = report["comparison"]
    assert c["seeds"] == 16 and report["settings"]["max_bounces"] == 9 and report["settings"]["spp"] == 128
    png = (tmp_path / "v" / "verify.png").read_bytes()
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    width, height = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    assert width > 3 * 64 * 4 and height > 64 * 4  # source, converted and the difference, side by side
    assert report["renderers"] == {"source": {"mitsuba-3": "Mitsuba 3", "luxcore": "LuxCore"}[source],
                                   "converted": {"mitsuba-3": "Mitsuba 3", "luxcore": "LuxCore"}[target]}


def _bitterli_pairs() -> list:
    pairs = CORPUS / "PAIRS.tsv"
    if not pairs.exists():
        return [pytest.param(None, None, marks=pytest.mark.skip(reason="../shared/corpus is absent"))]
    with open(pairs, newline="", encoding="utf-8") as f:
        rows = [r for r in csv.DictReader(f, delimiter="\t")
                if r["format_a"] == "mitsuba-0.5/0.6" and r["format_b"] == "mitsuba-3"
                and r["path_b"].startswith("gonsolo__bitterli/")]
    out = []
    for r in rows:
        present = r["a_refs_present"] in ("yes", "none-needed") and r["b_refs_present"] in ("yes", "none-needed")
        marks = () if present else pytest.mark.skip(reason=f"{r['scene']}: the scene's referenced files are absent")
        out.append(pytest.param(r["path_a"], r["path_b"], id=f"{r['scene']}:{r['path_a'].split('/')[0]}", marks=marks))
    return out


@pytest.mark.parametrize("ours, theirs", _bitterli_pairs())
def test_bitterli_mitsuba06_scenes_verify_against_the_mitsuba_teams_version(ours, theirs, tmp_path):
    """Mitsuba 0.6 has no renderer here, so the converted scene is judged against the Mitsuba 3 version of
    the same scene that the Mitsuba team published (gonsolo__bitterli)."""
    code, stdout, report = verify(CORPUS / ours, "--to", "mitsuba-3", "--reference", CORPUS / theirs,
                                  "-o", tmp_path / "v")
    assert code == 0 and report["verdict"] == "pass", stdout
    assert report["reference"] == str(CORPUS / theirs)


# ---------------------------------------------------------------- the verifier can fail

def _edit(rules: Path, file: str, after: str, old: str, new: str) -> None:
    """Replace the first `old` after the line holding `after` in rules/FILE (a deliberately broken rule)."""
    path = rules / file
    text = path.read_text()
    start = text.index(after)
    at = text.index(old, start)
    path.write_text(text[:at] + new + text[at + len(old):])


def _no_camera_mirror(rules: Path) -> None:
    """LuxCore: the mirrored pbrt camera's swapped screen window is not written."""
    text = (rules / "luxcore.yaml").read_text()
    broken = re.sub(r"screenwindow: \{canonical: to_world, type: floats, import: false, "
                    r"converter: luxcore\.values\.screenwindow,.*?\(measured\)\"\}",
                    'screenwindow: {drop: "broken on purpose"}', text, count=1, flags=re.S)
    assert broken != text
    (rules / "luxcore.yaml").write_text(broken)


def _light_doubled(rules: Path) -> None:
    """pbrt-v3: an area light's default `scale` becomes 2."""
    _edit(rules, "pbrt-v3.lights.yaml", "- native: diffuse", "default: 1, export_value", "default: 2, export_value")


def _roughness_unconverted(rules: Path) -> None:
    """pbrt-v3: metal's roughness taken as the microfacet alpha, without pbrt's remapping."""
    _edit(rules, "pbrt-v3.materials.yaml", "- native: metal",
          ",\n                      converter: common.roughness.pbrt3_to_alpha, args: [remaproughness]}", "}")


# A rough copper floor seen at a grazing angle with a ceiling light mirrored in it: its highlight's
# size is set by the roughness, so a roughness left unconverted shows in whole tiles, not a few pixels.
ROUGH_FLOOR = """LookAt 0 3 4  0 0 0  0 1 0
Camera "perspective" "float fov" [ 45 ]
Film "image" "integer xresolution" [ 64 ] "integer yresolution" [ 48 ]
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [ 8 8 8 ] "bool twosided" "true"
  Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ]
    "point P" [ -0.5 2 -1.5  0.5 2 -1.5  0.5 2 -0.5  -0.5 2 -0.5 ]
AttributeEnd
Material "metal" "float roughness" [ 0.05 ]
Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ] "point P" [ -4 0 -4  -4 0 4  4 0 4  4 0 -4 ]
WorldEnd
"""


@pytest.fixture(scope="module")
def rough_floor(tmp_path_factory) -> tuple[Path, Path]:
    """The rough floor scene (pbrt-v3) and its Mitsuba 3 conversion by the bundled rules."""
    base = tmp_path_factory.mktemp("floor")
    (base / "floor.pbrt").write_text(ROUGH_FLOOR)
    path, _ = transpiler.convert(base / "floor.pbrt", base / "m3", "mitsuba-3")
    return base / "floor.pbrt", path


@pytest.fixture(scope="module")
def pbrt_reference(tmp_path_factory) -> Path:
    """The pbrt-v3 sample converted to Mitsuba 3 by the bundled rules: what the broken conversions are
    judged against (pbrt-v3 itself has no renderer here)."""
    path, _ = transpiler.convert(SCENES / "cornell-box.pbrt", tmp_path_factory.mktemp("ref") / "m3", "mitsuba-3")
    return path


@pytest.mark.parametrize("breakage, scene, tiles", [
    (_no_camera_mirror, "box", {(r, c) for r in range(4) for c in (0, 3)}),  # the red and green walls swap
    (_light_doubled, "box", None),  # every tile doubles
    (_roughness_unconverted, "floor", {(r, c) for r in (1, 2, 3) for c in (1, 2)}),  # the highlight
], ids=["camera-mirror-removed", "light-doubled", "roughness-unconverted"])
def test_verify_fails_a_conversion_made_with_a_broken_rule(breakage, scene, tiles, pbrt_reference, rough_floor,
                                                           tmp_path):
    rules = tmp_path / "rules"
    shutil.copytree(ROOT / "rules", rules)
    breakage(rules)
    source, reference = (SCENES / "cornell-box.pbrt", pbrt_reference) if scene == "box" else rough_floor
    code, stdout, report = verify(source, "--to", "luxcore", "--reference", reference,
                                  "--rules", rules, "--size", "48", "--spp", "32", "--seeds", "6",
                                  "-o", tmp_path / "v")
    assert code == 1 and report["verdict"] == "fail", stdout
    worst = report["comparison"]["worst_tile"]
    assert f"tile (row {worst['row']}, col {worst['col']})" in stdout
    if tiles is not None:
        assert (worst["row"], worst["col"]) in tiles


@pytest.mark.parametrize("scene", ["box", "floor"])
def test_the_same_conversions_with_the_bundled_rules_are_not_failed(scene, pbrt_reference, rough_floor, tmp_path):
    """The control for the test above: the same scenes, settings and references, the rules unbroken."""
    source, reference = (SCENES / "cornell-box.pbrt", pbrt_reference) if scene == "box" else rough_floor
    code, stdout, report = verify(source, "--to", "luxcore", "--reference", reference,
                                  "--size", "48", "--spp", "32", "--seeds", "6", "-o", tmp_path / "v")
    assert report["verdict"] != "fail", stdout


def test_a_folder_verifies_scene_by_scene_with_a_table(samples, tmp_path):
    folder = tmp_path / "scenes"
    folder.mkdir()
    for fmt in ("mitsuba-3", "luxcore"):
        src = samples["cornell-box.xml", fmt].parent
        shutil.copytree(src, folder / fmt)
    proc = subprocess.run([sys.executable, "-m", "transpiler", "verify", str(folder), "--to", "mitsuba-3",
                           "--jobs", "2", "--size", "32", "--spp", "32", "-o", str(tmp_path / "out"), "-q"],
                          capture_output=True, text=True, timeout=1200)
    print(proc.stdout)
    lines = proc.stdout.strip().splitlines()
    assert lines[0].split()[:3] == ["scene", "from", "->"] and len(lines) == 4, proc.stdout + proc.stderr
    rows = {Path(line.split()[0]).parent.name: line for line in lines[2:]}
    assert set(rows) == {"mitsuba-3", "luxcore"}
    assert "mitsuba-3 -> mitsuba-3" in rows["mitsuba-3"] and "luxcore -> mitsuba-3" in rows["luxcore"]
    for sub in ("mitsuba-3__cornell-box", "luxcore__cornell-box"):
        assert json.loads((tmp_path / "out" / sub / "verify.json").read_text())["verdict"] in ("pass", "inconclusive")
    assert proc.returncode in (0, 3)
