"""Bad input: one located line on stderr, exit status 1, no traceback, no output."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import SCENES


def convert(src: Path, out: Path, to: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "transpiler", "convert", str(src), "--to", to, "-o", str(out)],
                          capture_output=True, text=True)


CASES = {
    "truncated.pbrt": ('WorldBegin\nShape "trianglemesh" "integer indices" [ 0 1 2\n', "mitsuba-0.6", 2),
    "unknown.pbrt": ('WorldBegin\nFrobnicate "x"\nWorldEnd\n', "mitsuba-0.6", 2),
    "include.pbrt": ('WorldBegin\n  Include "missing.pbrt"\nWorldEnd\n', "mitsuba-0.6", 2),
    "string.pbrt": ('Film "image" "string filename" "open\nWorldBegin\nWorldEnd\n', "mitsuba-0.6", 1),
    "malformed.xml": ('<scene version="0.6.0">\n  <shape type="sphere">\n</scene>\n', "pbrt-v3", 3),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_input_gives_one_located_line(name, tmp_path):
    text, to, line = CASES[name]
    src = tmp_path / name
    src.write_text(text)
    out = tmp_path / "out"
    res = convert(src, out, to)
    assert res.returncode == 1
    assert "Traceback" not in res.stderr
    lines = res.stderr.strip().split("\n")
    assert len(lines) == 1, res.stderr
    m = re.match(rf"transpiler: error: {re.escape(str(src))}:(\d+):(\d+): ", lines[0])
    assert m, lines[0]
    assert int(m.group(1)) == line
    assert not out.exists()


def test_missing_input_is_an_error(tmp_path):
    res = convert(tmp_path / "nope.pbrt", tmp_path / "o", "mitsuba-0.6")
    assert res.returncode == 1 and "not found" in res.stderr


def test_missing_asset_is_located_and_warn_mode_reports_it(tmp_path):
    src = tmp_path / "s.pbrt"
    src.write_text('WorldBegin\nShape "plymesh" "string filename" "gone.ply"\nWorldEnd\n')
    res = convert(src, tmp_path / "o", "mitsuba-0.6")
    assert res.returncode == 1 and "gone.ply" in res.stderr
    res = subprocess.run([sys.executable, "-m", "transpiler", "convert", str(src), "--to", "mitsuba-0.6", "-o",
                          str(tmp_path / "o2"), "--missing-assets", "warn"], capture_output=True, text=True)
    assert res.returncode == 0 and "missing" in res.stderr


def test_sample_scenes_convert_without_error(tmp_path):
    for scene, to in (("cornell-box.pbrt", "mitsuba-0.6"), ("cornell-box.xml", "pbrt-v3")):
        assert convert(SCENES / scene, tmp_path / scene, to).returncode == 0


def test_what_the_reader_skips_is_in_the_report(tmp_path):
    src = tmp_path / "s.pbrt"
    src.write_text('WorldBegin\nCamera "perspective"\nShape "sphere"\nWorldEnd\n')
    scene = __import__("transpiler").load(src)
    skipped = [e for e in scene.report.entries if e.reason and e.reason.startswith("reader:")]
    assert len(skipped) == 1 and skipped[0].status == "dropped" and skipped[0].source == f"{src}:2:1"
