"""Every sample and corpus scene with its files present, converted to each of the six formats, is accepted by
that format's own renderer (tests/support/acceptance_matrix.py; transpiler/verify/accept.py says how each judges):
pbrt-v4 and pbrt-v3 render an 8 x 8 pixel window at 1 spp, Mitsuba 3 loads and renders 1 spp at 16 x 12,
LuxCore renders one pass at 32 x 24, LuxRender 1.x output goes through LuxCore's own `ParseLXS` and one pass,
Mitsuba 0.6 output is checked against the structure of Mitsuba 0.6's XML schema.

A scene a renderer refuses for a reason we cannot fix is listed in KNOWN_REFUSALS with the renderer's own
message and the reason; any other refusal, and any conversion that fails, fails the test.
Skips with a reason when ../shared or a renderer is absent."""
from __future__ import annotations

import pytest

from acceptance_matrix import TARGETS, Source, convert_and_judge, run, sources

from transpiler.verify.accept import PARSELXS_VOLUME_BUG, unavailable

# Renders every scene with the real renderers: left out of the quick run (CONTRIBUTING.md).
pytestmark = pytest.mark.slow

SOURCES = sources()

#: Scenes with media whose LuxRender 1.x output pyluxcore's ParseLXS refuses: it loses a named volume's
#: properties once the graphics state is copied (shown on a minimal valid file by
#: tests/verify/test_accept_judges.py::test_parselxs_loses_volumes_across_attribute_blocks); LuxRender 1.x reads
#: the same Interior/Exterior in attribute blocks (core/context.cpp), and no other LuxRender syntax states a
#: shape's media, so nothing on our side avoids it.
PARSELXS_VOLUME_SCENES = (
    "LuxCoreRender__LuxCore/scenes/bigmonkey/bigmonkey-vol-emis.cfg",
    "LuxCoreRender__LuxCore/scenes/bigmonkey/bigmonkey-vol-null.cfg",
    "LuxCoreRender__LuxCore/scenes/bigmonkey/bigmonkey-vol.cfg",
    "LuxCoreRender__LuxCore/scenes/cornell/cornell-glass.cfg",
    "LuxCoreRender__LuxCore/scenes/cornell/cornell-vol-caustic-laser.cfg",
    "LuxCoreRender__LuxCore/scenes/cornell/cornell-vol-caustic.cfg",
    "LuxCoreRender__LuxCore/scenes/cornell/cornell-vol.cfg",
    "LuxCoreRender__LuxCore/scenes/juice/test.cfg",
    "LuxCoreRender__LuxCore/scenes/media/media.cfg",
    "LuxCoreRender__LuxCore/scenes/media/vol-h-vs-h.cfg",
    "LuxCoreRender__LuxCore/scenes/media/vol-hetero-homo.cfg",
    "LuxCoreRender__LuxCore/scenes/media/vol-pri-test-glass.cfg",
    "LuxCoreRender__LuxCore/scenes/media/vol-pri-test.cfg",
    "LuxCoreRender__LuxCore/scenes/media/vol-pri-trick.cfg",
    "LuxCoreRender__LuxCore/scenes/pool/render.cfg",
    "LuxRender__TestSuite/allmaterials_08/allmaterials_08.lxs",
    "gonsolo__bitterli/volumetric-caustic/pbrt/scene-v4.pbrt",
    "lahagemann__pbr_scene_converter/test_files/mitsuba/volumetric-caustic.xml",
    "lahagemann__pbr_scene_converter/test_files/pbrt/volumetric-caustic.pbrt",
    "mitsuba-renderer__mitsuba/data/tests/test_bidir_2.xml",
)

#: (source label, target) -> (text of the renderer's own message, why it cannot be fixed on our side).
KNOWN_REFUSALS: dict[tuple[str, str], tuple[str, str]] = {
    (label, "luxrender"): (PARSELXS_VOLUME_BUG, "pyluxcore's ParseLXS loses named volumes across attribute blocks")
    for label in PARSELXS_VOLUME_SCENES}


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
