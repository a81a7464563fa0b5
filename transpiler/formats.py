"""The formats transpiler reads and writes, built from the `declare` header of each format's main rule file
(rules/<id>.yaml): id, description, file extensions, how a file is detected, the reader and writer (a Python module
named by path, or the generic syntax reader and template writer), the mesh files the renderer reads.

Adding a format means rule tables in rules/ with such a header and a template in templates/; no entry here.
"""
from __future__ import annotations

import importlib
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable

from .errors import ParseError, UnknownFormat
from .resources import rules_dir

if TYPE_CHECKING:
    from .native import NativeScene


@dataclass(frozen=True)
class Format:
    """One format as its rule table's `declare` header states it (rules/<id>.yaml)."""

    id: str
    description: str
    extension: str
    read: Callable[[Path], NativeScene] | None  # None: write only
    # The scene text, or (suffix, text) pairs for a scene split over several files (main first).
    write: Callable[[NativeScene, str, str], "str | list[tuple[str, str]]"] | None  # (native, source name, output stem); None: read only
    # The output files' stem as the format can name them (a Lux Include, a LuxCore scene.file); None: as given.
    file_stem: Callable[[str], str] | None = None
    extensions: tuple[str, ...] = ()
    family: str = ""  # the syntax a file of it looks like (sniff): pbrt, xml, luxcore, json
    detect: dict = field(default_factory=dict)
    meshes: tuple[str, ...] = ()  # the mesh file formats the renderer reads
    templates: tuple[str, ...] = ()
    declaration: dict = field(default_factory=dict)  # the whole header and the syntax table, for the generic reader and writer


def _python(dotted: str) -> Callable[..., Any]:
    """The function a header names by module path (`transpiler.readers.pbrt.read_pbrt`)."""
    module, _, name = dotted.rpartition(".")
    return getattr(importlib.import_module(module), name)


def _reader(decl: dict, fid: str) -> Callable[[Path], NativeScene] | None:
    """The read function of a header's `read` entry: a Python reader named by module path (with fixed keyword
    arguments), or a generic syntax reader (`syntax: json`) configured by the rest of the entry."""
    spec = decl.get("read")
    if not spec:
        return None
    if "python" in spec:
        kwargs = dict(spec.get("kwargs") or {})
        return lambda path: _python(spec["python"])(path, **kwargs)
    from .readers import syntax

    return lambda path: syntax.read(path, fid, spec)


def _writer(decl: dict, fid: str) -> Callable[[NativeScene, str, str], Any] | None:
    """The write function of a header's `write` entry: a Python writer named by module path, called with the
    native tree, the source's name and the entry's `args` (`@stem`: the output's stem), or the generic template
    writer (`template:`, or `files:` one template per output file, plus the header's `syntax` table). Either runs with the cyclic GC paused
    (engine.gc_paused): a writer builds strings and lists, no cycles, and the collector's scans of a 100,000-element
    tree made LuxCore's write stage 1.8x slower per element than at 10,000 (benchmarks/scaling.py)."""
    spec = decl.get("write")
    if not spec:
        return None
    from .engine import gc_paused

    if "python" in spec:
        args = list(spec.get("args") or [])

        def write(native: NativeScene, source: str, stem: str) -> Any:
            with gc_paused():
                return _python(spec["python"])(native, source, *(stem if a == "@stem" else a for a in args))

        return write

    def write_template(native: NativeScene, source: str, stem: str) -> Any:
        from .writers import template

        with gc_paused():
            return template.write(native, source, stem, spec, decl.get("syntax") or {}, fid)

    return write_template


def _file_stem(spec: Any) -> Callable[[str], str] | None:
    """The output stem as a header's `file_stem` entry makes it: every character its `unsafe` pattern matches as
    `replace` (`_`), `empty` when nothing is left; or a Python function named by module path."""
    if not spec:
        return None
    if isinstance(spec, str):
        return lambda s: _python(spec)(s)
    unsafe, by, empty = re.compile(spec["unsafe"]), spec.get("replace", "_"), spec.get("empty", "")
    return lambda s: unsafe.sub(by, s) or empty or s


def _format(fid: str, decl: dict) -> Format:
    exts = tuple(decl.get("extensions") or ())
    stem = _file_stem(decl.get("file_stem"))
    write = decl.get("write") or {}
    return Format(fid, decl.get("description", fid), exts[0] if exts else "", _reader(decl, fid), _writer(decl, fid),
                  stem, exts, decl.get("family", ""),
                  dict(decl.get("detect") or {}), tuple(decl.get("meshes") or ()),
                  tuple([write["template"]] if "template" in write else [f["template"] for f in write["files"]]
                        if "files" in write else decl.get("templates") or ()), decl)


def _headers() -> list[tuple[int, str, dict]]:
    """(order, id, header) of every main rule file (`rules/<id>.yaml`) with a `declare` header."""
    from .engine.tables import load_yaml

    found: list[tuple[int, str, dict]] = []
    for path in sorted(rules_dir().glob("*.yaml")):
        doc = load_yaml(path)
        # Only the main file, rules/<id>.yaml, holds a header; rules/<id>.<part>.yaml hold rules.
        if isinstance(doc, dict) and doc.get("format") == path.stem and isinstance(doc.get("declare"), dict):
            # The `syntax` table, beside the header, belongs to the format's writer.
            decl = {**doc["declare"], "syntax": doc.get("syntax") or {}}
            found.append((int(decl.get("order", 1000)), str(doc["format"]), decl))
    return sorted(found, key=lambda t: (t[0], t[1]))


def _declared() -> dict[str, Format]:
    """Every format whose main rule file has a `declare` header, in the headers' `order`. The headers are read
    once and cached with the rule tables (transpiler/cache.py), so a CLI call does not parse every rule file."""
    from .cache import cached, source_files

    files = [*sorted(rules_dir().glob("*.yaml")), *source_files("engine/tables.py", "formats.py")]
    return {fid: _format(fid, decl) for _, fid, decl in cached("formats", files, _headers)}


FORMATS: dict[str, Format] = _declared()


def writable() -> list[str]:
    return [f.id for f in FORMATS.values() if f.write is not None]


def readable() -> list[str]:
    return [f.id for f in FORMATS.values() if f.read is not None]


def get(fmt: str) -> Format:
    """The format `fmt`; an UnknownFormat (a TranspileError) listing the known ones otherwise."""
    try:
        return FORMATS[fmt]
    except (KeyError, TypeError):
        raise UnknownFormat(f"unknown format {fmt!r} (known: {', '.join(FORMATS)})") from None


# Signals that tell pbrt-v4 from pbrt-v3 text (what pbrt-v4's src/pbrt/parser.cpp and scene.cpp accept and pbrt-v3
# refuses): each is one kind of evidence, counted once. Each pattern comes with words one of which any text it
# matches holds: a text without them is not searched (a pattern that finds nothing scans the whole 64 KB head).
# v4: its own directives, bare bools, its film/sampler/material names and filter radii.
_PBRT_V4_SIGNS = (
    (r'^[ \t]*(?:ColorSpace|Option|Import|Attribute)[ \t]+"', ("ColorSpace", "Option", "Import", "Attribute")),
    (r'"bool[ \t]+[A-Za-z_]\w*"[ \t\r\n]*\[?[ \t\r\n]*(?:true|false)\b', ('"bool',)),
    (r'^[ \t]*Film[ \t]+"(?:rgb|gbuffer|spectral)"', ("Film",)),
    (r'^[ \t]*Sampler[ \t]+"(?:zsobol|paddedsobol|pmj02bn|independent)"', ("Sampler",)),
    (r'(?:^[ \t]*Material[ \t]+|"string[ \t]+type"[ \t\r\n]*\[?[ \t\r\n]*)"(?:diffuse|coateddiffuse|coatedconductor|'
     r'conductor|dielectric|thindielectric|diffusetransmission|measured|interface)"', ("Material", '"string')),
    (r'"float[ \t]+[xy]radius"', ("radius",)),
    (r'"(?:point3|vector3)[ \t]+\w+"', ('"point3', '"vector3')),
    (r'^[ \t]*LightSource[ \t]+"infinite"[^A-Z]*"string[ \t]+filename"', ('"infinite"',)),
    (r'^[ \t]*(?:LightSource|AreaLightSource)[ \t]+"[a-z]+"[^A-Z]*"float[ \t]+scale"', ("scale",)),
)
# v3: WorldEnd, quoted bools, its film/sampler/material names, filter widths and v3-only types.
_PBRT_V3_SIGNS = (
    (r'^[ \t]*WorldEnd\b', ("WorldEnd",)),
    (r'"bool[ \t]+[A-Za-z_]\w*"[ \t\r\n]*\[?[ \t\r\n]*"(?:true|false)"', ('"bool',)),
    (r'^[ \t]*Film[ \t]+"image"', ("Film",)),
    (r'^[ \t]*Sampler[ \t]+"(?:lowdiscrepancy|02sequence|maxmindist|random)"', ("Sampler",)),
    (r'(?:^[ \t]*Material[ \t]+|"string[ \t]+type"[ \t\r\n]*\[?[ \t\r\n]*)"(?:matte|plastic|metal|glass|mirror|'
     r'substrate|uber|translucent|kdsubsurface|fourier)"', ("Material", '"string')),
    (r'"float[ \t]+[xy]width"', ("width",)),
    (r'"(?:point|vector|color|xyz)[ \t]+\w+"', ('"point', '"vector', '"color', '"xyz')),
)


def _signs(text: str, signs: tuple[tuple[str, tuple[str, ...]], ...]) -> int:
    """How many of `signs` the text shows (each pattern searched only where one of its words occurs)."""
    return sum(1 for pattern, words in signs
               if any(w in text for w in words) and re.search(pattern, text, re.M))


def _pbrt_dialect(head: str, complete: bool = False) -> str:
    """pbrt-v4 when more kinds of v4-only evidence than v3-only evidence appear in the text (comments removed);
    pbrt-v3 otherwise, and for a file with no evidence either way (the v3 reader is the lenient default).
    `complete`: `head` is the whole file, so a missing WorldEnd counts too."""
    text = re.sub(r"#[^\n]*", "", head) if "#" in head else head
    v4 = _signs(text, _PBRT_V4_SIGNS)
    if complete and "WorldBegin" in text and re.search(r"^[ \t]*WorldBegin\b", text, re.M) \
            and not ("WorldEnd" in text and re.search(r"^[ \t]*WorldEnd\b", text, re.M)):
        v4 += 1  # a whole file with a world block and no WorldEnd: pbrt-v3 requires one
    v3 = _signs(text, _PBRT_V3_SIGNS)
    return "pbrt-v4" if v4 > v3 else "pbrt-v3"


def pbrt_dialect_of(path: Path) -> str:
    """pbrt-v4 or pbrt-v3 for a `.pbrt` (or `.pbrt.gz`) file, by a scan of its first 64 KB (`_PBRT_V4_SIGNS`
    against `_PBRT_V3_SIGNS`; a tie, e.g. a file of shapes only, stays pbrt-v3): the pbrt headers' `detect`."""
    gz = path.name.lower().endswith(".gz")
    try:
        with open(path, "rb") as f:  # the head only: the reader bounds the whole (inputs.read_bytes)
            data = f.read(1 << 20 if gz else 65537)
    except OSError as exc:
        raise ParseError(f"cannot read input: {exc.strerror}", None) from None
    if gz:
        import gzip
        import io
        import zlib

        try:
            data = gzip.GzipFile(fileobj=io.BytesIO(data)).read(65537)
        except (OSError, EOFError, zlib.error):
            return "pbrt-v3"
    return _pbrt_dialect(data[:65536].decode("utf-8", "replace"), complete=len(data) <= 65536)


def _head(path: Path) -> str:
    try:
        with open(path, "rb") as f:
            return f.read(4096).decode("utf-8", "replace")
    except OSError as exc:
        raise ParseError(f"cannot read input: {exc.strerror}", None) from None


def _detects(f: Format, path: Path, head: str | None = None) -> bool:
    """Whether the header's `detect` entry claims the file: `python` (a function of the path returning the id it
    detects), `head_regex` (a regular expression found in the first 4 KB)."""
    d = f.detect
    if "python" in d:
        return _python(d["python"])(path) == f.id
    if "head_regex" in d:
        return re.search(d["head_regex"], _head(path) if head is None else head, re.M) is not None
    return False


def _pick(candidates: list[Format], path: Path, head: str | None = None) -> Format | None:
    """The candidate whose `detect` claims the file, else the one marked `default`, else the only one."""
    for f in candidates:
        if _detects(f, path, head):
            return f
    defaults = [f for f in candidates if f.detect.get("default")]
    if defaults:
        return defaults[0]
    return candidates[0] if len(candidates) == 1 else None


def detect(path: Path) -> str:
    """Guess a file's format from its name (the headers' `extensions`) and, where formats share an extension,
    their `detect` entries (`.pbrt`: pbrt_dialect_of; `.xml`: the scene version)."""
    name = path.name.lower()
    candidates = [f for f in FORMATS.values() if f.read is not None and any(name.endswith(e) for e in f.extensions)]
    found = _pick(candidates, path) if candidates else None
    if found is None:
        raise ParseError(f"cannot tell the format of {path.name}; give --from ({', '.join(FORMATS)})")
    return found.id


# The first word of a pbrt-like file (pbrt-v3 api.cpp, pbrt-v4 parser.cpp, LuxRender 1.x): a directive.
_PBRT_WORDS = frozenset((
    "Accelerator ActiveTransform AreaLightSource AttributeBegin AttributeEnd Attribute Camera ColorSpace "
    "ConcatTransform CoordinateSystem CoordSysTransform Film Identity Import Include Integrator LightSource "
    "LookAt MakeNamedMaterial MakeNamedMedium Material MediumInterface NamedMaterial ObjectBegin ObjectEnd "
    "ObjectInstance Option PixelFilter ReverseOrientation Rotate Sampler Scale Shape Texture Transform "
    "TransformBegin TransformEnd TransformTimes Translate WorldBegin WorldEnd").split())
_LUX_WORDS = frozenset(("SurfaceIntegrator VolumeIntegrator Renderer LightGroup MakeNamedVolume Interior Exterior "
                        "PortalShape PortalInstance MotionBegin MotionEnd MotionInstance Volume").split())
_LOOKS = {"xml": "Mitsuba XML", "pbrt": "pbrt text", "luxcore": "LuxCore properties (name = value lines)",
          "json": "JSON"}


def sniff(path: Path) -> str | None:
    """The format a file's first 4 KB look like, whatever its name: Mitsuba XML (`<`), LuxCore properties
    (`name = value` lines), or pbrt-like text (a pbrt or LuxRender directive first); None when it looks like
    none of them (or cannot be read)."""
    try:
        with open(path, "rb") as f:
            head = f.read(4096)
    except OSError:
        return None
    if head[:2] == b"\x1f\x8b":
        return None  # gzip: only pbrt reads it, and only by its name
    text = head.decode("utf-8", "replace").lstrip("\ufeff \t\r\n")
    for family, first in (("xml", "<"), ("json", "{")):
        if text.startswith(first):
            found = _pick([f for f in FORMATS.values() if f.family == family and f.read is not None], path, text)
            return found.id if found else None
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
    family = FORMATS[fmt].family if fmt in FORMATS else None
    if guess is None or FORMATS[guess].family == family:
        return None
    return f"{path.name} looks like {_LOOKS.get(FORMATS[guess].family, guess)}, not {fmt}: give --from {guess}, or no --from"
