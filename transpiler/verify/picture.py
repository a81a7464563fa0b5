"""The picture of a verification: source, converted and their difference side by side in one PNG (issue 6, item 5).

Layout, left to right with `GAP` pixels of `BACKGROUND` between: the source, the converted image and a
false-colour difference, each upscaled `scale` times by pixel repetition (nearest neighbour) so that a 64-pixel
verification render is visible; under the difference, after another gap, a colour bar `BAR_HEIGHT` pixels high
spans its width from -0.5 (left) to +0.5 (right) with a dark tick at 0.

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


def comparison_image(source_mean: np.ndarray, converted_mean: np.ndarray, *, scale: int = 4) -> np.ndarray:
    """The uint8 (H*scale + GAP + BAR_HEIGHT, 3*W*scale + 2*GAP, 3) picture that `write_comparison_png` writes."""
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
    ph, pw = panels[0].shape[:2]
    canvas = np.empty((ph + GAP + BAR_HEIGHT, 3 * pw + 2 * GAP, 3), dtype=np.uint8)
    canvas[:] = BACKGROUND
    for i, p in enumerate(panels):
        canvas[:ph, i * (pw + GAP):i * (pw + GAP) + pw] = p
    x0 = 2 * (pw + GAP)
    bar = diverging(np.linspace(-DIFF_RANGE, DIFF_RANGE, pw))
    canvas[ph + GAP:, x0:x0 + pw] = bar[None]
    canvas[ph + GAP:, x0 + pw // 2] = (0, 0, 0)  # tick at 0
    return canvas


def write_comparison_png(path: str | os.PathLike, source_mean: np.ndarray, converted_mean: np.ndarray, *,
                         scale: int = 4) -> None:
    """Write source | converted | difference (with its colour bar) as one PNG; see the module docstring."""
    write_png(path, comparison_image(source_mean, converted_mean, scale=scale))
