"""The diffuse albedo of Mitsuba's layered plastic and of the FresnelBlend-family models that stand in for it.

A canonical `plastic` (Mitsuba 3 src/bsdfs/plastic.cpp, roughplastic.cpp) has the diffuse lobe

    f_d(i, o) = rho' T(mu_i) T(mu_o) / (pi eta^2),   rho' = rho / (1 - F_int [x rho if nonlinear])

with T the transmittance of the interface (1 - F(mu, eta) when smooth; for roughplastic the rough
transmittance: the mean over visible normals m of (1 - F(wi.m, eta)) G1(wt, m), wt refracted) and F_int the
internal diffuse reflectance (smooth: 2 int F(mu, 1/eta) mu dmu; rough: Mitsuba 3 takes 2 x the mean of
R(mu, 1/eta) mu over 64 equally spaced mu in [0, 1], R the rough reflectance). Its cosine-weighted
hemispherical-hemispherical albedo is

    A_plastic = rho' Tbar^2 / eta^2,   Tbar = 2 int_0^1 T(mu) mu dmu.

The stand-ins' diffuse lobes and their albedos, with Ks the normal-incidence reflectance they are given:
- pbrt-v3 FresnelBlend (src/core/reflection.cpp, Ashikhmin-Shirley):
  28/(23 pi) Kd (1-Ks)(1-(1-mu_i/2)^5)(1-(1-mu_o/2)^5), albedo (23/28) Kd (1-Ks) (exactly: the mean of
  1-(1-mu/2)^5 is 23/28).
- LuxCore glossy2 and Lux 1.x glossy (slg/materials/glossy2.cpp, core/reflection/bsdf/schlickbsdf.cpp):
  Kd/pi (1 - S(wi.h)), S the Schlick Fresnel of Ks at the half vector: albedo Kd (1-Ks)(1-Q),
  Q = (1/pi^2) int int (1 - wi.h)^5 mu_i mu_o dwi dwo (`schlick_q`, about 0.0212).

Everything is a vectorised numpy quadrature (Gauss-Legendre), cached per (eta, alpha, distribution).
"""
from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import numpy as np

from ... import accuracy
from .. import Approx, converter


AS_FACTOR = 23.0 / 28.0  # hemispherical albedo of the Ashikhmin-Shirley diffuse lobe per unit Kd (1 - Ks)


_N_MU = 64  # Gauss-Legendre nodes in mu for Tbar


_N_U, _N_PHI = 96, 48  # nodes over the microfacet normal (slope-CDF u, azimuth phi in [0, pi])


_MI_RES = 64  # Mitsuba 3's MI_ROUGH_TRANSMITTANCE_RES (roughplastic.cpp)


def gauss_legendre(n: int, a: float = 0.0, b: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (b - a) * x + 0.5 * (b + a), 0.5 * (b - a) * w


def fresnel(cos_i: np.ndarray, eta: float) -> np.ndarray:
    """Unpolarised dielectric Fresnel reflectance for cos_i >= 0 and relative IOR eta (1 inside TIR)."""
    c = np.clip(cos_i, 0.0, 1.0)
    sin2_t = (1.0 - c * c) / (eta * eta)
    cos_t = np.sqrt(np.clip(1.0 - sin2_t, 0.0, None))
    rs = (c - eta * cos_t) / np.maximum(c + eta * cos_t, 1e-300)
    rp = (eta * c - cos_t) / np.maximum(eta * c + cos_t, 1e-300)
    return np.where(sin2_t >= 1.0, 1.0, 0.5 * (rs * rs + rp * rp))


def _tan2(v_z: np.ndarray) -> np.ndarray:
    z2 = np.maximum(v_z * v_z, 1e-300)
    return np.clip(1.0 - z2, 0.0, None) / z2


def _g1(tan2: np.ndarray, alpha: float, distribution: str) -> np.ndarray:
    """Smith's G1 for a direction with tan^2(theta) = tan2 (Mitsuba 3's forms: exact GGX, rational Beckmann)."""
    t = alpha * alpha * tan2
    if distribution == "beckmann":
        a = 1.0 / np.sqrt(np.maximum(t, 1e-300))
        g = np.where(a >= 1.6, 1.0, (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a))
    else:
        g = 2.0 / (1.0 + np.sqrt(1.0 + t))
    return np.where(t == 0.0, 1.0, g)


def _rough(mu: np.ndarray, eta: float, alpha: float, distribution: str, transmit: bool,
           n_u: int = _N_U, n_phi: int = _N_PHI) -> np.ndarray:
    """Rough transmittance (transmit) or reflectance of an interface of relative IOR eta at cos theta_i = mu:
    E over visible normals m of (1-F)(wi.m) G1(wt, m), or of F(wi.m) G1(wr, m) with wr above the surface.
    D cos(theta_m) dm is sampled through the slope CDF u (GGX tan^2 = a^2 u/(1-u), Beckmann -a^2 ln(1-u)), so
    the integrand is the visible-normal weight G1(wi, m)(wi.m)^+ / (mu cos theta_m) times the term."""
    t, wu = gauss_legendre(n_u)  # u = 1 - (1-t)^3 puts nodes into GGX's long tail (u -> 1)
    u, wu = 1.0 - (1.0 - t) ** 3, wu * 3.0 * (1.0 - t) ** 2
    phi, wphi = gauss_legendre(n_phi, 0.0, math.pi)
    tan2_m = alpha * alpha * (-3.0 * np.log1p(-t) if distribution == "beckmann" else u / (1.0 - t) ** 3)
    cm = 1.0 / np.sqrt(1.0 + tan2_m)
    sm = np.sqrt(1.0 - cm * cm)
    m = np.stack(np.broadcast_arrays(sm[:, None] * np.cos(phi)[None], sm[:, None] * np.sin(phi)[None],
                                     cm[:, None]), axis=-1)  # (U, P, 3)
    mu = np.asarray(mu, dtype=float)[:, None, None]  # (M, 1, 1)
    wi = np.stack([np.sqrt(np.clip(1.0 - mu * mu, 0.0, None)), np.zeros_like(mu), mu], axis=-1)  # (M, 1, 1, 3)
    c = np.sum(wi * m[None], axis=-1)  # wi.m, (M, U, P)
    front = c > 0.0
    cp = np.where(front, c, 0.0)
    f = fresnel(cp, eta)
    mz = m[None, ..., 2]
    if transmit:
        sin2_t = (1.0 - cp * cp) / (eta * eta)
        cos_t = np.sqrt(np.clip(1.0 - sin2_t, 0.0, None))
        wo_z = -wi[..., 2] / eta + (cp / eta - cos_t) * mz  # refracted: -wi/eta + (c/eta - cos_t) m
        term = (1.0 - f) * _g1(_tan2(wo_z), alpha, distribution)
        ok = front & (wo_z < 0.0) & (sin2_t < 1.0)
    else:
        wo_z = 2.0 * cp * mz - wi[..., 2]
        term = f * _g1(_tan2(wo_z), alpha, distribution)
        ok = front & (wo_z > 0.0)
    vis = _g1(_tan2(mu), alpha, distribution) * cp / (mu * mz)
    val = np.where(ok, vis * term, 0.0)
    return np.einsum("mup,u,p->m", val, wu, wphi) / math.pi


def _quadrature() -> float:
    """The node-count multiplier of the running conversion (accuracy knob fit.quadrature, default 1)."""
    return float(accuracy.value("fit.quadrature"))


@lru_cache(maxsize=256)
def interface(eta: float, alpha: float = 0.0, distribution: str = "ggx", quadrature: float = 1.0) -> tuple[float, float]:
    """(Tbar, 1 - F_int) of a plastic's coat: Tbar = 2 int T(mu) mu dmu, F_int as Mitsuba 3 computes it
    (smooth: the exact integral 2 int F(mu, 1/eta) mu dmu, taken as Tbar/eta^2 by reciprocity; rough: Mitsuba 3's
    2 x mean over 64 equally spaced mu). Smooth eta 1 is no coat: (1, 1)."""
    n_mu, n_u, n_phi = (max(4, round(n * quadrature)) for n in (_N_MU, _N_U, _N_PHI))
    if alpha <= 0.0:
        # The smooth coat is a 1-D integral that costs nothing: never fewer than the full 64 nodes.
        mu, w = gauss_legendre(max(n_mu, _N_MU))
        tbar = float(2.0 * np.sum((1.0 - fresnel(mu, eta)) * mu * w))
        return tbar, tbar / (eta * eta)
    mu, w = gauss_legendre(n_mu)
    tbar = float(2.0 * np.sum(_rough(mu, eta, alpha, distribution, True, n_u, n_phi) * mu * w))
    mu_mi = np.maximum(1e-6, np.linspace(0.0, 1.0, _MI_RES))
    f_int = float(2.0 * np.mean(_rough(mu_mi, 1.0 / eta, alpha, distribution, False, n_u, n_phi) * mu_mi))
    return tbar, 1.0 - f_int


def plastic_albedo(rho: Any, eta: float, alpha: float = 0.0, distribution: str = "ggx",
                   nonlinear: bool = False) -> np.ndarray:
    """Hemispherical-hemispherical albedo of a plastic's diffuse lobe, per channel of rho."""
    rho = np.asarray(rho, dtype=float)
    tbar, one_minus_fint = interface(float(eta), float(alpha), str(distribution), _quadrature())
    denom = (1.0 - (1.0 - one_minus_fint) * rho) if nonlinear else one_minus_fint
    return rho * tbar * tbar / (eta * eta * denom)


def plastic_rho(albedo: Any, eta: float, alpha: float = 0.0, distribution: str = "ggx",
                nonlinear: bool = False) -> np.ndarray:
    """The rho whose plastic diffuse albedo is `albedo` (the inverse of plastic_albedo)."""
    a = np.asarray(albedo, dtype=float)
    tbar, one_minus_fint = interface(float(eta), float(alpha), str(distribution), _quadrature())
    k = tbar * tbar / (eta * eta)
    if nonlinear:  # a = k rho / (1 - F rho)  ->  rho = a / (k + a F)
        return a / (k + a * (1.0 - one_minus_fint))
    return a * one_minus_fint / k


@lru_cache(maxsize=1)
def schlick_q() -> float:
    """Q = (1/pi^2) int int (1 - wi.h)^5 mu_i mu_o dwi dwo: the part of the cosine-weighted albedo the Schlick
    factor (1 - S) of LuxCore's glossy2 removes beyond (1 - Ks)."""
    mu, w = gauss_legendre(128)
    phi, wp = gauss_legendre(128, 0.0, math.pi)
    s = np.sqrt(1.0 - mu * mu)
    cos_io = mu[:, None, None] * mu[None, :, None] + s[:, None, None] * s[None, :, None] * np.cos(phi)[None, None]
    c_h = np.sqrt(np.clip(0.5 * (1.0 + cos_io), 0.0, 1.0))
    return float(4.0 / math.pi * np.einsum("ijk,i,j,k->", (1.0 - c_h) ** 5, w * mu, w * mu, wp))


def lobe_factor(model: str) -> float:
    """Albedo of a stand-in's diffuse lobe per unit Kd (1 - Ks): `fresnelblend` (pbrt-v3) or `schlick` (Lux)."""
    return AS_FACTOR if model == "fresnelblend" else 1.0 - schlick_q()


def channels(v: Any) -> np.ndarray | None:
    """A constant reflectance as an array (a number gives one channel); None for textures and spectra."""
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return np.array([float(v)])
    if isinstance(v, dict) and "rgb" in v and len(v) == 1:
        return np.asarray(v["rgb"], dtype=float)
    return None


def constant_like(a: np.ndarray, like: Any) -> Any:
    """Channels back as the kind of value `like` was (a number stays a number)."""
    vals = [float(x) for x in a]
    if isinstance(like, dict) or len(vals) > 1:
        return {"rgb": vals if len(vals) > 1 else vals * 3}
    return vals[0]


def schlick_to_fresnelblend() -> float:
    """K = (1 - Q) / (23/28): a Schlick-coat (glossy2) Kd is a canonical FresnelBlend Kd of K times it with the
    same diffuse albedo for the same Ks (docs/canonical.md 6.4)."""
    return lobe_factor("schlick") / lobe_factor("fresnelblend")


def _scale_kd(kd: Any, factor: float, what: str) -> Any:
    """A constant Kd times `factor`, clamped to [0, 1] (reported); a texture kept, reported (a converter makes
    no textures)."""
    c = channels(kd)
    if c is None:
        if isinstance(kd, dict) and "texture" in kd:
            return Approx(kd, f"a textured Kd is kept as it is: {what} (x {factor:.5f}) is not applied to it")
        return kd
    out = c * factor
    clipped = np.clip(out, 0.0, None)
    if np.any(clipped != out):
        return Approx(constant_like(clipped, kd), f"{what}: negative Kd clamped to 0")
    return constant_like(clipped, kd)


@converter(inverse="common.plastic_fit.kd_to_schlick")
def schlick_kd(kd: Any, *_: Any) -> Any:
    """LuxCore glossy2 / Lux glossy Kd -> the canonical substrate's FresnelBlend Kd with the same diffuse albedo:
    x K = (1 - Q)/(23/28) = 1.21290 (glossy2's diffuse Kd/pi (1 - Schlick(Ks, wi.h)), albedo (1 - Q) Kd (1 - Ks);
    FresnelBlend's 23/28 Kd (1 - Ks): slg/materials/glossy2.cpp, pbrt-v3 src/core/reflection.cpp).

    Domain: a number or RGB >= 0: exact (the albedo; the angular shape of the lobe differs, which the rule's
    approximate entry says); negative parts clamped to 0, reported; a texture kept, reported; spectra pass.
    Round trip with kd_to_schlick 1e-12 relative."""
    return _scale_kd(kd, schlick_to_fresnelblend(), "glossy2's diffuse albedo is 1.21290 x FresnelBlend's")


@converter(inverse=schlick_kd)
def kd_to_schlick(kd: Any, *_: Any) -> Any:
    """The canonical substrate's FresnelBlend Kd -> a glossy2 / Lux glossy Kd with the same diffuse albedo:
    x 1/K = 0.82447, clamped to 1 (reported).

    Domain: a number or RGB: exact inside [0, K]; above, clamped to 1 (glossy2 refuses nothing but a Kd above 1
    reflects more than it receives), reported; a texture kept, reported. Round trip with schlick_kd 1e-12."""
    out = _scale_kd(kd, 1.0 / schlick_to_fresnelblend(), "glossy2's diffuse albedo is 1.21290 x FresnelBlend's")
    value, reason = (out.value, out.reason) if isinstance(out, Approx) else (out, "")
    c = channels(value)
    if c is not None and np.any(c > 1.0 + 1e-12):
        return Approx(constant_like(np.minimum(c, 1.0), value), "; ".join(
            r for r in (reason, f"Kd {np.round(c, 4).tolist()} clamped to 1") if r))
    return out
