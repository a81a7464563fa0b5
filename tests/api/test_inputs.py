"""What a scene may read (issue 14, items 2 and 8): included files follow the assets' folder rule and are
refused before they are read; an error never echoes a file that is not a scene; compressed data is
inflated under a bound and refused with a located error beyond it."""
from __future__ import annotations

import gzip
import os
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
    assert one_line(res) == (f'transpiler: error: {src}:2:1: expected a directive, got string '
                             '"a very long string that goes on ..."')


# -- item 8: decompression bombs ------------------------------------------------------------------------------

def _peak_while(fn) -> tuple[object, int]:
    """fn()'s result (or the exception it raised) and the peak of Python memory allocated meanwhile."""
    import tracemalloc

    tracemalloc.start()
    try:
        try:
            result = fn()
        except Exception as exc:  # noqa: BLE001 - returned for the test to judge
            result = exc
        return result, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_a_gzip_include_is_inflated_under_the_bound_and_refused_beyond_it(tmp_path):
    src = tmp_path / "s.pbrt"
    src.write_text('WorldBegin\nInclude "b.pbrt.gz"\nWorldEnd\n')
    bomb = tmp_path / "b.pbrt.gz"
    bomb.write_bytes(gzip.compress(b"\0" * (64 << 20)))  # 64 KB expanding to 64 MiB
    assert bomb.stat().st_size < 100_000
    res = run("convert", str(src), "--to", "pbrt-v4", "-o", str(tmp_path / "o"), "--max-input-size", "1M")
    assert one_line(res) == (f"transpiler: error: {src}:2:1: {bomb} inflates to more than --max-input-size 1 MiB "
                             "(a larger --max-input-size accepts it)")
    assert not (tmp_path / "o").exists()
    err, peak = _peak_while(lambda: transpiler.load(src, max_input_size=1 << 20))
    assert isinstance(err, ParseError) and "inflates to more than" in str(err)
    assert peak < 16 << 20, peak  # the bound and one chunk, never the 64 MiB
    # under the bound the same file is read (and fails on its content, quoted by a short token)
    bomb.write_bytes(gzip.compress(b'Shape "sphere"\n' * 1000))
    scene = transpiler.load(src, max_input_size=1 << 20)
    assert len(scene.tree["shapes"]) == 1000


def test_a_scene_file_larger_than_the_bound_is_refused_before_it_is_read(tmp_path):
    src = tmp_path / "s.pbrt"
    src.write_text("WorldBegin\n" + "# padding\n" * 300 + "WorldEnd\n")
    res = run("convert", str(src), "--to", "pbrt-v4", "-o", str(tmp_path / "o"), "--max-input-size", "1K")
    assert one_line(res) == (f"transpiler: error: {src}: the file holds 2.9 KiB, more than --max-input-size 1 KiB "
                             "(a larger --max-input-size accepts it)")
    res = run("convert", str(src), "--to", "pbrt-v4", "-o", str(tmp_path / "o"), "--max-input-size", "lots")
    assert res.returncode == 2 and "--max-input-size takes a size such as 8G" in res.stderr


def _serialized(nv: int, nf: int, data: bytes) -> bytes:
    """A version-4 .serialized block (Mitsuba 0.6 src/librender/trimesh.cpp) whose header declares nv vertices and nf
    triangles, single precision, no normals or uvs, followed in its zlib stream by `data`."""
    body = struct.pack("<I", 0x1000) + b"m\0" + struct.pack("<QQ", nv, nf) + data
    return struct.pack("<HH", 0x041C, 4) + zlib.compress(body, 9)


SQUARE = (struct.pack("<12f", 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0) + struct.pack("<6I", 0, 1, 2, 0, 2, 3))


def _serialized_scene(tmp_path: Path, data: bytes) -> Path:
    (tmp_path / "mesh.serialized").write_bytes(data)
    src = tmp_path / "s.xml"
    src.write_text('<scene version="0.6.0">\n<shape type="serialized">\n'
                   '  <string name="filename" value="mesh.serialized"/>\n</shape>\n</scene>\n')
    return src


def test_a_serialized_header_declaring_more_than_the_bound_is_refused_before_inflating(tmp_path):
    src = _serialized_scene(tmp_path, _serialized(10**9, 10**9, b""))
    res = run("convert", str(src), "--to", "pbrt-v4", "-o", str(tmp_path / "o"))
    assert one_line(res) == (f"transpiler: error: {src}:2:1: shape (serialized): mesh file 'mesh.serialized': mesh at offset 0: its "
                             "header declares 1000000000 vertices and 1000000000 triangles (22.4 GiB), more than "
                             "--max-input-size 8 GiB")
    assert not (tmp_path / "o").exists()
    # a header declaring 2 MiB, refused through the API's smaller bound
    src = _serialized_scene(tmp_path, _serialized(174763, 0, b"\0" * (174763 * 12)))
    with pytest.raises(ConversionError, match=r"\(2\.0 MiB\), more than --max-input-size 1 MiB"):
        transpiler.convert(src, tmp_path / "o", "pbrt-v4", max_input_size=1 << 20)
    assert not (tmp_path / "o").exists()
    transpiler.convert(src, tmp_path / "o", "pbrt-v4", max_input_size=4 << 20)
    assert (tmp_path / "o" / "s.pbrt").is_file()


def test_a_serialized_stream_is_inflated_only_as_far_as_its_header_declares(tmp_path):
    from transpiler.meshio.serialized import count_serialized, read_serialized

    path = tmp_path / "m.serialized"
    path.write_bytes(_serialized(4, 2, SQUARE + b"\0" * (64 << 20)))  # 64 MiB more than the header declares
    mesh, peak = _peak_while(lambda: read_serialized(path))
    assert mesh.positions.tolist() == [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
    assert mesh.indices.tolist() == [[0, 1, 2], [0, 2, 3]]
    assert peak < 8 << 20, peak
    # walking blocks (a file without dictionary) runs a stream to its end without keeping it, and refuses one
    # that holds more than its header declares
    path.write_bytes(path.read_bytes() + _serialized(4, 2, SQUARE))
    err, peak = _peak_while(lambda: count_serialized(path))
    assert isinstance(err, ValueError)
    assert str(err) == (f"{path}: the zlib stream at offset 4 holds more than the 72 bytes of mesh data its "
                        "header declares")
    assert peak < 8 << 20, peak
    path.write_bytes(_serialized(4, 2, SQUARE) + _serialized(4, 2, SQUARE))
    assert count_serialized(path) == 2


def test_a_fifo_where_a_scene_file_is_expected_is_refused_not_waited_on(tmp_path):
    """The readers' own entry points (no is_file check before them) open without blocking: a FIFO put where a
    checked regular file was, or handed to a reader, is refused at once."""
    fifo = tmp_path / "s.pbrt"
    os.mkfifo(fifo)
    code = ("import sys\nfrom transpiler.readers.pbrt import read_pbrt\n"
            "try:\n    read_pbrt(sys.argv[1])\nexcept Exception as e:\n    print(e)\n")
    res = subprocess.run([sys.executable, "-c", code, str(fifo)], capture_output=True, text=True, timeout=60)
    assert res.stdout == f"{fifo}: not a regular file\n"
