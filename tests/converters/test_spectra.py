"""Named spectra and blackbodies reduced to RGB through the tabulated CIE 1931 observer (issue 7 item 5):
expected values computed here independently of converters/common/color.py and spectrum.py (a direct trapezoid of the raw
tables), the white point, the step knob, the reverse pick and the shipped data."""
from __future__ import annotations

import csv
import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

import transpiler
from transpiler.converters import Approx
from transpiler.converters.common import color
from transpiler.converters.common import spectrum
from transpiler.converters.pbrt_v4.materials import GLASS_ND

DATA = Path(spectrum.__file__).resolve().parent.parent / "data"
ROOT = Path(__file__).resolve().parents[2]
# XYZ -> linear sRGB (IEC 61966-2-1 / Rec.709, D65), the 6-digit matrix of pbrt-v3 and Mitsuba
M = np.array([[3.240479, -1.537150, -0.498535], [-0.969256, 1.875991, 0.041556], [0.055648, -0.204043, 1.057311]])


def _cie() -> tuple[np.ndarray, np.ndarray]:
    with open(DATA / "cie1931_2deg_1nm.csv", newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#") and r[0] != "nm"]
    a = np.array(rows, dtype=float)
    return a[:, 0], a[:, 1:]


def _raw(name: str) -> tuple[np.ndarray, np.ndarray]:
    e = json.loads((DATA / "named_spectra.json").read_text())["spectra"][name]
    return np.array(e["nm"]), np.array(e["value"])


def _d65() -> tuple[np.ndarray, np.ndarray]:
    with open(DATA / "cie_d65_5nm.csv", newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#") and r[0] != "nm"]
    a = np.array(rows, dtype=float)
    return a[:, 0], a[:, 1]


def _trapezoid_rgb(values_on_1nm: np.ndarray, d65: bool = False) -> np.ndarray:
    """On the CIE table's own 1 nm grid. Emission (and white E): XYZ = int(S cmf) / int(ybar), then the matrix.
    Reflectance (d65): XYZ = int(S D65 cmf) / int(D65 ybar), the RGB divided by that of a flat 1."""
    lam, cmf = _cie()
    if d65:
        cmf = cmf * np.interp(lam, *_d65())[:, None]
    xyz = np.trapezoid(values_on_1nm[:, None] * cmf, dx=1.0, axis=0) / np.trapezoid(cmf[:, 1], dx=1.0)
    if d65:
        return (M @ xyz) / (M @ (np.trapezoid(cmf, dx=1.0, axis=0) / np.trapezoid(cmf[:, 1], dx=1.0)))
    return M @ xyz


def _planck(lam_nm: np.ndarray, T: float) -> np.ndarray:
    h, c, k = 6.62607004e-34, 2.99792458e8, 1.38064852e-23
    lam = lam_nm * 1e-9
    return 2 * h * c * c / lam ** 5 / np.expm1(h * c / (lam * k * T)) * 1e-9


def test_cie_table_is_the_standard():
    lam, cmf = _cie()
    assert lam[0] == 360 and lam[-1] == 830 and len(lam) == 471 and np.all(np.diff(lam) == 1)
    # CIE 1931 2-degree values (CIE 15:2004 Table T.4)
    assert cmf[lam == 555][0, 1] == pytest.approx(1.0, abs=1e-6)
    assert cmf[lam == 360][0].tolist() == pytest.approx([0.0001299, 0.000003917, 0.0006061], rel=1e-4)
    assert cmf[lam == 600][0, 0] == pytest.approx(1.0622, rel=1e-4)
    assert cmf[lam == 450][0, 2] == pytest.approx(1.7721, rel=1e-4)
    np.testing.assert_array_equal(color.CMF, cmf)
    # D65 is 100 at 560 nm; its XYZ white through the table is (0.95047, 1, 1.08883) (CIE 15)
    lam5 = np.arange(360, 831, 1.0)
    w = color.d65(lam5)[:, None] * cmf
    white = np.trapezoid(w, axis=0) / np.trapezoid(w[:, 1])
    np.testing.assert_allclose(white, (0.95047, 1.0, 1.08883), atol=2e-4)


@pytest.mark.parametrize("name", ["metal-Cu-eta", "metal-Cu-k", "metal-Au-eta", "metal-Au-k", "metal-Ag-k",
                                  "metal-Cr-eta", "metal-CuZn-eta"])
def test_named_rgb_is_the_trapezoid_of_the_raw_table(name):
    lam, _ = _cie()
    nm, v = _raw(name)
    s = np.interp(lam, nm, v, left=0.0, right=0.0)
    np.testing.assert_allclose(spectrum.named_rgb(name, 1.0), np.maximum(_trapezoid_rgb(s, d65=True), 0), rtol=1e-9)
    np.testing.assert_allclose(spectrum.named_rgb(name, 1.0, "E"), np.maximum(_trapezoid_rgb(s), 0), rtol=1e-9)


def test_named_rgb_exact_values():
    np.testing.assert_allclose(spectrum.named_rgb("metal-Cu-eta"), (0.1044943986, 0.9781712472, 1.2046721070), rtol=1e-9)
    np.testing.assert_allclose(spectrum.named_rgb("metal-Cu-k"), (3.2733339990, 2.5923517470, 2.3692463250), rtol=1e-9)
    np.testing.assert_allclose(spectrum.named_rgb("metal-Au-eta"), (0.0800504284, 0.4046552778, 1.5613544190), rtol=1e-9)
    np.testing.assert_allclose(spectrum.named_rgb("metal-Au-k"), (3.3904620490, 2.5037723790, 1.7708932860), rtol=1e-9)
    # white E (Mitsuba 3 RGB variants): the same files reduced by tunabrain/tungsten (ComplexIorData.hpp) agree to 1e-4
    np.testing.assert_allclose(spectrum.named_rgb("metal-Cu-eta", white="E"), (0.2004152646, 0.9240469331, 1.1022124570),
                               rtol=1e-9)
    np.testing.assert_allclose(spectrum.named_rgb("metal-Au-eta", white="E"), (0.1431189557, 0.3749570432, 1.4424785571),
                               rtol=1e-4)
    # a flat IOR is grey (D65), not tinted (E)
    np.testing.assert_allclose(color.reduce_rgb([[300, 1.5], [900, 1.5]]), (1.5, 1.5, 1.5), atol=1e-12)
    eta, k = spectrum.conductor_rgb("metal-Cu-k").value
    np.testing.assert_array_equal(eta, spectrum.named_rgb("metal-Cu-eta"))
    np.testing.assert_array_equal(k, spectrum.named_rgb("metal-Cu-k"))


@pytest.mark.parametrize("T", [2700.0, 6500.0])
def test_blackbody_rgb_is_the_trapezoid_of_planck(T):
    lam, _ = _cie()
    expected = _trapezoid_rgb(_planck(lam, T))
    got = spectrum.blackbody_rgb({"blackbody": T, "scale": 2.0}, 1.0)
    assert isinstance(got, Approx) and "blackbody" in got.reason
    np.testing.assert_allclose(got.value, 2.0 * expected, rtol=1e-9)


def test_blackbody_rgb_exact_values_and_chromaticity():
    np.testing.assert_allclose(spectrum.blackbody_rgb(2700.0).value, (314.19258864, 130.49023639, 31.1555881), rtol=1e-8)
    np.testing.assert_allclose(spectrum.blackbody_rgb(6500.0).value, (43918.64024017, 41407.77998501, 43585.03319655),
                               rtol=1e-8)
    # on the Planckian locus: 6500 K at (x, y) = (0.3135, 0.3236), 2700 K at (0.4599, 0.4106) (CIE 15)
    for T, xy in ((6500.0, (0.3135, 0.3236)), (2700.0, (0.4599, 0.4106))):
        xyz = np.linalg.solve(M, spectrum.blackbody_rgb(T).value)
        assert xyz[:2] / xyz.sum() == pytest.approx(xy, abs=5e-4)
    # Y of blackbody 6500 K, scale 1, is int(B ybar) / int(ybar) = 4.21e4 (Mitsuba 3 src/spectra/blackbody.cpp)
    assert float(color.LUMA @ spectrum.blackbody_rgb(6500.0).value) == pytest.approx(4.21e4, rel=0.01)
    # the extremes of the domain stay finite
    for T in (100.0, 1e5):
        assert np.all(np.isfinite(spectrum.blackbody_rgb(T).value))


@pytest.mark.parametrize("step", [0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 7.3])
def test_flat_white(step):
    flat = [[300.0, 1.0], [900.0, 1.0]]
    np.testing.assert_allclose(color.spectrum_to_rgb(flat, step_nm=step).value, (1, 1, 1), atol=1e-4)
    np.testing.assert_allclose(color.reduce_rgb(flat, step_nm=step), (1, 1, 1), atol=1e-12)
    # emission: equal-energy white, Y = 1 (Mitsuba 3 RGB variants; src/core/properties.cpp)
    e = color.reduce_rgb(flat, illuminant=True, step_nm=step)
    assert float(color.LUMA @ e) == pytest.approx(1.0, abs=2e-4)
    np.testing.assert_allclose(e, (1.2048, 0.9483, 0.9089), atol=5e-4 if step <= 5 else 2e-3)


def test_step_knob_error_decreases():
    assert spectrum.STEP_NM == color.STEP_NM == 1.0
    for which in ("metal-Cu-eta", "metal-Cu-k", "metal-Au-eta", "metal-Au-k", "blackbody-2700", "blackbody-6500"):
        errors = [spectrum.step_error(which, h) for h in (20.0, 10.0, 5.0, 1.0)]
        assert all(a > b for a, b in zip(errors, errors[1:])), (which, errors)
        assert errors[-1] < 3e-5  # the default step's error (module docstring table)
    with pytest.raises(ValueError):
        color.grid(0.0)
    with pytest.raises(ValueError):
        spectrum.named_rgb("metal-Cu-eta", float("nan"))


def test_every_named_spectrum_is_sane():
    for name in spectrum.NAMED_SPECTRA:
        rgb = spectrum.named_rgb(name)
        assert rgb.shape == (3,) and np.all(np.isfinite(rgb)), name
        assert np.all(rgb >= 0) and np.all(rgb < 25), (name, rgb)
        assert spectrum.named_source(name)
    for key in spectrum.CONDUCTOR_NAMES + spectrum.PBRT4_ONLY:
        eta, k = spectrum.conductor_rgb(key).value
        assert np.all(np.isfinite(eta)) and np.all(np.isfinite(k))
    for g in spectrum.GLASS_NAMES:
        assert np.all((spectrum.glass_rgb(g).value > 1.4) & (spectrum.glass_rgb(g).value < 2.0)), g
        # the table at the d line is the catalogue n_d pbrt_v4.materials writes for a one-number IOR
        assert spectrum.glass_ior(g) == pytest.approx(GLASS_ND[g], abs=2e-3), g
    assert set(spectrum.GLASS_NAMES) == set(GLASS_ND)
    # every Mitsuba preset (data/ior/*.spd) is a canonical named conductor
    for preset in ("a-C", "Ag", "AlAs_palik", "Cu2O", "d-C", "Na_palik", "Se-e", "TiO2-e_palik", "V_palik", "W"):
        assert spectrum.conductor_key(preset) in spectrum.MITSUBA_MATERIAL
    assert spectrum.MITSUBA_MATERIAL["Na"] == "Na_palik"


def test_reverse_pick_cu_au():
    for metal, white in (("Cu", "D65"), ("Au", "D65"), ("Ag", "D65"), ("Al", "D65"), ("CuZn", "D65"),
                         ("Cu", "E"), ("Au", "E")):
        eta, k = spectrum.conductor_rgb(metal, white=white).value
        got = spectrum.conductor_to_named({"rgb": list(eta)}, {"rgb": list(k)}, "eta", None, "pbrt-v4")
        assert isinstance(got, Approx) and got.value == {"named": f"metal-{metal}-eta"}, metal
        assert f"nearest the named conductor {metal}" in got.reason
        got_k = spectrum.conductor_to_named({"rgb": list(eta)}, {"rgb": list(k)}, "k", None, "pbrt-v4")
        assert got_k.value == {"named": f"metal-{metal}-k"}
    # a hand-typed copper (1.4% away) is still copper; a made-up metal keeps its RGB and says how far the nearest is
    key, d = spectrum.nearest_conductor({"rgb": [0.2, 0.9, 1.1]}, {"rgb": [3.9, 2.4, 2.1]})
    assert key == "Cu" and d < spectrum.PICK_TOLERANCE
    kept = spectrum.conductor_to_named({"rgb": [0.5, 0.5, 0.9]}, {"rgb": [1.9, 2.4, 2.1]}, "eta", None, "pbrt-v4")
    assert isinstance(kept, Approx) and kept.value == {"rgb": [0.5, 0.5, 0.9]} and "kept" in kept.reason
    # grey values, names and textures pass unchanged
    assert spectrum.conductor_to_named(0.0, 1.0, "k", None, "pbrt-v4") == 1.0
    assert spectrum.conductor_to_named({"named": "metal-Cu-eta"}, {"named": "metal-Cu-k"}, "eta", None, "x") == \
        {"named": "metal-Cu-eta"}


def test_pbrt4_export_picks_the_named_metal(tmp_path):
    (tmp_path / "in.xml").write_text(
        '<scene version="3.0.0"><bsdf type="conductor" id="x"><rgb name="eta" value="0.2, 0.9, 1.1"/>'
        '<rgb name="k" value="3.9, 2.4, 2.1"/></bsdf><shape type="sphere"><ref id="x"/></shape></scene>')
    out, report = transpiler.convert(tmp_path / "in.xml", tmp_path / "o", "pbrt-v4")
    text = out.read_text()
    assert '"spectrum eta" "metal-Cu-eta" "spectrum k" "metal-Cu-k"' in text
    e = next(e for e in report.entries if e.converter == "pbrt_v4.materials.conductor_eta_to_pbrt4")
    assert e.status == "approximated" and "relative RMS 1.39%" in e.reason


def test_pbrt4_brass_round_trip(tmp_path):
    (tmp_path / "in.pbrt").write_text(
        'Film "rgb" "integer xresolution" 8 "integer yresolution" 8\nCamera "perspective"\nWorldBegin\n'
        'Material "conductor" "spectrum eta" "metal-CuZn-eta" "spectrum k" "metal-CuZn-k"\nShape "sphere"\n')
    out, _ = transpiler.convert(tmp_path / "in.pbrt", tmp_path / "o", "pbrt-v4")
    assert '"spectrum eta" "metal-CuZn-eta" "spectrum k" "metal-CuZn-k"' in out.read_text()


def test_data_files_ship_in_the_wheel():
    conf = tomllib.loads((ROOT / "pyproject.toml").read_text())
    patterns = conf["tool"]["setuptools"]["package-data"]["transpiler"]
    for f in ("cie1931_2deg_1nm.csv", "cie_d65_5nm.csv", "named_spectra.json"):
        assert (DATA / f).is_file()
        assert any(Path("converters/data", f).match(p) for p in patterns), f
    assert math.isfinite(float(color._D65[:, 1].max()))


@pytest.mark.parametrize("target", ["mitsuba-3", "mitsuba-0.6"])
def test_mitsuba_export_picks_the_preset(tmp_path, target):
    eta, k = spectrum.conductor_rgb("Au").value
    (tmp_path / "in.xml").write_text(
        '<scene version="3.0.0">'
        f'<bsdf type="conductor" id="x"><rgb name="eta" value="{", ".join(map(str, eta))}"/>'
        f'<rgb name="k" value="{", ".join(map(str, k))}"/></bsdf>'
        '<bsdf type="conductor" id="y"><rgb name="eta" value="0.5, 0.5, 0.9"/><rgb name="k" value="1.9, 2.4, 2.1"/></bsdf>'
        '<shape type="sphere"><ref id="x"/></shape><shape type="sphere"><ref id="y"/></shape></scene>')
    out, report = transpiler.convert(tmp_path / "in.xml", tmp_path / "o", target)
    text = out.read_text()
    assert '<string name="material" value="Au"/>' in text and '<rgb name="eta" value="0.5, 0.5, 0.9"/>' in text
    e = next(e for e in report.entries if e.converter == "common.spectrum.material_to_mitsuba")
    assert e.status == "approximated" and "the reduction of Mitsuba's Au preset" in e.reason
    # an RGB only near a preset (a hand-typed copper, 1.4%) is rendered as given by Mitsuba's RGB variants: kept
    assert not spectrum.picks_named({"rgb": [0.2, 0.9, 1.1]}, {"rgb": [3.9, 2.4, 2.1]})
    assert not spectrum.picks_named(*(list(x) for x in spectrum.conductor_rgb("Au", white="E").value))


def test_mitsuba_material_names():
    f = spectrum.mitsuba_material
    assert f("Cu_palik") == ({"named": "metal-Cu_palik-eta"}, {"named": "metal-Cu_palik-k"})
    assert f("none") == (0.0, 1.0)
    assert spectrum.material_to_mitsuba({"named": "metal-Na-eta"}, {"named": "metal-Na-k"}) == "Na_palik"
    assert spectrum.material_to_mitsuba({"named": "metal-a-C-eta"}, {"named": "metal-a-C-k"}) == "a-C"
    assert spectrum.material_to_mitsuba(0.0, 1.0) == "none"
