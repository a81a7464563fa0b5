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
  Kd/pi (1 - S(wi.h)) exp(-tau (1/mu_i + 1/mu_o)), S the Schlick Fresnel of Ks at the half vector and tau = ka d
  the coat absorption (CoatingAbsorption in slg/materials/material.cpp): albedo Kd (1-Ks) P(tau), P(0) = 1 - Q,
  Q = (1/pi^2) int int (1 - wi.h)^5 mu_i mu_o dwi dwo (`schlick_q`, 0.0036845).

glossy2 has no grazing falloff of its own, but its coat absorption exp(-tau/mu) per direction is one: the tau
whose falloff best matches (cosine-weighted least squares of the normalised directional albedos) FresnelBlend's
1 - (1 - mu/2)^5 (`fresnelblend_tau`, 0.226) or a plastic's T(mu) (`plastic_tau`, 0.03-0.09) is what we write.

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
    return 1.0 - schlick_albedo(0.0)


@lru_cache(maxsize=1)
def _schlick_kernel() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes mu, weights w on [0, 1] and M_ij = int_0^pi (1 - (1 - wi.h)^5) dphi at (mu_i, mu_j)."""
    mu, w = gauss_legendre(128)
    phi, wp = gauss_legendre(128, 0.0, math.pi)
    s = np.sqrt(1.0 - mu * mu)
    cos_io = mu[:, None, None] * mu[None, :, None] + s[:, None, None] * s[None, :, None] * np.cos(phi)[None, None]
    c_h = np.sqrt(np.clip(0.5 * (1.0 + cos_io), 0.0, 1.0))
    return mu, w, np.einsum("ijk,k->ij", 1.0 - (1.0 - c_h) ** 5, wp)


def schlick_albedo(tau: float | np.ndarray) -> float | np.ndarray:
    """P(tau) = (1/pi^2) int int (1 - (1 - wi.h)^5) exp(-tau (1/mu_i + 1/mu_o)) mu_i mu_o dwi dwo: glossy2's diffuse
    albedo per unit Kd (1 - Ks) under a coat absorption tau = ka d (P(0) = 1 - Q); per element of an array."""
    mu, w, m = _schlick_kernel()
    t = np.asarray(tau, dtype=float)
    wm = w * mu * np.exp(-t.reshape(-1, 1) / mu)  # (T, N)
    out = 4.0 / math.pi * np.einsum("ti,ij,tj->t", wm, m, wm)
    return float(out[0]) if t.ndim == 0 else out.reshape(t.shape)


def max_tau(albedo: float) -> float:
    """The largest tau with P(tau) >= albedo (P falls from 1 - Q at 0 to 0): the most coat absorption a glossy2 Kd
    <= 1 can carry and still reach a diffuse albedo `albedo` per unit (1 - Ks); 0 when even tau 0 cannot."""
    if albedo >= schlick_albedo(0.0):
        return 0.0
    if albedo <= 0.0:
        return math.inf
    lo, hi = 0.0, 1.0
    while schlick_albedo(hi) > albedo:
        lo, hi = hi, 2.0 * hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if schlick_albedo(mid) >= albedo else (lo, mid)
    return lo


def _falloff_tau(shape: np.ndarray, mu: np.ndarray, w: np.ndarray) -> float:
    """The tau >= 0 whose exp(-tau/mu), normalised to a cosine-weighted mean of 1, is closest to `shape` (sampled
    at the Gauss-Legendre nodes mu, w of [0, 1]) in cosine-weighted least squares: a golden-section search."""
    def norm(f: np.ndarray) -> np.ndarray:
        return f / (2.0 * np.sum(f * mu * w))

    target = norm(shape)

    def err(t: float) -> float:
        return float(np.sum(w * mu * (norm(np.exp(-t / mu)) - target) ** 2))

    lo, hi, g = 0.0, 2.0, (math.sqrt(5.0) - 1.0) / 2.0
    a, b = hi - g * (hi - lo), lo + g * (hi - lo)
    fa, fb = err(a), err(b)
    for _ in range(80):
        if fa < fb:
            hi, b, fb = b, a, fa
            a = hi - g * (hi - lo)
            fa = err(a)
        else:
            lo, a, fa = a, b, fb
            b = lo + g * (hi - lo)
            fb = err(b)
    t = 0.5 * (lo + hi)
    return t if err(t) < err(0.0) else 0.0


@lru_cache(maxsize=1)
def fresnelblend_tau() -> float:
    """The glossy2 coat absorption whose grazing falloff best matches FresnelBlend's 1 - (1 - mu/2)^5 (0.226)."""
    mu, w = gauss_legendre(256)
    return _falloff_tau(1.0 - (1.0 - mu / 2.0) ** 5, mu, w)


def plastic_tau(eta: float, alpha: float = 0.0, distribution: str = "ggx") -> float:
    """The glossy2 coat absorption whose grazing falloff best matches a plastic coat's transmittance T(mu)
    (the shape of its diffuse lobe per direction); 0 for no coat (eta 1, smooth)."""
    return _plastic_tau(float(eta), float(alpha), str(distribution), _quadrature())


@lru_cache(maxsize=256)
def _plastic_tau(eta: float, alpha: float, distribution: str, quadrature: float) -> float:
    n_mu, n_u, n_phi = (max(4, round(n * quadrature)) for n in (_N_MU, _N_U, _N_PHI))
    mu, w = gauss_legendre(max(n_mu, _N_MU))
    if alpha <= 0.0:
        if eta == 1.0:
            return 0.0
        t = 1.0 - fresnel(mu, eta)
    else:
        t = _rough(mu, eta, alpha, distribution, True, n_u, n_phi)
    return _falloff_tau(np.maximum(t, 0.0), mu, w)


def lobe_factor(model: str, tau: float = 0.0) -> float:
    """Albedo of a stand-in's diffuse lobe per unit Kd (1 - Ks): `fresnelblend` (pbrt-v3) or `schlick` (Lux) under
    a coat absorption tau."""
    return AS_FACTOR if model == "fresnelblend" else schlick_albedo(float(tau))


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


def schlick_to_fresnelblend(tau: float = 0.0) -> float:
    """K = P(tau) / (23/28): a Schlick-coat (glossy2) Kd under coat absorption tau is a canonical FresnelBlend Kd
    of K times it with the same diffuse albedo for the same Ks (1.21290 with no absorption; docs/canonical.md 6.4)."""
    return lobe_factor("schlick", tau) / lobe_factor("fresnelblend")


def _scale_kd(kd: Any, factor: float | np.ndarray, what: str) -> Any:
    """A constant Kd times `factor`, clamped to [0, 1] (reported); a texture kept, reported (a converter makes
    no textures)."""
    c = channels(kd)
    if c is None:
        if isinstance(kd, dict) and "texture" in kd:
            return Approx(kd, f"a textured Kd is kept as it is: {what} is not applied to it")
        return kd
    out = c * factor
    clipped = np.clip(out, 0.0, None)
    if np.any(clipped != out):
        return Approx(constant_like(clipped, kd), f"{what}: negative Kd clamped to 0")
    return constant_like(clipped, kd)


def _tau_value(tau: np.ndarray) -> Any:
    """A coat absorption as a canonical value: a number when grey, else RGB."""
    return float(tau[0]) if np.ptp(tau) == 0.0 else {"rgb": [float(x) for x in np.broadcast_to(tau, 3)]}


def _numbers(v: Any) -> np.ndarray | None:
    """A constant as channels: a number, an RGB value or a native list of 1 or 3 numbers (an argument read
    as the file gives it); None for anything else (a texture)."""
    c = channels(v)
    if c is None and isinstance(v, (list, tuple)) and len(v) in (1, 3) and all(
            isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
        c = np.asarray(v, dtype=float)
    return c


def _coat_tau(ka: Any, d: Any) -> tuple[np.ndarray, str]:
    """tau = clamp(ka, 0, 1) x d per channel, as LuxCore and Lux apply it (0 unless d > 0); a textured ka or d is
    taken as no absorption, with the reason."""
    ka_c = np.array([0.0]) if ka is None else _numbers(ka)
    d_c = np.array([0.0]) if d is None else _numbers(d)
    if ka_c is None or d_c is None:
        return np.array([0.0]), "a textured coat absorption (ka, d) is not converted: read as none"
    depth = float(d_c[0])
    if not depth > 0.0 or not math.isfinite(depth):
        return np.zeros_like(ka_c), ""
    return np.clip(ka_c, 0.0, 1.0) * depth, ""


def _albedo_factor(tau: np.ndarray) -> np.ndarray:
    """P(tau) / (23/28) per channel: a glossy2 Kd under coat absorption tau times this is the canonical
    (FresnelBlend) Kd with the same diffuse albedo."""
    return np.array([schlick_albedo(float(t)) for t in tau]) / AS_FACTOR


def _kd_times(kd: Any, factor: np.ndarray) -> tuple[Any, str]:
    """Kd x the per-channel factor between glossy2's and FresnelBlend's diffuse albedo (a number becomes RGB when
    the factor is coloured), with the reason when it is not exact (`_scale_kd`)."""
    c = channels(kd)
    if c is not None and factor.size > c.size:
        kd = {"rgb": [float(x) for x in np.broadcast_to(c, 3)]}
    shown = f"{factor[0]:.5f}" if np.ptp(factor) == 0.0 else str(np.round(factor, 5).tolist())
    out = _scale_kd(kd, factor, f"glossy2's diffuse albedo under coat absorption tau is P(tau) Kd (1-Ks), "
                                f"FresnelBlend's 23/28 Kd (1-Ks): x {shown}")
    return (out.value, out.reason) if isinstance(out, Approx) else (out, "")


@converter(inverse="common.plastic_fit.kd_to_schlick")
def schlick_kd(kd: Any, ka: Any = None, d: Any = None, *_: Any) -> Any:
    """LuxCore glossy2 / Lux glossy (kd, ka, d) -> the canonical substrate's (diffuse_reflectance, coat_absorption):
    the FresnelBlend Kd with the same diffuse albedo, Kd x P(tau)/(23/28) (x 1.21290 with no absorption), and
    tau = clamp(ka, 0, 1) d (glossy2's base is Kd/pi (1 - Schlick(ks, wi.h)) exp(-tau (1/mu_i + 1/mu_o)),
    FresnelBlend's albedo 23/28 Kd (1 - Ks): slg/materials/glossy2.cpp and material.cpp CoatingAbsorption,
    pbrt-v3 src/core/reflection.cpp).

    Domain: kd a number or RGB >= 0: exact (the albedo; the lobe's angular shape differs, which the rule's
    approximate entry says); negative parts clamped to 0, reported; a texture kept, reported; spectra pass. ka a
    number or RGB (clamped to [0, 1] as LuxCore does), d a number (no absorption unless > 0); a textured ka or d is
    read as no absorption, reported. Round trip with kd_to_schlick 1e-12 relative."""
    tau, why = _coat_tau(ka, d)
    value, reason = _kd_times(kd, _albedo_factor(tau))
    reason = "; ".join(r for r in (reason, why) if r)
    result = (value, _tau_value(tau))
    return Approx(result, reason) if reason else result


@converter(inverse=schlick_kd)
def kd_to_schlick(kd: Any, tau: Any = None, *_: Any) -> Any:
    """The canonical substrate's (diffuse_reflectance, coat_absorption) -> a glossy2 / Lux glossy Kd with the same
    diffuse albedo under the coat absorption written (`coat_ka`, `coat_d`): x (23/28)/P(tau), clamped to 1
    (reported). With no coat_absorption (a pbrt-v3 substrate) tau is `stand_in_tau(kd)`: `fresnelblend_tau`, whose
    exp(-tau/mu) falloff stands in for FresnelBlend's 1 - (1 - mu/2)^5, or less where Kd would pass 1 (reported).

    Domain: kd a number or RGB: exact inside the range that stays <= 1; above, clamped to 1 (glossy2 refuses nothing
    but a Kd above 1 reflects more than it receives), reported; a texture kept, reported. tau None, a number or RGB
    >= 0. Round trip with schlick_kd 1e-12."""
    t, why = _export_tau(tau, kd)
    value, reason = _kd_times(kd, 1.0 / _albedo_factor(t))
    c = channels(value)
    if c is not None and np.any(c > 1.0 + 1e-12):
        value = constant_like(np.minimum(c, 1.0), value)
        reason = "; ".join(r for r in (reason, f"Kd {np.round(c, 4).tolist()} clamped to 1") if r)
    reason = "; ".join(r for r in (why, reason) if r)
    return Approx(value, reason) if reason else value


def stand_in_tau(kd: Any) -> float:
    """The coat absorption that stands in for FresnelBlend's falloff under a canonical Kd: `fresnelblend_tau`, less
    where the glossy2 Kd that keeps the albedo would pass 1 (`max_tau`); 0 for a Kd that is not a constant."""
    c = channels(kd)
    if c is None:
        return 0.0
    return min(fresnelblend_tau(), max_tau(AS_FACTOR * float(np.max(np.clip(c, 0.0, None)))))


def _export_tau(tau: Any, kd: Any) -> tuple[np.ndarray, str]:
    """The coat absorption to write: the canonical one, or FresnelBlend's stand-in when there is none."""
    if tau is None:
        t = stand_in_tau(kd)
        if t <= 0.0:
            return np.array([0.0]), ""
        bound = "" if t == fresnelblend_tau() else f", less than the best fit {fresnelblend_tau():.4f} to keep Kd <= 1"
        return np.array([t]), (f"FresnelBlend's diffuse falloff 1 - (1 - mu/2)^5 per direction as glossy2's coat "
                               f"absorption exp(-{t:.4f}/mu) (least squares, cosine-weighted{bound}; "
                               f"transpiler/converters/common/plastic_fit.py)")
    c = channels(tau)
    if c is None:
        return np.array([0.0]), "a coat absorption that is not a constant is not written"
    return np.clip(np.where(np.isfinite(c), c, 0.0), 0.0, None), ""


@converter
def coat_ka(tau: Any = None, kd: Any = None, *_: Any) -> Any:
    """glossy2 / Lux glossy `ka` for the canonical coat_absorption tau (FresnelBlend's stand-in for the canonical
    Kd when None, `stand_in_tau`): tau
    itself when it is at most 1, else tau / max(tau) (`coat_d` writes the depth); None (not written) for none.

    Domain: tau None, a number or RGB >= 0 (negative or non-finite parts as 0), kd any canonical Kd; exact:
    ka x d = tau."""
    t, _ = _export_tau(tau, kd)
    top = float(np.max(t))
    if top <= 0.0:
        return None
    return _tau_value(t if top <= 1.0 else t / top)


@converter
def coat_d(tau: Any = None, kd: Any = None, *_: Any) -> Any:
    """glossy2 / Lux glossy `d` for the canonical coat_absorption tau: 1, or max(tau) above 1 (`coat_ka`); None
    (not written) for none.

    Domain: as coat_ka; exact."""
    t, _ = _export_tau(tau, kd)
    top = float(np.max(t))
    if top <= 0.0:
        return None
    return 1.0 if top <= 1.0 else top
