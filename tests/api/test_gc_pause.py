"""A conversion runs with the cyclic garbage collector paused (engine.gc_paused) and leaves no cycles behind: what
it drops is freed by reference counting, so the collector has nothing of a scene's size to scan or free later,
and a process that converts many scenes holds none of them afterwards."""
from __future__ import annotations

import gc
import shutil
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

import transpiler
from transpiler.native import NativeScene
from transpiler.report import Entry


def _pbrt(n: int) -> str:
    lines = ['LookAt 0 0 5  0 0 0  0 1 0', 'Camera "perspective" "float fov" [45]',
             'Film "image" "integer xresolution" [32] "integer yresolution" [24]', "WorldBegin",
             'Texture "checks" "spectrum" "checkerboard" "float uscale" [4]',
             'MakeNamedMaterial "m" "string type" ["matte"] "texture Kd" ["checks"]']
    for i in range(n):
        lines += ["AttributeBegin", f"Translate {i} 0 0", 'NamedMaterial "m"' if i % 2 else
                  'Material "plastic" "rgb Kd" [0.5 0.2 0.1] "float roughness" [0.1]',
                  f'Shape "sphere" "float radius" [{0.1 + i * 1e-3}]' if i % 3 else
                  'Shape "trianglemesh" "integer indices" [0 1 2] "point P" [0 0 0 1 0 0 0 1 0]', "AttributeEnd"]
    return "\n".join(lines + ["WorldEnd", ""])


def _mitsuba(n: int) -> str:
    shapes = "".join(
        f'<shape type="sphere"><float name="radius" value="{0.1 + i * 1e-3}"/>'
        f'<transform name="toWorld"><translate x="{i}"/><rotate y="1" angle="{i}"/></transform>'
        + ('<ref id="b"/>' if i % 2 else '<bsdf type="twosided"><bsdf type="diffuse"/></bsdf>') + "</shape>"
        for i in range(n))
    return ('<scene version="0.6.0"><sensor type="perspective"><float name="fov" value="45"/>'
            '<film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="24"/></film>'
            '</sensor><bsdf type="roughplastic" id="b"><float name="alpha" value="0.2"/></bsdf>'
            f"{shapes}</scene>\n")


CASES = [("pbrt", _pbrt, ".pbrt", "pbrt-v4"), ("pbrt", _pbrt, ".pbrt", "mitsuba-3"),
         ("mitsuba", _mitsuba, ".xml", "mitsuba-3"), ("mitsuba", _mitsuba, ".xml", "pbrt-v3")]


def _cycles_left(src: Path, out: Path, to: str) -> int:
    """The objects a conversion leaves in reference cycles, counted by a collection after it."""
    shutil.rmtree(out, ignore_errors=True)
    gc.collect()
    gc.disable()
    try:
        transpiler.convert(src, out, to)
    finally:
        gc.enable()
    return gc.collect()


@pytest.mark.parametrize("name, text, suffix, to", CASES, ids=[f"{c[0]}->{c[3]}" for c in CASES])
def test_a_conversion_leaves_no_cycles_that_grow_with_the_scene(tmp_path: Path, name, text, suffix, to) -> None:
    small, big = tmp_path / f"small{suffix}", tmp_path / f"big{suffix}"
    small.write_text(text(20))
    big.write_text(text(400))
    _cycles_left(small, tmp_path / "warm", to)  # first calls (imports, caches) leave their own garbage once
    few, many = _cycles_left(small, tmp_path / "a", to), _cycles_left(big, tmp_path / "b", to)
    assert many <= few + 10, f"{many} objects left in cycles by 400 shapes, {few} by 20"
    assert many < 300


def test_nothing_of_a_conversion_is_alive_after_it(tmp_path: Path) -> None:
    """With the collector off, the scenes (read and written) and the report are freed once convert returns and its
    report is dropped: no cycle holds them, and no cache of the writers does."""
    src = tmp_path / "s.pbrt"
    src.write_text(_pbrt(50))
    transpiler.convert(src, tmp_path / "warm", "mitsuba-3")
    gc.collect()
    gc.disable()
    try:
        _, report = transpiler.convert(src, tmp_path / "out", "mitsuba-3")
        assert len(report.entries) > 100
        del report
        here = str(tmp_path)  # other tests' objects may be alive: only this test's count
        alive = [o for o in gc.get_objects() if isinstance(o, NativeScene) and here in str(o.source)
                 or isinstance(o, Entry) and here in (o.source or "")]
    finally:
        gc.enable()
    assert alive == []


def test_the_shared_template_environment_keeps_no_scene(tmp_path: Path) -> None:
    """A render's filters are its own overlay's: the cached environment every render starts from is unchanged."""
    from transpiler.writers.common import environment

    before = dict(environment().filters)
    src = tmp_path / "s.pbrt"
    src.write_text(_pbrt(5))
    transpiler.convert(src, tmp_path / "out", "pbrt-v4")
    assert environment().filters == before
    assert not any(type(getattr(f, "__self__", None)).__name__ == "Syntax" for f in environment().filters.values())


def test_scenes_written_on_threads_at_once_are_each_their_own(tmp_path: Path) -> None:
    """Renders on several threads share the cached environment and none of their per-scene state."""
    sources = []
    for i, (text, suffix) in enumerate([(_pbrt, ".pbrt"), (_mitsuba, ".xml")] * 2):
        p = tmp_path / f"s{i}{suffix}"
        p.write_text(text(60 + 7 * i))
        sources.append(p)
    alone = {p: (transpiler.convert(p, tmp_path / f"alone-{p.stem}", "mitsuba-3")[0]).read_text() for p in sources}

    def convert(job: tuple[int, Path]) -> tuple[Path, str]:
        k, p = job
        return p, transpiler.convert(p, tmp_path / f"t{k}-{p.stem}", "mitsuba-3")[0].read_text()

    with ThreadPoolExecutor(max_workers=4) as pool:
        together = list(pool.map(convert, enumerate(sources * 3)))
    assert all(text == alone[p] for p, text in together)


def test_a_windowed_pbrt_read_leaves_no_cycles(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The lexer of a large file reads it through a window (readers/pbrt_tokens.open_lexer): it too is freed when
    the read is done. The window is shrunk so that both scenes are read through it."""
    from transpiler.readers import pbrt_tokens

    monkeypatch.setattr(pbrt_tokens, "WINDOW", 1024)
    monkeypatch.setattr(pbrt_tokens, "_LOOKBEHIND", 256)
    small, big = tmp_path / "small.pbrt", tmp_path / "big.pbrt"
    small.write_text(_pbrt(20))
    big.write_text(_pbrt(400))
    assert small.stat().st_size > 1024
    _cycles_left(small, tmp_path / "warm", "pbrt-v4")
    few, many = _cycles_left(small, tmp_path / "a", "pbrt-v4"), _cycles_left(big, tmp_path / "b", "pbrt-v4")
    assert many <= few + 10 and many < 300
