"""What a scene may read (issue 14, items 2 and 8): included files follow the assets' folder rule and are
refused before they are read; an error never echoes a file that is not a scene; compressed data is
inflated under a bound and refused with a located error beyond it."""
from __future__ import annotations

import gzip
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import pytest

import transpiler
from transpiler.errors import ConversionError, ParseError

SECRET = "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin\n"


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "transpiler", *args], capture_output=True, text=True)


def one_line(res: subprocess.CompletedProcess) -> str:
    """The single error line of a failed run (and no traceback)."""
    assert res.returncode == 1, res.stderr
    assert "Traceback" not in res.stderr
    lines = res.stderr.strip().split("\n")
    assert len(lines) == 1, res.stderr
    return lines[0]


# Each format's way of including another file, naming `{inc}`; the include is on line 2.
INCLUDES = {
    "pbrt-v3": ("s.pbrt", 'WorldBegin\nInclude "{inc}"\nWorldEnd\n'),
    "pbrt-v4": ("s.pbrt", 'WorldBegin\nImport "{inc}"\n'),
    "luxrender": ("s.lxs", 'WorldBegin\nInclude "{inc}"\nWorldEnd\n'),
    "luxcore": ("s.cfg", 'film.width = 8\nscene.file = "{inc}"\n'),
    "mitsuba-0.6": ("s.xml", '<scene version="0.6.0">\n  <include filename="{inc}"/>\n</scene>\n'),
}
COLUMN = {"luxcore": 14}  # where the located value starts (LuxCore locates the value of scene.file)


def _scene(tmp_path: Path, fmt: str, inc: str) -> Path:
    (tmp_path / "scene").mkdir(exist_ok=True)
    name, text = INCLUDES[fmt]
    src = tmp_path / "scene" / name
    src.write_text(text.format(inc=inc))
    return src


@pytest.mark.parametrize("fmt", sorted(INCLUDES))
def test_an_include_outside_the_scene_folder_is_refused_before_it_is_read(fmt, tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text(SECRET)
    src = _scene(tmp_path, fmt, str(secret))
    out = tmp_path / "out"
    res = run("convert", str(src), "--from", fmt, "--to", "pbrt-v4", "-o", str(out))
    what = "scene.file" if fmt == "luxcore" else "included file"
    assert one_line(res) == (f"transpiler: error: {src}:2:{COLUMN.get(fmt, 1)}: {what} '{secret}' lies outside the "
                             f"scene's folder {tmp_path / 'scene'} (use --allow-outside-assets to accept it)")
    assert not out.exists()


@pytest.mark.parametrize("fmt", sorted(INCLUDES))
def test_a_symlink_inside_the_folder_counts_where_it_points(fmt, tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text(SECRET)
    src = _scene(tmp_path, fmt, "inc.txt")
    (tmp_path / "scene" / "inc.txt").symlink_to(secret)
    with pytest.raises(ConversionError, match="lies outside the scene's folder"):
        transpiler.load(src, fmt)


def test_a_relative_include_climbing_out_is_refused(tmp_path):
    (tmp_path / "x.pbrt").write_text('Shape "sphere"\n')
    src = _scene(tmp_path, "pbrt-v3", "../x.pbrt")
    with pytest.raises(ConversionError) as ei:
        transpiler.load(src)
    assert str(ei.value) == (f"{src}:2:1: included file '{tmp_path / 'scene' / '../x.pbrt'}' lies outside the "
                             f"scene's folder {tmp_path / 'scene'} (use --allow-outside-assets to accept it)")
    scene = transpiler.load(src, allow_outside_assets=True)
    assert [s["type"] for s in scene.tree["shapes"]] == ["sphere"]


@pytest.mark.parametrize("fmt,quoted", [("pbrt-v3", "unknown directive 'root...'"),
                                        ("luxrender", "unknown directive 'root...'"),
                                        ("luxcore", "expected 'name = value', found 'root...'")])
def test_an_allowed_include_that_is_not_a_scene_is_quoted_by_a_short_token_only(fmt, quoted, tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text(SECRET)
    src = _scene(tmp_path, fmt, str(secret))
    res = run("convert", str(src), "--from", fmt, "--to", "pbrt-v4", "-o", str(tmp_path / "o"),
              "--allow-outside-assets")
    assert one_line(res) == f"transpiler: error: {secret}:1:1: {quoted}"


def test_the_main_file_is_quoted_by_a_short_token_only(tmp_path):
    src = tmp_path / "passwd"
    src.write_text(SECRET)
    res = run("convert", str(src), "--from", "pbrt-v3", "--to", "pbrt-v4", "-o", str(tmp_path / "o"))
    assert one_line(res) == f"transpiler: error: {src}:1:1: unknown directive 'root...'"
    src.write_text('WorldBegin\n"' + "a very long string that goes on " * 10 + '"\n')
    res = run("convert", str(src), "--from", "pbrt-v3", "--to", "pbrt-v4", "-o", str(tmp_path / "o"))
    assert one_line(res) == f'transpiler: error: {src}:2:1: expected a directive, got string "a..."'
