"""Parameter converters that belong to one format's way of spelling a value:
film file names, crop windows, sampler grids, Mitsuba's sphere centre and
disk frame, light scales, texture gamma and wrap names. Named in rule tables."""
from __future__ import annotations

import math
import sys
from pathlib import PurePosixPath
from typing import Any

import numpy as np

from .. import transforms
from ..native import Node, Param
from . import Approx, converter, get

# -- typed values -------------------------------------------------------------


@converter("value.identity", inverse="value.identity")
def identity(v: Any, *_: Any) -> Any:
    """The value unchanged (used where only the name or slot changes).

    Domain: any value, returned unchanged (exact; its own inverse)."""
    return v


@converter("value.mitsuba_blackbody", inverse="value.blackbody_to_mitsuba")
def mitsuba_blackbody(v: Any) -> dict:
    """Mitsuba 0.6 <blackbody temperature scale>: absolute Planck radiance x scale, already canonical (Mitsuba 0.6 src/libcore/spectrum.cpp BlackBodySpectrum).

    Domain: one or two numbers [temperature K in [1, 1e7], scale (default 1)]: exact; round trip with
    value.blackbody_to_mitsuba exact. A temperature <= 0 (black: Planck's law gives 0 or, below 0, negative radiance)
    is {blackbody: 1, scale: 0}, one outside [1, 1e7] K is clamped into it (spectrum.clamp_temperature), reported;
    another count of values or a non-number raises ValueError."""
    from .spectrum import clamp_temperature

    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.size not in (1, 2):
        raise ValueError(f"a Mitsuba blackbody is a temperature and an optional scale, got {a.size} values")
    t, black, why = clamp_temperature(a[0])
    value = {"blackbody": t, "scale": 0.0 if black else (float(a[1]) if a.size > 1 else 1.0)}
    return Approx(value, why) if why else value


@converter("value.blackbody_to_mitsuba", inverse="value.mitsuba_blackbody")
def blackbody_to_mitsuba(v: dict) -> dict:
    """Canonical blackbody as Mitsuba 0.6 writes it (same units).

    Domain: a canonical {blackbody, scale (default 1)} dict: exact; round trip exact; anything else or a non-number
    raises ValueError."""
    if not isinstance(v, dict) or "blackbody" not in v:
        raise ValueError(f"expected a canonical blackbody {{blackbody, scale}}, got {v!r}")
    return {"blackbody": float(v["blackbody"]), "scale": float(v.get("scale", 1.0))}


@converter("value.srgb")
def srgb(v: Any) -> Any:
    """Mitsuba 0.6 <srgb>: sRGB-encoded values, linearised (IEC 61966-2-1), Mitsuba 0.6 src/librender/scenehandler.cpp.

    Domain: a list of sRGB-encoded numbers, decoded as color.srgb_to_linear: exact to the IEC curve, negatives
    clamped to 0 and values above 1e128 to 1e128, reported; non-finite raises ValueError."""
    out = get("color.srgb_to_linear").func(np.asarray(v, dtype=np.float64).reshape(-1))
    return out


@converter("value.to_gray", inverse="value.identity")
def to_gray(v: Any) -> Any:
    """A blend weight as one number: an rgb becomes its mean (approximated unless gray); textures pass.

    Domain: a number or texture (passed, exact) or an {rgb} colour: a gray one is exact, a coloured one (components
    differing by more than 1e-9) becomes its mean, reported."""
    if isinstance(v, dict) and "rgb" in v:
        r = v["rgb"]
        mean = float(sum(r) / 3.0)
        if max(r) - min(r) > 1e-9:
            return Approx(mean, "a coloured blend weight became its mean")
        return mean
    return v


@converter("value.numbers", inverse="value.numbers_text")
def numbers(v: Any) -> list:
    """A comma/space separated list of numbers in a string (Mitsuba mixturebsdf weights).

    Domain: a comma/space separated string or a list of numbers: exact; round trip with value.numbers_text exact
    (repr); a word that is not a number raises ValueError."""
    if isinstance(v, str):
        return [float(x) for x in v.replace(",", " ").split()]
    return [float(x) for x in np.asarray(v, dtype=np.float64).reshape(-1)]


@converter("value.numbers_text", inverse="value.numbers")
def numbers_text(v: Any) -> str:
    """Numbers written back as Mitsuba's comma separated string.

    Domain: a list of finite numbers, written with repr: exact; round trip with value.numbers exact."""
    return ", ".join(repr(float(x)) for x in v)


@converter("value.half", inverse="value.double")
def half(v: Any) -> Any:
    """x / 2 (pbrt's checkerboard has 1-uv checks, Mitsuba's 0.5-uv checks; Mitsuba src/textures/checkerboard.cpp).

    Domain: any finite x: exact for |x| >= 4.5e-308 (a subnormal loses its last bit); round trip with value.double
    exact there; a non-number raises ValueError."""
    return float(v) / 2.0


@converter("value.double", inverse="value.half")
def double(v: Any) -> Any:
    """x * 2.

    Domain: finite x with |x| <= 8.99e307, exact (round trip with value.half exact); beyond, 2x overflows and is
    clamped to +-1.797e308 (the largest double), reported; a non-number raises."""
    x = float(v) * 2.0
    if math.isinf(x) and math.isfinite(float(v)):
        return Approx(math.copysign(sys.float_info.max, x),
                      f"{float(v):g} x 2 overflows a double; clamped to the largest")
    return x


@converter("value.pbrt_eta", inverse="value.eta_over_ext")
def pbrt_eta(v: Any) -> Any:
    """pbrt glass `eta` (relative IOR, outside = vacuum) as the interior IOR.

    Domain: eta > 0, exact (round trip with value.eta_over_ext in vacuum exact); eta <= 0 is clamped to 1 (index
    matched), reported, as pbrt-v4 renders eta 0 (src/pbrt/materials.h: sampledEta 0 -> 1)."""
    x = float(v)
    if x <= 0:
        return Approx(1.0, _IOR_NOT_POSITIVE.format(what="pbrt glass eta", v=x))
    return x


_IOR_NOT_POSITIVE = ("{what} {v:g} <= 0 taken as 1 (index matched), as pbrt-v4 takes an eta of 0 "
                     "(src/pbrt/materials.h: if (sampledEta == 0) sampledEta = 1)")


@converter("value.eta_over_ext", inverse="value.pbrt_eta")
def eta_over_ext(int_ior: Any, ext_ior: Any = 1.0) -> Any:
    """Interior over exterior IOR: pbrt's relative eta.

    Domain: int_ior > 0 and ext_ior > 0 (a non-number ext_ior is vacuum, 1): int/ext to 1e-12 relative (exact in
    vacuum); an IOR <= 0 is clamped to 1, reported (pbrt-v4 takes eta 0 as 1)."""
    ext = float(ext_ior) if isinstance(ext_ior, (int, float, np.floating, np.integer)) else 1.0
    n = float(int_ior)
    reasons = []
    if ext <= 0:
        reasons.append(_IOR_NOT_POSITIVE.format(what="exterior IOR", v=ext))
        ext = 1.0
    if n <= 0:
        reasons.append(_IOR_NOT_POSITIVE.format(what="interior IOR", v=n))
        n = 1.0
    rel = n / ext
    if math.isinf(rel):
        reasons.append(f"relative IOR {n:g} / {ext:g} overflows; clamped to the largest double")
        rel = sys.float_info.max
    return Approx(rel, "; ".join(reasons)) if reasons else rel


@converter("value.mitsuba_ior", inverse="value.identity")
def mitsuba_ior(v: Any) -> float:
    """Mitsuba intIOR/extIOR: a number or a named material (`bk7`, `air`; Mitsuba 0.6 src/bsdfs/ior.h).

    Domain: a positive finite number (or its text), or a name ior.named knows (bk7, air, water ...): exact; an IOR
    <= 0 is clamped to 1 (index matched), reported; an unknown name or a non-finite number raises ValueError."""
    if isinstance(v, str):
        try:
            x = float(v)
        except ValueError:
            return get("ior.named").func(v)
    else:
        x = float(v)
    if not math.isfinite(x):
        raise ValueError(f"an IOR must be a finite number, got {v!r}")
    if x <= 0:
        return Approx(1.0, _IOR_NOT_POSITIVE.format(what="Mitsuba IOR", v=x))
    return x


@converter("value.mitsuba_conductor", inverse="value.conductor_to_mitsuba")
def mitsuba_conductor(name: Any) -> tuple:
    """Mitsuba conductor `material` preset -> canonical (eta, k): named spectra, `none` = (0, 1) (Mitsuba src/bsdfs/conductor.cpp).

    Domain: a Mitsuba conductor preset name: `none` is (eta 0, k 1), any other name the named spectra
    metal-<name>-eta/-k (checked where those are reduced); exact."""
    n = str(name)
    if n.lower() == "none":
        return (0.0, 1.0)
    return ({"named": f"metal-{n}-eta"}, {"named": f"metal-{n}-k"})


@converter("value.conductor_to_mitsuba", inverse="value.mitsuba_conductor")
def conductor_to_mitsuba(eta: Any, k: Any) -> str:
    """Canonical (eta, k) named spectra -> the Mitsuba `material` name.

    Domain: canonical (eta, k): a named metal-<name>-eta spectrum gives <name>, exact; any other eta gives `none`
    (the rule writes eta and k themselves)."""
    if isinstance(eta, dict) and "named" in eta:
        return str(eta["named"]).removeprefix("metal-").removesuffix("-eta")
    return "none"


@converter("value.named_conductor", inverse="value.conductor_spectrum_rgb")
def named_conductor(v: Any) -> Any:
    """A conductor eta/k value as given (named spectra stay named).

    Domain: any conductor eta/k value, returned unchanged (exact)."""
    return v


@converter("value.conductor_spectrum_rgb", inverse="value.named_conductor")
def conductor_spectrum_rgb(v: Any) -> Any:
    """A named conductor spectrum reduced to RGB for formats without named spectra.

    Domain: a named metal-<name>-eta/-k spectrum (the metals spectrum.conductor_rgb knows; another raises
    ValueError) is reduced to RGB, reported; any other value passes unchanged (exact)."""
    if isinstance(v, dict) and "named" in v:
        name = str(v["named"])
        metal, part = name.removeprefix("metal-").rsplit("-", 1)
        from . import unwrap

        (eta, k), _ = unwrap(get("spectrum.conductor_rgb").func(metal))
        rgb = eta if part == "eta" else k
        return Approx({"rgb": [float(x) for x in np.asarray(rgb).reshape(3)]},
                      f"spectral {name} reduced to RGB")
    return v


# -- emission -------------------------------------------------------------------


def _uniform(a: np.ndarray, to: float | None = None) -> bool:
    """All entries equal (to `to` if given) within 1e-12 relative: no absolute tolerance, which would make a dim
    colour (components below 1e-8) gray or a scale of 1 + 1e-9 one."""
    ref = a.reshape(-1)[0] if to is None else to
    return bool(np.all(np.abs(a - ref) <= 1e-12 * np.maximum(np.abs(a), abs(ref))))


def _times(v: Any, s: Any) -> Any:
    """An emission value times a scale (number or rgb); a product with three equal components is gray."""
    if s is None:
        return v
    if isinstance(s, dict) and "rgb" in s:
        s_rgb = np.asarray(s["rgb"], dtype=np.float64)
    elif isinstance(s, (list, tuple, np.ndarray)):
        s_rgb = np.resize(np.asarray(s, dtype=np.float64).reshape(-1), 3)
    else:
        s_rgb = np.full(3, float(s))
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        out = float(v) * s_rgb
    elif isinstance(v, dict) and "rgb" in v:
        out = np.asarray(v["rgb"], dtype=np.float64) * s_rgb
    elif isinstance(v, dict) and "blackbody" in v and _uniform(s_rgb):
        return {"blackbody": v["blackbody"], "scale": v.get("scale", 1.0) * float(s_rgb[0])}
    elif isinstance(v, dict) and "spectrum" in v and _uniform(s_rgb):
        pairs = np.asarray(v["spectrum"], dtype=np.float64).reshape(-1, 2).copy()
        pairs[:, 1] *= s_rgb[0]
        return {"spectrum": pairs.tolist()}
    elif _uniform(s_rgb, 1.0):
        return v
    else:
        return Approx(v, "a scale on a texture or spectrum file was not applied")
    if _uniform(out):
        return float(out[0])
    return {"rgb": [float(x) for x in out]}


@converter("emission.scaled", inverse="emission.unscaled")
def scaled(v: Any, scale: Any = None) -> Any:
    """pbrt light value x its `scale` spectrum (pbrt-v3 src/lights/*.cpp): the canonical emission is the product.

    Domain: an emission (number, {rgb}, {blackbody, scale}, {spectrum}) times a scale (number, {rgb} or list; None
    is 1): the product, exact to rounding (round trip with emission.unscaled 1e-12 relative); a coloured scale on a
    blackbody or spectrum, or any scale but 1 on a texture, is not applied, reported."""
    return _times(v, scale)


@converter("emission.unscaled", inverse="emission.scaled")
def unscaled(v: Any, scale: Any = None) -> Any:
    """Canonical emission written with the scale the rule writes (normally 1).

    Domain: as emission.scaled with 1 / scale (1e-12 relative round trip); a scale with a 0 component cannot be
    undone: the emission is written unscaled, reported."""
    if scale is None:
        return v
    if isinstance(scale, dict):
        s = np.asarray(scale["rgb"], dtype=np.float64)
    else:
        s = np.resize(np.asarray(scale, dtype=np.float64).reshape(-1), 3)
    if (s == 0).any():
        return Approx(v, "a light scale of 0 cannot be undone; the emission is written unscaled")
    return _times(v, {"rgb": (1.0 / s).tolist()})


@converter("emission.float_scale", inverse="emission.identity_scale")
def float_scale(v: Any) -> Any:
    """Mitsuba envmap `scale` (a float) as the canonical scale.

    Domain: a finite number: exact; round trip with emission.identity_scale exact; a non-number raises."""
    return float(v)


@converter("emission.identity_scale", inverse="emission.float_scale")
def identity_scale(v: Any) -> Any:
    """Canonical envmap scale as Mitsuba's float: a coloured scale becomes its luminance.

    Domain: a number or gray {rgb}: exact; a coloured {rgb} becomes its Rec.709 luminance and a textured scale 1,
    both reported."""
    if isinstance(v, dict) and "rgb" in v:
        r = v["rgb"]
        if max(r) - min(r) > 1e-9:
            return Approx(0.2126 * r[0] + 0.7152 * r[1] + 0.0722 * r[2], "a coloured environment scale became its luminance")
        return float(r[0])
    return float(v) if isinstance(v, (int, float)) else Approx(1.0, "a textured environment scale was dropped")


# -- camera and film --------------------------------------------------------------


@converter("view.smaller_fov_to_x", inverse="view.x_fov_to_smaller")
def smaller_fov_to_x(fov: Any, width: Any, height: Any) -> Any:
    """pbrt `fov` spans the shorter image side (pbrt-v3 src/cameras/perspective.cpp); canonical fov spans x.

    Domain: as camera.fov_to_x on the "smaller" axis: fov in [1e-9, 179.999] degrees, image sides > 0, clamped into
    it and reported outside; round trip with view.x_fov_to_smaller 1e-9 relative."""
    return get("camera.fov_to_x").func(fov, "smaller", width, height)


@converter("view.x_fov_to_smaller", inverse="view.smaller_fov_to_x")
def x_fov_to_smaller(fov_x: Any, width: Any, height: Any) -> Any:
    """Canonical x fov to pbrt's shorter-side fov.

    Domain: as camera.fov_from_x on the "smaller" axis; round trip 1e-9 relative when nothing clamps."""
    return get("camera.fov_from_x").func(fov_x, "smaller", width, height)


@converter("view.mitsuba_fov_to_x", inverse="view.x_fov_to_mitsuba")
def mitsuba_fov_to_x(fov: Any, axis: Any, width: Any, height: Any) -> Any:
    """Mitsuba `fov` along `fovAxis` (default x) to canonical x fov (Mitsuba 0.6 src/librender/sensor.cpp).

    Domain: as camera.fov_to_x on Mitsuba's fovAxis (None is x; x, y, diagonal, smaller, larger), fov clamped into
    [1e-9, 179.999] degrees and reported; an unknown axis raises ValueError; round trip 1e-9 relative."""
    return get("camera.fov_to_x").func(fov, str(axis or "x"), width, height)


@converter("view.x_fov_to_mitsuba", inverse="view.mitsuba_fov_to_x")
def x_fov_to_mitsuba(fov_x: Any, axis: Any, width: Any, height: Any) -> Any:
    """Canonical x fov along the fovAxis the rule writes.

    Domain: as camera.fov_from_x on the fovAxis the rule writes (None is x); round trip 1e-9 relative when nothing
    clamps."""
    return get("camera.fov_from_x").func(fov_x, str(axis or "x"), width, height)


#: The diagonal of 35 mm film, in mm: Mitsuba's focal lengths are 35 mm equivalents.
_FILM_35MM_DIAGONAL = math.sqrt(36.0 * 36.0 + 24.0 * 24.0)


@converter("view.mitsuba_focal_length_to_x")
def mitsuba_focal_length_to_x(focal: Any, width: Any, height: Any) -> Any:
    """Mitsuba's focal length ("50mm", its default when no fov is given) to canonical x fov: the fov along the
    film's diagonal is 2 atan(43.27 / 2f) for 35 mm film (Mitsuba 0.6 src/sensors/perspective.cpp
    PerspectiveCamera::configure; Mitsuba 3 src/render/sensor.cpp parse_fov: its default renders a square film at
    an x fov of 34.02 degrees, measured with mitsuba 3.x).

    Domain: a positive number of millimetres, with or without the "mm" suffix; the result as camera.fov_to_x on
    the diagonal (exact). Anything else raises ValueError. Import only: export writes `fov`."""
    text = str(focal).strip()
    number = text[:-2] if text.endswith("mm") else text
    try:
        f = float(number)
    except ValueError:
        raise ValueError(f"a focal length is a number of millimetres (\"50mm\"), got {text!r}") from None
    if not math.isfinite(f) or f <= 0:
        raise ValueError(f"a focal length must be positive and finite, got {text!r}")
    diagonal = math.degrees(2.0 * math.atan(_FILM_35MM_DIAGONAL / (2.0 * f)))
    return get("camera.fov_to_x").func(diagonal, "diagonal", width, height)


_EXT = {".exr": "exr", ".png": "png", ".tga": "tga", ".pfm": "pfm", ".jpg": "jpeg", ".jpeg": "jpeg", ".hdr": "hdr"}


@converter("film.filename_to_format", inverse="film.format_to_filename")
def filename_to_format(name: Any) -> str:
    """pbrt picks the image format from the film filename's extension (pbrt-v3 src/core/imageio.cpp WriteImage, pbrt-v4 src/pbrt/util/image.cpp Image::Write).

    Domain: any file name: the extensions .exr .png .tga .pfm .jpg/.jpeg .hdr (any case) name their format; any
    other or no extension is exr."""
    return _EXT.get(PurePosixPath(str(name)).suffix.lower(), "exr")


@converter("film.format_to_filename", inverse="film.filename_to_format")
def format_to_filename(fmt: Any) -> str:
    """An output file name with the canonical format's extension.

    Domain: the formats exr, png, tga, pfm, jpeg, hdr: render.<ext>; any other name writes render.exr."""
    ext = {v: k for k, v in _EXT.items() if k != ".jpeg"}.get(str(fmt), ".exr")
    return "render" + ext


_MTS_FMT = {"openexr": "exr", "exr": "exr", "rgbe": "hdr", "hdr": "hdr", "pfm": "pfm", "png": "png", "jpeg": "jpeg",
            "jpg": "jpeg"}


@converter("film.mitsuba_format", inverse="film.format_to_mitsuba")
def mitsuba_format(v: Any) -> str:
    """Mitsuba fileFormat names to canonical file formats.

    Domain: Mitsuba fileFormat names openexr/exr, rgbe/hdr, pfm, png, jpeg/jpg (any case) to the canonical format;
    another name passes lower-cased."""
    return _MTS_FMT.get(str(v).lower(), str(v).lower())


@converter("film.format_to_mitsuba", inverse="film.mitsuba_format")
def format_to_mitsuba(v: Any) -> Any:
    """Canonical file format as Mitsuba's fileFormat.

    Domain: canonical formats: exr -> openexr, hdr -> rgbe; any other name passes unchanged."""
    return {"exr": "openexr", "hdr": "rgbe"}.get(str(v), str(v))


_STOPS_MAX = 1000.0


@converter("film.stops_to_scale", inverse="film.scale_to_stops")
def stops_to_scale(e: Any) -> float:
    """Mitsuba ldrfilm `exposure` in stops -> a linear multiplier 2^e (Mitsuba 0.6 src/films/ldrfilm.cpp).

    Domain: |e| <= 1000 stops, exact (round trip with film.scale_to_stops 1e-12 absolute); beyond (+-inf included;
    2^1024 overflows a double), clamped to +-1000 and reported; NaN or a non-number raises ValueError."""
    x = float(e)
    if math.isnan(x):
        raise ValueError(f"exposure must be a number, got {e!r}")
    if abs(x) > _STOPS_MAX:
        return Approx(float(2.0 ** math.copysign(_STOPS_MAX, x)), f"exposure beyond +-{_STOPS_MAX:g} stops clamped")
    return float(2.0 ** x)


@converter("film.scale_to_stops", inverse="film.stops_to_scale")
def scale_to_stops(s: Any) -> Any:
    """A linear multiplier as stops, log2(s).

    Domain: s > 0, log2(s) (round trip 1e-12 relative); s <= 0 has no stops: 0, reported; s = inf is +1000 stops,
    reported; NaN raises ValueError."""
    s = float(s)
    if math.isnan(s):
        raise ValueError(f"a film scale must be a number, got {s!r}")
    if s <= 0:
        return Approx(0.0, "a film scale <= 0 has no exposure in stops")
    if math.isinf(s):
        return Approx(_STOPS_MAX, f"an infinite film scale clamped to +{_STOPS_MAX:g} stops")
    return math.log2(s)


def _full(width: int, height: int, off_x, off_y, cw, ch):
    w, h = max(int(width), 1), max(int(height), 1)
    ox = 0 if off_x is None else int(off_x)
    oy = 0 if off_y is None else int(off_y)
    cw = w if cw is None else int(cw)
    ch = h if ch is None else int(ch)
    return [ox / w, (ox + cw) / w, oy / h, (oy + ch) / h]


@converter("film.mitsuba_crop_window", inverse="film.crop_offset_x")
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


@converter("film.crop_offset_x", inverse="film.mitsuba_crop_window")
def crop_offset_x(window: Any, *_offsets_then_size: Any) -> int:
    """Crop window -> Mitsuba cropOffsetX (pixels).

    Of its arguments it reads only the last two, the film size; the Mitsuba offsets and crop size before them are
    the import's (the leading underscore tells `transpiler lint` that their order on export does not matter).

    Domain: a crop window [x0, x1, y0, y1] (fractions) and the film width, height (last two arguments): ceil(width x
    x0) as pbrt's pixel bounds (1e-6 pixel slack), exact; round trip with film.mitsuba_crop_window exact up to
    1:1000."""
    width, height = _wh(_offsets_then_size)
    return _px(window, 0, width)


@converter("film.crop_offset_y", inverse="film.crop_offset_y")
def crop_offset_y(window: Any, *args: Any) -> int:
    """Crop window -> Mitsuba cropOffsetY (pixels).

    Domain: as film.crop_offset_x: ceil(height x y0), exact."""
    width, height = _wh(args)
    return _px(window, 2, height)


@converter("film.crop_width", inverse="film.crop_width")
def crop_width(window: Any, *args: Any) -> int:
    """Crop window -> Mitsuba cropWidth (pixels).

    Domain: as film.crop_offset_x: ceil(width x x1) - ceil(width x x0), exact."""
    width, height = _wh(args)
    return _px(window, 1, width) - _px(window, 0, width)


@converter("film.crop_height", inverse="film.crop_height")
def crop_height(window: Any, *args: Any) -> int:
    """Crop window -> Mitsuba cropHeight (pixels).

    Domain: as film.crop_offset_x: ceil(height x y1) - ceil(height x y0), exact."""
    width, height = _wh(args)
    return _px(window, 3, height) - _px(window, 2, height)


@converter("sampler.stratified_count", inverse="sampler.count_to_xsamples")
def stratified_count(xs: Any, ys: Any = 4) -> int:
    """pbrt stratified xsamples x ysamples -> samples per pixel (pbrt-v3 src/samplers/stratified.cpp CreateStratifiedSampler).

    Domain: xsamples, ysamples (None: 4) truncated to integers >= 1: their product, exact; a count below 1 is
    clamped to 1, reported (pbrt would allocate a negative sample array); text that is not a number raises
    ValueError."""
    x, y = int(xs), int(ys if ys is not None else 4)
    if x < 1 or y < 1:
        return Approx(max(x, 1) * max(y, 1), f"stratified xsamples {x} x ysamples {y}: counts below 1 clamped to 1")
    return x * y


@converter("sampler.count_to_xsamples", inverse="sampler.stratified_count")
def count_to_xsamples(n: Any, *_: Any) -> Any:
    """Samples per pixel -> the side of the square stratified grid (rounded up).

    Domain: samples per pixel (truncated to an integer): a square n gives sqrt(n), exact; any other the side
    ceil(sqrt(n)) of the next square, and n <= 0 the side 1, both reported; text that is not a number raises
    ValueError."""
    side = max(1, math.isqrt(max(int(n) - 1, 0)) + 1) if int(n) > 1 else 1
    if side * side != int(n):
        return Approx(side, f"{n} samples is not a square; the grid holds {side * side}")
    return side


@converter("sampler.count_to_ysamples")
def count_to_ysamples(n: Any) -> int:
    """Samples per pixel -> ysamples of the square grid.

    Domain: integer samples per pixel: the same side as sampler.count_to_xsamples (ceil(sqrt(n)), at least 1), which
    reports the rounding; exact."""
    return max(1, math.isqrt(max(int(n) - 1, 0)) + 1) if int(n) > 1 else 1


# -- shapes ---------------------------------------------------------------------


def _mat(m: Any) -> np.ndarray:
    return np.eye(4) if m is None else np.asarray(m, dtype=np.float64).reshape(4, 4)


@converter("shape.mitsuba_sphere_to_world", inverse="shape.world_to_mitsuba_sphere")
def mitsuba_sphere_to_world(to_world: Any, center: Any = None) -> np.ndarray:
    """Mitsuba sphere `center` folded into the transform: to_world . Translate(center) (Mitsuba src/shapes/sphere.cpp).

    Domain: a 4x4 toWorld (None is the identity) and a centre 3-vector (None is the origin): exact composition
    to_world . T(centre) (1e-13 of the magnitudes); a wrong count raises ValueError."""
    c = np.zeros(3) if center is None else np.asarray(center, dtype=np.float64).reshape(3)
    return _mat(to_world) @ transforms.translate(*c)


@converter("shape.world_to_mitsuba_sphere", inverse="shape.mitsuba_sphere_to_world")
def world_to_mitsuba_sphere(to_world: Any, *_: Any) -> np.ndarray:
    """Canonical sphere transform written as Mitsuba's toWorld (the centre stays at the origin).

    Domain: a 4x4 to_world (None is the identity), returned unchanged: exact."""
    return _mat(to_world)


@converter("shape.mitsuba_disk", inverse="shape.disk_to_mitsuba")
def mitsuba_disk(to_world: Any) -> tuple:
    """Mitsuba's unit disk at z = 0: canonical (to_world, radius 1, height 0) (Mitsuba src/shapes/disk.cpp).

    Domain: a 4x4 toWorld (None is the identity): (to_world, 1, 0), exact; round trip exact."""
    return (_mat(to_world), 1.0, 0.0)


@converter("shape.disk_to_mitsuba", inverse="shape.mitsuba_disk")
def disk_to_mitsuba(to_world: Any, radius: Any = 1.0, height: Any = 0.0) -> np.ndarray:
    """A disk of radius r at height h as Mitsuba's unit disk: to_world . T(0,0,h) . S(r,r,1).

    Domain: a 4x4 to_world (None: identity), radius (None: 1) and height (None: 0): to_world . T(0, 0, h) . S(r, r,
    1), exact to rounding; radius 0 gives a disk of no area (a singular toWorld), passed as it is."""
    r = 1.0 if radius is None else float(radius)
    h = 0.0 if height is None else float(height)
    return _mat(to_world) @ transforms.translate(0, 0, h) @ transforms.scale(r, r, 1.0)


@converter("shape.mitsuba_cylinder", inverse="shape.cylinder_p0")
def mitsuba_cylinder(p0: Any, p1: Any, to_world: Any) -> tuple:
    """Mitsuba cylinder p0 -> p1 as canonical (to_world, z_min 0, z_max |p1 - p0|) along local +z.

    Domain: p0, p1 (None: origin, +z) distinct finite points and toWorld (None: identity): a frame along p1 - p0 and
    z range [0, |p1 - p0|], exact to rounding (the frame maps (0, 0, z_max) to p1 within 1e-9 of the magnitudes); p0
    = p1 (a NaN frame in Mitsuba) puts p1 1e-12 x max(1, |p0|) above p0 along +z, reported."""
    a = np.zeros(3) if p0 is None else np.asarray(p0, dtype=np.float64).reshape(3)
    b = np.array([0.0, 0.0, 1.0]) if p1 is None else np.asarray(p1, dtype=np.float64).reshape(3)
    d = b - a
    length = float(np.linalg.norm(d))
    if length == 0.0:
        # Mitsuba divides p1 - p0 by its length (src/shapes/cylinder.cpp, 0.6 and 3): a NaN frame.
        length = _min_height(a)
        b = a + np.array([0.0, 0.0, length])
        frame = transforms.look_at_to_world(a, b, _perp(np.array([0.0, 0.0, 1.0])))
        return Approx((_mat(to_world) @ frame, 0.0, length),
                      f"cylinder p0 and p1 coincide (Mitsuba's frame (p1 - p0)/|p1 - p0| is NaN); p1 set "
                      f"{length:.3g} above p0 along +z, Mitsuba's default axis")
    frame = transforms.look_at_to_world(a, b, _perp(d / length))
    return (_mat(to_world) @ frame, 0.0, length)


def _min_height(p: Any) -> float:
    """The height a degenerate cylinder is given: 1e-12 of its position's magnitude (at least 1e-12), so that
    the two end points still differ after rounding."""
    return 1e-12 * max(1.0, float(np.max(np.abs(np.asarray(p, dtype=np.float64)))))


def _perp(d: np.ndarray) -> np.ndarray:
    a = np.array([1.0, 0.0, 0.0]) if abs(d[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    return np.cross(d, a)


@converter("shape.cylinder_p0", inverse="shape.mitsuba_cylinder")
def cylinder_p0(to_world: Any, z_min: Any, z_max: Any, *_: Any) -> list:
    """Canonical cylinder z range -> Mitsuba p0 = (0, 0, z_min) in the written toWorld frame.

    Domain: finite z_min != z_max: (0, 0, z_min), exact (round trip with shape.mitsuba_cylinder: the frame maps (0,
    0, z_max) to p1 within 1e-9 of the magnitudes); z_min = z_max (zero height) moves p0 1e-12 x max(1, |z|) below,
    reported, since Mitsuba's cylinder frame (p1 - p0)/|p1 - p0| would be NaN."""
    lo, hi = float(z_min), float(z_max if z_max is not None else 1.0)
    if lo == hi:
        h = _min_height(lo)
        return Approx([0.0, 0.0, lo - h], f"a cylinder of zero height (z_min = z_max = {lo:g}) is written with "
                                          f"p0 {h:.3g} below p1: Mitsuba's cylinder frame (p1 - p0)/|p1 - p0| "
                                          "would be NaN")
    return [0.0, 0.0, lo]


@converter("shape.cylinder_p1", inverse="shape.cylinder_p1")
def cylinder_p1(z_max: Any, *_: Any) -> list:
    """Canonical cylinder z_max -> Mitsuba p1 = (0, 0, z_max).

    Domain: a finite z_max: (0, 0, z_max), exact."""
    return [0.0, 0.0, float(z_max)]


@converter("shape.mitsuba_point_position", inverse="shape.position_to_mitsuba")
def mitsuba_point_position(position: Any, to_world: Any = None) -> list:
    """Mitsuba point light: `position`, or toWorld applied to the origin (Mitsuba src/emitters/point.cpp).

    Domain: a position 3-vector (None: origin) and toWorld (None: identity): the transformed point, exact to
    rounding; a projective toWorld sending it to infinity (w = 0) uses its affine part, reported."""
    p = np.zeros(3) if position is None else np.asarray(position, dtype=np.float64).reshape(3)
    h = _mat(to_world) @ np.append(p, 1.0)
    if h[3] == 0 or not np.all(np.isfinite(h)):
        return Approx((_mat(to_world)[:3, :3] @ p + _mat(to_world)[:3, 3]).tolist(),
                      "a projective toWorld sends the point light to infinity; its affine part was used")
    return (h[:3] / h[3]).tolist()


@converter("shape.position_to_mitsuba", inverse="shape.mitsuba_point_position")
def position_to_mitsuba(position: Any, *_: Any) -> list:
    """Canonical position written as Mitsuba's `position`.

    Domain: a 3-vector, exact (round trip exact); a wrong count raises ValueError."""
    return [float(x) for x in np.asarray(position, dtype=np.float64).reshape(3)]


@converter("shape.mitsuba_direction", inverse="shape.direction_to_mitsuba")
def mitsuba_direction(direction: Any, to_world: Any = None) -> list:
    """Mitsuba directional `direction`, or toWorld's +z (Mitsuba src/emitters/directional.cpp): the direction light travels.

    Domain: a direction 3-vector (None: toWorld's +z) through toWorld's 3x3, normalised to 1e-15; a zero result
    (which Mitsuba normalises to NaN) becomes the default +z, reported; a wrong count raises ValueError."""
    if direction is None:
        d = _mat(to_world)[:3, 2]
    else:
        d = _mat(to_world)[:3, :3] @ np.asarray(direction, dtype=np.float64).reshape(3)
    big = float(np.max(np.abs(d)))
    if big == 0 or not math.isfinite(big):
        return Approx([0.0, 0.0, 1.0], "directional light direction has zero length (Mitsuba normalises it to "
                                       "NaN, src/emitters/directional.cpp); the default +z used")
    d = d / big  # a direction of 1e-300 would underflow in the norm
    return (d / np.linalg.norm(d)).tolist()


@converter("shape.direction_to_mitsuba", inverse="shape.mitsuba_direction")
def direction_to_mitsuba(direction: Any, *_: Any) -> list:
    """Canonical direction written as Mitsuba's `direction`.

    Domain: a nonzero 3-vector, exact (round trip with shape.mitsuba_direction: the unit vector to rounding); the
    zero vector, which Mitsuba normalises to NaN (src/emitters/directional.cpp), becomes +z, reported; a wrong count
    of values raises ValueError."""
    d = [float(x) for x in np.asarray(direction, dtype=np.float64).reshape(3)]
    if not any(d):
        return Approx([0.0, 0.0, 1.0], "directional light direction has zero length (Mitsuba normalises it to "
                                       "NaN, src/emitters/directional.cpp); the default +z written")
    return d


@converter("spot.mitsuba_beam", inverse="value.identity")
def mitsuba_beam(beam: Any, cutoff: Any) -> float:
    """Mitsuba spot beamWidth; absent, it is 3/4 of cutoffAngle (Mitsuba src/emitters/spot.cpp).

    Domain: beamWidth and cutoffAngle in degrees (None: 3/4 of the cutoff, default cutoff 20): exact, passed
    unchecked (the spot converters clamp the cone)."""
    c = 20.0 if cutoff is None else float(cutoff)
    return 0.75 * c if beam is None else float(beam)


# -- textures ----------------------------------------------------------------------


_SRGB_EXT = {".png", ".tga", ".jpg", ".jpeg", ".bmp"}


@converter("texture.pbrt3_gamma", inverse="texture.gamma_to_pbrt3")
def pbrt3_gamma(flag: Any, filename: Any = None) -> Any:
    """pbrt-v3 imagemap `gamma` bool (default true for .png/.tga): canonical gamma "srgb" or 1.0 (pbrt-v3 src/textures/imagemap.cpp CreateImageTexture).

    Domain: pbrt-v3's gamma bool (None: true for .png/.tga file names): "srgb" or 1.0; exact."""
    if flag is None:
        ext = PurePosixPath(str((filename or {}).get("file", "") if isinstance(filename, dict) else filename or "")).suffix.lower()
        flag = ext in (".png", ".tga")
    return "srgb" if flag else 1.0


@converter("texture.gamma_to_pbrt3", inverse="texture.pbrt3_gamma")
def gamma_to_pbrt3(gamma: Any, *_: Any) -> Any:
    """Canonical gamma as pbrt-v3's bool: sRGB -> true, 1 -> false; other gammas approximated.

    Domain: canonical gamma "srgb" (true) or 1 (false, within 1e-9): exact; any other number is approximated by sRGB
    above 1.5, else linear, reported; a non-number raises ValueError."""
    if gamma == "srgb":
        return True
    g = float(gamma)
    if abs(g - 1.0) < 1e-9:
        return False
    return Approx(g > 1.5, f"pbrt-v3 images are sRGB or linear; gamma {g} approximated by {'sRGB' if g > 1.5 else 'linear'}")


@converter("texture.mitsuba_gamma", inverse="texture.gamma_to_mitsuba")
def mitsuba_gamma(g: Any, filename: Any = None) -> Any:
    """Mitsuba bitmap `gamma`: absent = sRGB for 8-bit formats and linear for EXR/HDR, -1 = sRGB (Mitsuba 0.6 src/textures/bitmap.cpp).

    Domain: Mitsuba bitmap gamma: None follows the file extension (sRGB for 8-bit formats, else 1), -1 is "srgb",
    any other number passes; exact."""
    if g is None:
        ext = PurePosixPath(str(filename.get("file", "") if isinstance(filename, dict) else filename or "")).suffix.lower()
        return "srgb" if ext in _SRGB_EXT else 1.0
    g = float(g)
    return "srgb" if g == -1.0 else g


@converter("texture.gamma_to_mitsuba", inverse="texture.mitsuba_gamma")
def gamma_to_mitsuba(gamma: Any, *_: Any) -> float:
    """Canonical gamma as Mitsuba's: sRGB -> -1.

    Domain: canonical gamma: "srgb" -> -1, a number passes; exact; a non-number raises ValueError."""
    return -1.0 if gamma == "srgb" else float(gamma)


@converter("texture.mitsuba_wrap", inverse="texture.wrap_to_mitsuba")
def mitsuba_wrap(v: Any) -> str:
    """Mitsuba wrapMode (repeat, mirror, clamp, zero, one) in canonical names (zero -> black).

    Domain: Mitsuba wrapMode names repeat, mirror, clamp, zero (-> black), one; other names pass unchanged; exact."""
    return {"zero": "black"}.get(str(v), str(v))


@converter("texture.wrap_to_mitsuba", inverse="texture.mitsuba_wrap")
def wrap_to_mitsuba(v: Any) -> str:
    """Canonical wrap mode as Mitsuba's.

    Domain: canonical wrap names: black -> zero, others pass unchanged; exact."""
    return {"black": "zero"}.get(str(v), str(v))


@converter("texture.pbrt_wrap", inverse="texture.wrap_to_pbrt")
def pbrt_wrap(v: Any) -> str:
    """pbrt wrap (repeat, black, clamp) is already canonical.

    Domain: pbrt wrap names repeat, black, clamp (passed as text; exact)."""
    return str(v)


@converter("texture.wrap_to_pbrt", inverse="texture.pbrt_wrap")
def wrap_to_pbrt(v: Any) -> Any:
    """Canonical wrap as pbrt's: mirror and one have no pbrt counterpart.

    Domain: canonical wraps repeat, black, clamp exact; mirror becomes repeat and any other name (one) clamp,
    reported."""
    v = str(v)
    if v in ("repeat", "black", "clamp"):
        return v
    return Approx("repeat" if v == "mirror" else "clamp", f"pbrt-v3 has no {v!r} wrap mode")


# The 2D texture mappings pbrt reads: pbrt-v3 src/textures/imagemap.cpp (and checkerboard.cpp, dots.cpp, ...)
# TextureMapping2D from "mapping"; pbrt-v4 src/pbrt/textures.cpp TextureMapping2D::Create. Both know these four, and
# both answer any other name with `Error: 2D texture mapping "x" unknown` and a plain uv mapping.
PBRT_MAPPINGS_2D = ("uv", "spherical", "cylindrical", "planar")


@converter("texture.pbrt_mapping2d", inverse="texture.mapping2d_to_pbrt")
def pbrt_mapping2d(v: Any) -> str:
    """A pbrt 2D texture mapping name is canonical as it is.

    Domain: pbrt's mapping names uv, spherical, cylindrical, planar (passed as text; exact)."""
    return str(v)


@converter("texture.mapping2d_to_pbrt", inverse="texture.pbrt_mapping2d")
def mapping2d_to_pbrt(v: Any) -> Any:
    """A canonical 2D mapping as pbrt's: one pbrt lacks (LuxCore's uvrandommapping2d) becomes plain uv.

    Domain: uv, spherical, cylindrical, planar exact; any other name uv, reported (its random offsets, rotations and
    scales are not converted; uscale, vscale, udelta, vdelta are written as uv's)."""
    v = str(v)
    if v in PBRT_MAPPINGS_2D:
        return v
    return Approx("uv", f"pbrt has no {v!r} 2D texture mapping (pbrt-v4 textures.cpp TextureMapping2D::Create, pbrt-v3 "
                        "src/textures: \"2D texture mapping unknown\"); a plain uv mapping")


@converter("texture.pbrt3_filter", inverse="texture.filter_to_pbrt3")
def pbrt3_filter(trilinear: Any) -> str:
    """pbrt-v3 imagemap `trilinear` (false = EWA) as a canonical filter name.

    Domain: pbrt-v3's trilinear bool: true -> trilinear, false -> ewa; exact."""
    return "trilinear" if trilinear else "ewa"


@converter("texture.filter_to_pbrt3", inverse="texture.pbrt3_filter")
def filter_to_pbrt3(name: Any) -> Any:
    """Canonical filter as pbrt-v3's trilinear flag (bilinear and nearest become trilinear).

    Domain: canonical filters ewa (false) and trilinear (true): exact; any other (bilinear, nearest) becomes
    trilinear, reported."""
    if name == "ewa":
        return False
    if name == "trilinear":
        return True
    return Approx(True, f"pbrt-v3 filters images with EWA or trilinear MIP-mapping, not {name}")


# -- media -------------------------------------------------------------------------


@converter("phase.g_of", inverse="phase.node_of_g")
def g_of(node: Any) -> Any:
    """A Mitsuba phase function node as Henyey-Greenstein g: isotropic 0, hg its g (default 0.8).

    Domain: a Mitsuba phase node (isotropic: 0; hg: its g, default 0.8; another type: isotropic, reported) or a
    number (passed): exact; round trip with phase.node_of_g exact for g in [-1, 1]."""
    if isinstance(node, Node):
        if node.type == "isotropic":
            return 0.0
        if node.type == "hg":
            p = node.params.get("g")
            return float(p.value) if p is not None else 0.8
        return Approx(0.0, f"phase function {node.type!r} became isotropic")
    return float(node)


@converter("phase.node_of_g", inverse="phase.g_of")
def node_of_g(g: Any) -> Node:
    """Henyey-Greenstein g as a Mitsuba phase node (isotropic when g = 0).

    Domain: a number g: 0 gives an isotropic node, any other an hg node with g, exact (Mitsuba itself refuses |g| >=
    1); a non-number raises."""
    if float(g) == 0.0:
        return Node(kind="phase", type="isotropic")
    return Node(kind="phase", type="hg", params={"g": Param("float", float(g))})


@converter("medium.sigma_t_albedo", inverse="medium.sigma_s_of")
def sigma_t_albedo(sigma_t: Any, albedo: Any) -> Any:
    """Mitsuba sigmaT + albedo -> sigma_s = albedo * sigma_t (sigma_a is the rest).

    Domain: sigma_t and albedo (numbers or {rgb}; albedo None is 1): sigma_s = albedo x sigma_t, exact to rounding
    (round trip 1e-9 relative of the largest coefficient); a texture is passed, reported."""
    return _times(albedo if albedo is not None else 1.0, sigma_t)


@converter("medium.sigma_s_of", inverse="medium.sigma_t_albedo")
def sigma_s_of(sigma_s: Any, *_: Any) -> Any:
    """Canonical sigma_s unchanged.

    Domain: canonical sigma_s, returned unchanged (exact)."""
    return sigma_s


@converter("roughness.pbrt3_dielectric_to_alpha", inverse="roughness.alpha_to_pbrt3_dielectric")
def pbrt3_dielectric_to_alpha(r: Any, remap: Any = True) -> Any:
    """pbrt-v3 glass roughness: exactly 0 is perfectly specular before any remapping (src/materials/glass.cpp), else the v3 polynomial.

    Domain: as roughness.pbrt3_to_alpha, except that exactly 0 stays 0 (perfectly specular, pbrt-v3 glass.cpp): any
    finite r, below 1e-3 rendered as 1e-3 when remapping; round trip 1e-9."""
    if isinstance(r, (int, float)) and float(r) == 0.0:
        return 0.0
    return get("roughness.pbrt3_to_alpha").func(r, remap)


@converter("roughness.alpha_to_pbrt3_dielectric", inverse="roughness.pbrt3_dielectric_to_alpha")
def alpha_to_pbrt3_dielectric(alpha: Any, remap: Any = True, *rest: Any) -> Any:
    """Canonical alpha as pbrt-v3 glass roughness: 0 stays 0 (specular).

    Domain: as roughness.alpha_to_pbrt3, except that alpha exactly 0 stays 0 (specular): remapping, alpha in
    [~0.0471, ~1.6e8], clamped into it and reported outside."""
    if isinstance(alpha, (int, float)) and float(alpha) == 0.0:
        return 0.0
    return get("roughness.alpha_to_pbrt3").func(alpha, remap, *rest)


@converter("array.rows3", inverse="array.flat")
def rows3(v: Any) -> np.ndarray:
    """A flat list of 3-vectors (pbrt P, N, S, indices) as an N x 3 array, the canonical mesh layout.

    Domain: a flat list of numbers whose count is a multiple of 3: an N x 3 array, exact; another count raises
    ValueError."""
    a = np.asarray(v)
    if a.size % 3:
        raise ValueError(f"{a.size} values are not a whole number of 3-vectors")
    return a.reshape(-1, 3)


@converter("array.rows2", inverse="array.flat")
def rows2(v: Any) -> np.ndarray:
    """A flat list of 2-vectors (pbrt uv) as an N x 2 array.

    Domain: a flat list of numbers whose count is a multiple of 2: an N x 2 array, exact; another count raises
    ValueError."""
    a = np.asarray(v)
    if a.size % 2:
        raise ValueError(f"{a.size} values are not a whole number of 2-vectors")
    return a.reshape(-1, 2)


@converter("array.flat", inverse="array.rows3")
def flat(v: Any, *_: Any) -> np.ndarray:
    """Canonical N x k mesh arrays flattened the way pbrt lists them.

    Domain: any array, flattened in row order: exact."""
    return np.asarray(v).reshape(-1)


@converter("medium.sigma_a_of", inverse="value.identity")
def sigma_a_of(sigma_t: Any, albedo: Any = None) -> Any:
    """Mitsuba sigmaT + albedo -> sigma_a = (1 - albedo) * sigma_t.

    Domain: sigma_t and albedo (numbers, {rgb} or lists; None: sigma_a = sigma_t): sigma_a = (1 - albedo) x sigma_t,
    exact to rounding (round trip 1e-9 relative of the largest coefficient); an albedo above 1 is clamped to 1
    (sigma_a 0, not negative), reported."""
    if albedo is None:
        return sigma_t
    if isinstance(albedo, dict) and "rgb" in albedo:
        comps = [float(c) for c in albedo["rgb"]]
    elif isinstance(albedo, (list, tuple, np.ndarray)):
        comps = [float(c) for c in np.resize(np.asarray(albedo, dtype=float), 3)]
    else:
        comps = None
    if comps is None:
        a = float(albedo)
        one_minus, over = max(1.0 - a, 0.0), a > 1
    else:
        one_minus, over = {"rgb": [max(1.0 - c, 0.0) for c in comps]}, max(comps) > 1
    res = _times(one_minus, sigma_t)
    if over:
        why = "an albedo above 1 (more scattering than extinction) clamped to 1: sigma_a 0, not negative"
        if isinstance(res, Approx):
            return Approx(res.value, f"{res.reason}; {why}")
        return Approx(res, why)
    return res


# XYZ to linear sRGB (Rec. 709 primaries, D65), the matrix pbrt-v3 uses (src/core/spectrum.h XYZToRGB).
_XYZ_TO_RGB = np.array([[3.240479, -1.537150, -0.498535],
                        [-0.969256, 1.875991, 0.041556],
                        [0.055648, -0.204043, 1.057311]])


@converter("value.xyz_to_rgb")
def xyz_to_rgb(v: Any) -> Any:
    """pbrt-v3 `xyz` values as linear sRGB (src/core/spectrum.h XYZToRGB).

    Domain: an XYZ 3-vector: linear sRGB by pbrt-v3's XYZToRGB matrix, exact to rounding; a colour outside the sRGB
    gamut has its negative components clipped to 0, reported; a wrong count raises ValueError."""
    rgb = _XYZ_TO_RGB @ np.asarray(v, dtype=np.float64).reshape(3)
    if (rgb < 0).any():
        return Approx(np.maximum(rgb, 0.0), "an XYZ colour outside the sRGB gamut was clipped")
    return rgb


@converter("value.raw_rgb")
def raw_rgb(v: Any) -> Any:
    """Mitsuba 0.6 `<spectrum>` with bare numbers: in RGB builds three numbers are raw RGB (Mitsuba 0.6 src/librender/scenehandler.cpp).

    Domain: 3 numbers: raw RGB, exact; any other count of spectral bins is averaged to a gray, reported; no values
    raises ValueError."""
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.size == 3:
        return a
    if a.size == 0:
        raise ValueError("a Mitsuba <spectrum> without values")
    return Approx(np.full(3, float(a.mean())), f"{a.size} raw spectral bins averaged to a gray value")


@converter("shape.pbrt_mesh_orientation", inverse="shape.pbrt_mesh_orientation")
def pbrt_mesh_orientation(reverse: Any, ctm: Any = None, normals: Any = None) -> bool:
    """pbrt-v3 flips a triangle's winding normal when ReverseOrientation XOR the transform mirrors,
    unless the mesh has N (then N decides); Mitsuba and the canonical tree use the world winding
    (pbrt-v3 src/shapes/triangle.cpp Triangle::Intersect). Its own inverse.

    Domain: ReverseOrientation (bool), the CTM (4x4 or None) and the mesh's N (array or None): a bool, exact; its
    own inverse."""
    mirrored = ctm is not None and transforms.det(np.asarray(ctm, dtype=np.float64)[:3, :3]) < 0
    has_n = normals is not None and np.size(normals) > 0
    return bool(reverse) ^ (mirrored and not has_n)


def ply_has_normals(path: Any) -> bool:
    """Whether a PLY file declares vertex normals (nx), read from its header only."""
    try:
        with open(str(path.get("file") if isinstance(path, dict) else path), "rb") as f:
            head = f.read(8192)
    except (OSError, TypeError):
        return False
    header = head.split(b"end_header", 1)[0]
    return any(line.split()[-1:] == [b"nx"] for line in header.splitlines() if line.startswith(b"property"))


@converter("shape.pbrt_ply_orientation", inverse="shape.pbrt_ply_orientation")
def pbrt_ply_orientation(reverse: Any, ctm: Any = None, filename: Any = None) -> bool:
    """The pbrt-v3 mirrored-winding rule of shape.pbrt_mesh_orientation for a PLY file: its header tells
    whether it has normals. Its own inverse.

    Domain: as shape.pbrt_mesh_orientation with the normals read from the PLY header of `filename` (an unreadable
    file counts as having none); exact; its own inverse."""
    return pbrt_mesh_orientation(reverse, ctm, [1.0] if ply_has_normals(filename) else None)


@converter("mesh.flip_to_uv_origin", inverse="mesh.uv_origin_to_flip")
def flip_to_uv_origin(flip: Any) -> str:
    """Mitsuba obj `flipTexCoords` (default true: v -> 1 - v, Mitsuba src/shapes/obj.cpp) as the image origin the file's
    v refers to: flipping means the file's v = 0 is the image bottom (OBJ's convention).

    Domain: a bool (flipTexCoords): true -> "bottom", false -> "top"; exact."""
    return "bottom" if flip else "top"


@converter("mesh.uv_origin_to_flip", inverse="mesh.flip_to_uv_origin")
def uv_origin_to_flip(origin: Any) -> bool:
    """A mesh file's uv origin as Mitsuba's flipTexCoords.

    Domain: the uv origins "top" (false) and "bottom" or anything else (true); exact."""
    return str(origin) != "top"


@converter("texture.mitsuba3_raw_to_gamma", inverse="texture.gamma_to_mitsuba3_raw")
def mitsuba3_raw_to_gamma(raw: Any, filename: Any = None) -> Any:
    """Mitsuba 3 bitmap `raw`: true reads values as stored (linear); false decodes sRGB for 8-bit formats
    and reads EXR/HDR as linear (Mitsuba 3 src/textures/bitmap.cpp).

    Domain: Mitsuba 3's raw bool: true is 1.0, false the file's default decoding ("srgb" for 8-bit formats, else
    1.0); exact."""
    if raw:
        return 1.0
    return texture_gamma_default(filename)


def texture_gamma_default(filename: Any) -> Any:
    ext = PurePosixPath(str(filename.get("file", "") if isinstance(filename, dict) else filename or "")).suffix.lower()
    return "srgb" if ext in _SRGB_EXT else 1.0


@converter("texture.gamma_to_mitsuba3_raw", inverse="texture.mitsuba3_raw_to_gamma")
def gamma_to_mitsuba3_raw(gamma: Any, filename: Any = None) -> Any:
    """Canonical gamma as Mitsuba 3's raw flag: raw when the file's default decoding is not what is wanted.

    Domain: canonical gamma: the file's default decoding gives raw false, 1 or "linear" raw true, exact; any other
    gamma is approximated by sRGB (raw false), reported."""
    if gamma == texture_gamma_default(filename):
        return False
    if gamma == 1.0 or gamma == "linear":
        return True
    return Approx(False, f"Mitsuba 3 bitmaps decode sRGB or nothing; gamma {gamma} approximated by sRGB")


@converter("texture.to_uv_params", inverse="texture.params_to_uv")
def to_uv_params(m: Any) -> tuple:
    """Mitsuba 3 `to_uv` (uv' = M (u, v, 1)) as (uscale, vscale, uoffset, voffset) when it has no rotation.

    Domain: a 4x4 to_uv (16 values): (uscale, vscale, uoffset, voffset), exact (round trip with texture.params_to_uv
    exact); a rotation or shear (off-diagonal above 1e-12) is dropped, reported; a wrong count raises ValueError."""
    a = np.asarray(m, dtype=np.float64).reshape(4, 4)
    # A 3x3 to_uv read into a 4x4 keeps its translation in column 2, a translate element in column 3.
    out = (float(a[0, 0]), float(a[1, 1]), float(a[0, 2] + a[0, 3]), float(a[1, 2] + a[1, 3]))
    if abs(a[0, 1]) > 1e-12 or abs(a[1, 0]) > 1e-12:
        return Approx(out, "a rotated or sheared uv transform became its scale and offset")
    return out


@converter("texture.params_to_uv", inverse="texture.to_uv_params")
def params_to_uv(us: Any, vs: Any, uo: Any, vo: Any, *_: Any) -> np.ndarray:
    """(uscale, vscale, uoffset, voffset) as a Mitsuba 3 to_uv matrix: uv * s + o (not Mitsuba's own upgrade,
    which computes (uv + o) * s: src/core/parser.cpp upgrade_from_v1).

    Domain: finite uscale, vscale (None: 1), uoffset, voffset (None: 0): a to_uv matrix, exact; round trip exact."""
    m = np.eye(4)
    m[0, 0], m[1, 1] = float(us if us is not None else 1), float(vs if vs is not None else 1)
    m[0, 3], m[1, 3] = float(uo or 0.0), float(vo or 0.0)
    return m
