"""`transpiler lint`: the shipped tables are valid; a misspelled converter or a
parameter rule outside the schema is reported with file and line, exit 1."""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def lint(directory: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "transpiler", "lint", str(directory)], capture_output=True, text=True)


def test_shipped_rules_are_valid():
    res = lint(ROOT / "rules")
    assert res.returncode == 0, res.stderr


def test_misspelled_converter_is_located(tmp_path):
    shutil.copy(ROOT / "rules" / "pbrt-v3.materials.yaml", tmp_path / "pbrt-v3.materials.yaml")
    p = tmp_path / "pbrt-v3.materials.yaml"
    lines = p.read_text().split("\n")
    n = next(i for i, l in enumerate(lines) if "common.roughness.pbrt3_to_alpha" in l)
    lines[n] = lines[n].replace("common.roughness.pbrt3_to_alpha", "roughness.pbrt3_to_alfa")
    p.write_text("\n".join(lines))
    res = lint(tmp_path)
    assert res.returncode == 1
    assert f"pbrt-v3.materials.yaml:{n + 1}:" in res.stderr and "roughness.pbrt3_to_alfa" in res.stderr


def test_parameter_rule_outside_the_schema_is_located(tmp_path):
    p = tmp_path / "pbrt-v3.yaml"
    p.write_text("format: pbrt-v3\nclasses:\n  material:\n    rules:\n      - native: matte\n        canonical: diffuse\n"
                 "        params:\n          Kd: {canonical: reflectance, colour: red}\n")
    res = lint(tmp_path)
    assert res.returncode == 1
    assert "pbrt-v3.yaml:8:" in res.stderr and "colour" in res.stderr


def test_exported_parameter_needs_an_invertible_converter(tmp_path):
    p = tmp_path / "pbrt-v3.yaml"
    p.write_text("format: pbrt-v3\nclasses:\n  material:\n    rules:\n      - native: matte\n        canonical: diffuse\n"
                 "        params:\n          Kd: {canonical: reflectance, converter: common.color.rgb_luminance}\n")
    res = lint(tmp_path)
    assert res.returncode == 1 and "pbrt-v3.yaml:8:" in res.stderr and "no inverse" in res.stderr
