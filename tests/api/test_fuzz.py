"""Mutation fuzzing: every mutant of the sample and test scenes in every format (tests/support/fuzz_scenes.py:
byte flips, truncation, huge and non-finite numbers, empty values, unbalanced brackets, deep nesting, wrong value
counts, mangled strings and meshes) ends in exit 0 with no NaN or inf in the output, or in exit 1 with one located
line; never an internal error, a traceback or a printed warning. Seeded and deterministic: 2,000 mutants in the full
run (150 of another sequence in the quick one), TRANSPILER_FUZZ=50000 for more (TRANSPILER_FUZZ_SEED picks another
sequence)."""
from __future__ import annotations

import os

import pytest

import fuzz_scenes

COUNT = int(os.environ.get("TRANSPILER_FUZZ", "2000"))
SEED = int(os.environ.get("TRANSPILER_FUZZ_SEED", "0"))
#: the quick run's share (-m "not slow"): a sample of another sequence, a few seconds
QUICK_COUNT = 150


@pytest.mark.parametrize("seed", fuzz_scenes.seeds(), ids=lambda s: s.name)
def test_every_seed_scene_converts_to_every_target(seed, tmp_path):
    """The fuzzer's starting points are valid: a mutant's refusal is the mutation's doing."""
    for to in fuzz_scenes.TARGETS:
        o = fuzz_scenes.run_one(seed.files, seed.main, seed.fmt, to, tmp_path)
        assert o.kind == "ok", f"{seed.name} -> {to}: {o.why or o.stderr}"


@pytest.mark.parametrize("count,seed", [
    pytest.param(QUICK_COUNT, SEED + 1000, id="quick"),  # another sequence, so the full run adds its mutants
    pytest.param(COUNT, SEED, id="full", marks=pytest.mark.slow),
])
def test_mutants_end_in_success_or_one_located_line(tmp_path, count, seed):
    result = fuzz_scenes.run(count, seed, work=tmp_path / "work")
    failures = result["failures"]
    if failures:
        lines = [f"{len(failures)} of {count} mutants failed ({result['counts']}); the first ones, written under "
                 f"{tmp_path}:"]
        for k, s, files, what, to, o in failures[:10]:
            d = tmp_path / f"mutant{k}"
            for rel, data in files.items():
                (d / rel).parent.mkdir(parents=True, exist_ok=True)
                (d / rel).write_bytes(data)
            lines.append(f"  #{k} {s.name} -> {to} ({d / s.main}): {what}\n      {o.why or o.stderr.strip()[:300]}")
        pytest.fail("\n".join(lines))
    counts = result["counts"]
    assert counts["ok"] + counts["located"] == count
    # Both outcomes occur: the mutations are neither all harmless nor all fatal.
    assert counts["ok"] > count // 10 and counts["located"] > count // 10, counts
