"""The probe (scenes/probe/, written by hand in pbrt-v3, pbrt-v4, Mitsuba 3 and LuxCore form) passes `transpiler
verify` with default settings on all 12 directed pairs among the four renderable formats, each renderer judging its
own format. The sample Cornell boxes take minutes a pair: benchmarks/verify_pairs.py runs them, README shows the
figures."""
from __future__ import annotations

from pathlib import Path

import pytest

from transpiler.verify.accept import unavailable
from transpiler.verify.run import verify

ROOT = Path(__file__).resolve().parents[2]
PROBE = {"pbrt-v3": "probe-v3.pbrt", "pbrt-v4": "probe-v4.pbrt", "mitsuba-3": "probe.xml", "luxcore": "probe.cfg"}
PAIRS = [(a, b) for a in PROBE for b in PROBE if a != b]

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("source,target", PAIRS, ids=[f"{a}->{b}" for a, b in PAIRS])
def test_the_probe_passes_verify(source: str, target: str, tmp_path):
    for fmt in (source, target):
        why = unavailable(fmt)
        if why:
            pytest.skip(why)
    result = verify(ROOT / "scenes" / "probe" / PROBE[source], target, tmp_path, from_format=source,
                    show_progress=False)
    assert result.verdict == "pass", result.reason
