"""Value converters of pbrt-v4's materials, textures and media tables
(rules/pbrt-v4.materials.yaml, rules/pbrt-v4.textures.yaml, rules/pbrt-v4.media.yaml):
named spectra, the conductor `reflectance` form, mix material pairs, image
encodings, filters and wrap modes. Each cites the pbrt-v4 source it follows
(mmp/pbrt-v4, src/pbrt/...)."""
from __future__ import annotations

import math
from pathlib import Path, PurePosixPath
from typing import Any

import numpy as np

from ...native import Node, Param
from .. import Approx, converter, unwrap
from ..common.light import scaled, unscaled
from ..common.numbers import as_vec3, condition_clamped, invert4_clamped
from ..common.spectrum import conductor_spectrum_rgb, conductor_to_named, named_rgb


# src/pbrt/util/spectrum.cpp GetNamedSpectrum.
V4_GLASSES = ("glass-BK7", "glass-BAF10", "glass-FK51A", "glass-LASF9", "glass-F5", "glass-F10", "glass-F11")


V4_METALS = ("Ag", "Al", "Au", "Cu", "CuZn", "MgO", "TiO2")


V4_ILLUMINANTS = ("stdillum-A", "stdillum-D50", "stdillum-D65") + tuple(f"stdillum-F{i}" for i in range(1, 13)) + (
    "illum-acesD60",)


V4_NAMED = frozenset(V4_GLASSES + tuple(f"metal-{m}-{p}" for m in V4_METALS for p in ("eta", "k")) + V4_ILLUMINANTS)


# A representative IOR for each named glass: the catalogue n_d (587.6 nm, Schott). pbrt-v4 samples the full
# dispersion curve; a target with one number gets this one. glass-F5/F10/F11 hold the SF5/SF10/SF11 data.
GLASS_ND = {"glass-BK7": 1.5168, "glass-BAF10": 1.6700, "glass-FK51A": 1.4866, "glass-LASF9": 1.8503,
            "glass-F5": 1.6727, "glass-F10": 1.7283, "glass-F11": 1.7847}


def _name_of(v: Any) -> str | None:
    """The pbrt-v4 spectrum name a value spells, if it is one: a bare string, a {"named"} value, or a
    {"spectrum_file"} whose file does not exist and whose base name is a named spectrum (the pbrt reader
    reads every quoted spectrum as a file name, as pbrt-v3 does)."""
    if isinstance(v, str):
        return v if v in V4_NAMED else None
    if isinstance(v, dict):
        if "named" in v:
            return str(v["named"])
        if "spectrum_file" in v:
            path = str(v["spectrum_file"])
            base = PurePosixPath(path).name
            if base in V4_NAMED and not Path(path).is_file():
                return base
    return None


# pbrt-v4's brass (metal-CuZn-*, src/pbrt/util/spectrum.cpp CuZn_eta / CuZn_k) is not among the canonical named
# conductors (the Mitsuba presets every target knows, converters/common/spectrum.py), so it enters the canonical tree as its
# table reduced to RGB (spectrum.named_rgb); on export to pbrt-v4 that RGB is nearest metal-CuZn and becomes the
# name again (pbrt_v4.materials.conductor_eta_to_pbrt4).
_V4_ONLY_METALS = frozenset(f"metal-{m}-{p}" for m in ("CuZn",) for p in ("eta", "k"))


@converter(inverse="pbrt_v4.materials.spectrum_to_pbrt4")
def pbrt4_spectrum(v: Any, *_: Any) -> Any:
    """A pbrt-v4 spectrum value: a named spectrum ("metal-Cu-eta", "glass-BK7") becomes {"named": name};
    numbers, rgb, sampled spectra, files and textures pass unchanged (src/pbrt/util/spectrum.cpp). A pbrt-v4 metal
    the canonical named conductors lack (CuZn) becomes its spectrum reduced to RGB, approximated.

    Domain: any pbrt-v4 spectrum value: a name of pbrt-v4's list (GetNamedSpectrum: 7 glasses, 7 metals' eta/k, the
    std illuminants) becomes {"named"} exactly, metal-CuZn-* its RGB reduction (Approx); numbers, rgb, sampled
    spectra, files and textures pass exactly. Raises nothing."""
    name = _name_of(v)
    if name in _V4_ONLY_METALS:
        return Approx({"rgb": [float(x) for x in named_rgb(name)]},
                      f"{name} is not a canonical named conductor; its spectrum reduced to RGB (CIE 1931, 1 nm)")
    return {"named": name} if name is not None else v


@converter(inverse=pbrt4_spectrum)
def spectrum_to_pbrt4(v: Any, *_: Any) -> Any:
    """A canonical spectrum for pbrt-v4: names pbrt-v4 knows stay named; a conductor it lacks
    (metal-Cr-eta...) is reduced to RGB, approximated; everything else passes.

    Domain: any canonical spectrum: names pbrt-v4 knows stay named (exact), other metal-* names are reduced to RGB
    (Approx); numbers, rgb, spectra, textures pass exactly. A named spectrum that is neither raises ValueError (an
    unknown name)."""
    if isinstance(v, dict) and "named" in v:
        name = str(v["named"])
        if name in V4_NAMED:
            return {"named": name}
        if name.startswith("metal-"):
            out, reason = unwrap(conductor_spectrum_rgb(v))
            return Approx(out, f"pbrt-v4 has no named spectrum {name!r}; {reason or 'reduced to RGB'}")
        raise ValueError(f"pbrt-v4 has no named spectrum {name!r}")
    return v


_V4_CONDUCTORS = ("Ag", "Al", "Au", "Cu", "CuZn", "MgO", "TiO2")  # V4_METALS, as spectrum.py conductor keys


def _conductor_to_pbrt4(part: str, eta: Any, k: Any) -> Any:
    v = conductor_to_named(eta, k, part, _V4_CONDUCTORS, "pbrt-v4")
    out, reason = unwrap(v)
    if isinstance(out, dict) and "named" in out:
        return Approx(spectrum_to_pbrt4(out), reason) if reason else spectrum_to_pbrt4(out)
    res = spectrum_to_pbrt4(out)
    if reason:
        inner, why = unwrap(res)
        return Approx(inner, f"{why}; {reason}" if why else reason)
    return res


@converter(inverse="pbrt_v4.materials.conductor_eta_to_pbrt4")
def pbrt4_conductor_eta(v: Any, *_: Any) -> Any:
    """pbrt-v4 conductor `eta` (pbrt_v4.materials.pbrt4_spectrum on import).

    Domain: as pbrt_v4.materials.pbrt4_spectrum (exact for names, numbers, rgb, spectra; CuZn reduced to RGB, Approx)."""
    return pbrt4_spectrum(v)


@converter(inverse=pbrt4_conductor_eta)
def conductor_eta_to_pbrt4(eta: Any, k: Any = None, *_: Any) -> Any:
    """Canonical conductor eta (with its k) for pbrt-v4: an RGB pair nearest one of pbrt-v4's named metals within
    spectrum.PICK_TOLERANCE becomes that metal's spectrum, else stays RGB (either way a report entry says which);
    names, spectra, textures and greys as pbrt_v4.materials.spectrum_to_pbrt4.

    Domain: canonical eta with its k: names, spectra, textures, greys exact as pbrt_v4.materials.spectrum_to_pbrt4; a coloured RGB
    pair becomes the nearest of pbrt-v4's metals within 2% relative RMS (spectrum.PICK_TOLERANCE) or stays RGB, Approx
    either way. An unknown spectrum name raises ValueError."""
    return _conductor_to_pbrt4("eta", eta, k)


@converter(inverse="pbrt_v4.materials.conductor_k_to_pbrt4")
def pbrt4_conductor_k(v: Any, *_: Any) -> Any:
    """pbrt-v4 conductor `k` (pbrt_v4.materials.pbrt4_spectrum on import).

    Domain: as pbrt_v4.materials.pbrt4_spectrum (exact for names, numbers, rgb, spectra; CuZn reduced to RGB, Approx)."""
    return pbrt4_spectrum(v)


@converter(inverse=pbrt4_conductor_k)
def conductor_k_to_pbrt4(k: Any, eta: Any = None, *_: Any) -> Any:
    """Canonical conductor k (with its eta) for pbrt-v4: as pbrt_v4.materials.conductor_eta_to_pbrt4.

    Domain: as pbrt_v4.materials.conductor_eta_to_pbrt4, for k (nearest pbrt-v4 metal within 2%, else RGB, Approx; greys and names
    exact)."""
    return _conductor_to_pbrt4("k", eta, k)


@converter(inverse="pbrt_v4.materials.glass_to_pbrt4")
def pbrt4_glass_eta(v: Any, *_: Any) -> tuple:
    """pbrt-v4 dielectric `eta` given as a named glass -> (representative IOR n_d, {"named": glass}):
    canonical int_ior stays a number, int_ior_spectrum keeps the dispersion for pbrt-v4 (materials.cpp
    DielectricMaterial::Create reads eta as a float or a spectrum).

    Domain: the seven pbrt-v4 named glasses (glass-BK7, BAF10, FK51A, LASF9, F5, F10, F11): exact pair (catalogue n_d,
    the name); anything else raises ValueError (this converter is only named for a glass)."""
    name = _name_of(v)
    if name in GLASS_ND:
        return (GLASS_ND[name], {"named": name})
    raise ValueError(f"not a pbrt-v4 named glass: {v!r}")


@converter(inverse=pbrt4_glass_eta)
def glass_to_pbrt4(int_ior: Any, spectrum: Any = None, *_: Any) -> Any:
    """Canonical (int_ior, int_ior_spectrum) as pbrt-v4's eta: the named glass when pbrt-v4 knows it, else the number.

    Domain: a finite int_ior with an optional int_ior_spectrum: a pbrt-v4 glass name exact; no spectrum: the number
    exact; another spectrum: the number, Approx (dispersion not written)."""
    name = _name_of(spectrum)
    if name in GLASS_ND:
        return {"named": name}
    if spectrum is not None:
        return Approx(float(int_ior), f"pbrt-v4 has no named glass for {spectrum!r}; the IOR {float(int_ior)} is used")
    return float(int_ior)


def _k_of(r: float) -> float:
    r = min(max(float(r), 0.0), 0.9999)
    return 2.0 * math.sqrt(r) / math.sqrt(1.0 - r)


@converter
def pbrt4_reflectance(r: Any, *_: Any) -> Any:
    """pbrt-v4 conductor `reflectance` r -> canonical (eta, k, specular_reflectance) = (1, 2 sqrt(r)/sqrt(1-r), 1),
    r clamped to [0, 0.9999] (src/pbrt/materials.h ConductorMaterial::GetBxDF): the normal-incidence Fresnel
    reflectance of that conductor is r. RGB is converted per channel (pbrt-v4 does it per wavelength of the
    upsampled spectrum); a texture becomes a perfect mirror (eta 0, k 1) scaled by it.

    Domain: reflectance r as a number or rgb: exact (eta 1, k = 2 sqrt(r)/sqrt(1-r)) for r in [0, 0.9999]; outside
    clamped into it as pbrt-v4 does, Approx; coloured rgb per channel, Approx; a texture or other value becomes a
    mirror (eta 0, k 1) scaled by it, Approx. Raises nothing."""
    if isinstance(r, dict) and "texture" in r:
        return Approx((0.0, 1.0, r), "a textured conductor reflectance became a perfect mirror scaled by the texture")
    if isinstance(r, dict) and "rgb" in r:
        ch = [float(c) for c in r["rgb"]]
        k = [_k_of(c) for c in ch]
        clamped = any(c > 0.9999 or c < 0 for c in ch)
        if max(ch) - min(ch) <= 1e-12:
            value = (1.0, k[0], 1.0)
            return Approx(value, "reflectance above 0.9999 clamped (as pbrt-v4 does)") if clamped else value
        return Approx((1.0, {"rgb": k}, 1.0), "coloured reflectance converted per RGB channel, not per wavelength")
    if isinstance(r, (int, float)) and not isinstance(r, bool):
        value = (1.0, _k_of(r), 1.0)
        return Approx(value, "reflectance outside [0, 0.9999] clamped (as pbrt-v4 does)") if not 0 <= r <= 0.9999 else value
    return Approx((0.0, 1.0, r), f"a {type(r).__name__} conductor reflectance became a mirror scaled by it")


@converter(inverse="pbrt_v4.materials.pair_to_pbrt4")
def pbrt4_mix_pair(names: Any, *_: Any) -> tuple:
    """pbrt-v4 mix `"string materials" [A B]` -> canonical (bsdf_a, bsdf_b) = (A, B): MixMaterial::ChooseMaterial
    (src/pbrt/materials.h) returns materials[1] with probability `amount`, the canonical blend weight of bsdf_b.

    Domain: exactly two material names (a list, a space-separated string or {"ref"} values): exact ({"ref": A},
    {"ref": B}); another count raises ValueError."""
    if isinstance(names, str):
        names = names.split()
    names = [n["ref"] if isinstance(n, dict) and "ref" in n else str(n) for n in list(names)]
    if len(names) != 2:
        raise ValueError(f"pbrt-v4 mix needs exactly two material names, got {names!r}")
    return ({"ref": names[0]}, {"ref": names[1]})


@converter(inverse=pbrt4_mix_pair)
def pair_to_pbrt4(a: Any, b: Any, *_: Any) -> list:
    """Canonical blend (bsdf_a, bsdf_b) as pbrt-v4's materials list [bsdf_a, bsdf_b] (the exporter names them).

    Domain: any two canonical material references: exact [a, b]. Raises nothing."""
    return [a, b]


@converter(inverse="pbrt_v4.materials.gray_to_pbrt4")
def pbrt4_gray(v: Any, *_: Any) -> Any:
    """A pbrt-v4 float(-texture) parameter that the canonical tree may hold as a spectrum: unchanged on import.

    Domain: any value: passed unchanged (exact)."""
    return v


@converter(inverse=pbrt4_gray)
def gray_to_pbrt4(v: Any, *_: Any) -> Any:
    """A canonical spectrum written to a pbrt-v4 float slot (mix amount, scale texture `scale`): an rgb becomes its
    mean, approximated unless gray; numbers and textures pass.

    Domain: numbers and textures exact; a gray rgb its value exactly; a coloured rgb its mean, Approx; any other value
    (a spectrum) 1, Approx."""
    if isinstance(v, dict) and "rgb" in v:
        r = [float(c) for c in v["rgb"]]
        mean = sum(r) / 3.0
        if max(r) - min(r) > 1e-9:
            return Approx(mean, "pbrt-v4 takes a float here; the coloured value became its mean")
        return mean
    if isinstance(v, dict) and "texture" not in v:
        return Approx(1.0, f"pbrt-v4 takes a float here; {v!r} became 1")
    return v


def _ext(filename: Any) -> str:
    f = filename.get("file", "") if isinstance(filename, dict) else (filename or "")
    return PurePosixPath(str(f)).suffix.lower()


# 8-bit formats pbrt-v4 reads through stb_image: always sRGB, whatever `encoding` says (src/pbrt/util/image.cpp Image::Read).
_STB_8BIT = {".jpg", ".jpeg", ".tga", ".bmp"}


_LINEAR_FLOAT = {".exr", ".pfm", ".hdr"}


def encoding_to_gamma(enc: Any) -> Any:
    """A pbrt-v4 ColorEncoding name as a canonical gamma: "sRGB" -> "srgb", "linear" -> 1.0, "gamma g" -> g."""
    s = str(enc).strip()
    if s.lower() == "srgb":
        return "srgb"
    if s.lower() == "linear":
        return 1.0
    parts = s.split()
    if len(parts) == 2 and parts[0].lower() == "gamma":
        g = float(parts[1])
        if not math.isfinite(g) or g <= 0:
            raise ValueError(f"bad gamma in encoding {enc!r}")
        return g
    raise ValueError(f"unknown pbrt-v4 color encoding {enc!r} (sRGB, linear or \"gamma g\")")


@converter(inverse="pbrt_v4.materials.gamma_to_pbrt4")
def pbrt4_encoding(enc: Any, filename: Any = None) -> Any:
    """pbrt-v4 imagemap `encoding` as canonical gamma. Absent: sRGB for .png, linear otherwise
    (src/pbrt/textures.cpp ImageTexture Create). Only PNG honours it: 8-bit JPEG/TGA/BMP are always sRGB,
    EXR/PFM/HDR always linear (src/pbrt/util/image.cpp ReadEXR, ReadPFM, ReadHDR), so those files give their real decoding.

    Domain: the encodings "sRGB", "linear", "gamma g" (g > 0 finite) or None: exact (absent: sRGB for .png, linear
    otherwise); on 8-bit JPEG/TGA/BMP (always sRGB) or EXR/PFM/HDR (always linear) files a different encoding gives
    the file's real decoding, Approx. Another name or g <= 0 raises ValueError."""
    ext = _ext(filename)
    if enc is None:
        return "srgb" if ext == ".png" else 1.0
    g = encoding_to_gamma(enc)
    if ext in _STB_8BIT and g != "srgb":
        return Approx("srgb", f"pbrt-v4 decodes {ext} files as sRGB whatever the encoding; {enc!r} has no effect")
    if ext in _LINEAR_FLOAT and g != 1.0:
        return Approx(1.0, f"pbrt-v4 reads {ext} files as linear; encoding {enc!r} has no effect")
    return g


@converter(inverse=pbrt4_encoding)
def gamma_to_pbrt4(gamma: Any, filename: Any = None, *_: Any) -> Any:
    """Canonical gamma as pbrt-v4's encoding string ("sRGB", "linear", "gamma g"); approximated where pbrt-v4
    ignores the encoding of the file's format (8-bit JPEG/TGA/BMP are sRGB, EXR/PFM/HDR linear).

    Domain: "srgb", None or a gamma g > 0: exact ("sRGB", "linear" within 1e-9 of 1, "gamma g"); on files whose format
    pbrt-v4 decodes one way only, another encoding is Approx. g <= 0 or non-finite raises ValueError."""
    if gamma == "srgb" or gamma is None:
        enc = "sRGB"
    else:
        g = float(gamma)
        if not math.isfinite(g) or g <= 0:
            raise ValueError(f"bad gamma {gamma!r}")
        enc = "linear" if abs(g - 1.0) < 1e-9 else f"gamma {g:g}"
    ext = _ext(filename)
    if ext in _STB_8BIT and enc != "sRGB":
        return Approx(enc, f"pbrt-v4 decodes {ext} files as sRGB and ignores encoding {enc!r}")
    if ext in _LINEAR_FLOAT and enc != "linear":
        return Approx(enc, f"pbrt-v4 reads {ext} files as linear and ignores encoding {enc!r}")
    return enc


@converter(inverse="pbrt_v4.materials.gamma_to_pbrt4_ptex")
def pbrt4_ptex_encoding(enc: Any, *_: Any) -> Any:
    """pbrt-v4 ptex `encoding` (default "gamma 2.2", src/pbrt/textures.cpp PtexTexture Create) as canonical gamma.

    Domain: as pbrt_v4.materials.pbrt4_encoding's names ("sRGB", "linear", "gamma g", g > 0), default "gamma 2.2": exact;
    another name or g <= 0 raises ValueError."""
    return encoding_to_gamma("gamma 2.2" if enc is None else enc)


@converter(inverse=pbrt4_ptex_encoding)
def gamma_to_pbrt4_ptex(gamma: Any, *_: Any) -> str:
    """Canonical gamma as a pbrt-v4 ptex encoding string.

    Domain: "srgb" or a number: exact ("sRGB", "linear" within 1e-9 of 1, "gamma g"); a non-number raises ValueError."""
    if gamma == "srgb":
        return "sRGB"
    g = float(gamma)
    return "linear" if abs(g - 1.0) < 1e-9 else f"gamma {g:g}"


_V4_FILTERS = {"point": "nearest", "bilinear": "bilinear", "trilinear": "trilinear", "ewa": "ewa"}


@converter(inverse="pbrt_v4.materials.filter_to_pbrt4")
def pbrt4_filter(name: Any, *_: Any) -> str:
    """pbrt-v4 imagemap `filter` (point, bilinear, trilinear, ewa; src/pbrt/util/mipmap.cpp) as a canonical
    filter name (point = nearest).

    Domain: the names point, bilinear, trilinear, ewa (any case): exact (point -> nearest); another name raises
    ValueError."""
    key = str(name).strip().lower()
    if key not in _V4_FILTERS:
        raise ValueError(f"unknown pbrt-v4 image filter {name!r}")
    return _V4_FILTERS[key]


@converter(inverse=pbrt4_filter)
def filter_to_pbrt4(name: Any, *_: Any) -> Any:
    """Canonical filter as pbrt-v4's (nearest = point).

    Domain: nearest, bilinear, trilinear, ewa: exact; any other filter -> bilinear, Approx."""
    inv = {v: k for k, v in _V4_FILTERS.items()}
    key = str(name)
    if key in inv:
        return inv[key]
    return Approx("bilinear", f"pbrt-v4 has no {key!r} image filter; bilinear used")


@converter(inverse="pbrt_v4.materials.wrap_to_pbrt4")
def pbrt4_wrap(v: Any, *_: Any) -> str:
    """pbrt-v4 wrap (repeat, black, clamp, octahedralsphere; src/pbrt/util/image.cpp ParseWrapMode) in canonical names.

    Domain: the names repeat, black, clamp, octahedralsphere (any case): exact; another raises ValueError."""
    s = str(v).strip().lower()
    if s not in ("repeat", "black", "clamp", "octahedralsphere"):
        raise ValueError(f"unknown pbrt-v4 wrap mode {v!r}")
    return s


@converter(inverse=pbrt4_wrap)
def wrap_to_pbrt4(v: Any, *_: Any) -> Any:
    """Canonical wrap as pbrt-v4's: mirror and one have no pbrt-v4 counterpart.

    Domain: repeat, black, clamp, octahedralsphere: exact; mirror -> repeat and anything else -> clamp, Approx."""
    s = str(v)
    if s in ("repeat", "black", "clamp", "octahedralsphere"):
        return s
    return Approx("repeat" if s == "mirror" else "clamp", f"pbrt-v4 has no {s!r} wrap mode")


# pbrt-v4's directionmix default `dir` (src/pbrt/textures.cpp DirectionMixTexture::Create), in texture space.
_DEFAULT_DIR = np.array([0.0, 1.0, 0.0])


def _unit(v: np.ndarray) -> np.ndarray | None:
    """v / |v| computed without overflow or underflow (v first divided by its largest component); None for 0."""
    m = float(np.abs(v).max())
    if m == 0.0:
        return None
    v = v / m
    return v / float(np.linalg.norm(v))


def _linear(ctm: Any) -> np.ndarray:
    """The 3x3 linear part of a CTM, divided by its largest entry (the direction it maps to does not change)."""
    a = np.asarray(ctm, dtype=np.float64)
    if a.size not in (9, 16) or not np.all(np.isfinite(a)):
        raise ValueError(f"a texture CTM must be 16 (or 9) finite numbers, got {ctm!r}")
    n = 4 if a.size == 16 else 3
    lin = a.reshape(n, n)[:3, :3]
    m = float(np.abs(lin).max())
    return lin / m if m > 0 else lin


@converter(inverse="pbrt_v4.materials.world_dir_to_pbrt4")
def pbrt4_dir_to_world(d: Any, ctm: Any = None, *_: Any) -> list | Approx:
    """pbrt-v4 directionmix `dir` in texture space -> a unit world direction: normalize(CTM d)
    (src/pbrt/textures.cpp DirectionMixTexture Create applies renderFromTexture).

    Domain: any finite non-zero 3-vector and CTM (16 numbers, default identity): exact to round-off (a unit vector,
    1e-12). A zero `dir` (pbrt-v4 would normalise it to NaN) becomes pbrt-v4's default (0, 1, 0); a singular CTM that
    maps dir to 0 has its smallest singular values raised to 1e-12 of the largest (_common.condition_clamped): both
    Approx. A wrong count of values raises ValueError."""
    v = as_vec3(d, "directionmix dir")
    why = None
    if _unit(v) is None:
        v, why = _DEFAULT_DIR.copy(), "a zero directionmix dir became pbrt-v4's default (0, 1, 0)"
    if ctm is None:
        return Approx([float(x) for x in _unit(v)], why) if why else [float(x) for x in _unit(v)]
    lin = _linear(ctm)
    w = _unit(lin @ _unit(v))
    if w is None:
        fixed, cond = condition_clamped(lin)
        w = _unit(fixed @ _unit(v))
        why = "; ".join(r for r in (why, f"the texture CTM (condition {cond:.3g}) maps dir to 0; its smallest singular "
                                         "values were raised to 1e-12 of the largest") if r)
    out = [float(x) for x in w]
    return Approx(out, why) if why else out


@converter(inverse=pbrt4_dir_to_world)
def world_dir_to_pbrt4(d: Any, ctm: Any = None, *_: Any) -> list | Approx:
    """A canonical world direction as pbrt-v4's `dir` under the texture's CTM (identity when none is written):
    normalize(CTM^-1 d).

    Domain: any finite non-zero 3-vector and CTM: round trip through pbrt_v4.materials.pbrt4_dir_to_world 1e-9 x the CTM's
    condition number. A singular CTM is inverted through _common.invert4_clamped (its smallest singular values raised
    to 1e-12 of the largest), a zero direction becomes pbrt-v4's default dir (0, 1, 0): both Approx. A wrong count of
    values raises ValueError."""
    v = as_vec3(d, "direction")
    if _unit(v) is None:
        return Approx([0.0, 1.0, 0.0], "a zero direction became pbrt-v4's default directionmix dir (0, 1, 0)")
    if ctm is None:
        return [float(x) for x in _unit(v)]
    m = np.eye(4)
    m[:3, :3] = _linear(ctm)
    inv, why = invert4_clamped(m, "texture CTM")
    out = [float(x) for x in _unit(inv[:3, :3] @ _unit(v))]
    return Approx(out, why) if why else out


@converter(inverse="pbrt_v4.materials.eta_to_pbrt4")
def pbrt4_eta(v: Any, *_: Any) -> Any:
    """A pbrt-v4 interface IOR (coateddiffuse `eta`, coatedconductor `interface.eta`: a float or a spectrum,
    src/pbrt/materials.cpp): a number stays; a named glass becomes its n_d, approximated (dispersion lost).

    Domain: a number > 0: exact; a named glass: its n_d, a sampled spectrum: its value at 587.6 nm, a spectrum file:
    1.5 (each Approx, dispersion lost); an IOR <= 0 is clamped to 1 (pbrt-v4 turns eta 0 into 1), Approx. Round trip
    with pbrt_v4.materials.eta_to_pbrt4 exact. A non-finite number or another kind of value raises ValueError."""
    name = _name_of(v)
    if name in GLASS_ND:
        return Approx(GLASS_ND[name], f"the dispersion of {name} is not kept here; n_d {GLASS_ND[name]} used")
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        if not math.isfinite(float(v)):
            raise ValueError(f"IOR must be a finite number, got {v!r}")
        if float(v) <= 0:
            return Approx(1.0, _ior_reason(float(v)))
        return float(v)
    if isinstance(v, dict) and "spectrum" in v:
        pairs = np.asarray(v["spectrum"], dtype=np.float64).reshape(-1, 2)
        n = float(np.interp(587.6, pairs[:, 0], pairs[:, 1]))
        if not math.isfinite(n):
            raise ValueError(f"IOR spectrum must be finite, got {v!r}")
        why = f"a sampled IOR spectrum became its value at 587.6 nm ({n:.6g}); the dispersion is not kept"
        if n <= 0:
            return Approx(1.0, f"{why}; {_ior_reason(n)}")
        return Approx(n, why)
    if isinstance(v, dict) and "spectrum_file" in v:
        return Approx(1.5, f"an IOR spectrum file ({v['spectrum_file']}) is not read; IOR 1.5 used")
    raise ValueError(f"pbrt-v4 IOR must be a number, a named glass or a spectrum, got {v!r}")


def _ior_reason(n: float) -> str:
    return (f"IOR {n:g} <= 0 clamped to 1 (no interface): pbrt-v4 replaces an eta of 0 by 1 (materials.h "
            "CoatedDiffuse/CoatedConductor/Dielectric `if (eta == 0) eta = 1`)")


@converter(inverse=pbrt4_eta)
def eta_to_pbrt4(int_ior: Any, ext_ior: Any = None, *_: Any) -> Any:
    """Canonical interior (over exterior) IOR as pbrt-v4's relative eta: pbrt-v4 surfaces sit in vacuum.

    Domain: a finite int_ior (over ext_ior > 0, else 1): exact int/ext (round trip exact); a relative IOR <= 0 is
    clamped to 1, one that overflows to the largest finite float, Approx; a named glass stays named. Another dict or
    a non-finite int_ior raises ValueError."""
    ext = float(ext_ior) if isinstance(ext_ior, (int, float)) and not isinstance(ext_ior, bool) and ext_ior > 0 else 1.0
    if isinstance(int_ior, dict):
        name = _name_of(int_ior)
        if name in GLASS_ND:
            return {"named": name}
        raise ValueError(f"pbrt-v4 IOR must be a number or a named glass, got {int_ior!r}")
    n = float(int_ior)
    if not math.isfinite(n):
        raise ValueError(f"IOR must be a finite number, got {int_ior!r}")
    eta = n / ext
    if eta <= 0:
        return Approx(1.0, _ior_reason(eta))
    if not math.isfinite(eta):
        big = float(np.finfo(np.float64).max)
        return Approx(big, f"relative IOR {n:g} / {ext:g} overflows float64; clamped to the largest finite value")
    return eta


_ALBEDO_REASON = ("pbrt-v4 refuses an rgb albedo above 1 (src/pbrt/paramdict.cpp) and clamps albedos to [0, 1] "
                  "when rendering (src/pbrt/materials.h): clamped to 1")


def _clamp_albedo(v: Any) -> Any:
    """A canonical reflectance-like value clamped to [0, 1] the way pbrt-v4 renders it; textures and spectra pass."""
    if isinstance(v, bool):
        return v
    if isinstance(v, (int, float)):
        if 0.0 <= v <= 1.0:
            return v
        return Approx(min(max(float(v), 0.0), 1.0), _ALBEDO_REASON)
    if isinstance(v, dict) and "rgb" in v:
        rgb = [float(c) for c in v["rgb"]]
        if all(0.0 <= c <= 1.0 for c in rgb):
            return v
        return Approx({"rgb": [min(max(c, 0.0), 1.0) for c in rgb]}, _ALBEDO_REASON)
    return v


@converter(inverse="pbrt_v4.materials.albedo_to_pbrt4")
def pbrt4_albedo(v: Any, *_: Any) -> Any:
    """A pbrt-v4 albedo-type value (reflectance, transmittance, albedo): unchanged on import (pbrt-v4 already refused
    rgb values above 1).

    Domain: any value: passed unchanged (exact; pbrt-v4 already refused rgb above 1)."""
    return v


@converter(inverse=pbrt4_albedo)
def albedo_to_pbrt4(v: Any, *_: Any) -> Any:
    """A canonical albedo for pbrt-v4: numbers and rgb above 1 (pbrt-v3 accepts them) clamped to 1, approximated.

    Domain: numbers and rgb in [0, 1]: exact; outside clamped to [0, 1] as pbrt-v4 renders them, Approx; textures and
    spectra pass exactly. Round trip exact inside [0, 1]."""
    return _clamp_albedo(v)


@converter(inverse="pbrt_v4.materials.albedo_to_pbrt4_scaled")
def pbrt4_scaled_albedo(v: Any, scale: Any = None) -> Any:
    """pbrt-v4 diffusetransmission reflectance/transmittance x its `scale` (materials.cpp): the canonical value is the
    product (common.light.scaled's arithmetic).

    Domain: a value and its scale as common.light.scaled: the exact product."""
    return scaled(v, scale)


@converter(inverse=pbrt4_scaled_albedo)
def albedo_to_pbrt4_scaled(v: Any, scale: Any = None) -> Any:
    """The canonical product written back with the scale the rule writes (1), clamped to [0, 1] as pbrt-v4 clamps
    scale x value when rendering (materials.h DiffuseTransmissionMaterial).

    Domain: the canonical product over the rule's scale (common.light.unscaled; a scale of 0 Approx), clamped to [0, 1] as
    pbrt-v4 clamps scale x value, Approx; exact inside."""
    out, reason = unwrap(unscaled(v, scale))
    clamped, creason = unwrap(_clamp_albedo(out))
    if reason or creason:
        return Approx(clamped, "; ".join(r for r in (reason, creason) if r))
    return clamped


@converter(inverse="pbrt_v4.materials.texture_operand_to_pbrt4")
def pbrt4_texture_operand(v: Any, *_: Any) -> Any:
    """A pbrt-v4 spectrum texture's operand (constant value, scale tex, mix tex1/tex2...): unchanged on import.

    Domain: any value: passed unchanged (exact)."""
    return v


@converter(inverse=pbrt4_texture_operand)
def texture_operand_to_pbrt4(v: Any, *_: Any) -> Any:
    """A canonical spectrum texture operand for pbrt-v4: an RGB (or gray number) with a component > 1, which pbrt-v4
    refuses in a spectrum texture (an albedo), becomes a helper `scale` texture of rgb / m by the float m = its
    largest component; anything else passes.

    Domain: numbers and rgb with components <= 1, textures and spectra: unchanged, exact; a larger rgb or number: the
    helper texture node, exact (the product is the colour)."""
    if isinstance(v, bool):
        return v
    if isinstance(v, (int, float)):
        rgb = [float(v)] * 3
    elif isinstance(v, dict) and "rgb" in v:
        rgb = [float(c) for c in v["rgb"]]
    else:
        return v
    m = max(rgb)
    if not m > 1.0:
        return v
    return Node("texture", "scale", {"tex": Param("spectrum", {"rgb": [c / m for c in rgb]}),
                                     "scale": Param("float", m)}, extra={"datatype": "spectrum"})
