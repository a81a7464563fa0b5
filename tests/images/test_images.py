"""Image reading, writing and conversion (transpiler/images.py), on images the tests make."""
from __future__ import annotations

import struct

import numpy as np
import pytest

from transpiler import images
from transpiler.images import Image, convert_image, pick_target_format, read_image, readable_by, write_image

# Which library each format needs (issue 17: OpenImageIO, and OpenEXR for EXR); a test of that format skips when
# it is missing.
NEEDS = {**{fmt: "OpenImageIO" for fmt in ("png", "jpeg", "tga", "bmp", "hdr", "pfm")}, "exr": "OpenEXR"}
EXT = {"png": "png", "jpeg": "jpg", "tga": "tga", "bmp": "bmp", "exr": "exr", "hdr": "hdr", "pfm": "pfm"}
LOSSLESS_8BIT = ["png", "tga", "bmp"]
ALL = ["png", "jpeg", "tga", "bmp", "exr", "hdr", "pfm"]


def need(fmt: str) -> None:
    pytest.importorskip(NEEDS[fmt])


def codes(h: int, w: int, c: int, seed: int = 0, top: int = 255) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, top + 1, size=(h, w, c))


def red_top(h: int = 6, w: int = 9) -> np.ndarray:
    """Top row pure red, the rest blue, one green pixel at the bottom left."""
    px = np.zeros((h, w, 3), np.float32)
    px[0] = (1, 0, 0)
    px[1:] = (0, 0, 1)
    px[-1, 0] = (0, 1, 0)
    return px


def assert_red_top(px: np.ndarray, tol: float = 0.02) -> None:
    np.testing.assert_allclose(px[0, :, :3], np.tile([1, 0, 0], (px.shape[1], 1)), atol=tol)
    np.testing.assert_allclose(px[1, 1:, :3], np.tile([0, 0, 1], (px.shape[1] - 1, 1)), atol=tol)
    np.testing.assert_allclose(px[-1, 0, :3], [0, 1, 0], atol=tol)


# --------------------------------------------------------------------------- round trips


@pytest.mark.parametrize("fmt", LOSSLESS_8BIT)
@pytest.mark.parametrize("c", [1, 3])
def test_8bit_round_trip_exact(tmp_path, fmt, c):
    need(fmt)
    q = codes(5, 7, c)
    path = tmp_path / f"a.{EXT[fmt]}"
    write_image(Image(q / 255.0, "srgb", 8, fmt), path)
    back = read_image(path)
    assert (back.format, back.encoding, back.bit_depth) == (fmt, "srgb", 8)
    assert back.pixels.dtype == np.float32 and back.pixels.shape == (5, 7, c)
    np.testing.assert_array_equal(np.rint(back.pixels * 255), q)
    # the stored value divided by 255, not linearised
    np.testing.assert_array_equal(back.pixels, (q / 255.0).astype(np.float32))


@pytest.mark.parametrize("fmt", ["png", "tga"])
def test_alpha_kept_8bit(tmp_path, fmt):
    need(fmt)
    q = codes(4, 6, 4, seed=3)
    path = tmp_path / f"a.{EXT[fmt]}"
    write_image(Image(q / 255.0, "srgb", 8, fmt), path)
    back = read_image(path)
    assert back.channels == 4
    np.testing.assert_array_equal(np.rint(back.pixels * 255), q)


@pytest.mark.parametrize("c", [1, 3, 4])
def test_png_16bit_round_trip_exact(tmp_path, c):
    need("png")
    q = codes(5, 4, c, seed=c, top=65535)
    path = tmp_path / "a.png"
    write_image(Image(q / 65535.0, "srgb", 16, "png"), path)
    back = read_image(path)
    assert back.bit_depth == 16 and back.channels == c
    np.testing.assert_array_equal(np.rint(back.pixels.astype(np.float64) * 65535), q)


def test_quantisation_rounds_and_clamps(tmp_path):
    need("png")
    px = np.array([[[-0.5, 0.5 / 255 + 1e-4, 1.7], [np.nan, 254.4 / 255, 254.6 / 255]]], np.float32)
    path = tmp_path / "q.png"
    write_image(Image(px), path)
    got = np.rint(read_image(path).pixels * 255)
    np.testing.assert_array_equal(got, [[[0, 1, 255], [0, 254, 255]]])


@pytest.mark.parametrize("bits", [8, 16])
def test_quantise_matches_round_then_clamp(bits):
    """The in-place quantisation gives the codes of the plain formula (NaN and -inf to 0, +inf and values past
    float32's range to the top code), every rounding boundary included."""
    top = 255 if bits == 8 else 65535
    k = np.arange(-3, top + 4, dtype=np.float64)
    px = np.concatenate([np.random.default_rng(5).normal(0.5, 1, 5000), (k + 0.5) / top,
                         np.nextafter((k + 0.5) / top, 0), [np.nan, np.inf, -np.inf, -0.0, 3.4e38, -3.4e38, 1e-45]])
    px = px.astype(np.float32).reshape(-1, 1, 1)
    with np.errstate(over="ignore", invalid="ignore"):
        want = np.clip(np.rint(np.nan_to_num(px, nan=0.0, posinf=top, neginf=0.0) * np.float32(top)), 0, top)
    got = images._quantise(px, bits)
    assert got.dtype == (np.uint8 if bits == 8 else np.uint16)
    np.testing.assert_array_equal(got, want.astype(got.dtype))


@pytest.mark.parametrize("c", [1, 3, 4])
@pytest.mark.parametrize("depth", [32, "16-half"])
def test_exr_round_trip_exact(tmp_path, c, depth):
    need("exr")
    px = np.random.default_rng(7).normal(0, 100, (6, 5, c)).astype(np.float32)
    if depth == "16-half":
        px = px.astype(np.float16).astype(np.float32)
    path = tmp_path / "a.exr"
    write_image(Image(px, "linear", depth, "exr"), path)
    back = read_image(path)
    assert (back.format, back.encoding, back.bit_depth, back.channels) == ("exr", "linear", depth, c)
    np.testing.assert_array_equal(back.pixels, px)


def _oiio_write(path, channels: dict[str, np.ndarray]) -> None:
    """An EXR of the named float32 (H, W) channels, written with OpenImageIO directly."""
    oiio = pytest.importorskip("OpenImageIO")
    planes = list(channels.values())
    spec = oiio.ImageSpec(planes[0].shape[1], planes[0].shape[0], len(planes), "float")
    spec.channelnames = tuple(channels)
    out = oiio.ImageOutput.create(str(path))
    assert out.open(str(path), spec) and out.write_image(np.stack(planes, -1).astype(np.float32)), out.geterror()
    out.close()


def test_exr_half_written_as_half(tmp_path):
    oiio = pytest.importorskip("OpenImageIO")
    path = tmp_path / "h.exr"
    write_image(Image(np.full((2, 2, 3), 0.1, np.float32), "linear", "16-half", "exr"), path)
    spec = oiio.ImageInput.open(str(path)).spec()
    assert tuple(spec.channelnames) == ("R", "G", "B")
    assert {str(f) for f in spec.channelformats} | {str(spec.format)} == {"half"}
    # the file itself says half: the channel list's pixel type 1 (OpenEXR ImfPixelType HALF) for R, G and B
    data = path.read_bytes()
    chlist = data[data.index(b"channels\x00chlist\x00"):]
    assert [chlist[chlist.index(n + b"\x00") + 2] for n in (b"R", b"G", b"B")] == [1, 1, 1]


@pytest.mark.parametrize("c", [1, 3])
def test_pfm_round_trip_exact(tmp_path, c):
    need("pfm")
    px = np.random.default_rng(5).normal(0, 1e3, (7, 3, c)).astype(np.float32)
    path = tmp_path / "a.pfm"
    write_image(Image(px), path)
    back = read_image(path)
    assert (back.format, back.encoding, back.bit_depth, back.channels) == ("pfm", "linear", 32, c)
    np.testing.assert_array_equal(back.pixels, px)


@pytest.mark.parametrize("w", [5, 40])  # narrower than 8 is written flat, wider run-length encoded
def test_hdr_round_trip_within_rgbe_quantisation(tmp_path, w):
    need("hdr")
    px = np.random.default_rng(2).uniform(0, 50, (6, w, 3)).astype(np.float32)
    px[0, 0] = (1.0, 0.5, 0.25)  # representable exactly
    path = tmp_path / "a.hdr"
    write_image(Image(px), path)
    back = read_image(path)
    assert (back.format, back.encoding, back.bit_depth, back.channels) == ("hdr", "linear", 32, 3)
    # RGBE: 8-bit mantissas with one exponent per pixel: error below 1% of the pixel's largest channel
    err = np.abs(back.pixels - px).max(axis=2)
    assert (err <= 0.01 * px.max(axis=2)).all()
    np.testing.assert_array_equal(back.pixels[0, 0], [1.0, 0.5, 0.25])


def test_hdr_greyscale_and_alpha_adapted(tmp_path):
    need("hdr")
    path = tmp_path / "g.hdr"
    write_image(Image(np.full((2, 3, 1), 0.5, np.float32)), path)
    assert read_image(path).pixels.shape == (2, 3, 3)
    np.testing.assert_array_equal(read_image(path).pixels, 0.5)
    write_image(Image(np.full((2, 3, 4), 0.25, np.float32)), path)
    np.testing.assert_array_equal(read_image(path).pixels, np.full((2, 3, 3), 0.25))


def test_jpeg_round_trip_close(tmp_path):
    need("jpeg")
    px = np.full((16, 16, 3), (200, 100, 50), np.float64) / 255
    path = tmp_path / "a.jpg"
    write_image(Image(px, "srgb", 8, "jpeg"), path)
    back = read_image(path)
    assert (back.format, back.encoding, back.bit_depth) == ("jpeg", "srgb", 8)
    assert np.abs(back.pixels - px).max() <= 2 / 255


# --------------------------------------------------------------------------- hand-made files


def test_pfm_bottom_to_top_and_big_endian(tmp_path):
    """Files laid out by hand: PFM stores the bottom row first; scale > 0 means big-endian."""
    need("pfm")
    top_to_bottom = red_top(3, 2)
    for name, header, dtype in [("be.pfm", b"PF\n2 3\n1.0\n", ">f4"), ("le.pfm", b"PF\n2 3\n-1.0\n", "<f4")]:
        path = tmp_path / name
        path.write_bytes(header + top_to_bottom[::-1].astype(dtype).tobytes())
        back = read_image(path)
        np.testing.assert_array_equal(back.pixels, top_to_bottom)
    grey = tmp_path / "g.pfm"
    grey.write_bytes(b"Pf\n2 2\n1\n" + np.array([[3.0, 4.0], [1.0, 2.0]], ">f4").tobytes())
    np.testing.assert_array_equal(read_image(grey).pixels[:, :, 0], [[1.0, 2.0], [3.0, 4.0]])


def test_pfm_written_bottom_to_top_little_endian(tmp_path):
    """pbrt-v3's WritePFM layout: PF or Pf, the size, -1 (little-endian, scale 1), the rows bottom first."""
    px = red_top(3, 2)
    write_image(Image(px), tmp_path / "c.pfm")
    assert (tmp_path / "c.pfm").read_bytes() == b"PF\n2 3\n-1\n" + px[::-1].astype("<f4").tobytes()
    write_image(Image(px[:, :, :1]), tmp_path / "g.pfm")
    assert (tmp_path / "g.pfm").read_bytes() == b"Pf\n2 3\n-1\n" + px[::-1, :, 0].astype("<f4").tobytes()


def test_pfm_scale_multiplies_as_the_renderers_do(tmp_path):
    need("pfm")
    path = tmp_path / "s.pfm"
    path.write_bytes(b"Pf\n1 1\n-4.0\n" + np.array([1.5], "<f4").tobytes())
    np.testing.assert_array_equal(read_image(path).pixels, [[[6.0]]])


def test_hdr_hand_made_flat_rgbe(tmp_path):
    """A flat (not run-length encoded) Radiance file: top row red."""
    need("hdr")
    head = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n"
    red, blue = bytes([128, 0, 0, 129]), bytes([0, 0, 128, 129])  # 128 * 2^(129-136) = 1.0
    path = tmp_path / "flat.hdr"
    path.write_bytes(head + red + red + blue + blue)
    back = read_image(path)
    np.testing.assert_array_equal(back.pixels, [[[1, 0, 0], [1, 0, 0]], [[0, 0, 1], [0, 0, 1]]])


def test_hdr_hand_made_run_length_encoded(tmp_path):
    """New-style RLE scanlines (2, 2, width): per component, a count > 128 repeats the next byte."""
    need("hdr")
    head = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 8\n"

    def scanline(r, g, b, e):
        return bytes([2, 2, 0, 8]) + b"".join(bytes([128 + 8, v]) for v in (r, g, b, e))

    path = tmp_path / "rle.hdr"
    path.write_bytes(head + scanline(128, 0, 0, 129) + scanline(0, 0, 128, 130))
    back = read_image(path)
    np.testing.assert_array_equal(back.pixels[0], np.tile([1.0, 0, 0], (8, 1)))
    np.testing.assert_array_equal(back.pixels[1], np.tile([0, 0, 2.0], (8, 1)))


def test_tga_origin_bit_honoured(tmp_path):
    """A TGA with bottom-left origin (descriptor bit 5 clear) is flipped to top-first."""
    need("tga")
    header = struct.pack("<BBBHHBHHHHBB", 0, 0, 2, 0, 0, 0, 0, 0, 1, 2, 24, 0)
    rows = bytes([255, 0, 0]) + bytes([0, 0, 255])  # BGR, bottom row (blue) first
    path = tmp_path / "o.tga"
    path.write_bytes(header + rows)
    np.testing.assert_array_equal(read_image(path).pixels[:, 0], [[1, 0, 0], [0, 0, 1]])


def test_tga_has_v2_footer_for_mitsuba(tmp_path):
    need("tga")
    path = tmp_path / "f.tga"
    write_image(Image(np.zeros((2, 2, 3)), "srgb", 8, "tga"), path)
    assert path.read_bytes()[-18:] == b"TRUEVISION-XFILE.\x00"


# --------------------------------------------------------------------------- orientation


def test_top_row_red_through_every_format(tmp_path):
    present = [f for f in ALL if _has(NEEDS[f]) and f != "jpeg"]
    if _has(NEEDS["jpeg"]):
        present.append("jpeg")  # last: its compression error would carry through the rest
    image = Image(red_top(), "linear", 32, "exr")
    for fmt in present:
        path = tmp_path / f"chain.{EXT[fmt]}"
        convert_image(image, path)
        image = read_image(path)
        assert_red_top(image.pixels, tol=0.1 if fmt == "jpeg" else 1e-6)
    if not present:
        pytest.skip("no image library installed")


@pytest.mark.parametrize("fmt", ALL)
def test_top_row_red_each_format(tmp_path, fmt):
    need(fmt)
    path = tmp_path / f"r.{EXT[fmt]}"
    write_image(Image(red_top(8, 16)), path)
    assert_red_top(read_image(path).pixels, tol=0.1 if fmt == "jpeg" else 0)


def _has(module: str) -> bool:
    try:
        __import__(module)
        return True
    except ImportError:
        return False


# --------------------------------------------------------------------------- alpha, grey


def test_exr_alpha_and_grey_channels(tmp_path):
    need("exr")
    rgba = np.random.default_rng(1).random((3, 4, 4)).astype(np.float32)
    write_image(Image(rgba), tmp_path / "a.exr")
    np.testing.assert_array_equal(read_image(tmp_path / "a.exr").pixels, rgba)
    grey = rgba[:, :, :1].copy()
    write_image(Image(grey), tmp_path / "y.exr")
    back = read_image(tmp_path / "y.exr")
    assert back.channels == 1
    np.testing.assert_array_equal(back.pixels, grey)


def test_exr_layered_and_data_window(tmp_path):
    r = np.full((2, 3), 0.5, np.float32)
    _oiio_write(tmp_path / "layer.exr", {"diffuse.R": r, "diffuse.G": r * 0, "diffuse.B": r * 2})
    back = read_image(tmp_path / "layer.exr")
    np.testing.assert_array_equal(back.pixels[0, 0], [0.5, 0, 1])
    _oiio_write(tmp_path / "z.exr", {"Z": r})
    assert read_image(tmp_path / "z.exr").channels == 1


def test_exr_data_window_inside_the_display_window(tmp_path):
    """A data window smaller than the display window: the pixels outside the data are 0."""
    oiio = pytest.importorskip("OpenImageIO")
    spec = oiio.ImageSpec(2, 1, 3, "float")
    spec.x, spec.y, spec.full_x, spec.full_y, spec.full_width, spec.full_height = 1, 1, 0, 0, 4, 3
    path = tmp_path / "w.exr"
    out = oiio.ImageOutput.create(str(path))
    assert out.open(str(path), spec) and out.write_image(np.ones((1, 2, 3), np.float32))
    out.close()
    px = read_image(path).pixels
    assert px.shape == (3, 4, 3)
    np.testing.assert_array_equal(px[..., 0], [[0, 0, 0, 0], [0, 1, 1, 0], [0, 0, 0, 0]])


def _png(kind: int, width: int, height: int, rows: bytes, extra: bytes = b"") -> bytes:
    """A PNG laid out by hand (PNG spec, RFC 2083): 8-bit samples of colour type `kind`, rows with filter 0."""
    import zlib

    def chunk(name: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + name + data + struct.pack(">I", zlib.crc32(name + data))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, kind, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + extra + chunk(b"IDAT", zlib.compress(rows))
            + chunk(b"IEND", b""))


def test_png_grey_alpha_and_palette(tmp_path):
    need("png")
    import zlib

    la = b"".join(b"\x00" + bytes([10, 200] * 2) for _ in range(2))  # colour type 4: grey + alpha
    (tmp_path / "la.png").write_bytes(_png(4, 2, 2, la))
    back = read_image(tmp_path / "la.png")
    np.testing.assert_array_equal(np.rint(back.pixels[0, 0] * 255), [10, 10, 10, 200])
    plte = struct.pack(">I", 6) + b"PLTE" + bytes([255, 0, 0, 0, 0, 255])
    plte += struct.pack(">I", zlib.crc32(b"PLTE" + bytes([255, 0, 0, 0, 0, 255])))
    (tmp_path / "p.png").write_bytes(_png(3, 2, 1, b"\x00\x00\x01", plte))  # colour type 3: palette
    np.testing.assert_array_equal(read_image(tmp_path / "p.png").pixels[0], [[1, 0, 0], [0, 0, 1]])


@pytest.mark.parametrize("fmt", ["png", "jpeg", "tga", "bmp", "exr", "pfm"])
def test_greyscale_stays_one_channel(tmp_path, fmt):
    need(fmt)
    q = codes(8, 8, 1, seed=9)
    path = tmp_path / f"g.{EXT[fmt]}"
    write_image(Image(q / 255.0, "srgb", 8, fmt), path)
    back = read_image(path)
    assert back.channels == 1
    if fmt != "jpeg":
        np.testing.assert_array_equal(np.rint(back.pixels * 255), q)


# --------------------------------------------------------------------------- conversion


def test_jpeg_to_png_keeps_decoded_values(tmp_path):
    need("jpeg")
    q = codes(16, 16, 3, seed=4)
    src = tmp_path / "photo.jpg"
    write_image(Image(q / 255.0, "srgb", 8, "jpeg"), src)
    decoded = read_image(src).pixels
    reason = convert_image(src, tmp_path / "photo.png")
    back = read_image(tmp_path / "photo.png")
    assert back.format == "png" and back.bit_depth == 8
    np.testing.assert_array_equal(back.pixels, decoded)
    assert "kept exactly" in reason and "lossy" not in reason and "\n" not in reason


@pytest.mark.parametrize("dst", ["exr", "pfm"])
def test_hdr_to_float_keeps_values(tmp_path, dst):
    need("hdr")
    need(dst)
    src = tmp_path / "env.hdr"
    write_image(Image(np.random.default_rng(0).uniform(0, 1e4, (4, 12, 3))), src)
    decoded = read_image(src).pixels
    reason = convert_image(src, tmp_path / f"env.{dst}")
    back = read_image(tmp_path / f"env.{dst}")
    np.testing.assert_array_equal(back.pixels, decoded)
    assert back.bit_depth == 32
    assert reason.startswith(f"hdr -> {dst}:") and "kept exactly" in reason and "lossy" not in reason


def test_8bit_to_float_says_values_are_as_stored(tmp_path):
    need("png")
    need("exr")
    q = codes(3, 3, 3, seed=8)
    write_image(Image(q / 255.0, "srgb", 8, "png"), tmp_path / "t.png")
    reason = convert_image(tmp_path / "t.png", tmp_path / "t.exr")
    back = read_image(tmp_path / "t.exr")
    np.testing.assert_array_equal(back.pixels, (q / 255.0).astype(np.float32))
    assert "as stored" in reason and "not linearised" in reason and "lossy" not in reason


def test_float_to_8bit_says_what_is_lost(tmp_path):
    need("exr")
    need("png")
    px = np.array([[[0.5, 2.0, -1.0, 0.25]]], np.float32)
    write_image(Image(px), tmp_path / "f.exr")
    reason = convert_image(tmp_path / "f.exr", tmp_path / "f.png")
    assert reason.startswith("exr -> png: lossy:")
    assert "2 values clamped" in reason and "8 bits" in reason and "\n" not in reason
    np.testing.assert_array_equal(np.rint(read_image(tmp_path / "f.png").pixels * 255), [[[128, 255, 0, 64]]])


def test_alpha_drop_is_reported(tmp_path):
    need("exr")
    need("pfm")
    write_image(Image(np.ones((2, 2, 4))), tmp_path / "a.exr")
    reason = convert_image(tmp_path / "a.exr", tmp_path / "a.pfm")
    assert "lossy" in reason and "alpha channel dropped" in reason
    assert read_image(tmp_path / "a.pfm").channels == 3


def test_same_format_is_copied_byte_for_byte(tmp_path):
    need("png")
    src = tmp_path / "a.png"
    write_image(Image(codes(2, 2, 3) / 255.0, "srgb", 8, "png"), src)
    reason = convert_image(src, tmp_path / "b.png")
    assert (tmp_path / "b.png").read_bytes() == src.read_bytes()
    assert "copied unchanged" in reason


def test_misnamed_file_is_read_as_what_it_is(tmp_path):
    need("png")
    src = tmp_path / "really_png.tga"
    write_image(Image(np.zeros((1, 1, 3))), tmp_path / "x.png")
    src.write_bytes((tmp_path / "x.png").read_bytes())
    assert read_image(src).format == "png"


# --------------------------------------------------------------------------- errors


def test_missing_file(tmp_path):
    with pytest.raises(ValueError, match="not found") as e:
        read_image(tmp_path / "nope.png")
    assert "\n" not in str(e.value)
    with pytest.raises(ValueError, match="not found"):
        convert_image(tmp_path / "nope.exr", tmp_path / "out.png")


@pytest.mark.parametrize(
    "name, data",
    [
        ("bad.png", b"\x89PNG\r\n\x1a\n" + b"\x00" * 20),
        ("bad.jpg", b"\xff\xd8\xff\xe0" + b"\x00" * 10),
        ("bad.exr", b"\x76\x2f\x31\x01" + b"garbage"),
        ("bad.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 4\n\x01"),
        ("bad.pfm", b"PF\n4 4\n-1\n\x00\x00"),
        ("bad.tga", b"\x00\x00\x02"),
        ("bad.bmp", b"BM\x00\x00"),
        ("empty.png", b""),
        ("text.png", b"hello, not an image"),
    ],
)
def test_corrupt_file(tmp_path, name, data):
    fmt = images._EXTENSIONS["." + name.rsplit(".", 1)[1]]
    need(fmt)
    path = tmp_path / name
    path.write_bytes(data)
    with pytest.raises(ValueError) as e:
        read_image(path)
    msg = str(e.value)
    assert "\n" not in msg and name in msg


def test_a_corrupt_png_is_one_line_and_nothing_else_on_stderr(tmp_path):
    """libpng prints `libpng error: ...` on stderr itself; read_image captures it, the error says it once."""
    import subprocess
    import sys

    need("png")
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"\x89PNG\r\n\x1a\n" + b"\x00" * 20)
    code = ("import sys\nfrom transpiler.images import read_image\ntry:\n    read_image(sys.argv[1])\n"
            "except ValueError as e:\n    print(e)\n")
    from conftest import ROOT

    res = subprocess.run([sys.executable, "-c", code, str(bad)], capture_output=True, text=True,
                         env={"PYTHONPATH": str(ROOT)})
    assert res.stderr == ""
    assert res.stdout == f"{bad}: cannot read PNG image: PNG read error: [00][00][00][00]: bad header (invalid type)\n"


def test_written_files_carry_no_colour_tag_and_no_time_stamp(tmp_path):
    """As Pillow wrote them: an 8-bit PNG has no sRGB, gAMA or cHRM chunk (a renderer reading one could treat
    linear values as sRGB), and an EXR has no capDate, so that the same input gives the same bytes."""
    need("png")
    write_image(Image(codes(3, 3, 3) / 255.0, "srgb", 8, "png"), tmp_path / "a.png")
    data = (tmp_path / "a.png").read_bytes()
    assert not any(tag in data for tag in (b"sRGB", b"gAMA", b"cHRM", b"iCCP"))
    write_image(Image(np.ones((2, 2, 3))), tmp_path / "a.exr")
    write_image(Image(np.ones((2, 2, 3))), tmp_path / "b.exr")
    assert b"capDate" not in (tmp_path / "a.exr").read_bytes()
    assert (tmp_path / "a.exr").read_bytes() == (tmp_path / "b.exr").read_bytes()


def test_unknown_extension(tmp_path):
    with pytest.raises(ValueError, match="unsupported image extension"):
        write_image(Image(np.zeros((1, 1, 3))), tmp_path / "a.webp")
    (tmp_path / "a.xyz").write_bytes(b"????")
    with pytest.raises(ValueError, match="unsupported image format"):
        read_image(tmp_path / "a.xyz")


def test_bad_image_shape():
    with pytest.raises(ValueError, match="C in 1, 3, 4"):
        Image(np.zeros((2, 2, 2)))


def test_missing_library_is_one_line(monkeypatch, tmp_path):
    import sys

    monkeypatch.setitem(sys.modules, "OpenImageIO", None)  # makes `import OpenImageIO` raise ImportError
    path = tmp_path / "x.pfm"
    path.write_bytes(b"PF\n# a comment: OpenImageIO's to read\n1 1\n-1\n" + b"\x00" * 12)
    with pytest.raises(ValueError, match="pip install OpenImageIO") as e:
        read_image(path)
    assert "\n" not in str(e.value)


# --------------------------------------------------------------------------- renderers


def test_readable_by():
    assert readable_by("pbrt-v3") == {"exr", "tga", "png", "pfm"}
    assert "hdr" not in readable_by("pbrt-v3") and "jpeg" not in readable_by("pbrt-v3")
    for target in ("pbrt-v4", "mitsuba-0.6", "mitsuba-3", "luxcore"):
        assert readable_by(target) == {"png", "jpeg", "exr", "hdr", "pfm", "tga", "bmp"}
    readable_by("pbrt-v3").add("hdr")  # a copy: the table is not changed
    assert "hdr" not in readable_by("pbrt-v3")
    with pytest.raises(ValueError, match="unknown renderer"):
        readable_by("povray")


def test_pick_target_format():
    v3 = readable_by("pbrt-v3")
    assert pick_target_format("png", v3) == "png"
    assert pick_target_format("jpeg", v3) == "png"
    assert pick_target_format("bmp", v3) == "png"
    assert pick_target_format("hdr", v3) == "exr"
    assert pick_target_format("hdr", {"pfm", "png"}) == "pfm"
    assert pick_target_format("exr", {"png"}) == "png"
    assert pick_target_format("jpeg", {"tga", "exr"}) == "tga"
    assert pick_target_format("hdr", readable_by("mitsuba-3")) == "hdr"
    with pytest.raises(ValueError):
        pick_target_format("exr", set())
    with pytest.raises(ValueError):
        pick_target_format("webp", v3)
