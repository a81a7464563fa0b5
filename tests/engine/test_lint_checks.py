"""`transpiler lint` finds the rule author's mistakes that load without error (transpiler/lint_checks.py): one test
per mistake, each a copy of a real table with the mistake injected (or a minimal table), asserting the exact
`file:line:col: message` line."""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from transpiler.lint import lint

ROOT = Path(__file__).resolve().parents[2]
RULES = ROOT / "rules"
VOCAB = "transpiler/schemas/canonical.names.json, explained in docs/canonical.md"


def _copy(tmp_path: Path, fmt: str) -> Path:
    """The real tables of one format in a fresh folder."""
    for p in sorted(RULES.glob(f"{fmt}*.yaml")):
        if p.stem == fmt or p.stem.startswith(fmt + "."):
            shutil.copy(p, tmp_path / p.name)
    return tmp_path


def _edit(path: Path, old: str, new: str, nth: int = 0) -> int:
    """Replace `old` by `new` on the `nth` line holding it; the 1-based number of that line."""
    lines = path.read_text(encoding="utf-8").split("\n")
    n = [i for i, ln in enumerate(lines) if old in ln][nth]
    lines[n] = lines[n].replace(old, new)
    path.write_text("\n".join(lines), encoding="utf-8")
    return n + 1


def _line(path: Path, text: str, nth: int = 0) -> int:
    """The 1-based number of the `nth` line of `path` holding `text`."""
    return [i for i, ln in enumerate(path.read_text(encoding="utf-8").split("\n"), 1) if text in ln][nth]


def test_real_rules_lint_clean() -> None:
    assert lint(RULES) == []


def test_misspelt_canonical_parameter(tmp_path: Path) -> None:
    d = _copy(tmp_path, "pbrt-v3")
    p = d / "pbrt-v3.materials.yaml"
    n = _edit(p, "Kd: {canonical: reflectance,", "Kd: {canonical: reflectanse,")
    assert lint(d) == [f"{p}:{n}:1: 'reflectanse' is no parameter of canonical material 'diffuse' ({VOCAB}); "
                       "did you mean 'reflectance'?"]


def test_misspelt_canonical_type(tmp_path: Path) -> None:
    d = _copy(tmp_path, "pbrt-v3")
    p = d / "pbrt-v3.materials.yaml"
    n = _line(p, "native: matte") + 1
    assert _edit(p, "canonical: diffuse", "canonical: difuse") == n
    assert lint(d) == [f"{p}:{n}:1: 'difuse' is no canonical material type ({VOCAB}); did you mean 'diffuse'?"]


def test_unknown_name_in_export_when(tmp_path: Path) -> None:
    d = _copy(tmp_path, "pbrt-v4")
    p = d / "pbrt-v4.materials.yaml"
    n = _edit(p, 'export_when: "has_int_ior_spectrum"', 'export_when: "has_int_ior_spectra"')
    assert lint(d) == [f"{p}:{n}:1: export_when reads 'int_ior_spectra', which is no canonical material 'dielectric' "
                       "parameter: it is always missing, so the condition never sees a value; did you mean "
                       "'int_ior_spectrum'?"]


def test_unknown_native_name_in_when(tmp_path: Path) -> None:
    d = _copy(tmp_path, "pbrt-v4")
    p = d / "pbrt-v4.materials.yaml"
    n = _edit(p, "when: \"eta in ['glass-BK7'", "when: \"etta in ['glass-BK7'")
    assert lint(d) == [f"{p}:{n}:1: when reads 'etta', which is no native 'dielectric' parameter: it is always "
                       "missing, so the condition never sees a value; did you mean 'eta'?"]


def test_format_line_that_contradicts_the_file_name(tmp_path: Path) -> None:
    d = _copy(tmp_path, "pbrt-v4")
    p = d / "pbrt-v4.lights.yaml"
    n = _edit(p, "format: pbrt-v4", "format: pbrt-v3")
    assert lint(d) == [f"{p}:{n}:1: format 'pbrt-v3' does not match the file name 'pbrt-v4.lights.yaml', which makes "
                       "it a 'pbrt-v4' table (rules/<format>.yaml or rules/<format>.<part>.yaml)"]


def test_argument_written_by_a_later_parameter(tmp_path: Path) -> None:
    """pbrt-v4's conductor: `roughness` is exported through remaproughness's written value, so `remaproughness`
    must come first; moved after `roughness`, the exporter would read it as nothing."""
    d = _copy(tmp_path, "pbrt-v4")
    p = d / "pbrt-v4.materials.yaml"
    lines = p.read_text(encoding="utf-8").split("\n")
    anchor = next(i for i, ln in enumerate(lines) if "&conductor_roughness_after_reflectance" in ln)
    remap = next(i for i in range(anchor, len(lines)) if lines[i].strip().startswith("remaproughness:"))
    assert lines[remap + 1].strip().startswith("roughness:") and "args: [remaproughness]" in lines[remap + 2]
    lines[remap:remap + 3] = [lines[remap + 1], lines[remap + 2], lines[remap]]
    p.write_text("\n".join(lines), encoding="utf-8")
    expected = (f"{p}:{remap + 2}:1: parameter 'roughness' reads 'remaproughness' on export, which parameter "
                f"'remaproughness' (line {remap + 3}) writes after it: the exporter fills native parameters in rule "
                "order, so list 'remaproughness' before 'roughness'")
    assert lint(d) == [expected]


def test_exported_converter_without_inverse(tmp_path: Path) -> None:
    d = _copy(tmp_path, "pbrt-v3")
    p = d / "pbrt-v3.materials.yaml"
    n = _edit(p, "Kd: {canonical: reflectance, type: spectrum, default: 0.5}",
              "Kd: {canonical: reflectance, type: spectrum, default: 0.5, converter: common.color.rgb_luminance}")
    assert lint(d) == [f"{p}:{n}:1: converter 'common.color.rgb_luminance' has no inverse, but this parameter is exported"]


def test_import_rule_shadowed_by_an_earlier_one(tmp_path: Path) -> None:
    """Without its `when`, pbrt-v4's named-glass dielectric takes every dielectric on import: the plain one after it
    is never used for import (it still is for export, the first one having an export_when)."""
    d = _copy(tmp_path, "pbrt-v4")
    p = d / "pbrt-v4.materials.yaml"
    first = _line(p, "native: dielectric")
    _edit(p, "when: \"eta in ['glass-BK7'", "note: \"eta in ['glass-BK7'")
    second = _line(p, "native: dielectric", 1)
    assert lint(d) == [f"{p}:{second}:1: material rule for native 'dielectric' is never used for import: the rule at "
                       f"pbrt-v4.materials.yaml:{first} takes every 'dielectric' first (no condition; the first "
                       "matching rule wins); give it `import: false`"]


def test_export_rule_shadowed_by_the_same_condition(tmp_path: Path) -> None:
    d = tmp_path
    p = d / "pbrt-v3.yaml"
    p.write_text("format: pbrt-v3\nclasses:\n  material:\n    rules:\n"
                 "      - native: matte\n        canonical: diffuse\n        export_when: \"has_reflectance\"\n"
                 "      - native: plastic\n        canonical: diffuse\n        import: false\n"
                 "        export_when: \"has_reflectance\"\n", encoding="utf-8")
    assert lint(d) == [f"{p}:9:1: material rule for canonical 'diffuse' is never used for export: the rule at "
                       "pbrt-v3.yaml:6 takes every 'diffuse' first (the same export_when; the first matching rule wins)"]


def test_condition_that_can_never_hold(tmp_path: Path) -> None:
    d = _copy(tmp_path, "pbrt-v4")
    p = d / "pbrt-v4.materials.yaml"
    n = _edit(p, 'export_when: "has_int_ior_spectrum"', 'export_when: "has_int_ior_spectrum and not has_int_ior_spectrum"')
    assert lint(d) == [f"{p}:{n}:1: export_when 'has_int_ior_spectrum and not has_int_ior_spectrum' can never hold: "
                       "has_int_ior_spectrum and not has_int_ior_spectrum cannot both hold"]


def test_fallback_that_is_never_used(tmp_path: Path) -> None:
    p = tmp_path / "pbrt-v3.yaml"
    p.write_text("format: pbrt-v3\nclasses:\n  material:\n    rules:\n      - native: matte\n        canonical: diffuse\n"
                 "    fallbacks:\n      diffuse: {converter: fallbacks.materials.plastic_to_substrate, reason: \"never\"}\n",
                 encoding="utf-8")
    assert lint(tmp_path) == [f"{p}:8:1: fallback for material 'diffuse' is never used: the export rule at "
                              "pbrt-v3.yaml:6 takes every 'diffuse'"]


def test_a_format_names_only_its_own_or_shared_converters(tmp_path: Path) -> None:
    """A pbrt-v4 rule that names a LuxCore converter is reported at its `converter` key; common and fallback
    converters stay nameable by any format."""
    d = _copy(tmp_path, "pbrt-v4")
    p = d / "pbrt-v4.materials.yaml"
    old = "converter: pbrt_v4.roughness.pbrt4_to_alpha"
    n = _edit(p, old, "converter: luxcore.values.gamma")
    assert lint(d) == [f"{p}:{n}:1: converter 'luxcore.values.gamma' is luxcore's (transpiler/converters/luxcore), "
                       "which only luxcore's rules may name; a converter that pbrt-v4 shares belongs in "
                       "converters/common"]


def test_real_rules_name_only_their_own_or_shared_converters() -> None:
    from transpiler import formats
    from transpiler.engine.tables import load_yaml
    from transpiler.lint_checks import check_converter_owner

    files = [p for p in sorted(RULES.glob("*.yaml")) if p.name != "canonical.domains.yaml"]
    docs = [load_yaml(p) for p in files]
    assert all(check_converter_owner(doc, p, set(formats.FORMATS)) == [] for p, doc in zip(files, docs))
    named = {c for doc in docs for c in _all_converters(doc)}
    assert any(c.startswith("common.") for c in named) and any(c.startswith("fallbacks.") for c in named)
    assert any(c.startswith("luxcore.") for c in named) and any(c.startswith("mitsuba_0_6.") for c in named)


def _all_converters(node) -> list[str]:
    from transpiler.lint_checks import _converter_names

    return [name for name, _ in _converter_names(node)]


def test_domain_table_names_are_canonical(tmp_path: Path) -> None:
    p = tmp_path / "canonical.domains.yaml"
    shutil.copy(RULES / "canonical.domains.yaml", p)
    n = _edit(p, "int_ior: {above: 0", "int_iorr: {above: 0")
    assert lint(tmp_path) == [f"{p}:{n}:1: 'int_iorr' is no canonical material parameter ({VOCAB}); did you mean "
                              "'int_ior'?"]


def test_cli_exit_status_and_location(tmp_path: Path) -> None:
    d = _copy(tmp_path, "pbrt-v3")
    p = d / "pbrt-v3.materials.yaml"
    n = _edit(p, "Kd: {canonical: reflectance,", "Kd: {canonical: reflectanse,")
    res = subprocess.run([sys.executable, "-m", "transpiler", "lint", str(d)], capture_output=True, text=True)
    assert res.returncode == 1 and res.stderr.startswith(f"{p}:{n}:1: 'reflectanse'")


@pytest.mark.parametrize("name", ["pbrt_v4.roughness.pbrt4_to_alpha"])
def test_converters_names_their_source(name: str) -> None:
    res = subprocess.run([sys.executable, "-m", "transpiler", "converters", name], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert lines[0] == f"{name}  (inverse pbrt_v4.roughness.alpha_to_pbrt4)"
    path, line = lines[1].strip().rsplit(":", 1)
    source = (ROOT / path).read_text(encoding="utf-8").split("\n")
    assert path == "transpiler/converters/pbrt_v4/roughness.py" and source[int(line) - 1].startswith("@converter")
    assert source[int(line)].startswith(f"def {name.rsplit('.', 1)[1]}(")
    assert lines[2].strip().startswith("pbrt-v4 roughness to alpha")


def test_fallback_for_a_type_no_import_makes(tmp_path: Path) -> None:
    d = _copy(tmp_path, "pbrt-v4")
    p = d / "pbrt-v4.yaml"
    n = _edit(p, "      photonmapper: {converter:", "      photonmaper: {converter:")
    assert lint(d) == [f"{p}:{n}:1: fallback for 'photonmaper', which is no canonical integrator type ({VOCAB}): no "
                       "import makes one, so it is never used; did you mean 'photonmapper'?"]


def test_every_vocabulary_name_is_documented() -> None:
    """docs/canonical.md explains each type and parameter of transpiler/schemas/canonical.names.json (as a
    back-quoted name)."""
    import json
    import re

    doc = (ROOT / "docs" / "canonical.md").read_text(encoding="utf-8")
    quoted = {w for m in re.findall(r"`([^`]+)`", doc) for w in re.split(r"[\s,/()=]+", m)}
    vocab = json.loads((ROOT / "transpiler" / "schemas" / "canonical.names.json").read_text(encoding="utf-8"))
    names = {n for types in vocab["classes"].values() for t, ps in types.items() for n in [t, *ps]}
    assert sorted(names - quoted) == []


def test_every_converter_is_located_at_its_registration() -> None:
    """`transpiler converters` (all of them) names, for each, the file:line of its `@converter` line (the module
    the name begins with, the function named by its last part), or of the function's `def` for one a factory makes
    (fallbacks.shapes.file_to_ply_bottom and _top)."""
    res = subprocess.run([sys.executable, "-m", "transpiler", "converters"], capture_output=True, text=True, cwd=ROOT)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    heads = [i for i, ln in enumerate(lines) if ln and not ln.startswith(" ")]
    assert len(heads) > 100
    files: dict[str, list[str]] = {}
    for i in heads:
        name = lines[i].split()[0]
        path, line = lines[i + 1].strip().rsplit(":", 1)
        module, func = name.rsplit(".", 1)
        assert path == "transpiler/converters/" + module.replace(".", "/") + ".py", (name, path)
        source = files.setdefault(path, (ROOT / path).read_text(encoding="utf-8").split("\n"))
        at = source[int(line) - 1]
        assert (at.startswith("@converter") and source[int(line)].startswith(f"def {func}(")) \
            or at.lstrip().startswith("def "), (name, lines[i + 1])


def test_condition_of_a_direction_the_rule_is_not_used_in(tmp_path: Path) -> None:
    p = tmp_path / "pbrt-v3.yaml"
    p.write_text("format: pbrt-v3\nclasses:\n  material:\n    rules:\n      - native: matte\n        canonical: diffuse\n"
                 "        export: false\n        export_when: \"has_reflectance\"\n", encoding="utf-8")
    assert lint(tmp_path) == [f"{p}:8:1: export_when is never evaluated: the rule is not used for export "
                              "(`export: false`, `drop` or no canonical type)"]


def test_converter_argument_that_names_no_parameter(tmp_path: Path) -> None:
    d = _copy(tmp_path, "pbrt-v3")
    p = d / "pbrt-v3.materials.yaml"
    n = _edit(p, "converter: common.roughness.pbrt3_to_alpha, args: [remaproughness]}",
              "converter: common.roughness.pbrt3_to_alpha, args: [remaproughnes]}")
    assert lint(d) == [f"{p}:{n}:1: parameter 'roughness' reads 'remaproughnes', which this rule lists no parameter "
                       "for: the converter always gets nothing there (list it, with `canonical: ~` when it maps to "
                       "nothing); did you mean 'remaproughness'?"]


def test_converter_argument_of_another_class_that_names_no_parameter(tmp_path: Path) -> None:
    d = _copy(tmp_path, "pbrt-v3")
    p = d / "pbrt-v3.yaml"
    n = _edit(p, '"film:xresolution"', '"film:xresolutoin"')
    assert lint(d) == [f"{p}:{n}:1: parameter 'fov' reads 'film:xresolutoin', but no film rule lists a parameter "
                       "'xresolutoin': the converter always gets nothing there; did you mean 'xresolution'?"]


def test_writer_pattern_that_names_an_unknown_field(tmp_path: Path) -> None:
    d = _copy(tmp_path, "pbrt-v3")
    p = d / "pbrt-v3.yaml"
    n = _edit(p, """float_texture: '"float {name}" [ {number} ]'""", """float_texture: '"float {name}" [ {numbr} ]'""")
    [problem] = lint(d)
    assert problem.startswith(f"{p}:{n}:1: syntax.param.slots.float_texture: the pattern "
                              """'"float {name}" [ {numbr} ]' names {numbr}, which the writer does not fill (fields: """)
