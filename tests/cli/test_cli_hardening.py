"""Small command-line failures (issue 14, item 10): each is one line on stderr, found before anything is
written, and says what to do; a closed stdout pipe ends a listing quietly. (-o FILE and the umask are in
tests/cli/test_outdir.py.)"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from conftest import ROOT, SCENES


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "transpiler", *args], capture_output=True, text=True, cwd=ROOT)


def test_a_report_that_cannot_be_written_is_refused_before_the_scene_is_written(tmp_path):
    folder = tmp_path / "report"
    folder.mkdir()
    out = tmp_path / "out"
    res = run("convert", str(SCENES / "cornell-box.xml"), "--to", "pbrt-v4", "-o", str(out), "--report", str(folder))
    assert (res.returncode, res.stderr) == (1, f"transpiler: error: --report {folder}: is a folder, not a file\n")
    assert not out.exists()
    (tmp_path / "file").write_text("x")
    res = run("convert", str(SCENES / "cornell-box.xml"), "--to", "pbrt-v4", "-o", str(out), "--report",
              str(tmp_path / "file" / "r.json"))
    assert (res.returncode, res.stderr) == (1, f"transpiler: error: --report {tmp_path / 'file' / 'r.json'}: "
                                               f"{tmp_path / 'file'} is not a folder\n")
    assert not out.exists()


def test_a_closed_stdout_ends_a_listing_quietly():
    for command in ("formats", "converters"):
        p = subprocess.Popen([sys.executable, "-m", "transpiler", command], cwd=ROOT, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE)
        p.stdout.close()  # the reader is gone before the first line, as `| head -0`
        err = p.stderr.read()
        p.stderr.close()
        assert (p.wait(), err) == (0, b""), command
    res = subprocess.run(f"'{sys.executable}' -m transpiler converters | head -1", shell=True, cwd=ROOT,
                         capture_output=True, text=True)
    assert res.stdout.startswith("common.camera.") and res.stderr == ""


def test_missing_assets_are_counted_with_the_first_few_and_the_way_out(tmp_path):
    src = tmp_path / "s.pbrt"
    src.write_text("WorldBegin\n" + "".join(f'Shape "plymesh" "string filename" "models/m{i}.ply"\n'
                                            for i in range(5)) + "WorldEnd\n")
    res = run("convert", str(src), "--to", "mitsuba-3", "-o", str(tmp_path / "o"))
    assert (res.returncode, res.stderr) == (1, (
        f"transpiler: error: {src}:2:1: referenced mesh file not found: {tmp_path / 'models' / 'm0.ply'}; 5 "
        "referenced files are missing (models/m0.ply, models/m1.ply, models/m2.ply, ...): --missing-assets warn "
        "converts without them\n"))
    res = run("convert", str(src), "--to", "pbrt-v4", "-o", str(tmp_path / "o"))  # the PLY copied, not read
    assert res.returncode == 1 and res.stderr.endswith(
        "5 referenced files are missing (models/m0.ply, models/m1.ply, models/m2.ply, ...): --missing-assets warn "
        "converts without them\n")
    src.write_text('WorldBegin\nShape "plymesh" "string filename" "gone.ply"\nWorldEnd\n')
    res = run("convert", str(src), "--to", "mitsuba-3", "-o", str(tmp_path / "o"))
    assert res.stderr.endswith(f"{tmp_path / 'gone.ply'} (--missing-assets warn converts without it)\n")
    assert not (tmp_path / "o").exists()


def test_a_wrong_from_says_which_format_the_file_looks_like(tmp_path):
    xml = SCENES / "cornell-box.xml"
    res = run("convert", str(xml), "--from", "pbrt-v3", "--to", "pbrt-v4", "-o", str(tmp_path / "o"))
    assert (res.returncode, res.stderr) == (1, (
        f"transpiler: error: {xml}:1:1: unknown directive '<?xml' (cornell-box.xml looks like Mitsuba XML, not "
        "pbrt-v3: give --from mitsuba-0.6, or no --from)\n"))
    pbrt = SCENES / "cornell-box.pbrt"
    res = run("convert", str(pbrt), "--from", "mitsuba-3", "--to", "pbrt-v4", "-o", str(tmp_path / "o"))
    assert (res.returncode, res.stderr) == (1, (
        f"transpiler: error: {pbrt}:1:1: malformed XML: Start tag expected, '<' not found (cornell-box.pbrt looks "
        "like pbrt text, not mitsuba-3: give --from pbrt-v3, or no --from)\n"))
    scn = tmp_path / "x.scn"
    scn.write_text("scene.camera.lookat.orig = 0 0 1\n")
    res = run("convert", str(scn), "--from", "luxrender", "--to", "pbrt-v4", "-o", str(tmp_path / "o"))
    assert res.stderr.endswith("(x.scn looks like LuxCore properties (name = value lines), not luxrender: give "
                               "--from luxcore, or no --from)\n")
    # a file that merely fails in its own format gets no hint
    bad = tmp_path / "bad.pbrt"
    bad.write_text("WorldBegin\nFrobnicate\n")
    res = run("convert", str(bad), "--from", "pbrt-v3", "--to", "pbrt-v4", "-o", str(tmp_path / "o"))
    assert res.stderr == f"transpiler: error: {bad}:2:1: unknown directive 'Frobnicate'\n"
    assert not (tmp_path / "o").exists()
