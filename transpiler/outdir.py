"""Writing OUTDIR: nothing the user did not ask to replace is replaced, and a failed run leaves no
half-written output (README, Command line).

- Before anything is written, `check` refuses an OUTDIR that is not a folder, a file the output would
  replace (unless `overwrite`), a folder the output needs that is a file, and a path that leads out of
  OUTDIR through a symlink.
- Everything is written into a staging folder first. A fresh OUTDIR is the staging folder renamed in one
  step; into an existing OUTDIR the files are moved one by one, the assets first and the scene file last,
  so the scene never names a file that is not there yet. When a move fails, the files moved in are taken
  out again and the files they replaced put back.
- A staging folder's name records its process id (`.transpiler-<pid>-<random>`, and the converters'
  temporary `transpiler-generated-<pid>-<random>`): a later run removes the ones whose process is gone (a
  run killed with SIGKILL cannot remove its own), never a live run's.
- Folders are created with os.mkdir, so they follow the umask like any other program's.
"""
from __future__ import annotations

import os
import re
import secrets
import shutil
from pathlib import Path
from typing import Callable

from .errors import ConversionError, Loc

STAGE_PREFIX = ".transpiler-"
GENERATED_PREFIX = "transpiler-generated-"
_PREFIXES = (STAGE_PREFIX, GENERATED_PREFIX)
_LEFTOVER = re.compile(r"(?:\.transpiler-|transpiler-generated-)(\d+)-[0-9a-z_]+")


def make_dir(parent: Path, prefix: str, mode: int = 0o777) -> Path:
    """A new folder `<prefix><pid>-<random>` in `parent`, created with `mode` less the umask (mkdtemp's is
    0700, which a staging folder renamed to OUTDIR would keep)."""
    for _ in range(100):
        path = parent / f"{prefix}{os.getpid()}-{secrets.token_hex(4)}"
        try:
            os.mkdir(path, mode)
            return path
        except FileExistsError:
            continue
    raise FileExistsError(f"no unused folder name in {parent}")


def _alive(pid: int) -> bool:
    """Whether process `pid` runs (another user's counts as running; a reused pid keeps a leftover)."""
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


def remove_leftovers(folder: Path) -> list[Path]:
    """Remove the staging folders in `folder` that a dead process left (a kill -9 mid-run); return them.
    Only folders named by `make_dir`, owned by this user, whose recorded process no longer runs."""
    removed: list[Path] = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return removed
    uid = os.getuid() if hasattr(os, "getuid") else None
    for entry in entries:
        if not entry.name.startswith(_PREFIXES):  # cheaper than the regex, for a folder of many files
            continue
        m = _LEFTOVER.fullmatch(entry.name)
        if not m or not entry.is_dir(follow_symlinks=False):
            continue
        try:
            if uid is not None and entry.stat(follow_symlinks=False).st_uid != uid:
                continue
        except OSError:
            continue
        if not _alive(int(m.group(1))):
            shutil.rmtree(entry.path, ignore_errors=True)
            removed.append(Path(entry.path))
    return removed


def clean_leftovers(outdir: Path) -> None:
    """Remove dead runs' staging folders where a run on OUTDIR puts them: beside and inside OUTDIR. (The
    converters' folders in the temporary directory are cleaned by the run that next stages there,
    meshes.generated_dir: a conversion that generates nothing need not list a temporary directory that
    may hold thousands of other programs' files.)"""
    remove_leftovers(outdir.parent if str(outdir.parent) else Path("."))
    if outdir.is_dir():
        remove_leftovers(outdir)


def check(outdir: Path, rels: list[str], overwrite: bool) -> None:
    """Refuse, before anything is written, an output that cannot be written as asked (module docstring).
    `rels` are the output's files relative to OUTDIR."""
    for anc in [outdir, *outdir.parents]:
        if anc.exists() or anc.is_symlink():
            if not anc.is_dir():
                raise ConversionError("exists and is not a folder" + (" (OUTDIR must be a folder or not exist)"
                                      if anc == outdir else f", so OUTDIR {outdir} cannot be made"), Loc.of(anc))
            break
    if not outdir.is_dir():
        return
    top = outdir.resolve()
    for rel in rels:
        dest = outdir / rel
        for parent in reversed(Path(rel).parents[:-1]):
            d = outdir / parent
            if d.is_symlink() and not d.resolve().is_relative_to(top):
                raise ConversionError("is a symlink that leads out of OUTDIR; the output needs a folder there",
                                      Loc.of(d))
            if d.exists() and not d.is_dir():
                raise ConversionError(f"exists and is not a folder; the output needs a folder there for {rel}",
                                      Loc.of(d))
        if dest.is_dir():
            raise ConversionError("is a folder; the output writes a file there", Loc.of(dest))
        if dest.exists() or dest.is_symlink():
            if not overwrite:
                raise ConversionError("already exists (use --overwrite to replace it)", Loc.of(dest))
            if dest.is_symlink():
                raise ConversionError("is a symlink; the output does not write through it (remove it first)",
                                      Loc.of(dest))


def write(outdir: Path, files: list[tuple[str, str]], copy: Callable[[Path], None]) -> None:
    """Write the scene files (`files`: name and text, the scene to open first) and the assets (`copy(stage)`
    copies them into a folder) into OUTDIR, all or nothing (module docstring); `check` was passed first, so a
    file this replaces is one the user asked to replace."""
    fresh = not outdir.exists()
    created = _make_parents(outdir.parent) if fresh else []
    stage: Path | None = None
    try:
        stage = make_dir(outdir.parent if fresh else outdir, STAGE_PREFIX)
        for rel, text in files:
            (stage / rel).write_text(text, encoding="utf-8")
        copy(stage)
        if fresh:
            os.rename(stage, outdir)  # everything appears at once
            stage = None
        else:
            _commit(stage, outdir, [f for f, _ in files])
    except BaseException:
        if stage is not None:
            shutil.rmtree(stage, ignore_errors=True)
            stage = None
        _remove_dirs(created)
        raise
    finally:
        if stage is not None:
            shutil.rmtree(stage, ignore_errors=True)


def _commit(stage: Path, outdir: Path, scene_files: list[str]) -> None:
    """Move the staged files into the existing OUTDIR: assets first, the other scene files next, the scene
    file to open last; undo every move when one fails (the replaced files are kept aside until then)."""
    staged = sorted(p.relative_to(stage) for p in stage.rglob("*") if p.is_file() and not p.is_symlink())
    order = [p for p in staged if p.as_posix() not in scene_files]
    order += [Path(f) for f in reversed(scene_files)]  # the first scene file is the one to open: last
    backup: Path | None = None  # the replaced files, until every move is done
    done: list[tuple[Path, Path | None]] = []  # (dest, the file it replaced)
    created: list[Path] = []
    try:
        for rel in order:
            dest = outdir / rel
            created += _make_parents(dest.parent, stop=outdir)
            old = None
            if dest.exists():
                backup = backup or make_dir(outdir, STAGE_PREFIX)
                old = backup / rel
                old.parent.mkdir(parents=True, exist_ok=True)
                try:
                    os.link(dest, old)
                except OSError:
                    shutil.copy2(dest, old)
            os.replace(stage / rel, dest)
            done.append((dest, old))
    except BaseException:
        for dest, old in reversed(done):
            try:
                if old is not None:
                    os.replace(old, dest)
                else:
                    dest.unlink()
            except OSError:
                pass
        _remove_dirs(created)
        raise
    finally:
        if backup is not None:
            shutil.rmtree(backup, ignore_errors=True)


def _make_parents(folder: Path, stop: Path | None = None) -> list[Path]:
    """Create `folder` and its missing ancestors (below `stop`), return the ones created, deepest last."""
    missing = []
    for d in [folder, *folder.parents]:
        if d == stop or d.exists() or not str(d) or d == Path("."):
            break
        missing.append(d)
    created = []
    for d in reversed(missing):
        try:
            os.mkdir(d)
        except FileExistsError:
            if d.is_dir() and not d.is_symlink():
                continue  # made meanwhile by another conversion (convert_many on threads): not ours to remove
            raise
        created.append(d)
    return created


def _remove_dirs(created: list[Path]) -> None:
    """Remove the folders a failed run created, deepest first, when they are empty."""
    for d in reversed(created):
        try:
            d.rmdir()
        except OSError:
            pass
