"""The formats transpiler reads and writes: id -> reader, writer, file name.

Adding a format means a reader (or a dialect of one), rule tables in rules/,
a template in templates/ and one entry here.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from .errors import ParseError
from .native import NativeScene


@dataclass(frozen=True)
class Format:
    id: str
    description: str
    extension: str
    read: Callable[[Path], NativeScene]
    write: Callable[[NativeScene, str], str] | None  # None: read only, for now


def _read_pbrt_v3(path: Path) -> NativeScene:
    from .readers.pbrt import read_pbrt

    return read_pbrt(path, dialect="pbrt-v3")


def _write_pbrt_v3(native: NativeScene, source: str) -> str:
    from .writers import pbrt

    return pbrt.write(native, source, "pbrt-v3")


def _read_pbrt_v4(path: Path) -> NativeScene:
    from .readers.pbrt import read_pbrt

    return read_pbrt(path, dialect="pbrt-v4")


def _write_pbrt_v4(native: NativeScene, source: str) -> str:
    from .writers import pbrt

    return pbrt.write(native, source, "pbrt-v4")


def _read_mitsuba(path: Path) -> NativeScene:
    from .readers.mitsuba import read_mitsuba

    return read_mitsuba(path)


def _write_mitsuba_06(native: NativeScene, source: str) -> str:
    from .writers import mitsuba

    return mitsuba.write(native, source, "0.6.0")


def _write_mitsuba_3(native: NativeScene, source: str) -> str:
    from .writers import mitsuba

    return mitsuba.write(native, source, "3.0.0")


FORMATS: dict[str, Format] = {
    "pbrt-v3": Format("pbrt-v3", "pbrt-v3 .pbrt", ".pbrt", _read_pbrt_v3, _write_pbrt_v3),
    "pbrt-v4": Format("pbrt-v4", "pbrt-v4 .pbrt", ".pbrt", _read_pbrt_v4, _write_pbrt_v4),
    "mitsuba-0.6": Format("mitsuba-0.6", "Mitsuba 0.5/0.6 XML", ".xml", _read_mitsuba, _write_mitsuba_06),
    "mitsuba-3": Format("mitsuba-3", "Mitsuba 3 XML", ".xml", _read_mitsuba, _write_mitsuba_3),
}


def writable() -> list[str]:
    return [f.id for f in FORMATS.values() if f.write is not None]


def get(fmt: str) -> Format:
    try:
        return FORMATS[fmt]
    except KeyError:
        raise KeyError(f"unknown format {fmt!r} (known: {', '.join(FORMATS)})") from None


def detect(path: Path) -> str:
    """Guess a file's format from its name and first bytes."""
    suffix = path.suffix.lower()
    if suffix == ".pbrt":
        return "pbrt-v3"
    if suffix == ".xml":
        try:
            head = path.read_bytes()[:4096].decode("utf-8", "replace")
        except OSError as exc:
            raise ParseError(f"cannot read input: {exc.strerror}", None) from None
        import re

        m = re.search(r'<scene[^>]*version\s*=\s*["\'](\d+)\.', head)
        return "mitsuba-3" if m and int(m.group(1)) >= 2 else "mitsuba-0.6"
    raise ParseError(f"cannot tell the format of {path.name}; give --from ({', '.join(FORMATS)})")
