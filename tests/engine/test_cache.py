"""The disk cache of validated rule tables and compiled templates (transpiler.cache): a cached table is the
table, an edited file is read again, and a cache folder that cannot be used is no cache, not an error."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest

from conftest import ROOT, SCENES
from transpiler import cache
from transpiler.engine import tables
from transpiler.resources import rules_dir


def test_a_cached_value_is_built_once_per_content(tmp_path, monkeypatch):
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "c"))
    f = tmp_path / "in.txt"
    f.write_text("a")
    calls = []
    assert cache.cached("t", [f], lambda: calls.append(1) or "A") == "A"
    assert cache.cached("t", [f], lambda: calls.append(1) or "B") == "A" and len(calls) == 1
    f.write_text("b")  # same size, possibly the same modification time: the content decides
    assert cache.cached("t", [f], lambda: calls.append(1) or "C") == "C" and len(calls) == 2


def test_off_and_unwritable_folders_build_every_time(tmp_path, monkeypatch):
    monkeypatch.setenv(cache.CACHE_ENV, "off")
    assert cache.cache_dir() is None
    assert cache.cached("t", [], lambda: 1) == 1
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setenv(cache.CACHE_ENV, str(blocker / "sub"))
    assert cache.cache_dir() is None and cache.cached("t", [], lambda: 2) == 2


def test_a_cached_rule_table_equals_a_fresh_one_and_an_edit_is_seen(tmp_path, monkeypatch):
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "c"))
    rules = tmp_path / "rules"
    shutil.copytree(rules_dir(), rules)
    fresh = tables._build_table("pbrt-v3", tables.table_files("pbrt-v3", rules))
    tables._load_table.cache_clear()
    first = tables._load_table("pbrt-v3", rules)
    tables._load_table.cache_clear()
    again = tables._load_table("pbrt-v3", rules)  # from the disk cache
    assert again is not first and again.values == fresh.values and again.classes == fresh.classes
    main = rules / "pbrt-v3.yaml"
    main.write_text(main.read_text().replace("format: pbrt-v3", "format: pbrt-v4", 1))
    tables._load_table.cache_clear()
    with pytest.raises(Exception, match="expected 'pbrt-v3'"):
        tables._load_table("pbrt-v3", rules)
    tables._load_table.cache_clear()


def test_the_cli_output_is_the_same_with_a_cold_and_a_warm_cache(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT), cache.CACHE_ENV: str(tmp_path / "c")}
    outs = []
    for run in ("cold", "warm"):
        subprocess.run([sys.executable, "-m", "transpiler", "convert", str(SCENES / "cornell-box.pbrt"), "--to",
                        "mitsuba-3", "-o", str(tmp_path / run), "-q"], check=True, env=env)
        outs.append((tmp_path / run / "cornell-box.xml").read_bytes())
    assert outs[0] == outs[1]
    assert any(p.name.startswith("jinja-") for p in (tmp_path / "c").iterdir())


def test_a_cached_table_depends_on_every_converter_module():
    """The rule tables are checked against the converters, which live in subpackages (converters/common/,
    converters/luxcore/, ...): an edit to any of them must give a new cache entry."""
    from transpiler.cache import source_files

    names = {p.relative_to(p.parents[2]).as_posix() for p in source_files("converters")}
    assert "converters/common/camera.py" in names and "converters/luxcore/values.py" in names


def test_the_cached_conductor_table_is_every_conductors_fresh_reduction(tmp_path, monkeypatch):
    from transpiler.converters.common import spectrum

    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "c"))
    spectrum._conductor_table.cache_clear()
    built = spectrum._conductor_table(1.0, "E")  # built and stored
    spectrum._conductor_table.cache_clear()
    stored = spectrum._conductor_table(1.0, "E")  # read back from the folder
    spectrum._conductor_table.cache_clear()
    assert [p.name.startswith("conductor-rgb-1.0-E-") for p in (tmp_path / "c").iterdir()] == [True]
    metals = [n for n in spectrum.NAMED_SPECTRA if n.startswith("metal-")]
    assert sorted(stored) == metals and len(metals) > 40
    assert stored == built == {n: spectrum._reduce_named(n, 1.0, "E") for n in metals}
