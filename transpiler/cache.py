"""A per-user disk cache of what every run would otherwise rebuild from the same files: the validated rule
tables (YAML parsing and schema validation were a third of a small conversion's CPU time) and the compiled
Jinja templates.

Entries live in `$TRANSPILER_CACHE_DIR`, else `$XDG_CACHE_HOME/transpiler`, else `~/.cache/transpiler`; an
entry's name is a hash of what it was built from (each file's path and content, the package version and the
Python version), so an edited file or an upgraded package never meets a stale entry (a content hash, not
modification times: a file rewritten within the clock's granularity, or restored by git, is still told apart).
`TRANSPILER_CACHE_DIR=off` turns the cache off; a folder that cannot be written means no cache, never an
error: the caller builds the value as if there were none.
"""
from __future__ import annotations

import hashlib
import os
import pickle
import sys
import tempfile
from functools import lru_cache
from pathlib import Path
from typing import Callable, Iterable, TypeVar

T = TypeVar("T")

#: Names the cache folder, or `off`.
CACHE_ENV = "TRANSPILER_CACHE_DIR"
_PKG = Path(__file__).resolve().parent


def cache_dir() -> Path | None:
    """The cache folder, created if needed; None when the cache is off or the folder cannot be written."""
    return _cache_dir(os.environ.get(CACHE_ENV, ""), os.environ.get("XDG_CACHE_HOME", ""))


@lru_cache(maxsize=8)
def _cache_dir(chosen: str, xdg: str) -> Path | None:
    if chosen.lower() == "off":
        return None
    path = Path(chosen) if chosen else (Path(xdg) if xdg else Path.home() / ".cache") / "transpiler"
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return path if os.access(path, os.W_OK | os.X_OK) else None


def fingerprint(kind: str, files: Iterable[Path]) -> str:
    """A name for what `kind` builds from `files`: their paths and contents, the package version and the Python
    version (a missing file counts as such). Hashing the rule tables and the modules they are checked against
    (about 1 MB) takes a few milliseconds."""
    from . import __version__

    h = hashlib.sha1(f"{kind}\0{__version__}\0{sys.version}".encode())
    for f in files:
        h.update(f"\0{f}\0".encode())
        try:
            with open(f, "rb") as fp:
                h.update(hashlib.sha1(fp.read()).digest())
        except OSError:
            h.update(b"missing")
    return h.hexdigest()


def source_files(*names: str) -> list[Path]:
    """The package's own modules (`engine/tables.py`) and every module below the folders named (`converters/`):
    what a cached value depends on besides its input files."""
    out: list[Path] = []
    for name in names:
        p = _PKG / name
        out += sorted(p.rglob("*.py")) if p.is_dir() else [p]  # with its subpackages (converters/common/, ...)
    return out


def cached(kind: str, files: Iterable[Path], build: Callable[[], T]) -> T:
    """`build()`, or the value it gave for the same `kind` and files in an earlier run (pickled). A value that
    fails to build is not stored: its error is raised each time, as without a cache."""
    folder = cache_dir()
    if folder is None:
        return build()
    path = folder / f"{kind}-{fingerprint(kind, files)}.pickle"
    try:
        with open(path, "rb") as fp:
            return pickle.load(fp)  # noqa: S301 - the user's own cache folder, written below
    except Exception:  # noqa: BLE001 - absent, truncated or from an older layout: rebuilt
        pass
    value = build()
    try:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{kind}-", suffix=".tmp")
        with os.fdopen(fd, "wb") as fp:
            pickle.dump(value, fp, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, path)  # atomic: a run reading beside this one sees the old entry or the whole new one
    except Exception:  # noqa: BLE001 - a full disk or a value that does not pickle: no cache this time
        try:
            os.unlink(tmp)
        except (OSError, UnboundLocalError):
            pass
    return value
