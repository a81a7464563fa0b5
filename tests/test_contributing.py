"""Tests a contributor can run (issue 17, item 7): the slow render tests are marked so that `-m "not slow"` is a
quick run, every skip says why (`-rs`, also in a clean clone without ../shared), and no test asserts a wall-clock
time (speed is measured in benchmarks/)."""
from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tomllib

from conftest import ROOT

SLOW_MODULES = ("verify/test_acceptance.py", "verify/test_verify_render.py", "formats/mitsuba-3/test_mitsuba3_render.py")


def _pytest(*args: str, cwd=ROOT) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pytest", *args], capture_output=True, text=True, cwd=cwd,
                          env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})


def test_the_default_options_show_skip_reasons_and_register_slow():
    options = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["pytest"]["ini_options"]
    assert "-rs" in options["addopts"].split()
    assert any(m.startswith("slow:") for m in options["markers"])


def test_the_render_modules_are_slow_and_left_out_of_the_quick_run():
    files = [f"tests/{m}" for m in SLOW_MODULES]
    everything = _pytest("--co", "-p", "no:cacheprovider", *files)  # -q (addopts): one node id a line
    quick = _pytest("--co", "-p", "no:cacheprovider", "-m", "not slow", *files)
    assert everything.returncode == 0, everything.stdout[-2000:]
    ids = [ln for ln in everything.stdout.splitlines() if "::" in ln]
    assert {i.split("::")[0] for i in ids} == set(files)
    assert not any("::" in ln for ln in quick.stdout.splitlines())  # every one deselected
    assert f"no tests collected ({len(ids)} deselected)" in quick.stdout


def test_no_test_asserts_a_wall_clock_time():
    clock = re.compile(r"assert\b.*\b(perf_counter|monotonic|time\.time|process_time)\b")
    offenders = [f"{p.name}:{i}" for p in sorted((ROOT / "tests").rglob("test_*.py")) if p.name != "test_contributing.py"
                 for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1) if clock.search(line)]
    assert offenders == []


def test_a_clean_clone_without_shared_says_why_corpus_tests_skip(tmp_path):
    clone = tmp_path / "clone"  # no ../shared beside it
    (clone / "tests" / "conversions").mkdir(parents=True)
    shutil.copy(ROOT / "pyproject.toml", clone)
    shutil.copytree(ROOT / "tests" / "support", clone / "tests" / "support")
    for name in ("conftest.py", "conversions/test_meshes_corpus.py", "conversions/test_bitterli_pairs.py"):
        shutil.copy(ROOT / "tests" / name, clone / "tests" / name)
    res = _pytest("-p", "no:cacheprovider", "tests", cwd=clone)
    assert res.returncode == 0, res.stdout[-2000:]
    skipped = [ln for ln in res.stdout.splitlines() if ln.startswith("SKIPPED")]
    assert skipped and all(ln.endswith("../shared/corpus is absent") for ln in skipped), skipped
    assert "empty parameter set" not in res.stdout
