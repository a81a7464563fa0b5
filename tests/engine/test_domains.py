"""Values outside their domain are clamped with a report entry at their source line, never refused and
never NaN (issue 7 item 3): by the converters (fov, gaussian alpha, a light without direction) and by the
canonical domain table rules/canonical.domains.yaml (values a plain rename carries, such as an IOR or a
spot cone), for every target."""
from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

import transpiler
from transpiler.engine import domains
from transpiler.lint import lint

EDGE = """LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective" "float fov" [0]
PixelFilter "gaussian" "float alpha" [0]
Film "image" "integer xresolution" [64] "integer yresolution" [48]
Integrator "path" "integer maxdepth" [-7]
WorldBegin
AttributeBegin
  Translate 0 0 -1
  LightSource "spot" "point from" [1 1 1] "point to" [1 1 1] "float coneangle" [200]
AttributeEnd
AttributeBegin
  Material "glass" "float index" [-1.5]
  Shape "sphere" "float radius" [1]
AttributeEnd
WorldEnd
"""


@pytest.fixture()
def edge(tmp_path: Path) -> Path:
    src = tmp_path / "edge.pbrt"
    src.write_text(EDGE)
    return src


def _approximated(report: dict) -> dict[tuple[str, str | None], dict]:
    return {(e["element"], e.get("param")): e for e in report["entries"] if e["status"] == "approximated"}


@pytest.mark.parametrize("target", ["mitsuba-3", "pbrt-v4", "luxcore", "mitsuba-0.6", "luxrender"])
def test_out_of_domain_values_are_clamped_and_reported_with_their_line(edge: Path, tmp_path: Path, target: str) -> None:
    out, rep = tmp_path / "out", tmp_path / "report.json"
    res = subprocess.run([sys.executable, "-m", "transpiler", "convert", str(edge), "--to", target, "-o", str(out),
                          "--report", str(rep), "-q"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    found = _approximated(json.loads(rep.read_text()))
    expect = {("camera (perspective)", "fov"): (2, "outside [1e-09, 179.999]"),
              ("filter (gaussian)", "alpha"): (3, "default alpha 2"),
              ("light (spot)", "from"): (9, "default direction (0, 0, 1)"),
              ("light (spot)", "coneangle"): (9, "[0, 180]"),
              ("material (dielectric)", "index"): (12, "<= 0 becomes 1")}
    for key, (line, words) in expect.items():
        assert key in found, f"no approximated entry for {key}: {sorted(found)}"
        assert found[key]["source"].startswith(f"{edge}:{line}:"), found[key]["source"]
        assert words in found[key]["reason"]
    for f in out.rglob("*"):
        if f.is_file() and f.suffix in (".xml", ".pbrt", ".scn", ".cfg", ".lxs", ".lxm", ".lxo"):
            text = f.read_text()
            assert not re.search(r"\b(nan|inf|infinity)\b", text, re.IGNORECASE), f"{f.name} has a NaN or inf"


def test_clamped_values_are_the_stated_ones(edge: Path) -> None:
    scene = transpiler.load(edge)
    tree = scene.tree
    assert tree["camera"]["params"]["fov"] == pytest.approx(1e-9 * 64 / 48)  # 1e-9 on the shorter axis (pbrt)
    assert tree["filter"]["params"]["stddev"] == 0.5
    spot = tree["lights"][0]["params"]
    assert spot["cutoff_angle"] == 180.0
    import numpy as np

    m = np.asarray(spot["to_world"], dtype=float)
    assert m[:3, 2].tolist() == [0.0, 0.0, 1.0] and m[:3, 3].tolist() == [1.0, 1.0, 0.0]  # +z is the direction
    glass = next(m for m in tree["materials"].values() if m["type"] == "dielectric")
    assert glass["params"]["int_ior"] == 1.0
    assert tree["integrator"]["params"]["max_bounces"] == 0  # pbrt-v3 breaks at bounces >= maxDepth


def test_mitsuba3_renders_the_clamped_scene(edge: Path, tmp_path: Path) -> None:
    """Mitsuba 3 refuses a negative IOR and a g of 1; the clamped scene loads and renders finite pixels."""
    mi = pytest.importorskip("mitsuba")
    out = tmp_path / "out"
    transpiler.convert(edge, out, "mitsuba-3")
    mi.set_variant("scalar_rgb")
    import numpy as np

    img = np.array(mi.render(mi.load_file(str(out / "edge.xml")), spp=2))
    assert np.all(np.isfinite(img))


@pytest.mark.parametrize("integrator, depth, bounces", [("path", -1, -1), ("path", -9, -1), ("simplepath", -2, -1),
                                                         ("volpath", -3, 0), ("path", 7, 7)])
def test_pbrt4_negative_maxdepth(tmp_path: Path, integrator: str, depth: int, bounces: int) -> None:
    """pbrt-v4 path/simplepath/lightpath end a path at depth++ == maxDepth (a negative one: unlimited),
    volpath at depth++ >= maxDepth (a negative one: emission only), src/pbrt/cpu/integrators.cpp."""
    src = tmp_path / "d.pbrt"
    src.write_text(f'Integrator "{integrator}" "integer maxdepth" [{depth}]\nCamera "perspective"\nWorldBegin\n')
    assert transpiler.load(src, "pbrt-v4").tree["integrator"]["params"]["max_bounces"] == bounces


def test_clamp_keeps_kinds_and_skips_what_it_cannot_know() -> None:
    assert domains.clamp("material", "dielectric", "int_ior", 1.5) == (1.5, None)
    v, why = domains.clamp("material", "conductor", "alpha_u", [-0.5, 0.25])
    assert v == [0.0, 0.25] and "alpha_u" in why
    v, why = domains.clamp("medium", "homogeneous", "g", {"rgb": [1.0, -1.0, 0.5]})
    assert v == {"rgb": [0.999999, -0.999999, 0.5]} and "hg.cpp" in why
    v, why = domains.clamp("integrator", "path", "max_bounces", -5)
    assert v == -1 and isinstance(v, int) and why
    assert domains.clamp("medium", "homogeneous", "sigma_a", {"rgb": [-1.0, 0.5, 2.0]})[0] == {"rgb": [0.0, 0.5, 2.0]}
    assert domains.clamp("sampler", "independent", "sample_count", 0)[0] == 1
    tex = {"texture": "t1"}
    assert domains.clamp("material", "diffuse", "alpha", tex) == (tex, None)
    assert domains.clamp("material", "dielectric", "int_ior", {"named": "glass-BK7"})[1] is None
    assert domains.clamp("shape", "sphere", "radius", -1.0) == (-1.0, None)  # no domain stated: unchanged
    assert domains.clamp("material", "conductor", "eta", 0.0) == (0.0, None)  # eta 0, k 1: a perfect mirror
    assert domains.clamp("material", "hair", "eta", -1.55)[0] == 1.0
    assert all(math.isfinite(b.get(k, 0)) for t in domains._table(str(domains.rules_dir())).values()
               for ps in t.values() for b in ps.values() for k in ("min", "max", "above", "otherwise"))


def test_bounded_lists_what_clamp_would_look_up() -> None:
    """The importer skips `clamp` for a parameter `bounded` does not name: the two must agree on every entry."""
    table = {"material": {"*": {"alpha": {"min": 0, "why": "any material"}, "eta": {"min": 1, "why": "any"}},
                          "conductor": {"eta": {"min": 0, "why": "a conductor's own"}}}}
    assert domains.bounded("material", "conductor", table) == {
        "alpha": {"min": 0, "why": "any material"}, "eta": {"min": 0, "why": "a conductor's own"}}
    assert domains.bounded("material", "diffuse", table) == table["material"]["*"]
    assert domains.bounded("shape", "sphere", table) == {}
    real = domains.current_table()
    for cls, types in real.items():
        for ctype in types:
            for param in {p for t in types.values() for p in t}:
                assert (param in domains.bounded(cls, ctype, real)) == (domains.bounds(cls, ctype, param, real) is not None)


def test_lint_checks_the_domain_table(tmp_path: Path) -> None:
    bad = tmp_path / "rules"
    bad.mkdir()
    (bad / domains.DOMAINS_FILE).write_text(
        "light:\n  spot:\n    cutoff_angle: {min: 200, max: 180, why: 'a spot cone half-angle'}\n"
        "    beam_width: {mn: 0, why: 'a spot cone half-angle'}\n"
        "lamp:\n  spot:\n    x: {min: 0, why: 'not a canonical class'}\n")
    problems = lint(bad)
    assert any("lamp" in p for p in problems), problems
    assert any("'mn' was unexpected" in p for p in problems), problems
    assert all(re.match(r".*canonical\.domains\.yaml:\d+:\d+: ", p) for p in problems), problems
    assert lint(Path(transpiler.__file__).parent.parent / "rules") == []


def test_a_blackbody_at_or_below_zero_kelvin_imports_black() -> None:
    """Planck's law is 0 at T = 0 and negative below: every reader's blackbody comes in as scale 0, reported."""
    from transpiler.converters import get

    for name, raw in (("mitsuba_0_6.mitsuba_blackbody", [0.0, 3.0]), ("mitsuba_3.mitsuba3_blackbody", -20.0),
                      ("pbrt_v3.pbrt3_blackbody_to_planck", [-1.0, 1.0]), ("pbrt_v4.core.pbrt4_blackbody", 0.0),
                      ("luxcore.values.blackbody", 0.0)):
        r = get(name).func(raw)
        assert r.value == {"blackbody": 1.0, "scale": 0.0}, (name, r)
        assert "emits nothing" in r.reason
    hot = get("mitsuba_0_6.mitsuba_blackbody").func([1e9])
    assert hot.value == {"blackbody": 1e7, "scale": 1.0} and "lowered" in hot.reason
