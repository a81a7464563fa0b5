"""pbrt-v4 roughness to and from the canonical microfacet alpha.

pbrt-v4 has one microfacet model, Trowbridge-Reitz (GGX). With
`remaproughness` true (its default) a material's roughness r gives
alpha = sqrt(r) (pbrt-v4 src/pbrt/util/scattering.h
TrowbridgeReitzDistribution::RoughnessToAlpha); with it false, r is the alpha.
Both were checked by rendering against Mitsuba 3 (docs/canonical.md section
6.2). pbrt-v3's polynomial remap (common/roughness.py) does not apply to v4,
which is exactly what pbrt-v4's `--upgrade` gets wrong (src/pbrt/parser.cpp
upgradeMaterial keeps the number).

Export convention (chosen once, stated in rules/pbrt-v4.materials.yaml):
`remaproughness true` with roughness = alpha^2 for constant values, so the
file reads like a native pbrt-v4 scene; when a roughness slot holds a texture,
`remaproughness false` with roughness = alpha, which stays exact per texel.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from .. import Approx, Note, converter
from ..common.numbers import Number, as_array, as_bool, out, wrap
from ..common.roughness import is_texture


_TEXTURE_REMAP = ("textured roughness kept unconverted: pbrt-v4 takes the square root of every texel, "
                  "a texture reference cannot")


def _tidy(a: np.ndarray) -> np.ndarray:
    """Round to 15 significant digits: sqrt then square leaves round-off (0.1^2 = 0.010000000000000002); 15 digits
    keep every real digit and give back the roughness the source wrote. Non-finite values are left for out()."""
    flat = [float(f"{x:.15g}") if np.isfinite(x) else x for x in np.asarray(a, dtype=np.float64).reshape(-1)]
    return np.asarray(flat, dtype=np.float64).reshape(np.shape(a))


@converter(inverse="pbrt_v4.roughness.alpha_to_pbrt4")
def pbrt4_to_alpha(r: Number, remap: bool | None = True) -> Number | Approx:
    """pbrt-v4 roughness to alpha: sqrt(r) with remaproughness true (src/pbrt/util/scattering.h), else r itself.

    Domain: r >= 0; a negative roughness has no meaning (sqrt would give NaN): clamped to 0 and reported."""
    if is_texture(r):
        return r if not as_bool(remap, True) else Approx(r, _TEXTURE_REMAP)
    a, scalar = as_array(r, "roughness")
    neg = bool(np.any(a < 0))
    a = np.maximum(a, 0.0)
    res = np.sqrt(a) if as_bool(remap, True) else a
    return wrap(out(res, scalar), neg, "negative roughness clamped to 0")


@converter(inverse=pbrt4_to_alpha)
def alpha_to_pbrt4(alpha: Number, remap: bool | None = True, *_: Any) -> Number | Approx:
    """Alpha to pbrt-v4 roughness: alpha^2 when remaproughness is written true, alpha itself when false.

    Domain: alpha in [0, 1e154] (alpha^2 finite; below 1e-154 it squares to 0, still smooth); a negative alpha
    is clamped to 0 and reported. Round trip with pbrt4_to_alpha: 1e-14 relative."""
    if is_texture(alpha):
        return alpha if not as_bool(remap, True) else Approx(alpha, _TEXTURE_REMAP)
    a, scalar = as_array(alpha, "alpha")
    neg = bool(np.any(a < 0))
    a = np.maximum(a, 0.0)
    if as_bool(remap, True):
        with np.errstate(over="ignore"):
            res = _tidy(a * a)
    else:
        res = a
    return wrap(out(res, scalar), neg, "negative alpha clamped to 0")


@converter
def pbrt4_remap_ok(*alphas: Any) -> bool:
    """The remaproughness flag to write: true unless some roughness slot is a texture (or not a finite number),
    whose texels could not be squared.

    Domain: any values (None slots ignored); a texture, non-number or an alpha whose square overflows gives
    False. Never raises."""
    present = [a for a in alphas if a is not None]
    for v in present:
        if is_texture(v):
            return False
        try:
            arr = np.asarray(v, dtype=np.float64)
        except (TypeError, ValueError):
            return False
        if arr.size == 0 or not np.all(np.isfinite(arr)):
            return False
        with np.errstate(over="ignore"):
            if not np.all(np.isfinite(arr * arr)):
                return False
    return True


def _as_alpha(r: Any, remap: Any) -> tuple[Any, str | None]:
    """One pbrt-v4 roughness (a number, a texture reference, or the texture's bare name a converter argument
    gives) as an alpha, with the reason of any approximation."""
    if isinstance(r, str):
        r = {"texture": r}
    res = pbrt4_to_alpha(r, remap)
    return (res.value, res.reason) if isinstance(res, Approx) else (res, None)


def _fold_uv(u: Any, v: Any, remap: Any) -> Any:
    """pbrt-v4 coateddiffuse's u and v roughness (src/pbrt/materials.cpp CoatedDiffuseMaterial::Create: each
    falls back to `roughness`) -> the canonical plastic's (alpha, alpha_u, alpha_v). The canonical plastic is
    isotropic: equal alphas are its alpha (alpha_u/alpha_v not set); unequal ones give alpha their geometric mean
    sqrt(au av) and stay in alpha_u/alpha_v for a target that has both (pbrt-v4), stated in a Note (a single-alpha
    target reports the approximation: isotropic_out); a texture in either makes alpha that one (u first), reported."""
    au, uwhy = _as_alpha(u, remap)
    av, vwhy = _as_alpha(v, remap)
    notes = [w for w in dict.fromkeys((uwhy, vwhy)) if w]
    if is_texture(au) or is_texture(av):
        if au == av:
            return Approx((au, None, None), notes[0]) if notes else (au, None, None)
        alpha = au if is_texture(au) else av
        notes.append(f"a textured u or v roughness: alpha is {'u' if alpha is au else 'v'}'s "
                     f"({alpha['texture']!r}); both kept as alpha_u/alpha_v")
        return Approx((alpha, au, av), "; ".join(notes))
    au_f, av_f = float(np.asarray(au).reshape(-1)[0]), float(np.asarray(av).reshape(-1)[0])
    if au_f == av_f:
        return Approx((au_f, None, None), "; ".join(notes)) if notes else (au_f, None, None)
    g = float(np.sqrt(au_f * av_f))
    note = (f"u and v alphas {au_f:g} and {av_f:g} differ: both kept as alpha_u/alpha_v, and alpha is their "
            f"geometric mean {g:g} for a target with a single alpha")
    return Approx((g, au_f, av_f), "; ".join(notes + [note])) if notes else Note((g, au_f, av_f), note)


@converter(inverse="pbrt_v4.roughness.alphas_to_pbrt4_u")
def pbrt4_u_to_alphas(u: Any, v: Any = None, roughness: Any = 0.0, remap: bool | None = True) -> Any:
    """pbrt-v4 coateddiffuse `uroughness` (with its `vroughness`, else `roughness`) -> (alpha, alpha_u, alpha_v).

    Domain: roughness >= 0 numbers or textures (negative ones clamped to 0, reported): equal alphas give one alpha,
    exact; unequal ones their geometric mean as alpha with alpha_u/alpha_v kept, reported (`_fold_uv`)."""
    return _fold_uv(u, v if v is not None else roughness, remap)


@converter(inverse="pbrt_v4.roughness.alphas_to_pbrt4_v")
def pbrt4_v_to_alphas(v: Any, u: Any = None, roughness: Any = 0.0, remap: bool | None = True) -> Any:
    """pbrt-v4 coateddiffuse `vroughness` (with its `uroughness`, else `roughness`) -> (alpha, alpha_u, alpha_v).

    Domain: as pbrt_v4.roughness.pbrt4_u_to_alphas, with the axes' roles swapped."""
    return _fold_uv(u if u is not None else roughness, v, remap)


@converter(inverse=pbrt4_u_to_alphas)
def alphas_to_pbrt4_u(alpha: Any, alpha_u: Any = None, alpha_v: Any = None, _other: Any = None,
                      _roughness: Any = None, remap: bool | None = True, *_: Any) -> Any:
    """(alpha, alpha_u, alpha_v) -> pbrt-v4 `uroughness`: alpha_u (alpha when absent) as pbrt_v4.roughness.alpha_to_pbrt4
    with the written remaproughness (the rule's third native argument; the other two are the import's fallbacks).

    Domain: as pbrt_v4.roughness.alpha_to_pbrt4; round trip with pbrt4_u_to_alphas 1e-14 relative."""
    return alpha_to_pbrt4(alpha_u if alpha_u is not None else alpha, remap)


@converter(inverse=pbrt4_v_to_alphas)
def alphas_to_pbrt4_v(alpha: Any, alpha_u: Any = None, alpha_v: Any = None, _other: Any = None,
                      _roughness: Any = None, remap: bool | None = True, *_: Any) -> Any:
    """(alpha, alpha_u, alpha_v) -> pbrt-v4 `vroughness`: alpha_v (alpha when absent) as pbrt_v4.roughness.alpha_to_pbrt4
    with the written remaproughness (the rule's third native argument).

    Domain: as pbrt_v4.roughness.alpha_to_pbrt4; round trip with pbrt4_v_to_alphas 1e-14 relative."""
    return alpha_to_pbrt4(alpha_v if alpha_v is not None else alpha, remap)
