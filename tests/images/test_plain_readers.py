"""The numpy readers of plain TGA, BMP and PFM files (transpiler/images.py, _read_plain and _plain_pfm): they must
return exactly what OpenImageIO returns for the layouts they take (24 and 32-bit BI_RGB BMP, top-down and
bottom-up, every row padding; TGA image types 2 and 3, either origin, with and without an image ID and a TGA 2.0
footer; PFM in either byte order, any float32 scale), on files made here from the formats' layouts, written by
OpenImageIO and, when it is installed, by Pillow; and leave every other layout to OpenImageIO, which reads it (or
refuses it) as before."""
from __future__ import annotations

import struct

import numpy as np
import pytest

from transpiler import images
from transpiler.images import Image, ImageError, read_image, write_image

pytest.importorskip("OpenImageIO")


def codes(h: int, w: int, c: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 256, size=(h, w, c), dtype=np.uint8)


def bmp_bytes(q: np.ndarray, top_down: bool = False, gap: int = 0) -> bytes:
    """A BMP from R, G, B(, A) codes: 24-bit for 3 channels, 32-bit BI_RGB for 4; `gap` bytes between the headers
    and the pixels (the file header's pixel offset says where they start)."""
    h, w, c = q.shape
    stride = (w * c + 3) & ~3
    bgr = q[:, :, [2, 1, 0, 3][:c]]
    rows = bgr if top_down else bgr[::-1]
    pixels = b"".join(r.tobytes() + b"\0" * (stride - w * c) for r in rows)
    offset = 54 + gap
    head = struct.pack("<2sIHHI", b"BM", offset + len(pixels), 0, 0, offset)
    info = struct.pack("<IiiHHIIiiII", 40, w, -h if top_down else h, 1, 8 * c, 0, len(pixels), 2835, 2835, 0, 0)
    return head + info + b"\x7f" * gap + pixels


def tga_bytes(q: np.ndarray, top: bool = False, image_id: bytes = b"", footer: bool = False,
              alpha_type: int = 3) -> bytes:
    """An uncompressed TGA from codes: image type 3 (8-bit grey) for 1 channel, type 2 for 3 (24-bit) and 4 (32-bit,
    8 alpha bits); optionally a TGA 2.0 extension area (attributes type `alpha_type`) and footer."""
    h, w, c = q.shape
    kind = 3 if c == 1 else 2
    descriptor = (8 if c == 4 else 0) | (0x20 if top else 0)
    head = struct.pack("<BBBHHBHHHHBB", len(image_id), 0, kind, 0, 0, 0, 0, 0, w, h, 8 * c, descriptor)
    stored = q if c == 1 else q[:, :, [2, 1, 0, 3][:c]]
    body = head + image_id + np.ascontiguousarray(stored if top else stored[::-1]).tobytes()
    if not footer:
        return body
    area = bytearray(495)
    area[0:2] = struct.pack("<H", 495)
    area[494] = alpha_type
    return body + bytes(area) + struct.pack("<II", len(body), 0) + b"TRUEVISION-XFILE.\0"


def by_oiio(path) -> np.ndarray:
    """What OpenImageIO returns for the file (the fast reader's reference), a BMP's fourth byte dropped as
    read_image drops it."""
    a, _ = images._read_pixels(path, images._detect(path))
    return a[:, :, :3] if path.suffix == ".bmp" else a


def check_fast(path) -> np.ndarray:
    """The fast reader takes the file and returns exactly OpenImageIO's pixels, and read_image gives them / 255."""
    fmt = images._detect(path)
    fast = images._read_plain(path, fmt)
    assert fast is not None, "left to OpenImageIO"
    ref = by_oiio(path)
    assert fast.dtype == np.uint8 and fast.shape == ref.shape
    np.testing.assert_array_equal(fast, ref)
    back = read_image(path)
    assert (back.format, back.bit_depth, back.encoding) == (fmt, 8, "srgb")
    np.testing.assert_array_equal(back.pixels, ref.astype(np.float32) / np.float32(255))
    return fast


# --------------------------------------------------------------------------- BMP


@pytest.mark.parametrize("w", [1, 2, 3, 4, 5, 7])  # 24-bit rows padded by 1, 2 or 3 bytes, or not at all
@pytest.mark.parametrize("c", [3, 4])
@pytest.mark.parametrize("top_down", [False, True])
def test_bmp_hand_made(tmp_path, w, c, top_down):
    q = codes(4, w, c, seed=w * 10 + c)
    path = tmp_path / "a.bmp"
    path.write_bytes(bmp_bytes(q, top_down))
    np.testing.assert_array_equal(check_fast(path), q[:, :, :3])


def test_bmp_pixels_after_a_gap(tmp_path):
    """The pixels start where the file header's offset says, not right after the headers."""
    q = codes(3, 5, 3, seed=4)
    path = tmp_path / "g.bmp"
    path.write_bytes(bmp_bytes(q, gap=12))
    np.testing.assert_array_equal(check_fast(path), q)


@pytest.mark.parametrize("w", [3, 5, 64])
def test_bmp_written_by_openimageio(tmp_path, w):
    q = codes(6, w, 3, seed=w)
    path = tmp_path / "o.bmp"
    write_image(Image(q / 255.0, "srgb", 8, "bmp"), path)
    np.testing.assert_array_equal(check_fast(path), q)


@pytest.mark.parametrize("mode, c", [("RGB", 3), ("RGBA", 4)])
@pytest.mark.parametrize("w", [3, 5])
def test_bmp_written_by_pillow(tmp_path, mode, c, w):
    PIL = pytest.importorskip("PIL.Image")
    q = codes(4, w, c, seed=c + w)
    path = tmp_path / "p.bmp"
    PIL.fromarray(q, mode).save(path)
    fast = images._read_plain(path, "bmp")
    if fast is None:  # a layout this Pillow writes that is left to OpenImageIO: still read as before
        np.testing.assert_array_equal(np.rint(read_image(path).pixels * 255), q[:, :, :3])
    else:
        np.testing.assert_array_equal(check_fast(path), q[:, :, :3])


def test_bmp_left_to_openimageio(tmp_path):
    """A palette BMP (what a grey image is written as), a V4 header, RLE and a colour count are not read here."""
    path = tmp_path / "grey.bmp"
    q = codes(3, 5, 1, seed=2)
    write_image(Image(q / 255.0, "srgb", 8, "bmp"), path)
    assert images._read_plain(path, "bmp") is None
    np.testing.assert_array_equal(np.rint(read_image(path).pixels * 255), q)
    data = bytearray(bmp_bytes(codes(2, 3, 3)))
    for field, value in ((14, 108), (30, 1), (46, 1), (26, 2)):  # header size, compression, colours used, planes
        changed = bytearray(data)
        changed[field : field + (4 if field != 26 else 2)] = value.to_bytes(4 if field != 26 else 2, "little")
        path.write_bytes(bytes(changed))
        assert images._read_plain(path, "bmp") is None, field


# --------------------------------------------------------------------------- TGA


@pytest.mark.parametrize("c", [1, 3, 4])
@pytest.mark.parametrize("top", [False, True])
@pytest.mark.parametrize("image_id", [b"", b"made by hand"])
@pytest.mark.parametrize("footer", [False, True])
def test_tga_hand_made(tmp_path, c, top, image_id, footer):
    q = codes(4, 5, c, seed=c * 7 + top)
    path = tmp_path / "a.tga"
    path.write_bytes(tga_bytes(q, top, image_id, footer))
    np.testing.assert_array_equal(check_fast(path), q)


@pytest.mark.parametrize("alpha_type", [0, 1, 2, 3, 4])
def test_tga_alpha_as_stored_whatever_the_attributes_type(tmp_path, alpha_type):
    """Alpha stays unassociated (the module's convention), also when the extension area says premultiplied."""
    q = codes(3, 4, 4, seed=alpha_type)
    q[0, 0, 3] = 0
    path = tmp_path / "a.tga"
    path.write_bytes(tga_bytes(q, footer=True, alpha_type=alpha_type))
    np.testing.assert_array_equal(check_fast(path), q)


@pytest.mark.parametrize("c", [1, 3, 4])
@pytest.mark.parametrize("w", [3, 5])
def test_tga_written_by_openimageio(tmp_path, c, w):
    q = codes(6, w, c, seed=c + w)
    path = tmp_path / "o.tga"
    write_image(Image(q / 255.0, "srgb", 8, "tga"), path)
    np.testing.assert_array_equal(check_fast(path), q)


@pytest.mark.parametrize("mode, c", [("L", 1), ("RGB", 3), ("RGBA", 4)])
@pytest.mark.parametrize("orientation", [None, 1])
def test_tga_written_by_pillow(tmp_path, mode, c, orientation):
    PIL = pytest.importorskip("PIL.Image")
    q = codes(4, 5, c, seed=c)
    path = tmp_path / "p.tga"
    im = PIL.fromarray(q[:, :, 0] if c == 1 else q, mode)
    im.save(path, **({} if orientation is None else {"orientation": orientation}))
    np.testing.assert_array_equal(check_fast(path), q)


def test_tga_left_to_openimageio(tmp_path):
    """RLE, right-to-left, a colour map, a bad attributes type: OpenImageIO reads (or refuses) them as before."""
    PIL = pytest.importorskip("PIL.Image")
    q = codes(4, 5, 3, seed=9)
    path = tmp_path / "rle.tga"
    PIL.fromarray(q, "RGB").save(path, compression="tga_rle")
    assert images._read_plain(path, "tga") is None
    np.testing.assert_array_equal(np.rint(read_image(path).pixels * 255), q)
    data = tga_bytes(q)
    right_to_left = bytearray(data)
    right_to_left[17] |= 0x10
    path.write_bytes(bytes(right_to_left))
    assert images._read_plain(path, "tga") is None
    bad = tga_bytes(q, footer=True, alpha_type=7)
    path.write_bytes(bad)
    assert images._read_plain(path, "tga") is None
    with pytest.raises(ImageError) as e:
        read_image(path)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("fmt,cut", [*[("bmp", c) for c in (10, 40, 54, 60, -1)],
                                     *[("tga", c) for c in (3, 17, 18, 40, -1)]])
def test_a_truncated_bmp_or_tga_is_one_line(tmp_path, fmt, cut):
    data = (bmp_bytes if fmt == "bmp" else tga_bytes)(codes(4, 5, 3))
    path = tmp_path / f"t.{fmt}"
    path.write_bytes(data[:cut])
    assert images._read_plain(path, fmt) is None
    with pytest.raises(ImageError) as e:
        read_image(path)
    assert "\n" not in str(e.value) and path.name in str(e.value)


# --------------------------------------------------------------------------- PFM


def pfm_bytes(a: np.ndarray, scale: str = "-1", sep: bytes = b"\n") -> bytes:
    """A PFM of float32 values a (H, W, 1 or 3), rows bottom to top, byte order from the scale's sign."""
    h, w, c = a.shape
    order = "<f4" if scale.startswith("-") else ">f4"
    head = b"P" + (b"F" if c == 3 else b"f") + sep + b"%d %d" % (w, h) + sep + scale.encode() + b"\n"
    return head + np.ascontiguousarray(a[::-1], dtype=order).tobytes()


def check_fast_pfm(path) -> np.ndarray:
    fast = images._plain_pfm(path)
    assert fast is not None, "left to OpenImageIO"
    ref, _ = images._read_pixels(path, "pfm")
    assert fast.dtype == np.float32 and fast.shape == ref.shape and fast.flags.c_contiguous
    np.testing.assert_array_equal(fast.view(np.uint32), ref.view(np.uint32))  # the same bits, NaNs included
    np.testing.assert_array_equal(read_image(path).pixels.view(np.uint32), ref.view(np.uint32))
    return fast


def floats(h: int, w: int, c: int, seed: int = 0) -> np.ndarray:
    a = (np.random.default_rng(seed).normal(0, 100, (h, w, c))).astype(np.float32)
    a.flat[:5] = [np.inf, -np.inf, np.nan, -0.0, 1e-42][: a.size]
    return a


@pytest.mark.parametrize("c", [1, 3])
@pytest.mark.parametrize("scale", ["-1", "1", "-1.0", "-2.5", "0.5", "-3e2", "+4"])
def test_pfm_hand_made(tmp_path, c, scale):
    a = floats(4, 5, c, seed=c)
    path = tmp_path / "a.pfm"
    path.write_bytes(pfm_bytes(a, scale))
    fast = check_fast_pfm(path)
    np.testing.assert_array_equal(fast, a * np.float32(abs(float(scale))))


def test_pfm_white_space_between_the_fields(tmp_path):
    a = floats(2, 3, 3)
    path = tmp_path / "s.pfm"
    path.write_bytes(pfm_bytes(a, sep=b" \r\n\t "))
    np.testing.assert_array_equal(check_fast_pfm(path), a)


@pytest.mark.parametrize("c", [1, 3])
def test_pfm_written_here(tmp_path, c):
    a = floats(6, 7, c, seed=3)
    path = tmp_path / "w.pfm"
    write_image(Image(a, "linear", 32, "pfm"), path)
    np.testing.assert_array_equal(check_fast_pfm(path), a)


@pytest.mark.parametrize("head", [b"PF\n# a comment\n2 1\n-1\n", b"PF\n2 1\n-1.00000001\n", b"PF\n2 1\n0\n",
                                  b"PF\n2 1\n1e999\n", b"PF\n2 1\n-inf\n", b"PF\n+2 1\n-1\n"])
def test_pfm_left_to_openimageio(tmp_path, head):
    path = tmp_path / "o.pfm"
    path.write_bytes(head + np.arange(6, dtype="<f4").tobytes())
    assert images._plain_pfm(path) is None
    try:
        read_image(path)
    except ImageError as e:
        assert "\n" not in str(e)


@pytest.mark.parametrize("cut", [2, 9, 12, -1])
def test_truncated_pfm_is_one_line(tmp_path, cut):
    path = tmp_path / "t.pfm"
    path.write_bytes(pfm_bytes(floats(3, 4, 3))[:cut])
    assert images._plain_pfm(path) is None
    with pytest.raises(ImageError) as e:
        read_image(path)
    assert "\n" not in str(e.value) and "t.pfm" in str(e.value)


# --------------------------------------------------------------------------- without OpenImageIO


def test_plain_files_read_without_openimageio(tmp_path, monkeypatch):
    """The plain layouts need no library; another layout still says which package to install."""
    import sys

    paths = {"a.bmp": bmp_bytes(codes(2, 3, 3)), "a.tga": tga_bytes(codes(2, 3, 4), footer=True),
             "a.pfm": pfm_bytes(floats(2, 3, 3))}
    want = {}
    for name, data in paths.items():
        (tmp_path / name).write_bytes(data)
        want[name] = read_image(tmp_path / name).pixels
    monkeypatch.setitem(sys.modules, "OpenImageIO", None)  # makes `import OpenImageIO` raise ImportError
    for name in paths:
        np.testing.assert_array_equal(read_image(tmp_path / name).pixels.view(np.uint32), want[name].view(np.uint32))
    rle = bytearray(tga_bytes(codes(2, 3, 3)))
    rle[2] = 10  # run-length encoded: OpenImageIO's
    (tmp_path / "rle.tga").write_bytes(bytes(rle))
    with pytest.raises(ImageError, match="pip install OpenImageIO"):
        read_image(tmp_path / "rle.tga")
