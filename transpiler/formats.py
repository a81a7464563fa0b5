"""The formats transpiler reads and writes: id -> reader, writer, file name.

Adding a format means a reader (or a dialect of one), rule tables in rules/,
a template in templates/ and one entry here.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from .errors import ParseError, UnknownFormat

if TYPE_CHECKING:
    from .native import NativeScene


@dataclass(frozen=True)
class Format:
    id: str
    description: str
    extension: str
    read: Callable[[Path], NativeScene]
    # The scene text, or (suffix, text) pairs for a scene split over several files (main first).
    write: Callable[[NativeScene, str, str], "str | list[tuple[str, str]]"] | None  # (native, source name, output stem); None: read only
    # The output files' stem as the format can name them (a Lux Include, a LuxCore scene.file); None: as given.
    file_stem: Callable[[str], str] | None = None


def _read_pbrt_v3(path: Path) -> NativeScene:
    from .readers.pbrt import read_pbrt

    return read_pbrt(path, dialect="pbrt-v3")


def _write_pbrt_v3(native: NativeScene, source: str, stem: str) -> str:
    from .writers import pbrt

    return pbrt.write(native, source, "pbrt-v3")


def _read_pbrt_v4(path: Path) -> NativeScene:
    from .readers.pbrt import read_pbrt

    return read_pbrt(path, dialect="pbrt-v4")


def _write_pbrt_v4(native: NativeScene, source: str, stem: str) -> str:
    from .writers import pbrt

    return pbrt.write(native, source, "pbrt-v4")


def _read_mitsuba(path: Path) -> NativeScene:
    from .readers.mitsuba import read_mitsuba

    return read_mitsuba(path)


def _write_mitsuba_06(native: NativeScene, source: str, stem: str) -> str:
    from .writers import mitsuba

    return mitsuba.write(native, source, "0.6.0")


def _write_mitsuba_3(native: NativeScene, source: str, stem: str) -> str:
    from .writers import mitsuba

    return mitsuba.write(native, source, "3.0.0")


def _read_luxrender(path: Path) -> NativeScene:
    from .readers.pbrt import read_pbrt

    return read_pbrt(path, dialect="luxrender")  # the shared pbrt-style tokenizer (readers/pbrt.py)


def _write_luxrender(native: NativeScene, source: str, stem: str):
    from .writers import lux

    return lux.write(native, source, stem)


def _lux_stem(stem: str) -> str:
    from .writers import lux

    return lux.file_stem(stem)


def _luxcore_stem(stem: str) -> str:
    from .writers.common import controls_replaced

    return controls_replaced(stem)  # scene.file names the .scn on one line (a newline ends a LuxCore property)


def _read_luxcore(path: Path) -> NativeScene:
    from .readers.luxcore import read_luxcore

    return read_luxcore(path)


def _write_luxcore(native: NativeScene, source: str, stem: str):
    from .writers import luxcore

    return luxcore.write(native, source, stem)


FORMATS: dict[str, Format] = {
    "pbrt-v3": Format("pbrt-v3", "pbrt-v3 .pbrt", ".pbrt", _read_pbrt_v3, _write_pbrt_v3),
    "pbrt-v4": Format("pbrt-v4", "pbrt-v4 .pbrt", ".pbrt", _read_pbrt_v4, _write_pbrt_v4),
    "mitsuba-0.6": Format("mitsuba-0.6", "Mitsuba 0.5/0.6 XML", ".xml", _read_mitsuba, _write_mitsuba_06),
    "mitsuba-3": Format("mitsuba-3", "Mitsuba 3 XML", ".xml", _read_mitsuba, _write_mitsuba_3),
    "luxrender": Format("luxrender", "LuxRender 1.x .lxs (+ .lxm/.lxo)", ".lxs", _read_luxrender, _write_luxrender,
                        _lux_stem),
    "luxcore": Format("luxcore", "LuxCoreRender 2.x SDL .cfg + .scn", ".cfg", _read_luxcore, _write_luxcore, _luxcore_stem),
}


def writable() -> list[str]:
    return [f.id for f in FORMATS.values() if f.write is not None]


def get(fmt: str) -> Format:
    """The format `fmt`; an UnknownFormat (a TranspileError) listing the known ones otherwise."""
    try:
        return FORMATS[fmt]
    except (KeyError, TypeError):
        raise UnknownFormat(f"unknown format {fmt!r} (known: {', '.join(FORMATS)})") from None


# Signals that tell pbrt-v4 from pbrt-v3 text (pbrt-v4 src/pbrt/parser.cpp, pbrt-v3 src/core/parser.cpp): each is one kind of evidence, counted once.
# v4: its own directives, bare bools, its film/sampler/material names and filter radii.
_PBRT_V4_SIGNS = (
    r'^[ \t]*(?:ColorSpace|Option|Import|Attribute)[ \t]+"',
    r'"bool[ \t]+[A-Za-z_]\w*"[ \t\r\n]*\[?[ \t\r\n]*(?:true|false)\b',
    r'^[ \t]*Film[ \t]+"(?:rgb|gbuffer|spectral)"',
    r'^[ \t]*Sampler[ \t]+"(?:zsobol|paddedsobol|pmj02bn|independent)"',
    r'(?:^[ \t]*Material[ \t]+|"string[ \t]+type"[ \t\r\n]*\[?[ \t\r\n]*)"(?:diffuse|coateddiffuse|coatedconductor|'
    r'conductor|dielectric|thindielectric|diffusetransmission|measured|interface)"',
    r'"float[ \t]+[xy]radius"',
    r'"(?:point3|vector3)[ \t]+\w+"',
    r'^[ \t]*LightSource[ \t]+"infinite"[^A-Z]*"string[ \t]+filename"',
    r'^[ \t]*(?:LightSource|AreaLightSource)[ \t]+"[a-z]+"[^A-Z]*"float[ \t]+scale"',
)
# v3: WorldEnd, quoted bools, its film/sampler/material names, filter widths and v3-only types.
_PBRT_V3_SIGNS = (
    r'^[ \t]*WorldEnd\b',
    r'"bool[ \t]+[A-Za-z_]\w*"[ \t\r\n]*\[?[ \t\r\n]*"(?:true|false)"',
    r'^[ \t]*Film[ \t]+"image"',
    r'^[ \t]*Sampler[ \t]+"(?:lowdiscrepancy|02sequence|maxmindist|random)"',
    r'(?:^[ \t]*Material[ \t]+|"string[ \t]+type"[ \t\r\n]*\[?[ \t\r\n]*)"(?:matte|plastic|metal|glass|mirror|'
    r'substrate|uber|translucent|kdsubsurface|fourier)"',
    r'"float[ \t]+[xy]width"',
    r'"(?:point|vector|color|xyz)[ \t]+\w+"',
)


def _pbrt_dialect(head: str, complete: bool = False) -> str:
    """pbrt-v4 when more kinds of v4-only evidence than v3-only evidence appear in the text (comments removed);
    pbrt-v3 otherwise, and for a file with no evidence either way (the v3 reader is the lenient default).
    `complete`: `head` is the whole file, so a missing WorldEnd counts too."""
    import re

    text = re.sub(r"#[^\n]*", "", head)
    v4 = sum(1 for p in _PBRT_V4_SIGNS if re.search(p, text, re.M))
    if complete and re.search(r"^[ \t]*WorldBegin\b", text, re.M) and not re.search(r"^[ \t]*WorldEnd\b", text, re.M):
        v4 += 1  # a whole file with a world block and no WorldEnd: pbrt-v3 requires one
    v3 = sum(1 for p in _PBRT_V3_SIGNS if re.search(p, text, re.M))
    return "pbrt-v4" if v4 > v3 else "pbrt-v3"


def detect(path: Path) -> str:
    """Guess a file's format from its name and first bytes.

    A `.pbrt` file is pbrt-v4 or pbrt-v3 by a scan of its first 64 KB (`_PBRT_V4_SIGNS` against
    `_PBRT_V3_SIGNS`; a tie, e.g. a file of shapes only, stays pbrt-v3)."""
    suffix = path.suffix.lower()
    if suffix == ".pbrt" or path.name.lower().endswith(".pbrt.gz"):
        try:
            with open(path, "rb") as f:  # the head only: the reader bounds the whole (inputs.read_bytes)
                data = f.read(1 << 20 if path.name.lower().endswith(".gz") else 65537)
        except OSError as exc:
            raise ParseError(f"cannot read input: {exc.strerror}", None) from None
        if path.name.lower().endswith(".gz"):
            import gzip
            import zlib

            try:
                data = gzip.GzipFile(fileobj=__import__("io").BytesIO(data)).read(65537)
            except (OSError, EOFError, zlib.error):
                return "pbrt-v3"
        return _pbrt_dialect(data[:65536].decode("utf-8", "replace"), complete=len(data) <= 65536)
    if suffix == ".xml":
        try:
            with open(path, "rb") as f:
                head = f.read(4096).decode("utf-8", "replace")
        except OSError as exc:
            raise ParseError(f"cannot read input: {exc.strerror}", None) from None
        import re

        m = re.search(r'<scene[^>]*version\s*=\s*["\'](\d+)\.', head)
        return "mitsuba-3" if m and int(m.group(1)) >= 2 else "mitsuba-0.6"
    if suffix in (".lxs", ".lxm", ".lxo"):
        return "luxrender"  # LuxRender 1.x scene and its include fragments (Lux core/luxparse.y)
    if suffix in (".cfg", ".scn"):
        return "luxcore"  # LuxCoreRender SDL: render configuration or scene (LuxCore src/slg/renderconfig.cpp)
    raise ParseError(f"cannot tell the format of {path.name}; give --from ({', '.join(FORMATS)})")


# The first word of a pbrt-like file (pbrt-v3 api.cpp, pbrt-v4 parser.cpp, LuxRender 1.x): a directive.
_PBRT_WORDS = frozenset((
    "Accelerator ActiveTransform AreaLightSource AttributeBegin AttributeEnd Attribute Camera ColorSpace "
    "ConcatTransform CoordinateSystem CoordSysTransform Film Identity Import Include Integrator LightSource "
    "LookAt MakeNamedMaterial MakeNamedMedium Material MediumInterface NamedMaterial ObjectBegin ObjectEnd "
    "ObjectInstance Option PixelFilter ReverseOrientation Rotate Sampler Scale Shape Texture Transform "
    "TransformBegin TransformEnd TransformTimes Translate WorldBegin WorldEnd").split())
_LUX_WORDS = frozenset(("SurfaceIntegrator VolumeIntegrator Renderer LightGroup MakeNamedVolume Interior Exterior "
                        "PortalShape PortalInstance MotionBegin MotionEnd MotionInstance Volume").split())
_FAMILY = {"pbrt-v3": "pbrt", "pbrt-v4": "pbrt", "luxrender": "pbrt", "mitsuba-0.6": "xml", "mitsuba-3": "xml",
           "luxcore": "luxcore"}
_LOOKS = {"xml": "Mitsuba XML", "pbrt": "pbrt text", "luxcore": "LuxCore properties (name = value lines)"}


def sniff(path: Path) -> str | None:
    """The format a file's first 4 KB look like, whatever its name: Mitsuba XML (`<`), LuxCore properties
    (`name = value` lines), or pbrt-like text (a pbrt or LuxRender directive first); None when it looks like
    none of them (or cannot be read)."""
    import re

    try:
        with open(path, "rb") as f:
            head = f.read(4096)
    except OSError:
        return None
    if head[:2] == b"\x1f\x8b":
        return None  # gzip: only pbrt reads it, and only by its name
    text = head.decode("utf-8", "replace").lstrip("\ufeff \t\r\n")
    if text.startswith("<"):
        m = re.search(r'<scene[^>]*version\s*=\s*["\'](\d+)\.', text)
        return "mitsuba-3" if m and int(m.group(1)) >= 2 else "mitsuba-0.6"
    lines = [ln.strip() for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        return None
    m = re.match(r"[A-Za-z]+", lines[0])
    first = m.group(0) if m else ""
    if first in _LUX_WORDS:
        return "luxrender"
    if first in _PBRT_WORDS:
        return _pbrt_dialect(text)
    if all(re.match(r"[A-Za-z_][\w.-]*\s*=", ln) for ln in lines[:5]):
        return "luxcore"
    return None


def mismatch_hint(path: Path, fmt: str) -> str | None:
    """When the file read as `fmt` looks like another kind of file: a hint naming that format, else None."""
    guess = sniff(path)
    if guess is None or _FAMILY[guess] == _FAMILY.get(fmt):
        return None
    return f"{path.name} looks like {_LOOKS[_FAMILY[guess]]}, not {fmt}: give --from {guess}, or no --from"
