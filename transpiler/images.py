"""Image files (textures, environment maps): reading, writing, and converting
between the formats the renderers read.

Two libraries do the work (issue 17, item 4: before, Pillow, OpenCV and the OpenEXR bindings, OpenCV alone 173 MB
of a 321 MB install, there for HDR, PFM and 16-bit PNG), with exceptions in numpy where it was slow:

- OpenImageIO (the ``OpenImageIO`` wheel, the image library of the VFX and rendering world, and LuxCore's own:
  src/slg/imagemap/imagemap.cpp) reads PNG 8 and 16-bit, JPEG, TGA, BMP, Radiance HDR (RGBE, flat or run-length
  encoded) and PFM (either byte order, stored bottom-to-top, its |scale| multiplied in as pbrt and Mitsuba do),
  and writes all of them but PFM.
- OpenEXR stays on the official ``OpenEXR`` bindings (3.x): OpenImageIO 3.2 reads a float EXR in 1.8 times
  their time and writes it in 1.2 times (benchmarks/images.py, 2048 x 1024), for the same pixels.
- PFM is written here with numpy (a two-line header and the rows bottom to top, pbrt-v3's WritePFM layout):
  OpenImageIO's PNM writer took twice OpenCV's time.
- TGA, BMP and PFM in their plain layouts (uncompressed true colour or grey TGA; 24 or 32-bit BI_RGB BMP without
  a colour table; PFM with a header of plain numbers) are read here with numpy (_read_plain, _plain_pfm: a
  header, then the rows as stored), giving exactly the pixels OpenImageIO gives; every other layout (RLE,
  palettes, 16-bit, other headers, comments, a truncated file) is read, or refused, by OpenImageIO.

What the move cost, and what was done about it (benchmarks/images.py's cases, 2048 x 1024, ms: Pillow/OpenCV ->
OpenImageIO as first moved -> now, the three interleaved case by case in one run, best of 8 rounds of 3, on a
two-core machine under a render load). OpenImageIO's TGA and BMP readers convert pixel by pixel: 10.2 -> 89.3 ->
7.2 and 13.8 -> 31.1 -> 7.8, now with the numpy reader; its PFM reader row by row: 91.6 -> 91.1 -> 23.9. Its
16-bit PNG writer ran zlib's default strategy: 259.3 -> 442.8, now 231.1 with Z_RLE as OpenCV compressed
(OpenImageIO's "compression" "rle"), and the file is OpenCV's 11.30 MB, not 11.40. Quantising in place made
every integer write faster (JPEG 67.6 -> 65.1 -> 37.3, BMP 62.5 -> 78.6 -> 45.9). The one row still behind is
reading an 8-bit PNG: even in this run (49.6 -> 48.0 -> 49.6), 6 to 19 ms slower in five others. OpenImageIO
reads Pillow's file faster than Pillow did (38 against 41), but the file it writes with the Sub filter alone
(4.17 MB against 3.88) inflates slower; that filter is what makes writing it 222 ms against Pillow's 465, and
another would change the bytes of every PNG written. EXR is on the same bindings throughout (its rows move with
the load only). In all, writes 1768 -> 1666 -> 1349 ms, reads 555 -> 672 -> 454 ms; in a second such run under a
heavier load, writes 2699 -> 2559 -> 2048, reads 885 -> 899 -> 664. (As first measured, by benchmarks/images.py
alone under another load: TGA and BMP reading 99 and 39 against 14 and 13, 16-bit PNG writing 615 against 393,
writes 2565 -> 2498 ms, reads 797 -> 970 ms.)

What is ours: integer values are read as stored and divided here (the exact float32 of code / 255), and
quantised here on write; alpha stays unassociated both ways (``oiio:UnassociatedAlpha``: OpenImageIO would
otherwise multiply a PNG's or TGA's colour by its alpha on reading, and divide on writing); files are written
without colour metadata (``oiio:ColorSpace`` "Raw": no sRGB, gAMA or cHRM chunk in a PNG, as before) or time
stamps, so that the same input gives the same bytes. libpng prints its own errors on the process's stderr, so
a PNG is read with that output captured, and a corrupt file is still one line.

Each library is imported on first use, so a scene without images needs neither (nor does a plain TGA, BMP or
PFM); a missing one is reported as one line naming the package to install.

Pixel convention (:class:`Image`): float32 array (H, W, C), C in {1, 3, 4}, row 0
is the top row of the picture as displayed, whatever the file's storage order.
Integer formats hold the stored code values divided by 255 or 65535, *not*
linearised (``encoding == "srgb"``); float formats hold the stored values
(``encoding == "linear"``).
"""
from __future__ import annotations

import os
import re
import shutil
import struct
import sys
import tempfile
import threading
from contextlib import contextmanager, nullcontext
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator, Union

import numpy as np

from .errors import TranspileError

__all__ = [
    "Image",
    "ImageError",
    "FORMATS",
    "image_format",
    "read_image",
    "write_image",
    "convert_image",
    "readable_by",
    "pick_target_format",
]

BitDepth = Union[int, str]  # 8, 16, 32 or "16-half"

INTEGER_FORMATS = ("png", "jpeg", "tga", "bmp")
FLOAT_FORMATS = ("exr", "hdr", "pfm")
FORMATS = INTEGER_FORMATS + FLOAT_FORMATS

_EXTENSIONS = {
    ".png": "png",
    ".jpg": "jpeg",
    ".jpeg": "jpeg",
    ".jpe": "jpeg",
    ".exr": "exr",
    ".hdr": "hdr",
    ".rgbe": "hdr",
    ".pic": "hdr",
    ".pfm": "pfm",
    ".tga": "tga",
    ".bmp": "bmp",
}

# Channels each format can store (anything else is adapted on write).
_CHANNELS = {
    "png": {1, 3, 4},
    "tga": {1, 3, 4},
    "exr": {1, 3, 4},
    "jpeg": {1, 3},
    "bmp": {1, 3},  # a 32-bit BI_RGB BMP's fourth byte is "reserved", not alpha (read back as RGB)
    "pfm": {1, 3},
    "hdr": {3},
}


class ImageError(TranspileError, ValueError):
    """An image file is missing, corrupt, unsupported, or a library is absent (one line)."""


@dataclass
class Image:
    """Decoded pixels plus what the file said about them.

    pixels: float32 (H, W, C), C in {1, 3, 4}, row 0 = top row as displayed.
    encoding: "srgb" (integer formats, code values / max, not linearised) or "linear".
    bit_depth: 8 or 16 (integer formats), 32 (float32; also RGBE) or "16-half".
    format: one of FORMATS.
    """

    pixels: np.ndarray
    encoding: str = "linear"
    bit_depth: BitDepth = 32
    format: str = "exr"

    def __post_init__(self) -> None:
        px = np.asarray(self.pixels, dtype=np.float32)
        if px.ndim == 2:
            px = px[:, :, None]
        if px.ndim != 3 or px.shape[2] not in (1, 3, 4):
            raise ImageError(f"image pixels must be (H, W, C) with C in 1, 3, 4; got shape {px.shape}")
        self.pixels = px
        if self.encoding not in ("srgb", "linear"):
            raise ImageError(f"image encoding must be 'srgb' or 'linear', not {self.encoding!r}")
        if self.bit_depth not in (8, 16, 32, "16-half"):
            raise ImageError(f"image bit depth must be 8, 16, 32 or '16-half', not {self.bit_depth!r}")

    @property
    def height(self) -> int:
        return int(self.pixels.shape[0])

    @property
    def width(self) -> int:
        return int(self.pixels.shape[1])

    @property
    def channels(self) -> int:
        return int(self.pixels.shape[2])


# --------------------------------------------------------------------------- formats


def image_format(path: str | Path) -> str:
    """The format named by a file's extension (case-insensitive)."""
    ext = Path(path).suffix.lower()
    try:
        return _EXTENSIONS[ext]
    except KeyError:
        known = ", ".join(sorted(_EXTENSIONS))
        raise ImageError(f"{path}: unsupported image extension {ext or '(none)'!r} (known: {known})") from None


def _sniff(head: bytes) -> str | None:
    """The format told by a file's first bytes (its magic number); None for TGA or unknown."""
    if head.startswith(b"\x89PNG\r\n\x1a\n"):
        return "png"
    if head.startswith(b"\xff\xd8\xff"):
        return "jpeg"
    if head.startswith(b"\x76\x2f\x31\x01"):
        return "exr"
    if head.startswith(b"#?"):
        return "hdr"
    if head[:2] in (b"PF", b"Pf") and head[2:3].isspace():
        return "pfm"
    if head.startswith(b"BM"):
        return "bmp"
    return None


def _detect(path: Path) -> str:
    """Check that path is a readable file and return its format (content first, then extension)."""
    if not path.exists():
        raise ImageError(f"image file not found: {path}")
    if not path.is_file():
        raise ImageError(f"not a file: {path}")
    try:
        with open(path, "rb") as f:
            head = f.read(16)
    except OSError as e:
        raise ImageError(f"{path}: cannot read: {_one_line(e)}") from None
    by_ext = _EXTENSIONS.get(path.suffix.lower())
    sniffed = _sniff(head)
    if sniffed is not None:
        return sniffed  # a misnamed file is read as what it is
    if by_ext == "tga":  # TGA has no magic number at the start
        return "tga"
    if by_ext is None:
        raise ImageError(f"{path}: unsupported image format (extension {path.suffix or '(none)'!r})")
    what = "empty file" if not head else "unrecognised content"
    raise ImageError(f"{path}: not a valid {by_ext.upper()} file ({what})")


def _one_line(e: BaseException | str) -> str:
    return " ".join(str(e).split()) or type(e).__name__


def _kind(bit_depth: BitDepth) -> str:
    return "int" if bit_depth in (8, 16) else "float"


# --------------------------------------------------------------------------- the library


def _need(module: str, package: str, purpose: str):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise ImageError(f"{purpose} needs the Python package {package!r} (pip install {package})") from None


_OIIO_READY = False


def _exr(purpose: str):
    return _need("OpenEXR", "OpenEXR", purpose)


def _oiio(purpose: str):
    """The OpenImageIO module, set to keep its errors for us (never printed when an object is destroyed)."""
    global _OIIO_READY
    oiio = _need("OpenImageIO", "OpenImageIO", purpose)
    if not _OIIO_READY:
        oiio.attribute("oiio:print_uncaught_errors", 0)
        _OIIO_READY = True
    return oiio


_STDERR_LOCK = threading.Lock()


@contextmanager
def _libpng_quiet() -> Iterator[None]:
    """Capture what the C libraries print on file descriptor 2 inside the block (libpng's `libpng error: ...`,
    which OpenImageIO returns as its error too); anything else captured is written back to stderr after."""
    with _STDERR_LOCK:
        try:
            sys.stderr.flush()
            saved = os.dup(2)
        except (OSError, ValueError):  # no file descriptor 2 (an embedding): nothing to capture
            yield
            return
        with tempfile.TemporaryFile() as sink:
            os.dup2(sink.fileno(), 2)
            try:
                yield
            finally:
                os.dup2(saved, 2)
                os.close(saved)
                sink.seek(0)
                other = [ln for ln in sink.read().decode("utf-8", "replace").splitlines(True)
                         if not ln.startswith("libpng ")]
                if other:
                    sys.stderr.write("".join(other))


def _read_pixels(path: Path, fmt: str) -> tuple[np.ndarray, object]:
    """(the stored pixels: uint8 or uint16 when the file holds those, else float32, as (H, W, C); the ImageSpec)."""
    oiio = _oiio(f"reading {fmt.upper()} images")
    config = oiio.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)  # colour as stored, not multiplied by alpha (PNG, TGA)
    with _libpng_quiet() if fmt == "png" else nullcontext():
        inp = oiio.ImageInput.open(str(path), config)
        if not inp:
            raise ImageError(f"{path}: cannot read {fmt.upper()} image: {_one_line(oiio.geterror() or 'unreadable')}")
        try:
            spec = inp.spec()
            native = str(spec.format)
            a = inp.read_image(0, 0, 0, spec.nchannels, native if native in ("uint8", "uint16") else "float")
            if a is None:
                raise ImageError(f"{path}: cannot read {fmt.upper()} image: "
                                 f"{_one_line(inp.geterror() or 'corrupt or truncated')}")
        finally:
            inp.close()
    a = np.asarray(a)
    return (a[:, :, None] if a.ndim == 2 else a), spec


# --------------------------------------------------------------------------- plain TGA and BMP
#
# OpenImageIO's TGA and BMP readers decode pixel by pixel (src/targa.imageio/targainput.cpp, readimg();
# src/bmp.imageio/bmpinput.cpp, read_native_scanline()), several times Pillow's time (the module docstring).
# The layouts almost every file uses are a header and then the rows as stored, which numpy takes in one piece
# (the channels put in R, G, B order in one copy, then one division); anything else (RLE, palettes, 15/16-bit,
# right-to-left, OS/2 or V4/V5 BMP headers, a size or offset that does not fit the file) is left to OpenImageIO,
# so it is read, or refused, as before.


def _read_plain(path: Path, fmt: str) -> np.ndarray | None:
    """The stored pixels of an uncompressed TGA or BMP in a common layout: uint8 (H, W, C), top row first, in R, G,
    B(, A) order, exactly what OpenImageIO returns for it (a 32-bit BMP's fourth byte dropped, as _read_integer
    drops it); None for any other file, which OpenImageIO then reads (or reports)."""
    try:
        with open(path, "rb") as f:
            return _plain_bmp(f) if fmt == "bmp" else _plain_tga(f)
    except OSError:
        return None  # OpenImageIO says why


def _plain_bmp(f) -> np.ndarray | None:
    """BMP (Microsoft, "BITMAPFILEHEADER" and "BITMAPINFOHEADER", learn.microsoft.com/windows/win32/api/wingdi):
    the 14-byte file header ("BM", file size, two reserved words, offset of the pixels), the 40-byte info header
    (size 40, width, height: bottom-up rows when positive, top-down when negative, planes 1, bits per pixel,
    compression, image size, resolution, colours used, colours important), then the rows, each padded to a multiple
    of 4 bytes, pixels as B, G, R (24-bit) or B, G, R and a reserved byte (32-bit BI_RGB). Only 24 and 32-bit
    BI_RGB with no colour table (colours used 0) are read here: OpenImageIO refuses a colour count on a 24-bit file,
    and reads BI_BITFIELDS and the V4/V5 headers its own way."""
    head = f.read(54)
    if len(head) < 54:
        return None
    magic, _, _, _, offset, size, width, height, planes, bits, compression, _, _, _, used, _ = \
        struct.unpack("<2sIHHIIiiHHIIiiII", head)
    if (magic, size, planes, compression, used) != (b"BM", 40, 1, 0, 0) or bits not in (24, 32) or offset < 54:
        return None
    rows = abs(height)
    if not (0 < width <= 65536 and 0 < rows <= 65536):  # OpenImageIO's limits for a BMP
        return None
    c = bits // 8
    stride = (width * c + 3) & ~3
    f.seek(offset)
    data = f.read(stride * rows)
    if len(data) < stride * rows:  # truncated: OpenImageIO's error
        return None
    a = np.frombuffer(data, np.uint8).reshape(rows, stride)[:, : width * c].reshape(rows, width, c)
    if height > 0:
        a = a[::-1]
    return a[:, :, [2, 1, 0]]


def _plain_tga(f) -> np.ndarray | None:
    """TGA (Truevision, "Truevision TGA File Format Specification", version 2.0, 1989): an 18-byte header (ID
    length, colour map type, image type, the colour map's first entry, length and entry size, x and y origin,
    width, height, bits per pixel, descriptor: bits 0-3 alpha bits, bit 4 right-to-left, bit 5 top-to-bottom,
    bits 6-7 interleaving), the image ID, the colour map, then the pixels: B, G, R(, A) for image type 2
    (uncompressed true colour, 24 or 32 bits), one byte for type 3 (uncompressed black and white, 8 bits); rows
    bottom to top unless bit 5 is set. A TGA 2.0 file ends in a 26-byte footer (extension area offset, developer
    area offset, "TRUEVISION-XFILE.", NUL) whose 495-byte extension area OpenImageIO reads and refuses when its
    attributes type (byte 494) is past 4 or its postage stamp offset (bytes 486-489) lies outside the file: such a
    file is left to it. Alpha is returned as stored (unassociated, as OpenImageIO with oiio:UnassociatedAlpha)."""
    head = f.read(18)
    if len(head) < 18:
        return None
    idlen, cmap_type, kind, _, _, _, _, _, width, height, bits, descriptor = struct.unpack("<BBBHHBHHHHBB", head)
    if cmap_type != 0 or (kind, bits) not in ((2, 24), (2, 32), (3, 8)) or descriptor & 0xD0 or not width * height:
        return None
    c = bits // 8
    n = width * height * c
    f.seek(18 + idlen)
    data = f.read(n)
    if len(data) < n:  # truncated: OpenImageIO's error
        return None
    end = f.seek(0, os.SEEK_END)
    if end > 18 + 26:  # where OpenImageIO looks for a TGA 2.0 footer
        f.seek(end - 26)
        foot = f.read(26)
        if foot[8:25] == b"TRUEVISION-XFILE.":
            f.seek(struct.unpack("<I", foot[:4])[0])
            area = f.read(495)
            if len(area) < 2:
                return None
            if struct.unpack("<H", area[:2])[0] >= 495:  # a smaller extension area is ignored
                if len(area) < 495 or area[494] > 4:
                    return None
                stamp = struct.unpack("<I", area[486:490])[0]
                if stamp and stamp + 2 > end:
                    return None
    a = np.frombuffer(data, np.uint8).reshape(height, width, c)
    if not descriptor & 0x20:
        a = a[::-1]
    return a if c == 1 else a[:, :, [2, 1, 0, 3][:c]]


# --------------------------------------------------------------------------- reading


def read_image(path: str | Path) -> Image:
    """Read an image file; raise ImageError (a ValueError) with one line if it cannot be read."""
    path = Path(path)
    fmt = _detect(path)
    reader = {"exr": _read_exr, "hdr": _read_hdr, "pfm": _read_pfm}.get(fmt, _read_integer)
    return reader(path, fmt)


def _read_integer(path: Path, fmt: str) -> Image:
    """PNG, JPEG, TGA, BMP: the stored code values / 255 or / 65535 (sRGB-encoded, not linearised)."""
    a = _read_plain(path, fmt) if fmt in ("tga", "bmp") else None
    if a is None:
        a, spec = _read_pixels(path, fmt)
        if a.dtype not in (np.uint8, np.uint16):
            raise ImageError(f"{path}: {fmt.upper()} image of {spec.format} samples; only 8 and 16-bit are read")
    c = a.shape[2]
    if c == 2:  # grey + alpha (a PNG's LA): the grey into R, G and B
        a = a[:, :, [0, 0, 0, 1]]
    elif fmt == "bmp" and c == 4:  # a 32-bit BI_RGB BMP's fourth byte is "reserved", not alpha (as Pillow read it)
        a = a[:, :, :3]
    elif c > 4:
        a = a[:, :, :4]
    top = 65535 if a.dtype == np.uint16 else 255
    # one pass (uint8 or uint16 to float32, then the float32 division: the same values as astype, then /)
    return Image(np.divide(a, np.float32(top), dtype=np.float32), "srgb", 16 if top == 65535 else 8, fmt)


def _read_exr(path: Path, fmt: str = "exr") -> Image:
    OpenEXR = _exr("reading OpenEXR images")
    try:
        with OpenEXR.File(str(path), separate_channels=True) as f:
            part = f.parts[0]
            # the windows copied while the file is open: the bindings' header is empty once it is closed, which
            # had placed every data window at the origin
            header = {k: part.header[k] for k in ("dataWindow", "displayWindow") if k in part.header}
            channels = {name: ch for name, ch in part.channels.items()}
            names = _exr_pick_channels(path, list(channels))
            for n in names:
                ch = channels[n]
                if ch.xSampling != 1 or ch.ySampling != 1:
                    raise ImageError(f"{path}: EXR channel {n!r} is subsampled; not supported")
            planes = [np.asarray(channels[n].pixels) for n in names]
    except ImageError:
        raise
    except Exception as e:
        raise ImageError(f"{path}: cannot read EXR image: {_one_line(e)}") from None
    dtypes = {p.dtype for p in planes}
    bit_depth: BitDepth = "16-half" if dtypes == {np.dtype(np.float16)} else 32
    if len(names) == 2:  # Y + A: replicate the grey into R, G, B
        planes = [planes[0], planes[0], planes[0], planes[1]]
    a = np.stack([p.astype(np.float32) for p in planes], axis=-1)
    a = _exr_display_window(a, header)
    return Image(a, "linear", bit_depth, "exr")



def _exr_pick_channels(path: Path, names: list[str]) -> list[str]:
    """R, G, B(, A) of the unnamed layer, else of the first layer that has them; else Y(, A); else a lone channel."""
    have = set(names)
    layers = [""] + sorted({n.rsplit(".", 1)[0] + "." for n in names if "." in n})
    for p in layers:
        if {p + "R", p + "G", p + "B"} <= have:
            return [p + c for c in "RGB"] + ([p + "A"] if p + "A" in have else [])
    for p in layers:
        if p + "Y" in have:
            return [p + "Y"] + ([p + "A"] if p + "A" in have else [])
    if len(names) == 1:
        return names
    raise ImageError(f"{path}: EXR has no R, G, B or Y channels (found: {', '.join(sorted(names))})")


def _exr_display_window(a: np.ndarray, header: dict) -> np.ndarray:
    """Place the data window inside the display window (pixels outside the data are 0)."""
    try:
        (dx0, dy0), (dx1, dy1) = (tuple(int(v) for v in w) for w in header["dataWindow"])
        (wx0, wy0), (wx1, wy1) = (tuple(int(v) for v in w) for w in header["displayWindow"])
    except (KeyError, TypeError, ValueError):
        return a
    if (dx0, dy0, dx1, dy1) == (wx0, wy0, wx1, wy1):
        return a
    out = np.zeros((wy1 - wy0 + 1, wx1 - wx0 + 1, a.shape[2]), dtype=np.float32)
    x0, y0, x1, y1 = max(dx0, wx0), max(dy0, wy0), min(dx1, wx1), min(dy1, wy1)
    if x0 <= x1 and y0 <= y1:
        out[y0 - wy0 : y1 - wy0 + 1, x0 - wx0 : x1 - wx0 + 1] = a[y0 - dy0 : y1 - dy0 + 1, x0 - dx0 : x1 - dx0 + 1]
    return out


def _hdr_header(path: Path) -> list[str]:
    """The text lines of a Radiance header, up to and including the resolution line."""
    lines: list[str] = []
    with open(path, "rb") as f:
        for _ in range(128):
            raw = f.readline(4096)
            if not raw:
                break
            line = raw.decode("latin-1").strip()
            lines.append(line)
            if line[:2] in ("-Y", "+Y", "-X", "+X"):
                break
    return lines



def _read_hdr(path: Path, fmt: str = "hdr") -> Image:
    try:
        header = _hdr_header(path)
    except OSError as e:
        raise ImageError(f"{path}: cannot read: {_one_line(e)}") from None
    if any(line.startswith("FORMAT=") and "xyze" in line.lower() for line in header):
        raise ImageError(f"{path}: Radiance HDR in XYZE is not supported (only RGBE)")
    try:
        a, _ = _read_pixels(path, "hdr")
    except ImageError:
        res = header[-1] if header and header[-1][:2] in ("-Y", "+Y", "-X", "+X") else ""
        hint = f" (resolution line {res!r}; only '-Y H +X W' is read)" if res and not res.startswith("-Y") else ""
        raise ImageError(f"{path}: cannot read Radiance HDR image: corrupt or unsupported{hint}") from None
    if a.shape[2] != 3:
        raise ImageError(f"{path}: cannot read Radiance HDR image: {a.shape[2]} channels")
    return Image(a, "linear", 32, "hdr")


def _read_pfm(path: Path, fmt: str = "pfm") -> Image:
    """PFM: the rows turned top-first, either byte order, the header's |scale| multiplied in, as pbrt-v3, pbrt-v4,
    Mitsuba 0.6 and 3 do in their PFM readers; a plain header is read here (_plain_pfm), any other by OpenImageIO
    (src/pnm.imageio/pnminput.cpp), which does the same."""
    a = _plain_pfm(path)
    if a is None:
        a, _ = _read_pixels(path, "pfm")
    return Image(a, "linear", 32, "pfm")


#: A PFM header with nothing unusual: "PF" (RGB) or "Pf" (grey), width, height and scale separated by white space,
#: one white space character, then the floats. Comments, signs on the size, "inf" or "nan" as the scale are left
#: to OpenImageIO.
_PFM_HEADER = re.compile(rb"P([Ff])\s+(\d{1,9})\s+(\d{1,9})\s+([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d{1,3})?)\s")


def _plain_pfm(path: Path) -> np.ndarray | None:
    """The pixels of a PFM with a plain header (Paul Debevec's format: the scale's sign gives the byte order,
    negative little-endian, its magnitude multiplies the values; rows bottom to top), float32 (H, W, C) top row
    first: exactly OpenImageIO's result, the float32 product |scale| * value, in a quarter of its time (it converts
    row by row). None when the header is not plain, the scale is 0 or not a finite float32, or the file is short or past
    the 1 GB OpenImageIO reads of a PNM file: OpenImageIO then reads or refuses it."""
    try:
        with open(path, "rb") as f:
            m = _PFM_HEADER.match(f.read(128))
            if m is None:
                return None
            width, height, scale = int(m[2]), int(m[3]), float(m[4])
            c = 3 if m[1] == b"F" else 1
            n = width * height * c
            if not n or not 0 < abs(scale) <= 3.4e38 or float(np.float32(scale)) != scale or m.end() + 4 * n > 1 << 30:
                return None
            f.seek(m.end())
            data = f.read(4 * n)
    except OSError:
        return None  # OpenImageIO says why
    if len(data) < 4 * n:
        return None
    a = np.frombuffer(data, "<f4" if scale < 0 else ">f4").reshape(height, width, c)[::-1]
    return np.multiply(a, np.float32(abs(scale)), dtype=np.float32)


# --------------------------------------------------------------------------- writing


def _fit_channels(px: np.ndarray, fmt: str) -> tuple[np.ndarray, list[str]]:
    """Adapt the channels to what fmt stores; return the notes for the report."""
    c = px.shape[2]
    if c in _CHANNELS[fmt]:
        return px, []
    if c == 4:
        px = px[:, :, :3]
        if 3 in _CHANNELS[fmt]:
            return px, [f"alpha channel dropped ({fmt} has none)"]
        c = 3
    if c == 1 and 3 in _CHANNELS[fmt]:
        return np.repeat(px, 3, axis=2), [f"grey channel copied to R, G, B ({fmt} has no greyscale)"]
    raise ImageError(f"cannot store {c} channels in {fmt}")  # not reached with the table above


def _quantise(px: np.ndarray, bits: int) -> np.ndarray:
    """Round value * top to the nearest integer code and clamp to [0, top]: NaN and -inf give 0, +inf gives top.
    One array, worked in place (nan_to_num, *, rint and clip each made a copy: over half of an 8-bit BMP's
    writing time went here)."""
    top = 255 if bits == 8 else 65535
    with np.errstate(over="ignore"):  # a value past float32's range clamps to top, as +inf does
        q = np.multiply(px, np.float32(top), dtype=np.float32)
    np.rint(q, out=q)
    np.fmax(q, 0, out=q)  # fmax takes the number over a NaN: NaN and -inf become 0
    np.fmin(q, top, out=q)
    return q.astype(np.uint8 if bits == 8 else np.uint16)


def _out_depth(image: Image, fmt: str) -> BitDepth:
    if fmt == "png":
        return 16 if image.bit_depth == 16 else 8
    if fmt in ("jpeg", "tga", "bmp"):
        return 8
    if fmt == "exr":
        return "16-half" if image.bit_depth == "16-half" else 32
    return 32  # hdr, pfm



def write_image(image: Image, path: str | Path) -> None:
    """Write image to path in the format its extension names.

    Integer formats round and clamp to [0, max]; float formats keep float32 (EXR
    as half when image.bit_depth is "16-half"). Channels a format cannot hold are
    adapted: alpha is dropped (JPEG, BMP, PFM, HDR), grey is copied to RGB (HDR).
    """
    path = Path(path)
    fmt = image_format(path)
    px, _ = _fit_channels(image.pixels, fmt)
    depth = _out_depth(image, fmt)
    if fmt in INTEGER_FORMATS:
        data = _quantise(px, 16 if depth == 16 else 8)
    elif fmt == "hdr":  # RGBE holds no negative or non-finite values
        data = np.clip(np.nan_to_num(px, nan=0.0, posinf=np.finfo(np.float32).max, neginf=0.0), 0.0, None)
    else:
        data = px.astype(np.float16 if depth == "16-half" else np.float32)
    try:
        if fmt == "exr":
            _write_exr(data, path, half=depth == "16-half")
        elif fmt == "pfm":
            _write_pfm(data, path)
        else:
            _write_pixels(np.ascontiguousarray(data), path, fmt)
    except ImageError:
        raise
    except Exception as e:
        raise ImageError(f"{path}: cannot write {fmt.upper()} image: {_one_line(e)}") from None


def _write_exr(px: np.ndarray, path: Path, half: bool) -> None:
    OpenEXR = _exr("writing OpenEXR images")
    dtype = np.float16 if half else np.float32
    names = {1: "Y", 3: "RGB", 4: "RGBA"}[px.shape[2]]
    channels = {n: np.ascontiguousarray(px[:, :, i].astype(dtype)) for i, n in enumerate(names)}
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    with OpenEXR.File(header, channels) as f:
        f.write(str(path))



def _write_pfm(px: np.ndarray, path: Path) -> None:
    """PFM (Paul Debevec's format as pbrt-v3 writes it, src/core/imageio.cpp WritePFM): `PF` (RGB) or `Pf` (grey),
    the size, -1 (little-endian floats, scale 1), then the rows bottom to top."""
    c = px.shape[2]
    with open(path, "wb") as f:
        f.write(b"%s\n%d %d\n-1\n" % (b"PF" if c == 3 else b"Pf", px.shape[1], px.shape[0]))
        np.ascontiguousarray(px[::-1], dtype="<f4").tofile(f)


#: What each format is written with (OpenImageIO's attribute names): JPEG at quality 95 without chroma subsampling, TGA uncompressed (as Pillow wrote it). A PNG's rows are filtered with
#: libpng's Sub filter (0x10) alone: its default tries all five filters on every row, which made an 8-bit PNG
#: slower to write than Pillow did and a 16-bit one 2.5 times slower than OpenCV (benchmarks/images.py), for
#: files 1-3% smaller. 16-bit PNGs are compressed as OpenCV compressed them, zlib level 1 (its
#: IMWRITE_PNG_COMPRESSION default) with zlib's Z_RLE strategy (its IMWRITE_PNG_STRATEGY default; OpenImageIO's
#: "compression" "rle", src/png.imageio/pngoutput.cpp): with the default strategy zlib searched for matches that
#: noisy 16-bit samples hardly have (615 ms against OpenCV's 393 for 2048 x 1024 as first measured), and the file
#: came out 1% larger.
_WRITE_ATTRIBUTES = {"jpeg": {"Compression": "jpeg:95", "jpeg:subsampling": "4:4:4"},
                     "tga": {"compression": "none"}, "png": {"png:filter": 0x10, "png:compressionLevel": 6},
                     "png16": {"png:filter": 0x10, "png:compressionLevel": 1, "compression": "rle"}}
_TYPES = {np.dtype(np.uint8): "uint8", np.dtype(np.uint16): "uint16", np.dtype(np.float16): "half",
          np.dtype(np.float32): "float"}


def _write_pixels(data: np.ndarray, path: Path, fmt: str) -> None:
    oiio = _oiio(f"writing {fmt.upper()} images")
    h, w, c = data.shape
    spec = oiio.ImageSpec(w, h, c, _TYPES[data.dtype])
    spec.channelnames = {1: ("Y",), 3: ("R", "G", "B"), 4: ("R", "G", "B", "A")}[c] if fmt == "exr" else \
        spec.channelnames
    spec.attribute("oiio:ColorSpace", "Raw")  # the values as given: no colour chunk or tag in the file
    spec.attribute("DateTime", "")  # no time stamp (EXR capDate): the same input, the same bytes
    spec.attribute("oiio:UnassociatedAlpha", 1)  # colour as given, not divided by alpha (PNG, TGA)
    for k, v in _WRITE_ATTRIBUTES.get(fmt + ("16" if data.dtype == np.uint16 else ""), {}).items():
        spec.attribute(k, v)
    out = oiio.ImageOutput.create(str(path))
    if not out:
        raise ImageError(f"{path}: cannot write {fmt.upper()} image: {_one_line(oiio.geterror() or 'no writer')}")
    try:
        if not out.open(str(path), spec) or not out.write_image(data):
            raise ImageError(f"{path}: cannot write {fmt.upper()} image: {_one_line(out.geterror() or 'failed')}")
    finally:
        out.close()


# --------------------------------------------------------------------------- converting


def convert_image(src: str | Path | Image, dst_path: str | Path) -> str:
    """Write src (a path or an Image) as the format dst_path's extension names.

    A file already in that format is copied byte for byte. Returns a one-line
    reason for the conversion report, saying what was kept and what was lost.
    """
    dst_path = Path(dst_path)
    dst_fmt = image_format(dst_path)
    if isinstance(src, Image):
        image = src
    else:
        src = Path(src)
        src_fmt = _detect(src)
        if src_fmt == dst_fmt:
            try:
                if src.resolve() != dst_path.resolve():
                    shutil.copyfile(src, dst_path)
            except OSError as e:
                raise ImageError(f"{dst_path}: cannot copy {src}: {_one_line(e)}") from None
            return f"{src_fmt} kept: copied unchanged"
        image = read_image(src)
    reason = _describe(image, dst_fmt)
    write_image(image, dst_path)
    return reason


def _describe(image: Image, dst: str) -> str:
    src = image.format
    px = image.pixels
    depth = _out_depth(image, dst)
    _, channel_notes = _fit_channels(px, dst)
    notes: list[str] = []
    lossy = False
    src_kind = _kind(image.bit_depth)
    if src_kind == "int":
        bits = image.bit_depth
        if dst in INTEGER_FORMATS:
            if dst == "jpeg" and src != "jpeg":
                lossy = True
                notes.append("JPEG compression (quality 95)")
            if bits == 16 and depth == 8:
                lossy = True
                notes.append("16-bit values quantised to 8 bits")
            if not lossy:
                notes.append(f"{'decoded ' if src == 'jpeg' else ''}{bits}-bit values kept exactly")
        elif dst == "hdr":
            lossy = True
            notes.append(f"{bits}-bit sRGB-encoded values written as stored (value/{2**bits - 1}, not linearised)")
            notes.append("RGBE quantisation (8-bit mantissa, exponent shared by a pixel's channels)")
        else:
            notes.append(
                f"{bits}-bit sRGB-encoded values written as stored (value/{2**bits - 1}, not linearised) "
                f"as float32: the scene must still treat them as sRGB"
            )
    else:
        finite = np.isfinite(px)
        if dst in INTEGER_FORMATS:
            lossy = True
            clamped = int(np.count_nonzero((px < 0) | (px > 1) | ~finite))
            notes.append("linear float values written as stored (not sRGB-encoded)")
            notes.append(f"{clamped} values clamped to [0, 1]" if clamped else "values within [0, 1]")
            notes.append(f"quantised to {depth} bits")
            if dst == "jpeg":
                notes.append("JPEG compression (quality 95)")
        elif dst == "hdr":
            if src != "hdr":
                lossy = True
                notes.append("RGBE quantisation (8-bit mantissa, exponent shared by a pixel's channels: ~1% of the largest)")
                negative = int(np.count_nonzero((px < 0) | ~finite))
                if negative:
                    notes.append(f"{negative} negative or non-finite values set to 0")
            else:
                notes.append("RGBE values kept")
        else:  # exr or pfm
            kept = "half" if image.bit_depth == "16-half" else "float"
            notes.append(f"{kept} values kept exactly" + (" (as float32)" if kept == "half" and depth == 32 else ""))
    for n in channel_notes:
        if n.startswith("alpha"):
            lossy = True
        notes.append(n)
    head = f"{src} -> {dst}: " + ("lossy: " if lossy else "")
    return head + "; ".join(notes)


# --------------------------------------------------------------------------- renderers

_ALL = frozenset(FORMATS)

_READABLE: dict[str, frozenset[str]] = {
    # mmp/pbrt-v3 src/core/imageio.cpp, ReadImage(): by extension .exr, .tga, .png, .pfm only
    # (else "Unable to load image stored in format ..."). No .hdr, .jpg or .bmp. PNG goes
    # through lodepng_decode24_file: 8-bit RGB, so alpha and 16 bits are lost.
    "pbrt-v3": frozenset({"exr", "tga", "png", "pfm"}),
    # mmp/pbrt-v4 src/pbrt/util/image.cpp, Image::Read(): .exr, .png (lodepng, 8/16-bit),
    # .pfm, .hdr (stbi_loadf), .qoi; any other extension through stb_image (built with
    # STBI_NO_PNG, STBI_NO_PIC), so JPEG, TGA, BMP as 8-bit with alpha dropped.
    "pbrt-v4": frozenset({"exr", "png", "pfm", "hdr", "jpeg", "tga", "bmp"}),
    # mitsuba-renderer/mitsuba src/libcore/bitmap.cpp, Bitmap::readStream(): detected by
    # content: BMP ("BM", uncompressed, 40-byte header), RGBE ("#?"), PFM, PPM, JPEG, PNG,
    # OpenEXR, and TGA only with the TGA 2.0 footer "TRUEVISION-XFILE." (Pillow writes it).
    "mitsuba-0.6": frozenset({"png", "jpeg", "exr", "hdr", "pfm", "tga", "bmp"}),
    # mitsuba-renderer/mitsuba3 src/core/bitmap.cpp, Bitmap::read() / detect_file_format():
    # the same detection and formats as 0.6 (BMP, JPEG, OpenEXR, RGBE, PFM, PPM, TGA 2.0, PNG).
    "mitsuba-3": frozenset({"png", "jpeg", "exr", "hdr", "pfm", "tga", "bmp"}),
    # LuxCoreRender/LuxCore src/slg/imagemap/imagemap.cpp, ImageMap::Init(): OpenImageIO
    # ImageInput::open(), so any format OIIO has a plugin for: bmp, hdr, jpeg, openexr,
    # png, pnm (which reads .pfm: OIIO src/pnm.imageio), targa, tiff, ...
    "luxcore": _ALL,
}


def readable_by(target: str) -> set[str]:
    """The image formats (of FORMATS) that a renderer reads."""
    try:
        return set(_READABLE[target])
    except KeyError:
        raise ImageError(f"unknown renderer {target!r} (known: {', '.join(sorted(_READABLE))})") from None


# Nearest formats first: lossless, then keeping the way the renderer interprets the values
# (8-bit formats are decoded as sRGB, float formats as linear), then lossy.
_PREFERENCE = {
    "int": ("png", "tga", "bmp", "exr", "pfm", "jpeg", "hdr"),
    "float": ("exr", "pfm", "hdr", "png", "tga", "bmp", "jpeg"),
}


def pick_target_format(src_format: str, readable: set[str]) -> str:
    """src_format if the renderer reads it, else the nearest lossless format it reads:
    integer formats go to png (then tga, bmp, exr, pfm), float formats to exr (then pfm)."""
    if src_format not in FORMATS:
        raise ImageError(f"unknown image format {src_format!r} (known: {', '.join(FORMATS)})")
    if src_format in readable:
        return src_format
    for fmt in _PREFERENCE["int" if src_format in INTEGER_FORMATS else "float"]:
        if fmt in readable:
            return fmt
    raise ImageError(f"no image format the renderer reads (it reads: {', '.join(sorted(readable)) or 'none'})")
