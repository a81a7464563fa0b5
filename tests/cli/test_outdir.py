"""Writing OUTDIR (issue 14, items 3 and 4): no file in OUTDIR is replaced unless the user asks, nothing is
written when the run refuses, the scene file is moved in last, a failed move is undone, and a killed run's
staging folders are removed by the next run (never a live run's)."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT, SCENES

import transpiler
from transpiler.errors import ConversionError


def run(*args: str, env: dict | None = None, code: str | None = None, umask: int | None = None
        ) -> subprocess.CompletedProcess:
    """The CLI (or `code` before it: a patch) in a fresh interpreter."""
    head = [sys.executable, "-c", code + "\nfrom transpiler.cli import main\nsys.exit(main(sys.argv[1:]))"] \
        if code else [sys.executable, "-m", "transpiler"]
    return subprocess.run([*head, *args], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, **(env or {})},
                          preexec_fn=(lambda: os.umask(umask)) if umask is not None else None)


def listing(folder: Path) -> dict[str, bytes]:
    """Every file below `folder` (hidden ones too) -> its bytes; folders end in '/'."""
    out = {}
    for p in sorted(folder.rglob("*")):
        rel = p.relative_to(folder).as_posix()
        out[rel + "/" if p.is_dir() else rel] = b"" if p.is_dir() else p.read_bytes()
    return out


def samples(tmp_path: Path) -> Path:
    """A copy of the sample scenes (cornell-box.xml and the unrelated cornell-box.pbrt)."""
    d = tmp_path / "scenes"
    d.mkdir()
    for name in ("cornell-box.xml", "cornell-box.pbrt"):
        shutil.copy(SCENES / name, d / name)
    return d


def test_a_file_in_outdir_is_replaced_only_with_overwrite(tmp_path):
    scenes = samples(tmp_path)
    before = listing(scenes)
    res = run("convert", str(scenes / "cornell-box.xml"), "--to", "pbrt-v4", "-o", str(scenes))
    assert res.returncode == 1
    assert res.stderr == (f"transpiler: error: {scenes / 'cornell-box.pbrt'}: already exists "
                          "(use --overwrite to replace it)\n")
    assert listing(scenes) == before  # nothing written, nothing replaced, no staging folder
    with pytest.raises(ConversionError, match="already exists"):
        transpiler.convert(scenes / "cornell-box.xml", scenes, "pbrt-v4")
    assert listing(scenes) == before
    res = run("convert", str(scenes / "cornell-box.xml"), "--to", "pbrt-v4", "-o", str(scenes), "--overwrite")
    assert res.returncode == 0, res.stderr
    after = listing(scenes)
    assert sorted(after) == sorted(before)
    assert after["cornell-box.pbrt"] != before["cornell-box.pbrt"]


def test_a_converted_image_does_not_clobber_an_unrelated_file(tmp_path):
    images = pytest.importorskip("transpiler.images")
    import numpy as np

    scene = tmp_path / "scene"
    scene.mkdir()
    pixels = np.full((2, 2, 3), 0.5, np.float32)
    images.write_image(images.Image(pixels, "srgb", 8, "bmp"), scene / "tex.bmp")
    images.write_image(images.Image(pixels * 0, "srgb", 8, "png"), scene / "tex.png")  # not the scene's
    src = scene / "s.xml"
    src.write_text('<scene version="0.6.0">\n<bsdf type="diffuse" id="d"><texture type="bitmap" '
                   'name="reflectance"><string name="filename" value="tex.bmp"/></texture></bsdf>\n'
                   '<shape type="sphere"><ref id="d"/></shape>\n</scene>\n')
    before = listing(scene)
    res = run("convert", str(src), "--to", "pbrt-v3", "-o", str(scene))  # pbrt-v3 reads no BMP: tex.png
    assert res.returncode == 1
    assert res.stderr == f"transpiler: error: {scene / 'tex.png'}: already exists (use --overwrite to replace it)\n"
    assert listing(scene) == before
    # the scene's own assets are already in place when OUTDIR is the scene's folder: neither copied nor refused
    (scene / "tex.png").unlink()
    res = run("convert", str(src), "--to", "mitsuba-3", "-o", str(scene / "m3"))
    res = run("convert", str(src), "--to", "pbrt-v4", "-o", str(scene))
    assert res.returncode == 0, res.stderr
    assert sorted(listing(scene)) == ["m3/", "m3/s.xml", "m3/tex.bmp", "s.pbrt", "s.xml", "tex.bmp"]


def test_new_files_join_an_existing_outdir_and_its_other_files_stay(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    res = run("convert", str(SCENES / "cornell-box.pbrt"), "--to", "mitsuba-3", "-o", str(out))
    assert res.returncode == 0, res.stderr
    assert res.stderr.strip().endswith(f"wrote {out / 'cornell-box.xml'} (added to the existing folder {out})")
    files = listing(out)
    assert files["notes.txt"] == b"mine"
    assert sorted(files) == ["cornell-box.xml", "meshes/", *sorted(f for f in files if f.startswith("meshes/") and
                                                                     f != "meshes/"), "notes.txt"]
    assert not [f for f in files if ".transpiler-" in f]


def test_outdir_holding_a_file_where_a_folder_is_needed_writes_nothing(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "meshes").write_text("not a folder")
    before = listing(out)
    res = run("convert", str(SCENES / "cornell-box.pbrt"), "--to", "mitsuba-3", "-o", str(out))
    assert res.returncode == 1
    line = res.stderr.strip()
    assert line.startswith(f"transpiler: error: {out / 'meshes'}: exists and is not a folder; the output needs a "
                           "folder there for meshes/")
    assert listing(out) == before  # the scene that would name the missing meshes is not there


def test_outdir_that_is_a_file_is_named_as_the_user_gave_it(tmp_path):
    f = tmp_path / "out.txt"
    f.write_text("x")
    res = run("convert", str(SCENES / "cornell-box.xml"), "--to", "pbrt-v4", "-o", str(f))
    assert res.returncode == 1
    assert res.stderr == f"transpiler: error: {f}: exists and is not a folder (OUTDIR must be a folder or not exist)\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.txt"]
    res = run("convert", str(SCENES / "cornell-box.xml"), "--to", "pbrt-v4", "-o", str(f / "sub"))
    assert res.stderr == (f"transpiler: error: {f}: exists and is not a folder, so OUTDIR {f / 'sub'} cannot be "
                          "made\n")


def test_the_scene_file_is_moved_in_last_and_a_failed_move_is_undone(tmp_path, monkeypatch):
    out = tmp_path / "out"
    transpiler.convert(SCENES / "cornell-box.pbrt", out, "luxcore")
    moved: list[str] = []
    real = os.replace

    def replace(src, dst):
        if ".transpiler-" in str(src) and str(dst).startswith(str(out)):
            moved.append(Path(dst).relative_to(out).as_posix())
        real(src, dst)

    monkeypatch.setattr(os, "replace", replace)
    transpiler.convert(SCENES / "cornell-box.pbrt", out, "luxcore", overwrite=True)
    assert moved[-2:] == ["cornell-box.scn", "cornell-box.cfg"]  # the .cfg names the .scn: the very last
    assert all(m.startswith("meshes/") for m in moved[:-2]) and len(moved) == 10  # 8 meshes

    def failing(src, dst):
        if ".transpiler-" in str(src) and Path(dst).name == "cornell-box.scn":
            raise OSError(28, "No space left on device", str(dst))
        real(src, dst)

    for p in out.rglob("*"):
        if p.is_file():
            p.write_bytes(b"old " + p.name.encode())
    before = listing(out)
    monkeypatch.setattr(os, "replace", failing)
    with pytest.raises(OSError):
        transpiler.convert(SCENES / "cornell-box.pbrt", out, "luxcore", overwrite=True)
    assert listing(out) == before  # every replaced file back, no staging folder


KILL_IN_STAGE = """import os, signal, sys
import transpiler.assets as a
copy = a.copy_into
def copy_and_die(plan, stage, moves):
    copy(plan, stage, moves)
    os.kill(os.getpid(), signal.SIGKILL)
a.copy_into = copy_and_die"""

KILL_IN_COMMIT = """import os, signal, sys
real, n = os.replace, [0]
def replace(src, dst):
    if ".transpiler-" in str(src):
        n[0] += 1
        if n[0] == 3:
            os.kill(os.getpid(), signal.SIGKILL)
    real(src, dst)
os.replace = replace"""


def test_a_killed_runs_staging_folders_are_removed_by_the_next_run_and_a_live_runs_kept(tmp_path):
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    env = {"TMPDIR": str(tmp)}
    out = tmp_path / "out"
    args = ("convert", str(SCENES / "cornell-box.pbrt"), "--to", "mitsuba-3", "-o", str(out), "-q")
    res = run(*args, env=env, code=KILL_IN_STAGE)
    assert res.returncode == -9
    stages = [p.name for p in tmp_path.iterdir() if p.name.startswith(".transpiler-")]
    generated = [p.name for p in tmp.iterdir() if p.name.startswith("transpiler-generated-")]
    assert len(stages) == 1 and len(generated) == 1 and not out.exists()
    live = tmp_path / f".transpiler-{os.getpid()}-live"  # this test's own process: alive
    live.mkdir()
    (tmp / f"transpiler-generated-{os.getpid()}-live").mkdir()
    res = run(*args, env=env)
    assert res.returncode == 0, res.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == [live.name, "out", "tmp"]
    assert [p.name for p in tmp.iterdir()] == [f"transpiler-generated-{os.getpid()}-live"]
    complete = listing(out)
    # killed while moving into an existing OUTDIR: two meshes are in, the scene is not; the next run cleans up
    shutil.rmtree(out)
    out.mkdir()
    res = run(*args, env=env, code=KILL_IN_COMMIT)
    assert res.returncode == -9
    inside = listing(out)
    placed = [f for f in inside if not f.startswith(".transpiler-")]
    assert "cornell-box.xml" not in placed and len([f for f in placed if f.endswith(".ply")]) == 2
    assert len([f for f in inside if f.startswith(".transpiler-") and f.count("/") == 1 and f.endswith("/")]) == 1
    res = run(*args, "--overwrite", env=env)
    assert res.returncode == 0, res.stderr
    assert listing(out) == complete


def test_outdir_follows_the_umask(tmp_path):
    out = tmp_path / "out"
    res = run("convert", str(SCENES / "cornell-box.pbrt"), "--to", "mitsuba-3", "-o", str(out), "-q", umask=0o027)
    assert res.returncode == 0, res.stderr
    assert (out.stat().st_mode & 0o777, (out / "meshes").stat().st_mode & 0o777) == (0o750, 0o750)


def test_a_symlinked_folder_in_outdir_leading_out_of_it_is_not_written_through(tmp_path):
    out, elsewhere = tmp_path / "out", tmp_path / "elsewhere"
    out.mkdir()
    elsewhere.mkdir()
    (out / "meshes").symlink_to(elsewhere)
    res = run("convert", str(SCENES / "cornell-box.pbrt"), "--to", "mitsuba-3", "-o", str(out), "--overwrite")
    assert (res.returncode, res.stderr) == (1, f"transpiler: error: {out / 'meshes'}: is a symlink that leads out "
                                               "of OUTDIR; the output needs a folder there\n")
    assert list(elsewhere.iterdir()) == [] and sorted(p.name for p in out.iterdir()) == ["meshes"]


def test_a_parent_folder_made_meanwhile_by_another_conversion_is_taken_and_not_removed(tmp_path, monkeypatch):
    """Two conversions on threads (convert_many with a ThreadPoolExecutor) may both find OUTDIR's parent missing;
    the one that makes it second takes it as it is, and counts it as not its own (a failure removes only its own)."""
    from transpiler import outdir

    shared = tmp_path / "all"
    real_mkdir = os.mkdir

    def mkdir_after_the_other(path, *args):
        if Path(path) == shared:
            real_mkdir(path, *args)  # the other conversion got there first
        elif Path(path).name == "raced":
            Path(path).write_text("x")  # a file appeared there meanwhile
        return real_mkdir(path, *args)

    monkeypatch.setattr(outdir.os, "mkdir", mkdir_after_the_other)
    assert outdir._make_parents(shared / "one") == [shared / "one"]
    assert shared.is_dir() and (shared / "one").is_dir()
    with pytest.raises(FileExistsError):  # a file in the way is still an error
        outdir._make_parents(tmp_path / "raced" / "two")
