"""pbrt-v3 and pbrt-v4 accept what we write: each refusal the acceptance matrix found, reproduced on a small scene
written here (or a corpus scene, skipped when ../shared is absent), with the value written, the report entry, and
the renderer's own verdict (`transpiler.verify.accept`, skipped when `pbrt` / `pbrt3` is not on PATH)."""
from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

import pytest

from conftest import CORPUS, need_corpus

import transpiler
from transpiler.verify.accept import accept, unavailable


def convert(tmp_path: Path, name: str, text: str, to: str, *, from_format: str | None = None,
            **files: str) -> tuple[str, list[dict]]:
    """Write `text` (and `files`) under tmp_path/src, convert it to `to`; the output text and the report entries."""
    src = tmp_path / "src"
    src.mkdir(exist_ok=True)
    for fname, body in files.items():
        (src / fname.replace("__", ".")).write_text(body)
    path = src / name
    path.write_text(text)
    out, report = transpiler.convert(path, tmp_path / f"out-{to}", to, from_format=from_format)
    return Path(out).read_text(), [asdict(e) for e in report.entries]


def convert_corpus(tmp_path: Path, rel: str, to: str) -> tuple[Path, str, list[dict]]:
    """Convert a corpus scene (skipped when the corpus is absent); the output path, text and report entries."""
    need_corpus()
    src = CORPUS / rel
    if not src.exists():
        pytest.skip(f"{rel} is not in the corpus")
    out, report = transpiler.convert(src, tmp_path / f"out-{to}", to, allow_outside_assets=True)
    return Path(out), Path(out).read_text(), [asdict(e) for e in report.entries]


def accepted(fmt: str, path: Path, tmp_path: Path) -> None:
    """Assert that the target renderer accepts `path` (skip when it is not installed)."""
    why = unavailable(fmt)
    if why:
        pytest.skip(why)
    verdict = accept(fmt, path, tmp_path / f"judge-{fmt}")
    assert verdict.accepted, verdict.message


def entries(report: list[dict], **match: str) -> list[dict]:
    """Report entries whose fields contain the given substrings."""
    return [e for e in report if all(v in str(e.get(k, "")) for k, v in match.items())]


# -- 1. pbrt-v4 refuses a shutter that does not open ----------------------------------------------------------------

MITSUBA3_INSTANT = """<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="45"/>
    <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
  </sensor>
  <emitter type="point"><point name="position" x="0" y="0" z="4"/></emitter>
  <shape type="sphere"><bsdf type="diffuse"/></shape>
</scene>
"""


def test_mitsuba3_instant_shutter_is_pbrt4_default_interval(tmp_path):
    """Mitsuba 3's shutter 0..0 (an instant) is no pbrt-v4 shutter: both times are left out (pbrt-v4's 0..1),
    iso 100 keeps the exposure, exact (the scene has no motion), and pbrt-v4 accepts it."""
    text, report = convert(tmp_path, "scene.xml", MITSUBA3_INSTANT, "pbrt-v4")
    assert "shutteropen" not in text and "shutterclose" not in text
    assert '"float iso" [ 100 ]' in text
    assert entries(report, param="shutter_open", status="converted", converter="camera.shutter_open_to_pbrt4")
    assert not entries(report, param="exposure_scale", status="approximated")
    accepted("pbrt-v4", tmp_path / "out-pbrt-v4" / "scene.pbrt", tmp_path)


def test_instant_shutter_at_a_later_time_is_reported(tmp_path):
    """A shutter open and closed at t = 0.5 (LuxCore cornell-anim) becomes pbrt-v4's 0..1, reported."""
    scene = MITSUBA3_INSTANT.replace('<float name="fov" value="45"/>',
                                     '<float name="fov" value="45"/><float name="shutter_open" value="0.5"/>'
                                     '<float name="shutter_close" value="0.5"/>')
    text, report = convert(tmp_path, "scene.xml", scene, "pbrt-v4")
    assert "shutteropen" not in text and "shutterclose" not in text
    hits = entries(report, param="shutter_open", status="approximated")
    assert hits and "t = 0.5" in hits[0]["reason"] and "scene.cpp" in hits[0]["reason"]
    accepted("pbrt-v4", tmp_path / "out-pbrt-v4" / "scene.pbrt", tmp_path)


def test_reversed_shutter_is_written_ordered(tmp_path):
    """pbrt-v4 refuses close < open before its camera would swap them (scene.cpp): the times are written ordered."""
    scene = MITSUBA3_INSTANT.replace('<float name="fov" value="45"/>',
                                     '<float name="fov" value="45"/><float name="shutter_open" value="0.75"/>'
                                     '<float name="shutter_close" value="0.25"/>')
    text, _ = convert(tmp_path, "scene.xml", scene, "pbrt-v4")
    assert '"float shutteropen" [ 0.25 ] "float shutterclose" [ 0.75 ]' in text
    assert '"float iso" [ 200 ]' in text  # exposure 1 over an interval of 0.5
    accepted("pbrt-v4", tmp_path / "out-pbrt-v4" / "scene.pbrt", tmp_path)


def test_corpus_cornell_anim_is_accepted_by_pbrt4(tmp_path):
    out, text, _ = convert_corpus(tmp_path, "LuxCoreRender__LuxCore/scenes/cornell/cornell-anim.cfg", "pbrt-v4")
    assert "shutterclose" not in text
    accepted("pbrt-v4", out, tmp_path)
