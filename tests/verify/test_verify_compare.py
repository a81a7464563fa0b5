"""The statistical verdict of `transpiler verify` (transpiler/verify/compare.py) and its picture
(transpiler/verify/picture.py), on synthetic renders: a known image times seeded noise, one draw per "seed"."""
from __future__ import annotations

import json
import struct
import zlib

import numpy as np
import pytest

pytest.importorskip("scipy")

from transpiler.verify.compare import LUMA, compare, holm_reject, margin_pvalues  # noqa: E402
from transpiler.verify.picture import (BAR_HEIGHT, BACKGROUND, FONT, GAP, TEXT, comparison_image, layout,  # noqa: E402
                                       text_mask, write_comparison_png, write_png)

H, W = 64, 64


def scene(h: int = H, w: int = W) -> np.ndarray:
    """A smooth, coloured, asymmetric image of radiance about 0.2..0.9 in every channel."""
    yy, xx = np.mgrid[0:h, 0:w] / np.array([h, w])[:, None, None]
    return np.stack([0.3 + 0.5 * xx, 0.2 + 0.6 * yy, 0.5 + 0.2 * np.sin(7 * xx * yy)], axis=-1)


def renders(image: np.ndarray, k: int = 4, seed: int = 0, shape: float = 100.0) -> np.ndarray:
    """K renders of `image`: each pixel and channel times Gamma(shape, 1/shape) noise (mean 1, relative standard
    deviation 1/sqrt(shape)), positive and skewed like a Monte Carlo estimate; black stays exactly black."""
    rng = np.random.default_rng(seed)
    return (image[None] * rng.gamma(shape, 1.0 / shape, size=(k, *image.shape))).astype(np.float32)


def test_equal_means_pass_with_no_significant_pixel():
    img = scene()
    img[:16, :16] = 0.0  # a black tile: measured against the image mean, not divided by zero
    res = compare(renders(img, seed=1), renders(img, seed=2))
    assert res.verdict == "pass", res.reason
    assert res.significant_pixels == 0 and res.pixels == H * W
    assert all(t.verdict == "pass" for t in res.tiles) and len(res.tiles) == 16
    black = res.tiles[0]
    assert (black.row, black.col, black.rel_diff, black.ci_low, black.ci_high) == (0, 0, 0.0, 0.0, 0.0)
    assert abs(res.worst_tile.largest) < 0.05 and res.reason.startswith("pass: ")
    assert res.seeds == 4 and res.tolerance == 0.05 and res.pixel_alpha == 0.01
    assert res.relmse < 0.01  # the noise of the two means: about 2 x 0.1^2 / 4
    np.testing.assert_allclose(res.mean_converted, res.mean_source, rtol=0.01)


def test_brighter_half_fails_on_a_changed_tile():
    img = scene()
    conv = img.copy()
    conv[:, W // 2:] *= 1.10
    res = compare(renders(img, seed=3), renders(conv, seed=4))
    assert res.verdict == "fail", res.reason
    failing = [t for t in res.tiles if t.verdict == "fail"]
    assert failing and all(t.col >= 2 for t in failing)
    assert res.worst_tile.col >= 2 and res.worst_tile.x0 >= W // 2
    assert 0.05 < res.worst_tile.diff(res.worst_tile.quantity)[0] < 0.16
    assert all(t.verdict == "pass" for t in res.tiles if t.col < 2)
    assert f"tile (row {res.worst_tile.row}, col {res.worst_tile.col})" in res.reason


def test_mirrored_red_green_walls_of_equal_luminance_fail_per_channel():
    """A camera mirrored left-right swaps a Cornell box's walls; with equal luminance only the channels see it."""
    red = np.array([0.8, 0.1, 0.1])
    y = red @ np.array(LUMA)
    g = (y - (LUMA[0] + LUMA[2]) * 0.1) / LUMA[1]
    green = np.array([0.1, g, 0.1])
    assert green @ np.array(LUMA) == pytest.approx(y)
    img = np.empty((H, W, 3))
    img[:, : W // 2], img[:, W // 2:] = red, green
    res = compare(renders(img, seed=5), renders(img[:, ::-1], seed=6))
    assert res.verdict == "fail", res.reason
    assert all(abs(t.rel_diff) < 0.05 for t in res.tiles)  # luminance alone would have passed
    assert all(t.verdict == "fail" for t in res.tiles)
    assert res.worst_tile.quantity in ("red", "green")
    # Red 0.8 vs 0.1 at 10% noise is t ~ 17, but Welch's df is ~3 at K = 4 and Holm over 4 x 4096 tests needs
    # t ~ 150 there; at K = 8 (df ~ 7, t ~ 17 needed) the pixel test sees nearly every pixel.
    assert 0 < res.significant_pixels < H * W // 2
    res8 = compare(renders(img, k=8, seed=5), renders(img[:, ::-1], k=8, seed=6))
    assert res8.verdict == "fail" and res8.significant_pixels > 0.99 * H * W


def test_very_noisy_renders_are_inconclusive():
    img = scene()
    res = compare(renders(img, seed=7, shape=0.1), renders(img, seed=8, shape=0.1))
    assert res.verdict == "inconclusive", res.reason
    assert "more spp or seeds" in res.reason
    assert res.significant_pixels == 0


def test_change_in_one_tile_of_an_uneven_grid_names_that_tile():
    img = scene(60, 50)  # tiles 15 rows high; columns at x = 0, 12, 25, 37, 50
    conv = img.copy()
    conv[30:45, 12:25] *= 1.25
    res = compare(renders(img, seed=9), renders(conv, seed=10))
    assert res.verdict == "fail", res.reason
    worst = res.worst_tile
    assert (worst.row, worst.col, worst.y0, worst.y1, worst.x0, worst.x1) == (2, 1, 30, 45, 12, 25)
    assert worst.verdict == "fail" and 0.2 < worst.rel_diff < 0.3 and worst.sim_ci_low > 0.05
    assert [t for t in res.tiles if t.verdict == "fail"] == [worst]
    assert "tile (row 2, col 1) y 30:45 x 12:25" in res.reason
    assert [(t.y0, t.y1) for t in res.tiles[::4]] == [(0, 15), (15, 30), (30, 45), (45, 60)]
    assert [(t.x0, t.x1) for t in res.tiles[:4]] == [(0, 12), (12, 25), (25, 37), (37, 50)]


def test_pattern_changed_inside_a_tile_fails_by_its_pixels():
    """A checkerboard where the source is flat keeps the tile's mean: only the pixel test sees it."""
    img = scene()
    img[16:32, 16:32] = 0.5
    conv = img.copy()
    yy, xx = np.mgrid[16:32, 16:32]
    conv[16:32, 16:32] = np.where(((yy // 2 + xx // 2) % 2 == 0)[..., None], 0.8, 0.2)
    res = compare(renders(img, k=8, seed=20, shape=400), renders(conv, k=8, seed=21, shape=400))
    assert res.verdict == "fail" and not [t for t in res.tiles if t.verdict == "fail"], res.reason
    assert 200 < res.significant_pixels <= 256
    worst = res.worst_tile
    assert (worst.row, worst.col) == (1, 1) and worst.significant_pixels == res.significant_pixels
    assert "pixels significant" in res.reason and "tile (row 1, col 1)" in res.reason


def test_a_few_fireflies_do_not_fail_a_correct_conversion():
    img = scene()
    src, conv = renders(img, seed=11), renders(img, seed=12)
    rng = np.random.default_rng(13)
    for side, k in ((conv, 0), (conv, 2), (src, 1)):
        ys, xs = rng.integers(0, H, 3), rng.integers(0, W, 3)
        side[k, ys, xs] = 1e4  # one render's pixel 10^4 times too bright
    res = compare(src, conv)
    assert res.verdict != "fail", res.reason
    assert res.significant_pixels == 0  # one outlier among K renders gives Welch's t = 1, however large


def test_holm_step_down_rejects_an_exact_count():
    p = np.array([0.011, 0.5, 0.005, 0.04, 0.02])
    # Sorted: 0.005 <= 0.05/5, 0.011 <= 0.05/4, then 0.02 > 0.05/3 stops; Bonferroni would keep 0.011.
    assert holm_reject(p, 0.05).tolist() == [True, False, True, False, False]
    assert holm_reject(p, 0.05).sum() == 2 and (p <= 0.05 / 5).sum() == 1
    assert holm_reject(np.array([0.001, 0.002]), 0.01).all() and not holm_reject(np.array([]), 0.01).size


def test_hand_built_pixels_with_zero_variance_count_exactly():
    """Zero variance on both sides: beyond the tolerance -> significant (p = 0), within it -> not (p = 1)."""
    src = np.ones((2, 8, 8, 3))
    src[:, 0, 0] = [[1.0] * 3, [1.2] * 3]  # one noisy pixel, so the renders are not identical
    conv = src.copy()
    conv[:, 0, 0] = conv[::-1, 0, 0]  # same mean, swapped order: t = 0
    changed = [(1, 1), (2, 5), (3, 3), (4, 7), (6, 0), (7, 7), (7, 2)]
    for y, x in changed:
        conv[:, y, x, 1] = 2.0  # green doubled
    conv[:, 5, 5] = 1.01  # within 5%
    res = compare(src, conv, tiles=(2, 2))
    assert res.significant_pixels == len(changed) and res.pixels == 64


def test_tolerance_zero_is_welchs_test_of_equal_means():
    from scipy.stats import ttest_ind

    rng = np.random.default_rng(14)
    a, b = rng.normal(1.0, 0.2, (5, 200)), rng.normal(1.05, 0.4, (3, 200))
    p = margin_pvalues(a.mean(0), a.var(0, ddof=1), np.full(200, 5), b.mean(0), b.var(0, ddof=1), np.full(200, 3),
                       0.0, 0.0)
    np.testing.assert_allclose(p, ttest_ind(a, b, equal_var=False).pvalue, rtol=1e-9)


def test_wrong_shapes_and_degenerate_renders_raise():
    img = scene()
    with pytest.raises(ValueError, match="same size"):
        compare(renders(img), renders(img[:, :-1]))
    with pytest.raises(ValueError, match="K >= 2"):
        compare(renders(img, k=1), renders(img))
    with pytest.raises(ValueError, match=r"\(K, H, W, 3\)"):
        compare(renders(img)[..., :2], renders(img))
    with pytest.raises(ValueError, match="were the seeds varied"):
        compare(np.repeat(renders(img, k=1), 4, axis=0), renders(img))
    assert compare(renders(img, k=3), renders(img, k=5, seed=1)).seeds == 3  # K may differ


def test_to_dict_is_json_without_nan():
    img = scene()
    src, conv = renders(img, seed=15), renders(img, seed=16)
    conv[:, :16, :16] = np.nan  # a tile with no finite pixel: untestable, and 6% of the converted samples
    src[0, 40, 40] = np.inf
    res = compare(src, conv)
    assert res.nonfinite_converted == 4 * 256 and res.nonfinite_source == 1
    assert res.verdict == "fail" and "NaN or infinite" in res.reason and "masked" in res.reason
    d = json.loads(json.dumps(res.to_dict(), allow_nan=False))
    assert d["tiles"][0]["rel_diff"] is None and d["tiles"][0]["verdict"] == "inconclusive"
    assert d["worst_tile"]["row"] == res.worst_tile.row and len(d["tiles"]) == 16
    few = renders(img, seed=17)
    few[1, 3, 3, 0] = np.nan  # one masked sample changes nothing
    res = compare(renders(img, seed=18), few)
    assert res.verdict == "pass" and res.nonfinite_converted == 1, res.reason
    json.dumps(res.to_dict(), allow_nan=False)


def _decode_png(data: bytes) -> np.ndarray:
    """An 8-bit RGB PNG with filter 0 rows back to pixels; checks signature and every CRC."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, kinds = 8, b"", []
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        assert struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])[0] == zlib.crc32(kind + body)
        kinds.append(kind)
        if kind == b"IHDR":
            w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert (depth, colour, interlace) == (8, 2, 0)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    assert kinds[0] == b"IHDR" and kinds[-1] == b"IEND"
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(h, 1 + 3 * w)
    assert (raw[:, 0] == 0).all()
    return raw[:, 1:].reshape(h, w, 3)


def test_write_png_decodes_to_the_exact_pixels(tmp_path):
    px = np.random.default_rng(19).integers(0, 256, (7, 13, 3)).astype(np.uint8)
    write_png(tmp_path / "a.png", px)
    np.testing.assert_array_equal(_decode_png((tmp_path / "a.png").read_bytes()), px)
    try:
        from PIL import Image
    except ImportError:
        pass
    else:
        with Image.open(tmp_path / "a.png") as im:
            np.testing.assert_array_equal(np.asarray(im.convert("RGB")), px)
    with pytest.raises(ValueError):
        write_png(tmp_path / "b.png", np.full((2, 2, 3), 300))


def test_comparison_png_layout_and_colours(tmp_path):
    img = scene(10, 12)
    scale = 3
    write_comparison_png(tmp_path / "c.png", img, img * 1.2, scale=scale)
    pic = _decode_png((tmp_path / "c.png").read_bytes())
    at = layout(10, 12, scale)
    # a title band (GAP, 7 font pixels, GAP), the panels, GAP, the bar, GAP / 2, the scale's 7 font pixels, GAP
    assert at["text_scale"] == 1 and at["panel_top"] == GAP + 7 + GAP
    assert pic.shape == (GAP + 7 + GAP + 10 * scale + GAP + BAR_HEIGHT + GAP // 2 + 7 + GAP, 3 * 12 * scale + 4 * GAP, 3)
    pw, top = 12 * scale, at["panel_top"]
    assert at["left"] == [GAP, GAP + pw + GAP, GAP + 2 * (pw + GAP)]
    src, conv, diff = (pic[top:top + 30, GAP:GAP + pw], pic[top:top + 30, GAP + pw + GAP:GAP + 2 * pw + GAP],
                       pic[top:top + 30, GAP + 2 * (pw + GAP):GAP + 2 * (pw + GAP) + pw])
    assert (conv.astype(int) >= src).all() and (conv.astype(int) > src).any()  # same exposure: brighter shows
    np.testing.assert_array_equal(src[::scale, ::scale], src[1::scale, 1::scale])  # nearest-neighbour blocks
    assert (diff[..., 0].astype(int) > diff[..., 2] + 50).all()  # +20%: red
    same = comparison_image(img, img, scale=1)
    t1 = layout(10, 12, 1)["panel_top"]
    l1 = layout(10, 12, 1)["left"]
    assert (same[t1:t1 + 10, l1[2]:l1[2] + 12] == 247).all()  # equal: white
    np.testing.assert_array_equal(same[t1:t1 + 10, l1[0]:l1[0] + 12], same[t1:t1 + 10, l1[1]:l1[1] + 12])
    bar = pic[at["bar_top"]:at["bar_top"] + BAR_HEIGHT, at["left"][2]:at["left"][2] + pw]
    assert bar[0, 0, 2] > bar[0, 0, 0] and bar[0, -1, 0] > bar[0, -1, 2]  # blue (darker) left, red right


def _text_at(pic, mask, y, x):
    """Whether pic holds exactly `mask` in TEXT on the background at (y, x)."""
    region = pic[y:y + mask.shape[0], x:x + mask.shape[1]]
    want = np.where(mask[..., None], np.array(TEXT, np.uint8), np.array(BACKGROUND, np.uint8))
    return region.shape == want.shape and (region == want).all()


def test_the_picture_titles_its_panels_and_numbers_its_colour_bar():
    img = scene(16, 64)  # verify's 64 pixels wide, at the default scale 4
    pic = comparison_image(img, img, scale=4, titles=("source: Mitsuba 3", "converted: LuxCore", "difference"))
    at = layout(16, 64, 4)
    pw, ts = at["panel_width"], at["text_scale"]
    assert (pw, ts) == (256, 2)
    # each title at its panel's left edge, GAP from the top, in the 5 x 7 capitals at twice their size
    assert _text_at(pic, text_mask("SOURCE: MITSUBA 3", 2), GAP, GAP)
    assert _text_at(pic, text_mask("converted: LuxCore", 2), GAP, GAP + pw + GAP)
    assert _text_at(pic, text_mask("DIFFERENCE", 2), GAP, GAP + 2 * (pw + GAP))
    # the scale: -50% at the bar's left end, +50% at its right end, 0 centred on the tick
    x0, y = at["left"][2], at["labels_top"]
    minus, zero, plus = text_mask("-50%", 2), text_mask("0", 2), text_mask("+50%", 2)
    assert _text_at(pic, minus, y, x0) and _text_at(pic, plus, y, x0 + pw - plus.shape[1])
    assert _text_at(pic, zero, y, x0 + round(0.5 * (pw - 1)) - zero.shape[1] // 2)
    assert FONT["0"].shape == (7, 5) and text_mask("-50%", 1).shape == (7, 4 * 5 + 3)
    # a title wider than its panel is cut, ending in "."
    narrow = comparison_image(scene(4, 18), scene(4, 18), scale=1, titles=("source: Mitsuba 3", "b", "c"))
    assert _text_at(narrow, text_mask("SO.", 1), GAP, GAP)
