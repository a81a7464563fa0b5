"""pbrt-v4 value conventions of the core tables (rules/pbrt-v4.yaml, pbrt-v4.lights.yaml,
pbrt-v4.shapes.yaml): luminance-normalised light spectra, one-value blackbody, named
spectra, the film's exposure (iso x shutter interval), point-light placement, the
light sampler and bilinear patches.

Light normalisation (pbrt-v4 src/pbrt/lights.cpp, each `::Create`:
`scale /= SpectrumToPhotometric(L)`; src/pbrt/util/spectrum.cpp
SpectrumToPhotometric = InnerProduct(Y, s), the 1 nm sum over 360..830 nm, using
only the illuminant of an RGB value). The film (src/pbrt/film.cpp, PixelSensor
with the cie1931 sensor) integrates x-bar, y-bar, z-bar against the radiance with
no division by CIE_Y_integral, so:
- `rgb L [r g b]` with `scale` s renders as rgb (r, g, b) * s, the same as pbrt-v3;
  canonical radiance = rgb * s.
- `blackbody T` or a sampled `spectrum` S renders with luminance Y = s: its shape is
  kept, its level discarded. Canonical values render with Y = sum(ybar L) / sum(ybar)
  (pbrt-v3 and Mitsuba: a flat spectrum of 1 has Y 1), so
  canonical L = S * s * sum(ybar) / sum(ybar S), i.e. for a blackbody
  {"blackbody": T, "scale": s * sum(ybar) / sum(ybar B_abs(T))} (pbrt-v4 src/pbrt/lights.cpp, util/spectrum.cpp SpectrumToPhotometric).
Both sums use the CIE 1931 fit of converters/common/color.py on its 1 nm grid 360..830 nm,
so the ratio does not depend on the fit's absolute level.

Film exposure (src/pbrt/film.cpp PixelSensor::Create: imagingRatio =
exposureTime * iso / 100; src/pbrt/scene.cpp: exposureTime = shutterclose -
shutteropen of the camera): canonical exposure_scale = iso / 100 * (close - open)."""
from __future__ import annotations

from typing import Any

import numpy as np

from ...meshio.bilinear import bilinear_to_triangles
from .. import Approx, Note, converter
from ..common.color import CMF, LAMBDAS
from ..common.depth import UNLIMITED
from ..common.film import filename_to_format
from ..common.numbers import as_array, as_int, as_matrix4, as_vec3, invert4_clamped
from ..common.spectrum import T_MIN, clamp_finite, clamp_temperature, join_reasons, peak_radiance, planck


def _shutter_times(shutter_open: Any, shutter_close: Any) -> tuple[float, float]:
    """The canonical shutter times as floats, pbrt-v4's defaults (0, 1) for absent ones; non-finite ones raise."""
    o = 0.0 if shutter_open is None else float(np.asarray(shutter_open, dtype=np.float64).reshape(-1)[0])
    c = 1.0 if shutter_close is None else float(np.asarray(shutter_close, dtype=np.float64).reshape(-1)[0])
    if not (np.isfinite(o) and np.isfinite(c)):
        raise ValueError("shutter times must be finite")
    return o, c


def pbrt4_shutter_interval(shutter_open: Any, shutter_close: Any) -> tuple[float, float] | None:
    """The (open, close) pbrt-v4 is given for canonical shutter times: ordered, or None when they do not open
    (pbrt-v4's default interval 0..1 is then written, by leaving both parameters out)."""
    o, c = _shutter_times(shutter_open, shutter_close)
    if o == c:
        return None
    return (min(o, c), max(o, c))


def _degenerate(o: float) -> Approx | None:
    """What an instant shutter at time `o` becomes in pbrt-v4: no parameter (pbrt-v4's 0..1); reported when o != 0."""
    if o == 0.0:
        return None
    return Approx(None, f"pbrt-v4 refuses a shutter that does not open (src/pbrt/scene.cpp BasicScene::SetOptions: "
                        f"shutterclose - shutteropen <= 0); the instant t = {o:g} is written as pbrt-v4's default "
                        "interval 0..1, the same image for a scene without motion")


@converter(inverse="pbrt_v4.core.shutter_open_to_pbrt4")
def pbrt4_shutter_open(value: Any) -> float:
    """pbrt-v4 `shutteropen` to the canonical shutter_open (the same time).

    Domain: a finite number: exact; a non-finite one raises ValueError."""
    return _shutter_times(value, None)[0]


@converter(inverse=pbrt4_shutter_open)
def shutter_open_to_pbrt4(shutter_open: Any, shutter_close: Any = None) -> float | Approx | None:
    """Canonical shutter_open to pbrt-v4 `shutteropen`: the earlier of the two times, or nothing when the shutter
    does not open (src/pbrt/scene.cpp refuses close <= open; pbrt-v4's default 0..1 stands in).

    Domain: finite times (absent: pbrt-v4's 0 and 1): close > open exact; reversed times are written ordered, exact
    (cameras.cpp CameraBaseParameters swaps them, but scene.cpp refuses them first); equal times give None, exact
    at t = 0 (Mitsuba 3's default) and Approx otherwise. A non-finite time raises ValueError."""
    o, c = _shutter_times(shutter_open, shutter_close)
    ordered = pbrt4_shutter_interval(o, c)
    return _degenerate(o) if ordered is None else ordered[0]


@converter(inverse="pbrt_v4.core.shutter_close_to_pbrt4")
def pbrt4_shutter_close(value: Any) -> float:
    """pbrt-v4 `shutterclose` to the canonical shutter_close (the same time).

    Domain: a finite number: exact; a non-finite one raises ValueError."""
    return _shutter_times(None, value)[1]


@converter(inverse=pbrt4_shutter_close)
def shutter_close_to_pbrt4(shutter_close: Any, shutter_open: Any = None) -> float | Approx | None:
    """Canonical shutter_close to pbrt-v4 `shutterclose`: the later of the two times, or nothing when the shutter
    does not open (as shutter_open_to_pbrt4).

    Domain: as shutter_open_to_pbrt4 (equal times: None, Approx unless both are 0)."""
    o, c = _shutter_times(shutter_open, shutter_close)
    ordered = pbrt4_shutter_interval(o, c)
    return _degenerate(o) if ordered is None else ordered[1]


@converter(inverse="common.depth.bounces_to_pbrt")
def pbrt4_to_bounces(d: Any) -> int | Note:
    """pbrt-v4 maxdepth to bounces: identity, and a negative maxdepth is unlimited (-1): pbrt-v4's path,
    volpath, simplepath and lightpath integrators end a path at `if (depth++ == maxDepth)`, which a negative
    maxDepth never matches (src/pbrt/cpu/integrators.cpp), where pbrt-v3 breaks at `bounces >= maxDepth`.

    Domain: any integer (exact: a negative one is what pbrt-v4 renders unlimited, noted); round trip with
    bounces_to_pbrt exact for maxdepth >= 0; a non-integer raises ValueError."""
    n = as_int(d, "maxdepth")
    if n < 0:
        return Note(UNLIMITED, f"pbrt-v4 maxdepth {n} never ends a path (depth++ == maxDepth never matches): unlimited")
    return n


_YBAR = CMF[:, 1]


_Y_SUM = float(_YBAR.sum())


def luminance_integral(value: dict) -> float:
    """sum over 1 nm steps of ybar(lambda) S(lambda), 360..830 nm, for a canonical blackbody or sampled spectrum
    (pbrt-v4 SpectrumToPhotometric), divided by the same sum for a flat spectrum of 1 (so flat 1 gives 1)."""
    if "blackbody" in value:
        t, black, _ = clamp_temperature(value["blackbody"])
        if black:
            return 0.0
        with np.errstate(over="ignore"):
            s = float(value.get("scale", 1.0)) * np.asarray(planck(LAMBDAS, float(t)))
    elif "spectrum" in value:
        pairs = np.asarray(value["spectrum"], dtype=np.float64).reshape(-1, 2)
        # pbrt-v4 PiecewiseLinearSpectrum is 0 outside its wavelength range.
        s = np.interp(LAMBDAS, pairs[:, 0], pairs[:, 1], left=0.0, right=0.0)
    else:
        raise ValueError(f"not a blackbody or sampled spectrum: {value!r}")
    with np.errstate(over="ignore", invalid="ignore"):
        y = float((_YBAR * s).sum()) / _Y_SUM
    return float(clamp_finite(y, "the luminance")[0])


def _scale_number(scale: Any) -> float:
    if scale is None:
        return 1.0
    if isinstance(scale, dict) and "rgb" in scale:
        r = scale["rgb"]
        if max(r) - min(r) > 1e-12:
            raise ValueError("a pbrt-v4 light scale is a float, not a colour")
        return float(r[0])
    a, _ = as_array(scale, "light scale")
    return float(a.reshape(-1)[0])


def _clamped_blackbody(v: Any) -> tuple[Any, str | None]:
    """A canonical blackbody with its temperature clamped into [T_MIN, T_MAX] (T <= 0: scale 0, black), and the
    reason; any other value unchanged."""
    if not (isinstance(v, dict) and "blackbody" in v):
        return v, None
    t, black, why = clamp_temperature(v["blackbody"])
    if why is None:
        return v, None
    return {"blackbody": t, "scale": 0.0 if black else float(v.get("scale", 1.0))}, why


def _finite_emission(v: Any) -> tuple[Any, str | None]:
    """An emission whose numbers overflowed (a huge scale x power) clamped to the largest finite float."""
    if isinstance(v, dict):
        if "rgb" in v:
            rgb, why = clamp_finite(np.asarray(v["rgb"], dtype=np.float64), "the light's emission")
            return ({"rgb": [float(x) for x in rgb]}, why) if why else (v, None)
        if "blackbody" in v:
            sc, why = clamp_finite(float(v.get("scale", 1.0)), "the light's blackbody scale")
            return ({"blackbody": v["blackbody"], "scale": float(sc)}, why) if why else (v, None)
        if "spectrum" in v:
            pairs, why = clamp_finite(np.asarray(v["spectrum"], dtype=np.float64), "the light's spectrum")
            return ({"spectrum": np.asarray(pairs).tolist()}, why) if why else (v, None)
        return v, None
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        x, why = clamp_finite(float(v), "the light's emission")
        return float(x), why
    return v, None


def _result(v: Any, *reasons: str | None) -> Any:
    """v with any overflow clamped, as an Approx when there is a reason."""
    v, over = _finite_emission(v)
    reason = join_reasons(*reasons, over)
    return Approx(v, reason) if reason else v


_ZERO_Y = ("the light spectrum has zero luminance over 360-830 nm; pbrt-v4 divides its scale by it "
           "(lights.cpp `scale /= SpectrumToPhotometric`, no guard: an infinite scale, NaN radiance): converted black")


def _times(v: Any, s: float) -> Any:
    if isinstance(v, dict):
        if "rgb" in v:
            return {"rgb": [float(x) * s for x in v["rgb"]]}
        if "blackbody" in v:
            return {"blackbody": v["blackbody"], "scale": float(v.get("scale", 1.0)) * s}
        if "spectrum" in v:
            pairs = np.asarray(v["spectrum"], dtype=np.float64).reshape(-1, 2).copy()
            pairs[:, 1] *= s
            return {"spectrum": pairs.tolist()}
        return v
    return float(v) * s


@converter(inverse="pbrt_v4.core.pbrt4_unnormalized")
def pbrt4_normalized(v: Any, scale: Any = None) -> Any:
    """pbrt-v4 light spectrum and float `scale` to canonical emission: rgb and numbers times scale; a blackbody or
    sampled spectrum rescaled to luminance `scale` (pbrt-v4 lights.cpp `scale /= SpectrumToPhotometric`).

    Domain: rgb, numbers, blackbodies and sampled spectra with any finite float scale: rgb and numbers exactly x
    scale; a blackbody or spectrum keeps its shape exactly and is rescaled to luminance `scale` (round trip with
    pbrt_v4.core.pbrt4_light_scale 1e-12 relative; a negative luminance is divided by, as pbrt-v4 does). A spectrum of
    zero luminance (pbrt-v4 divides by it unguarded) converts black, a blackbody T outside [1, 1e7] K is clamped (T <=
    0: black), an overflow is clamped to the largest finite float, a named or file spectrum keeps its level: each
    Approx. A colour scale raises ValueError (a v4 scale is a float)."""
    s = _scale_number(scale)
    if isinstance(v, dict) and ("blackbody" in v or "spectrum" in v):
        v, why = _clamped_blackbody(v)
        y = luminance_integral(v)
        if y == 0:
            return Approx(_times(v, 0.0), join_reasons(why, _ZERO_Y))
        with np.errstate(over="ignore"):
            return _result(_times(v, s / y), why)
    if isinstance(v, dict) and v.get("named") == "stdillum-D65":
        # D65 at luminance 1 is rgb (1, 1, 1) in linear sRGB, whose white is D65 (colorspace.cpp sRGB);
        # it is also what a v4 light emits when it is given no spectrum at all.
        return {"rgb": [s, s, s]}
    if isinstance(v, dict) and ("named" in v or "spectrum_file" in v or "texture" in v):
        return Approx(v, "pbrt-v4 normalises a named or file spectrum to luminance 1; its level is not converted")
    with np.errstate(over="ignore"):
        return _result(_times(v, s))


def _target(v: Any, scale: Any, target: Any, k_e: float) -> Any:
    """pbrt4_normalized, then x target / k_e when a target (power or illuminance) > 0 is given (lights.cpp)."""
    base = pbrt4_normalized(v, scale)
    if target is None or float(target) <= 0:
        return base
    value, reason = (base.value, base.reason) if isinstance(base, Approx) else (base, None)
    with np.errstate(over="ignore"):
        return _result(_times(value, float(target) / k_e), reason)


@converter(inverse="pbrt_v4.core.pbrt4_unnormalized")
def pbrt4_point_power(v: Any, scale: Any = None, power: Any = None) -> Any:
    """pbrt-v4 point light I, scale and `power` P: the normalised intensity x P / 4pi when P > 0
    (lights.cpp PointLight::Create k_e = 4 Pi; an rgb I keeps its own level, as pbrt-v4 does).

    Domain: as pbrt_v4.core.pbrt4_normalized, with power P: P > 0 multiplies exactly by P / 4pi, P <= 0 or absent is not
    applied (pbrt-v4 `if (phi_v > 0)`); a product that overflows is clamped to the largest finite float, Approx."""
    return _target(v, scale, power, 4.0 * np.pi)


@converter(inverse="pbrt_v4.core.pbrt4_unnormalized")
def pbrt4_spot_power(v: Any, scale: Any = None, power: Any = None, coneangle: Any = 30.0,
                     conedelta: Any = 5.0) -> Any:
    """pbrt-v4 spot light I, scale and `power` P: x P / k_e, k_e = 2 pi ((1 - cosStart) + (cosStart - cosEnd) / 2),
    cosEnd = cos(coneangle), cosStart = cos(coneangle - conedeltaangle) (lights.cpp SpotLight::Create).

    Domain: coneangle and conedeltaangle in [0, 180] degrees. A zero cone (k_e = 0) emits nothing in pbrt-v4
    (its scale would be P / 0): the power is not applied and that is reported."""
    end = np.radians(30.0 if coneangle is None else float(coneangle))
    start = end - np.radians(5.0 if conedelta is None else float(conedelta))
    # 1 - cos s = 2 sin^2(s/2) and cos s - cos e = 2 sin((e+s)/2) sin((e-s)/2): the same k_e without the
    # cancellation that rounds it to 0 for cones below ~1e-6 degrees
    k_e = 2.0 * np.pi * (2.0 * np.sin(start / 2.0) ** 2 + np.sin((end + start) / 2.0) * np.sin((end - start) / 2.0))
    if power is not None and float(power) > 0 and not k_e > 0:
        base = pbrt4_normalized(v, scale)
        value = base.value if isinstance(base, Approx) else base
        return Approx(value, "a spot light of zero cone emits nothing; its power is not applied")
    return _target(v, scale, power, float(k_e))


@converter(inverse="pbrt_v4.core.pbrt4_unnormalized")
def pbrt4_distant_illuminance(v: Any, scale: Any = None, illuminance: Any = None) -> Any:
    """pbrt-v4 distant light L, scale and `illuminance` E: x E when E > 0 (lights.cpp DistantLight::Create).

    Domain: as pbrt_v4.core.pbrt4_normalized, with illuminance E: E > 0 multiplies exactly by E, E <= 0 or absent is not
    applied (as pbrt-v4); an overflowing product is clamped to the largest finite float, Approx."""
    return _target(v, scale, illuminance, 1.0)


@converter(inverse="pbrt_v4.core.pbrt4_unnormalized")
def pbrt4_uniform_illuminance(v: Any, scale: Any = None, illuminance: Any = None) -> Any:
    """pbrt-v4 uniform infinite light L, scale and `illuminance` E: x E / pi when E > 0 (lights.cpp
    Light::Create "infinite", k_e = Pi).

    Domain: as pbrt_v4.core.pbrt4_normalized, with illuminance E: E > 0 multiplies exactly by E / pi, E <= 0 or absent is
    not applied (as pbrt-v4); an overflowing product is clamped to the largest finite float, Approx."""
    return _target(v, scale, illuminance, float(np.pi))


@converter(inverse=pbrt4_normalized)
def pbrt4_unnormalized(v: Any, *_: Any) -> Any:
    """Canonical emission to the pbrt-v4 light spectrum written next to `pbrt_v4.core.pbrt4_light_scale`: rgb and numbers
    as they are, a blackbody as `blackbody [T]`, a sampled spectrum as its samples (pbrt-v4 lights.cpp).

    Domain: any canonical emission: rgb, numbers, sampled spectra and names pass exactly; a blackbody becomes
    `blackbody [T]` (its level is written by pbrt_v4.core.pbrt4_light_scale), T outside [1, 1e7] K clamped, Approx; a
    blackbody or spectrum of zero luminance is written rgb 0 0 0, Approx (pbrt-v4 would divide the scale by 0). Round
    trip with pbrt_v4.core.pbrt4_normalized 1e-12 relative."""
    if _black_spectrum(v):
        return Approx({"rgb": [0.0, 0.0, 0.0]}, _BLACK_OUT)
    if isinstance(v, dict) and "blackbody" in v:
        v, why = _clamped_blackbody(v)
        out = {"native": "blackbody", "value": [float(v["blackbody"])]}
        return Approx(out, why) if why else out
    return v


_BLACK_OUT = ("a blackbody or sampled spectrum of zero luminance is written as rgb 0 0 0: pbrt-v4 would divide the "
              "light's scale by its luminance, 0 (lights.cpp SpectrumToPhotometric)")


def _black_spectrum(v: Any) -> bool:
    """A blackbody or sampled spectrum whose luminance is 0 (scale 0, T <= 0, or nothing inside 360-830 nm)."""
    return isinstance(v, dict) and ("blackbody" in v or "spectrum" in v) and luminance_integral(v) == 0.0


@converter
def pbrt4_light_scale(v: Any) -> float:
    """The pbrt-v4 float light `scale` that reproduces a canonical emission written by `pbrt_v4.core.pbrt4_unnormalized`:
    1 for rgb and numbers, the luminance of a blackbody or sampled spectrum (pbrt-v4 lights.cpp).

    Domain: any canonical emission: 1 for rgb, numbers, named spectra and zero-luminance spectra (which
    pbrt_v4.core.pbrt4_unnormalized writes as rgb 0); for a blackbody or sampled spectrum its luminance sum(ybar S) /
    sum(ybar) over 360-830 nm at 1 nm, exact (blackbody T clamped into [1, 1e7] K as in the spectrum it goes with; an
    overflow clamped to the largest finite float). Undoes pbrt_v4.core.pbrt4_normalized to 1e-12 relative."""
    if isinstance(v, dict) and ("blackbody" in v or "spectrum" in v) and not _black_spectrum(v):
        return luminance_integral(_clamped_blackbody(v)[0])
    return 1.0


@converter(inverse="pbrt_v4.core.blackbody_to_pbrt4")
def pbrt4_blackbody(values: Any) -> dict:
    """pbrt-v4 "blackbody [T]", Planck normalised to 1 at Wien's peak (src/pbrt/util/spectrum.h BlackbodySpectrum),
    to canonical {"blackbody": T, "scale": 1 / B_nm(lambda_max, T)}; lights renormalise it (pbrt_v4.core.pbrt4_normalized).

    Domain: one temperature T in [1, 1e7] K: exact (round trip through pbrt_v4.core.blackbody_to_pbrt4 gives T back
    exactly, 100 K..1e5 K tested). T <= 0 gives black {"blackbody": 1, "scale": 0} (pbrt-v4's own value is 0 x 1/0,
    util/spectrum.h BlackbodySpectrum), other T are clamped into the range: Approx. More than one value or a non-
    number raises ValueError."""
    a, _ = as_array(values, "blackbody")
    a = a.reshape(-1)
    if a.size != 1:
        raise ValueError(f"pbrt-v4 blackbody takes one temperature, got {a.size} values")
    t, black, why = clamp_temperature(a[0])
    res = {"blackbody": float(t), "scale": 0.0 if black else float(1.0 / peak_radiance(np.float64(t)))}
    return Approx(res, why) if why else res


@converter(inverse=pbrt4_blackbody)
def blackbody_to_pbrt4(value: Any) -> list[float] | Approx:
    """Canonical blackbody to pbrt-v4 "blackbody [T]" (peak-normalised); another level cannot be written in the
    value itself (lights write it as their `scale`, pbrt_v4.core.pbrt4_light_scale).

    Domain: a canonical blackbody with T in [1, 1e7] K and the peak-normalised scale (to 1e-9 relative): exact [T].
    Another scale: [T] with the factor lost; scale 0 or T <= 0: [1] (1 K, black over 360-830 nm in pbrt-v4); T outside
    the range: clamped; each Approx. A value with no "blackbody" raises."""
    t, black, why = clamp_temperature(value["blackbody"])
    expected = 1.0 / float(peak_radiance(np.float64(t)))
    s = 0.0 if black else float(value.get("scale", expected))
    if s == 0.0:
        return Approx([T_MIN], join_reasons(why, f"a black blackbody (scale 0) is written as {T_MIN:g} K, whose "
                                          "peak-normalised spectrum is 0 over 360-830 nm in pbrt-v4 (Blackbody())"))
    if abs(s - expected) > 1e-9 * expected:
        return Approx([t], join_reasons(why, f"pbrt-v4 blackbody values are peak-normalised; the factor "
                                      f"{s / expected:.6g} is lost"))
    return Approx([t], why) if why else [t]


@converter(inverse="pbrt_v4.core.named_to_pbrt4")
def pbrt4_named(name: Any) -> dict:
    """pbrt-v4 named spectrum ("metal-Cu-eta", "glass-BK7", "stdillum-D65"; src/pbrt/util/spectrum.cpp
    GetNamedSpectrum), which the pbrt-v4 reader types `named`, to canonical {"named": name}.

    Domain: any non-empty string (pbrt_v4.materials.spectrum_to_pbrt4 checks it against pbrt-v4's list on export): exact; a non-
    string or an empty string raises ValueError."""
    if not isinstance(name, str) or not name:
        raise ValueError(f"a named spectrum must be a non-empty string, got {name!r}")
    return {"named": name}


@converter(inverse=pbrt4_named)
def named_to_pbrt4(value: Any) -> str:
    """Canonical {"named": name} to the pbrt-v4 spectrum name.

    Domain: a canonical {"named": name}: exact (the name as it is); any other value raises ValueError."""
    if not (isinstance(value, dict) and "named" in value):
        raise ValueError(f"not a named spectrum: {value!r}")
    return str(value["named"])


def _interval(shutter_open: Any, shutter_close: Any) -> float:
    o = 0.0 if shutter_open is None else float(shutter_open)
    c = 1.0 if shutter_close is None else float(shutter_close)
    if not (np.isfinite(o) and np.isfinite(c)):
        raise ValueError("shutter times must be finite")
    return abs(c - o)  # pbrt-v4 swaps reversed shutter times (cameras.cpp CameraBaseParameters)


@converter(inverse="pbrt_v4.core.scale_to_pbrt4_iso")
def pbrt4_iso_to_scale(iso: Any, shutter_open: Any = None, shutter_close: Any = None) -> float:
    """pbrt-v4 film `iso` to the canonical linear exposure_scale = iso / 100 * (shutterclose - shutteropen)
    (src/pbrt/film.cpp PixelSensor::Create imagingRatio).

    Domain: iso >= 0 and finite shutter times (default 0 and 1; reversed ones swapped, as pbrt-v4 does): exact, round
    trip 1e-12 relative when the interval is > 0. iso < 0 is clamped to 0 (black) and an overflowing product to the
    largest finite float: Approx. A non-number raises ValueError."""
    a, _ = as_array(iso, "iso")
    v = float(a.reshape(-1)[0])
    why = None
    if v < 0:
        v, why = 0.0, (f"iso {v:g} < 0 clamped to 0 (a black image; pbrt-v4 would scale the image by the negative "
                       "imaging ratio iso / 100 x exposure time, film.cpp)")
    res, over = clamp_finite(v / 100.0 * _interval(shutter_open, shutter_close), "the exposure scale")
    reason = join_reasons(why, over)
    return Approx(float(res), reason) if reason else float(res)


@converter(inverse=pbrt4_iso_to_scale)
def scale_to_pbrt4_iso(scale: Any, shutter_open: Any = None, shutter_close: Any = None) -> float | Approx:
    """Canonical exposure_scale to pbrt-v4 `iso` = 100 * scale / (shutterclose - shutteropen) (src/pbrt/film.cpp).

    Domain: exposure_scale >= 0 and finite shutter times: iso = 100 s / interval, round trip 1e-12 relative. A zero
    interval is written as pbrt-v4's default 0..1 (pbrt_v4.core.shutter_open_to_pbrt4: pbrt-v4 refuses a shutter that does
    not open), so iso = 100 s, exact. s < 0 is clamped to 0, an overflow to the largest finite float: each Approx. A
    non-number raises ValueError."""
    a, _ = as_array(scale, "exposure scale")
    s = float(a.reshape(-1)[0])
    why = None
    if s < 0:
        s, why = 0.0, f"exposure scale {s:g} < 0 clamped to 0 (iso 0: a black image; pbrt-v4 has no negative exposure)"
    written = pbrt4_shutter_interval(shutter_open, shutter_close)  # the interval the camera is written with
    dt = 1.0 if written is None else written[1] - written[0]
    iso, over = clamp_finite(100.0 * s / dt, "the iso")
    reason = join_reasons(why, over)
    return Approx(float(iso), reason) if reason else float(iso)


@converter(inverse="pbrt_v4.core.position_to_pbrt4")
def pbrt4_point_position(from_xyz: Any, ctm: Any = None) -> np.ndarray:
    """pbrt-v4 point light world position = CTM * from: light-to-world is CTM * Translate(from), the offset is in
    light space (src/pbrt/lights.cpp PointLight::Create; pbrt-v3 applied it in world space).

    Domain: a finite 3-vector `from` and any finite 4x4 CTM: exact to round-off (CTM x from). A projective CTM sending
    the point to infinity (w = 0) or an overflow gives coordinates clamped to the largest finite float, Approx. A
    wrong count of values or a non-number raises ValueError."""


    f = as_vec3(from_xyz, "from")
    m = np.eye(4) if ctm is None else as_matrix4(ctm, "light transform")
    with np.errstate(all="ignore"):
        h = m @ np.append(f, 1.0)
    p, why = _dehomogenise(h)
    return Approx(p, why) if why else p


@converter(inverse=pbrt4_point_position)
def position_to_pbrt4(position: Any, ctm: Any = None) -> np.ndarray:
    """World position to pbrt-v4 point light `from` = CTM^-1 * position (identity when no CTM is written).

    Domain: a finite position and CTM: CTM^-1 x position, round trip 1e-13 x the CTM's condition number (relative to
    the magnitudes involved; tests/properties/test_properties_frames.py). A singular or ill-conditioned CTM (condition > 1e12) is
    inverted through _common.invert4_clamped, Approx. A wrong count of values raises ValueError."""


    p = as_vec3(position, "position")
    if ctm is None:
        return p.copy()
    inv, singular = invert4_clamped(ctm, "light transform")
    with np.errstate(all="ignore"):
        h = inv @ np.append(p, 1.0)
    out, why = _dehomogenise(h)
    reason = join_reasons(singular, why)
    return Approx(out, reason) if reason else out


def _dehomogenise(h: np.ndarray) -> tuple[np.ndarray, str | None]:
    """The point h[:3] / h[3]; a w of 0 (a projective transform sending the point to infinity) or an overflow gives
    the coordinates clamped to the largest finite float (0 where undefined), with the reason."""
    with np.errstate(all="ignore"):
        p = h[:3] / h[3] if h[3] != 0.0 else h[:3] * np.inf
    if np.all(np.isfinite(p)):
        return p, None
    fixed = np.nan_to_num(p, nan=0.0, posinf=np.finfo(np.float64).max, neginf=-np.finfo(np.float64).max)
    return fixed, "the light transform maps the point to infinity; its coordinates clamped to the largest finite float"


_V4_SAMPLERS = {"bvh": "spatial", "power": "power", "uniform": "uniform", "exhaustive": "exhaustive"}


@converter(inverse="pbrt_v4.core.light_sampler_to_pbrt4")
def pbrt4_light_sampler(name: Any) -> str:
    """pbrt-v4 `lightsampler` (bvh, power, uniform, exhaustive; src/pbrt/lightsamplers.cpp) to the canonical
    light_sample_strategy, whose names are pbrt-v3's: the light BVH plays the part of v3's `spatial`.

    Domain: the names bvh, power, uniform, exhaustive: exact (bvh -> spatial); any other name raises ValueError."""
    s = str(name)
    if s not in _V4_SAMPLERS:
        raise ValueError(f"unknown pbrt-v4 light sampler {name!r} (bvh, power, uniform or exhaustive)")
    return _V4_SAMPLERS[s]


@converter(inverse=pbrt4_light_sampler)
def light_sampler_to_pbrt4(name: Any) -> str | Approx:
    """Canonical light_sample_strategy to pbrt-v4 `lightsampler`: spatial -> bvh; an unknown strategy -> bvh, approximated.

    Domain: spatial, power, uniform, exhaustive: exact (spatial -> bvh); any other strategy -> bvh, Approx."""
    back = {v: k for k, v in _V4_SAMPLERS.items()}
    s = str(name)
    if s in back:
        return back[s]
    return Approx("bvh", f"pbrt-v4 has no light sampler {s!r}; its default bvh is used")


@converter
def pbrt4_bilinear_indices(indices: Any) -> np.ndarray:
    """pbrt-v4 bilinearmesh indices (p00 p10 p01 p11 per patch, src/pbrt/shapes.cpp BilinearPatch::CreateMesh) to canonical triangles (2 per patch,
    meshio/bilinear.py): the patch's two triangles span the same four corners (a non-planar patch is approximated
    by its diagonal split).

    Domain: a non-empty integer index list whose length is a multiple of 4: the four corners exactly, two triangles
    per patch (a non-planar patch is approximated by its diagonal split, not reported); any other length raises
    ValueError."""
    a = np.asarray(indices)
    if a.size == 0 or a.size % 4:
        raise ValueError(f"bilinearmesh indices must come in fours, got {a.size}")
    return bilinear_to_triangles(a.astype(np.int64).reshape(-1, 4))


@converter(inverse="pbrt_v4.core.format_to_pbrt4_filename")
def pbrt4_filename_to_format(name: Any) -> str:
    """pbrt-v4 film filename to the canonical file format, by extension (common.film.filename_to_format).

    Domain: any filename: its extension .exr .png .pfm .tga .jpg/.jpeg .hdr gives that format exactly; any other
    extension gives exr (common.film.filename_to_format)."""
    return filename_to_format(name)


@converter(inverse=pbrt4_filename_to_format)
def format_to_pbrt4_filename(fmt: Any) -> str | Approx:
    """Canonical file format to a pbrt-v4 film filename: pbrt-v4 writes only EXR, PNG, PFM (and QOI)
    (src/pbrt/util/image.cpp Image::Write), so TGA, JPEG and HDR outputs become EXR, approximated.

    Domain: the canonical formats exr, png, pfm: exact ("render.<ext>"); any other format (tga, jpeg, hdr, unknown) ->
    render.exr, Approx."""
    f = str(fmt)
    if f in ("exr", "png", "pfm"):
        return "render." + f
    return Approx("render.exr", f"pbrt-v4 cannot write {f} images (util/image.cpp Image::Write); the film writes EXR")
