"""The picture of a verification: source, converted and their difference side by side in one PNG (issue 6, item 5).

Layout, left to right with `GAP` pixels of `BACKGROUND` between and around them: the source, the converted image and a
false-colour difference, each upscaled `scale` times by pixel repetition (nearest neighbour) so that a 64-pixel
verification render is visible. Above each panel its title (by default the renderer that made it: `source:
Mitsuba 3`, `converted: LuxCore`, and what the difference is); under the difference, after another gap, a colour
bar `BAR_HEIGHT` pixels high spans its width from -0.5 (left) to +0.5 (right) with a dark tick at 0, and under
the bar its scale, `-50%`, `0` and `+50%`, at its left end, tick and right end. Text is drawn with the 5 x 7
pixel capitals of `FONT` (a title too wide for its panel is cut, ending in `.`), `TEXT` on the background, each
font pixel `text_scale` pixels square (2 when the panels are 96 pixels wide or more, else 1).

- Source and converted are tonemapped identically, with the source's exposure: the source's 99th-percentile
  luminance (Rec. 709 weights) maps to 1, then values are clamped to [0, 1], encoded with the sRGB transfer
  curve (IEC 61966-2-1) and rounded to 8 bits. A brighter converted image therefore looks brighter.
- The difference is the signed relative luminance difference (Y_c - Y_s) / (Y_s + eps), eps = 1% of the
  source's mean luminance (`DIFF_EPS_FRACTION`, so black pixels do not explode), clipped to [-0.5, +0.5]
  (`DIFF_RANGE`) and shown through ColorBrewer's diverging RdBu map reversed: blue where the converted image is
  darker, white where equal, red where it is brighter; +-0.5 and beyond are the darkest blue and red.

The PNG is written by `write_png` with zlib and struct alone (8-bit RGB, PNG spec / RFC 2083), no Pillow.
"""
from __future__ import annotations

import os
import struct
import zlib

import numpy as np

GAP = 4
BAR_HEIGHT = 8
BACKGROUND = (48, 48, 48)
TEXT = (230, 230, 230)
#: The colour bar's scale: its values (fractions of DIFF_RANGE's ends) and their labels.
BAR_LABELS = ((-0.5, "-50%"), (0.0, "0"), (0.5, "+50%"))
DIFF_RANGE = 0.5
DIFF_EPS_FRACTION = 0.01
#: Percentile of the source luminance that the tonemap maps to 1.
EXPOSURE_PERCENTILE = 99.0
_LUMA = np.array([0.2126, 0.7152, 0.0722])
#: ColorBrewer RdBu (11 classes), reversed: from -DIFF_RANGE (dark blue) through white to +DIFF_RANGE (dark red).
_RDBU = np.array([
    (0x05, 0x30, 0x61), (0x21, 0x66, 0xAC), (0x43, 0x93, 0xC3), (0x92, 0xC5, 0xDE), (0xD1, 0xE5, 0xF0),
    (0xF7, 0xF7, 0xF7), (0xFD, 0xDB, 0xC7), (0xF4, 0xA5, 0x82), (0xD6, 0x60, 0x4D), (0xB2, 0x18, 0x2B),
    (0x67, 0x00, 0x1F)], dtype=np.float64)

#: 5 x 7 pixel capitals, digits and the signs the titles and the scale use (after the HD44780 character
#: generator's 5 x 7 matrix); lower case is drawn in capitals, anything else as `?`.
_GLYPHS = {
    "A": ".###. #...# #...# ##### #...# #...# #...#", "B": "####. #...# #...# ####. #...# #...# ####.",
    "C": ".###. #...# #.... #.... #.... #...# .###.", "D": "###.. #..#. #...# #...# #...# #..#. ###..",
    "E": "##### #.... #.... ####. #.... #.... #####", "F": "##### #.... #.... ####. #.... #.... #....",
    "G": ".###. #...# #.... #.### #...# #...# .####", "H": "#...# #...# #...# ##### #...# #...# #...#",
    "I": ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###.", "J": "..### ...#. ...#. ...#. ...#. #..#. .##..",
    "K": "#...# #..#. #.#.. ##... #.#.. #..#. #...#", "L": "#.... #.... #.... #.... #.... #.... #####",
    "M": "#...# ##.## #.#.# #.#.# #...# #...# #...#", "N": "#...# #...# ##..# #.#.# #..## #...# #...#",
    "O": ".###. #...# #...# #...# #...# #...# .###.", "P": "####. #...# #...# ####. #.... #.... #....",
    "Q": ".###. #...# #...# #...# #.#.# #..#. .##.#", "R": "####. #...# #...# ####. #.#.. #..#. #...#",
    "S": ".#### #.... #.... .###. ....# ....# ####.", "T": "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",
    "U": "#...# #...# #...# #...# #...# #...# .###.", "V": "#...# #...# #...# #...# #...# .#.#. ..#..",
    "W": "#...# #...# #...# #.#.# #.#.# #.#.# .#.#.", "X": "#...# #...# .#.#. ..#.. .#.#. #...# #...#",
    "Y": "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#..", "Z": "##### ....# ...#. ..#.. .#... #.... #####",
    "0": ".###. #...# #..## #.#.# ##..# #...# .###.", "1": "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###.",
    "2": ".###. #...# ....# ...#. ..#.. .#... #####", "3": "##### ...#. ..#.. ...#. ....# #...# .###.",
    "4": "...#. ..##. .#.#. #..#. ##### ...#. ...#.", "5": "##### #.... ####. ....# ....# #...# .###.",
    "6": "..##. .#... #.... ####. #...# #...# .###.", "7": "##### ....# ...#. ..#.. .#... .#... .#...",
    "8": ".###. #...# #...# .###. #...# #...# .###.", "9": ".###. #...# #...# .#### ....# ...#. .##..",
    " ": "..... ..... ..... ..... ..... ..... .....", "+": "..... ..#.. ..#.. ##### ..#.. ..#.. .....",
    "-": "..... ..... ..... ##### ..... ..... .....", "%": "##... ##..# ...#. ..#.. .#... #..## ...##",
    ".": "..... ..... ..... ..... ..... .##.. .##..", ":": "..... .##.. .##.. ..... .##.. .##.. .....",
    "(": "...#. ..#.. .#... .#... .#... ..#.. ...#.", ")": ".#... ..#.. ...#. ...#. ...#. ..#.. .#...",
    "/": "..... ....# ...#. ..#.. .#... #.... .....", ",": "..... ..... ..... ..... .##.. ..#.. .#...",
    "_": "..... ..... ..... ..... ..... ..... #####", "=": "..... ..... ##### ..... ##### ..... .....",
    "?": ".###. #...# ....# ...#. ..#.. ..... ..#..",
}
FONT = {ch: np.array([[c == "#" for c in row] for row in rows.split()], dtype=bool) for ch, rows in _GLYPHS.items()}
GLYPH_W, GLYPH_H = 5, 7
#: Blank font pixels between two characters.
LETTER_SPACING = 1


def text_mask(text: str, text_scale: int = 1) -> np.ndarray:
    """The bool (7 s, (6 n - 1) s) mask of `text` in FONT, s = text_scale, n characters."""
    glyphs = [FONT.get(ch.upper(), FONT["?"]) for ch in text]
    if not glyphs:
        return np.zeros((GLYPH_H * text_scale, 0), dtype=bool)
    gap = np.zeros((GLYPH_H, LETTER_SPACING), dtype=bool)
    row = np.concatenate([part for g in glyphs for part in (g, gap)][:-1], axis=1)
    return np.repeat(np.repeat(row, text_scale, axis=0), text_scale, axis=1)


def _fit(text: str, width: int, text_scale: int) -> str:
    """text, cut to the characters that fit in `width` pixels (the last of them `.`) when it is wider."""
    per = (GLYPH_W + LETTER_SPACING) * text_scale
    fits = (width + LETTER_SPACING * text_scale) // per
    return text if len(text) <= fits else text[:max(fits - 1, 0)] + "." if fits else ""


def _stamp(canvas: np.ndarray, mask: np.ndarray, y: int, x: int) -> None:
    """Draw `mask` in TEXT with its top-left corner at (y, x), clipped to the canvas."""
    h, w = mask.shape
    x0, x1 = max(x, 0), min(x + w, canvas.shape[1])
    if x1 > x0:
        canvas[y:y + h, x0:x1][mask[:, x0 - x:x1 - x]] = TEXT


def write_png(path: str | os.PathLike, rgb8: np.ndarray) -> None:
    """Write an (H, W, 3) array of 0..255 integers as an 8-bit RGB PNG (filter 0 on every row)."""
    a = np.asarray(rgb8)
    if a.ndim != 3 or a.shape[2] != 3 or a.shape[0] == 0 or a.shape[1] == 0:
        raise ValueError(f"write_png: expected an (H, W, 3) image, got shape {a.shape}")
    if a.dtype != np.uint8:
        if not np.issubdtype(a.dtype, np.integer) or a.min() < 0 or a.max() > 255:
            raise ValueError(f"write_png: expected 8-bit values 0..255, got {a.dtype} in [{a.min()}, {a.max()}]")
        a = a.astype(np.uint8)
    h, w = a.shape[:2]
    raw = np.zeros((h, 1 + 3 * w), dtype=np.uint8)  # a filter-type byte (0, None) before each row
    raw[:, 1:] = a.reshape(h, 3 * w)

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)  # bit depth 8, colour type 2 (RGB), deflate, no interlace
    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw.tobytes(), 9))
           + chunk(b"IEND", b""))
    with open(path, "wb") as f:
        f.write(png)


def _luminance(rgb: np.ndarray) -> np.ndarray:
    return np.nan_to_num(rgb, nan=0.0, posinf=0.0, neginf=0.0) @ _LUMA


def exposure_of(source_mean: np.ndarray) -> float:
    """The factor mapping the source's 99th-percentile luminance to 1 (its maximum if that is 0; else 1)."""
    y = _luminance(np.asarray(source_mean, dtype=np.float64))
    for v in (np.percentile(y, EXPOSURE_PERCENTILE), y.max()):
        if v > 0:
            return float(1.0 / v)
    return 1.0


def tonemap(rgb: np.ndarray, exposure: float) -> np.ndarray:
    """Linear RGB times `exposure`, clamped to [0, 1], sRGB-encoded, as uint8 (non-finite values black)."""
    x = np.clip(np.nan_to_num(np.asarray(rgb, dtype=np.float64) * exposure, nan=0.0, posinf=0.0, neginf=0.0), 0, 1)
    srgb = np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)
    return np.round(srgb * 255).astype(np.uint8)


def diverging(v: np.ndarray) -> np.ndarray:
    """Values in [-DIFF_RANGE, +DIFF_RANGE] (clipped) to uint8 RGB through reversed RdBu, white at 0."""
    v = np.clip(np.nan_to_num(np.asarray(v, dtype=np.float64)), -DIFF_RANGE, DIFF_RANGE)
    t = (v + DIFF_RANGE) / (2 * DIFF_RANGE)
    nodes = np.linspace(0.0, 1.0, len(_RDBU))
    return np.stack([np.round(np.interp(t, nodes, _RDBU[:, k])) for k in range(3)], axis=-1).astype(np.uint8)


def relative_difference(source_mean: np.ndarray, converted_mean: np.ndarray) -> np.ndarray:
    """(Y_c - Y_s) / (Y_s + eps) per pixel, eps = DIFF_EPS_FRACTION x the source's mean luminance (unclipped)."""
    ys, yc = _luminance(source_mean), _luminance(converted_mean)
    eps = DIFF_EPS_FRACTION * float(ys.mean())
    eps = eps if eps > 0 else 1e-8
    return (yc - ys) / (np.abs(ys) + eps)


def text_scale_for(panel_width: int) -> int:
    """The font's pixel size for panels `panel_width` pixels wide: 2 from 96 pixels, else 1."""
    return 2 if panel_width >= 96 else 1


def layout(height: int, width: int, scale: int) -> dict[str, int]:
    """Where things are in the picture of (height, width) renders at `scale`: the panels' top row and size, the
    bar's top row, the scale labels' top row, and the picture's size."""
    ph, pw = height * scale, width * scale
    ts = text_scale_for(pw)
    top = GAP + GLYPH_H * ts + GAP
    bar = top + ph + GAP
    labels = bar + BAR_HEIGHT + GAP // 2
    return {"panel_top": top, "panel_height": ph, "panel_width": pw, "bar_top": bar, "labels_top": labels,
            "text_scale": ts, "height": labels + GLYPH_H * ts + GAP, "width": 3 * pw + 4 * GAP,
            "left": [GAP + i * (pw + GAP) for i in range(3)]}


DEFAULT_TITLES = ("source", "converted", "difference")


def comparison_image(source_mean: np.ndarray, converted_mean: np.ndarray, *, scale: int = 4,
                     titles: tuple[str, str, str] = DEFAULT_TITLES) -> np.ndarray:
    """The uint8 (layout height, 3*W*scale + 4*GAP, 3) picture that `write_comparison_png` writes: titles,
    the three panels, the colour bar and its scale."""
    src = np.asarray(source_mean, dtype=np.float64)
    conv = np.asarray(converted_mean, dtype=np.float64)
    if src.ndim != 3 or src.shape[2] != 3 or src.shape != conv.shape:
        raise ValueError(f"expected two (H, W, 3) images of the same size, got {src.shape} and {conv.shape}")
    if int(scale) < 1:
        raise ValueError(f"scale must be a positive integer, got {scale}")
    scale = int(scale)
    exposure = exposure_of(src)
    panels = [tonemap(src, exposure), tonemap(conv, exposure), diverging(relative_difference(src, conv))]
    panels = [np.repeat(np.repeat(p, scale, axis=0), scale, axis=1) for p in panels]
    at = layout(src.shape[0], src.shape[1], scale)
    ph, pw, top, ts = at["panel_height"], at["panel_width"], at["panel_top"], at["text_scale"]
    canvas = np.empty((at["height"], at["width"], 3), dtype=np.uint8)
    canvas[:] = BACKGROUND
    for left, p, title in zip(at["left"], panels, titles):
        canvas[top:top + ph, left:left + pw] = p
        _stamp(canvas, text_mask(_fit(title, pw, ts), ts), GAP, left)
    x0 = at["left"][2]
    bar_top = at["bar_top"]
    canvas[bar_top:bar_top + BAR_HEIGHT, x0:x0 + pw] = diverging(np.linspace(-DIFF_RANGE, DIFF_RANGE, pw))[None]
    canvas[bar_top:bar_top + BAR_HEIGHT, x0 + pw // 2] = (0, 0, 0)  # tick at 0
    for value, label in BAR_LABELS:
        mask = text_mask(label, ts)
        centre = x0 + round((value + DIFF_RANGE) / (2 * DIFF_RANGE) * (pw - 1))
        x = min(max(centre - mask.shape[1] // 2, x0), x0 + pw - mask.shape[1])  # the ends' labels inside the bar
        _stamp(canvas, mask, at["labels_top"], x)
    return canvas


def write_comparison_png(path: str | os.PathLike, source_mean: np.ndarray, converted_mean: np.ndarray, *,
                         scale: int = 4, titles: tuple[str, str, str] = DEFAULT_TITLES) -> None:
    """Write source | converted | difference (titled, with its colour bar and scale) as one PNG; see the module
    docstring."""
    write_png(path, comparison_image(source_mean, converted_mean, scale=scale, titles=titles))
