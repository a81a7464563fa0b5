"""Image I/O benchmark: write and read a generated picture in every format transpiler.images handles.

    python benchmarks/images.py [--width W] [--height H] [--repeat R] [--dir DIR]

Each format is written from, and read back into, the `transpiler.images.Image` of a smooth colour ramp with
noise (so the compressors have work) at W x H (default 2048 x 1024): 8-bit PNG, JPEG, TGA and BMP from sRGB code
values, 16-bit PNG, float and half EXR, HDR and PFM from linear values. Times are the best of R runs (default 3)
in milliseconds, with the file's size. This is a measurement, not a test: it asserts nothing about speed.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from transpiler.images import Image, read_image, write_image  # noqa: E402

#: (name, file suffix, Image encoding, bit depth)
CASES = (("png 8-bit", ".png", "srgb", 8), ("png 16-bit", ".png", "srgb", 16), ("jpeg", ".jpg", "srgb", 8),
         ("tga", ".tga", "srgb", 8), ("bmp", ".bmp", "srgb", 8), ("exr float", ".exr", "linear", 32),
         ("exr half", ".exr", "linear", "16-half"), ("hdr", ".hdr", "linear", 32), ("pfm", ".pfm", "linear", 32))


def picture(width: int, height: int) -> np.ndarray:
    """A float32 (H, W, 3) ramp in [0, 1] with 2% seeded noise."""
    y, x = np.mgrid[0:height, 0:width].astype(np.float32)
    ramp = np.stack([x / width, y / height, 0.5 + 0.5 * np.sin(x / 37.0) * np.cos(y / 23.0)], axis=-1)
    noise = np.random.default_rng(17).normal(0, 0.02, ramp.shape).astype(np.float32)
    return np.clip(ramp + noise, 0, 1).astype(np.float32)


def best(f, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def run(width: int, height: int, repeat: int, folder: Path) -> list[tuple[str, float, float, int]]:
    """(case, write ms, read ms, bytes) for each of CASES."""
    px = picture(width, height)
    out = []
    for name, suffix, encoding, depth in CASES:
        image = Image(px, encoding, depth, suffix[1:] if suffix != ".jpg" else "jpeg")
        path = folder / (name.replace(" ", "-") + suffix)
        w = best(lambda: write_image(image, path), repeat)
        r = best(lambda: read_image(path), repeat)
        out.append((name, w * 1e3, r * 1e3, path.stat().st_size))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--width", type=int, default=2048)
    ap.add_argument("--height", type=int, default=1024)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--dir", type=Path, help="where to write the files (default: a temporary folder)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        folder = args.dir or Path(tmp)
        folder.mkdir(parents=True, exist_ok=True)
        rows = run(args.width, args.height, args.repeat, folder)
    print(f"{args.width} x {args.height}, best of {args.repeat}")
    print(f"{'format':<11} {'write ms':>9} {'read ms':>9} {'MB':>7}")
    for name, w, r, size in rows:
        print(f"{name:<11} {w:9.1f} {r:9.1f} {size / 1e6:7.2f}")
    print(f"{'total':<11} {sum(x[1] for x in rows):9.1f} {sum(x[2] for x in rows):9.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
