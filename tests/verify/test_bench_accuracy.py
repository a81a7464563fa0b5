"""The accuracy benchmark (issue 7, item 2): `python -m transpiler.bench accuracy --quick` prints a row per
step, and the error falls as tessellation.segments and envmap.supersample rise."""
from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import ROOT

from transpiler import bench


def _rows(stdout: str) -> list[list[str]]:
    return [[c.strip() for c in line.strip("|").split("|")] for line in stdout.splitlines()
            if line.startswith("| ") and not line.startswith("| step ")]


@pytest.mark.slow
def test_quick_run_has_a_row_per_step_and_errors_fall(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "transpiler.bench", "accuracy", "--quick", "--out", str(tmp_path)],
                          capture_output=True, text=True, cwd=ROOT, timeout=300)
    if bench.NO_SOURCE in proc.stderr:
        pytest.skip("the benchmarks are in the source tree, which is absent")
    assert proc.returncode == 0, proc.stderr
    by_step: dict[str, list[tuple[float, float]]] = {}
    for row in _rows(proc.stdout):
        step, setting, _metric, error = row[0], row[1], row[2], row[3]
        by_step.setdefault(step, []).append((float(setting.split("=")[1]), float(error)))
    steps = list(by_step)
    assert steps[0] == "tessellation"
    assert sum(s.startswith("envmap ") and "->" in s and "resolution" not in s for s in steps) == 2
    assert any(s.startswith("envmap resolution") for s in steps)
    assert any(s.startswith("plastic albedo fit") for s in steps)
    assert (tmp_path / "accuracy.md").is_file()
    for step, pts in by_step.items():
        if (step == "tessellation" or (step.startswith("envmap ") and "resolution" not in step)  # supersample
                or step.startswith("plastic albedo fit")):
            pts.sort()
            errors = [e for _, e in pts]
            assert all(a > b for a, b in zip(errors, errors[1:])), (step, pts)


def test_an_unknown_benchmark_is_wrong_usage():
    proc = subprocess.run([sys.executable, "-m", "transpiler.bench", "nothing"], capture_output=True, text=True)
    assert proc.returncode == 2 and "usage" in proc.stderr
