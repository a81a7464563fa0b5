"""Every registered converter states its domain (issue 7 item 3): a "Domain:" paragraph in its docstring
says which inputs it converts exactly, what it clamps (with a report entry) outside them, and, when it has
an inverse, the tolerance of the round trip. The property tests (tests/properties/test_properties*.py) check those
statements; this test keeps a new converter from being registered without one."""
from __future__ import annotations

from transpiler.converters import REGISTRY, _domain, load_all


def test_domain_paragraph_is_read_from_the_docstring() -> None:
    doc = """Degrees to radians.

    Domain: any finite angle (exact);
    round trip 1e-15 relative.

    Not part of it."""
    assert _domain(doc) == "any finite angle (exact); round trip 1e-15 relative."
    assert _domain("No domain here.") == ""


def test_every_converter_states_its_domain() -> None:
    load_all()
    missing = sorted(name for name, conv in REGISTRY.items() if len(conv.domain) < 12)
    assert not missing, (f"{len(missing)} of {len(REGISTRY)} converters have no 'Domain:' paragraph in their "
                         f"docstring: {', '.join(missing)}")


def test_cli_lists_a_converter_with_its_domain() -> None:
    import subprocess
    import sys

    res = subprocess.run([sys.executable, "-m", "transpiler", "converters", "common.ior."], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    assert lines[0].startswith("common.ior.f0_to_eta  (inverse common.ior.fresnel_f0)")
    assert any(ln.strip().startswith("Domain: eta > 0 (1 and 1 + 1e-9 included") for ln in lines)
    bad = subprocess.run([sys.executable, "-m", "transpiler", "converters", "no.such"], capture_output=True, text=True)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1
