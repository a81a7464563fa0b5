"""Film parameters more than one format spells alike: Mitsuba's crop window (0.6 and 3) and pbrt-v3's image file
name and its output format (the name pbrt-v4's rules take over as well)."""
from __future__ import annotations

import math
from pathlib import PurePosixPath
from typing import Any

from .. import Approx, converter


_EXT = {".exr": "exr", ".png": "png", ".tga": "tga", ".pfm": "pfm", ".jpg": "jpeg", ".jpeg": "jpeg", ".hdr": "hdr"}


@converter(inverse="common.film.format_to_filename")
def filename_to_format(name: Any) -> str:
    """pbrt picks the image format from the film filename's extension (pbrt-v3 src/core/imageio.cpp WriteImage, pbrt-v4 src/pbrt/util/image.cpp Image::Write).

    Domain: any file name: the extensions .exr .png .tga .pfm .jpg/.jpeg .hdr (any case) name their format; any
    other or no extension is exr."""
    return _EXT.get(PurePosixPath(str(name)).suffix.lower(), "exr")


@converter(inverse=filename_to_format)
def format_to_filename(fmt: Any) -> str:
    """An output file name with the canonical format's extension.

    Domain: the formats exr, png, tga, pfm, jpeg, hdr: render.<ext>; any other name writes render.exr."""
    ext = {v: k for k, v in _EXT.items() if k != ".jpeg"}.get(str(fmt), ".exr")
    return "render" + ext


def _full(width: int, height: int, off_x, off_y, cw, ch):
    w, h = max(int(width), 1), max(int(height), 1)
    ox = 0 if off_x is None else int(off_x)
    oy = 0 if off_y is None else int(off_y)
    cw = w if cw is None else int(cw)
    ch = h if ch is None else int(ch)
    return [ox / w, (ox + cw) / w, oy / h, (oy + ch) / h]


@converter(inverse="common.film.crop_offset_x")
def mitsuba_crop_window(off_x: Any, off_y: Any, cw: Any, ch: Any, width: Any, height: Any) -> list:
    """Mitsuba crop offset/size in pixels -> canonical crop window [x0, x1, y0, y1] in NDC, y from the top.

    Domain: a film of width, height >= 1 and a crop inside it (None: the whole film): exact (round trip with
    film.crop_* exact up to 1:1000); a film side below 1 is clamped to 1, reported; a crop beyond the film gives a
    window beyond [0, 1], unchanged."""
    win = _full(width, height, off_x, off_y, cw, ch)
    if int(width) < 1 or int(height) < 1:
        return Approx(win, f"a film of {int(width)} x {int(height)} pixels: sides below 1 clamped to 1")
    return win


def _px(window: Any, i: int, size: Any) -> int:
    """The pixel edge of a crop window fraction as pbrt computes it, ceil(size x fraction) (pbrt-v3
    src/core/film.cpp, pbrt-v4 src/pbrt/film.cpp croppedPixelBounds), with 1e-6 pixel of slack so that a
    fraction k / size that rounding put a hair above k still gives pixel k."""
    return int(math.ceil(float(window[i]) * int(size) - 1e-6))


def _wh(args: tuple) -> tuple[int, int]:
    """The film width and height: the last two converter arguments."""
    return int(args[-2]), int(args[-1])


@converter(inverse=mitsuba_crop_window)
def crop_offset_x(window: Any, *_offsets_then_size: Any) -> int:
    """Crop window -> Mitsuba cropOffsetX (pixels).

    Of its arguments it reads only the last two, the film size; the Mitsuba offsets and crop size before them are
    the import's (the leading underscore tells `transpiler lint` that their order on export does not matter).

    Domain: a crop window [x0, x1, y0, y1] (fractions) and the film width, height (last two arguments): ceil(width x
    x0) as pbrt's pixel bounds (1e-6 pixel slack), exact; round trip with common.film.mitsuba_crop_window exact up to
    1:1000."""
    width, height = _wh(_offsets_then_size)
    return _px(window, 0, width)


@converter(inverse="common.film.crop_offset_y")
def crop_offset_y(window: Any, *args: Any) -> int:
    """Crop window -> Mitsuba cropOffsetY (pixels).

    Domain: as common.film.crop_offset_x: ceil(height x y0), exact."""
    width, height = _wh(args)
    return _px(window, 2, height)


@converter(inverse="common.film.crop_width")
def crop_width(window: Any, *args: Any) -> int:
    """Crop window -> Mitsuba cropWidth (pixels).

    Domain: as common.film.crop_offset_x: ceil(width x x1) - ceil(width x x0), exact."""
    width, height = _wh(args)
    return _px(window, 1, width) - _px(window, 0, width)


@converter(inverse="common.film.crop_height")
def crop_height(window: Any, *args: Any) -> int:
    """Crop window -> Mitsuba cropHeight (pixels).

    Domain: as common.film.crop_offset_x: ceil(height x y1) - ceil(height x y0), exact."""
    width, height = _wh(args)
    return _px(window, 3, height) - _px(window, 2, height)
