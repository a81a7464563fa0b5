"""Every sample and corpus scene with its files present, converted to each of the six formats, is accepted by
that format's own renderer (tests/acceptance_matrix.py; transpiler/verify/accept.py says how each judges):
pbrt-v4 and pbrt-v3 render an 8 x 8 pixel window at 1 spp, Mitsuba 3 loads and renders 1 spp at 16 x 12,
LuxCore renders one pass at 32 x 24, LuxRender 1.x output goes through LuxCore's own `ParseLXS` and one pass,
Mitsuba 0.6 output is checked against the structure of Mitsuba 0.6's XML schema.

A scene a renderer refuses for a reason we cannot fix is listed in KNOWN_REFUSALS with the renderer's own
message and the reason; any other refusal, and any conversion that fails, fails the test.
Skips with a reason when ../shared or a renderer is absent."""
from __future__ import annotations

import pytest

from acceptance_matrix import TARGETS, Source, convert_and_judge, run, sources

from transpiler.verify.accept import unavailable

SOURCES = sources()

#: (source label, target) -> (text of the renderer's own message, why it cannot be fixed on our side).
KNOWN_REFUSALS: dict[tuple[str, str], tuple[str, str]] = {}


@pytest.fixture(scope="session")
def cells(tmp_path_factory):
    """(source label, target) -> Cell, for every judge available here, 2 conversions at a time."""
    targets = tuple(t for t in TARGETS if unavailable(t) is None)
    root = tmp_path_factory.mktemp("acceptance")
    return {(c.source, c.target): c for c in run(SOURCES, targets, jobs=2, root=str(root))}


@pytest.mark.parametrize("target", TARGETS)
@pytest.mark.parametrize("source", SOURCES, ids=lambda s: s.label)
def test_target_renderer_accepts_the_conversion(source: Source, target: str, cells):
    why = unavailable(target)
    if why:
        pytest.skip(why)
    cell = cells[(source.label, target)]
    assert cell.converted, f"{source.label} -> {target}: {cell.message}"
    known = KNOWN_REFUSALS.get((source.label, target))
    if known is not None:
        message, reason = known
        assert cell.accepted is False and message in cell.message, (
            f"{source.label} -> {target} is listed as refused ({reason}), but the renderer said: "
            f"{'accepted' if cell.accepted else cell.message}")
        return
    assert cell.accepted is True, f"{target}'s renderer refused {source.label}: {cell.message}"


def test_the_matrix_has_every_format_as_a_source():
    if not SOURCES or len({s.format for s in SOURCES}) < 6:
        pytest.skip("../shared/corpus is absent: only the samples are sources")
    assert {s.format for s in SOURCES} == set(TARGETS)
