"""A layered plastic written as a FresnelBlend-family substrate keeps its diffuse albedo
(fallbacks.materials.plastic_to_substrate for pbrt-v3, fallbacks.materials.plastic_to_glossy2 for LuxCore and Lux 1.x,
fallbacks.materials.substrate_to_plastic back; transpiler/converters/common/plastic_fit.py).

The expected values are computed here by other quadratures than the module's Gauss-Legendre rules
(scipy.integrate.quad, a midpoint rule), with a Fresnel function of the test's own. The render check
draws a rough plastic sphere under a constant environment with LuxCore from our LuxCore output and with
Mitsuba 3 from our Mitsuba 3 output: each pixel is then the BSDF's directional albedo at its view angle,
and the sphere's mean their cosine-weighted mean, the quantity the fit matches."""
from __future__ import annotations

import copy
import math
import re

import numpy as np
import pytest

from transpiler import converters
from transpiler.converters import unwrap
from transpiler.converters.common import plastic_fit

converters.load_all()
integrate = pytest.importorskip("scipy.integrate")

ETA = 1.49 / 1.000277  # Mitsuba's default polypropylene / air


def fb(name):
    return converters.get(f"fallbacks.materials.{name}").func


def plastic(**params):
    p = {"diffuse_reflectance": {"rgb": [0.1, 0.2, 0.5]}, "specular_reflectance": 1.0, "int_ior": 1.49,
         "ext_ior": 1.000277, "alpha": 0.0, "distribution": "ggx", "nonlinear": False}
    p.update(params)
    return {"class": "material", "type": "plastic", "id": "p", "params": p}


def fresnel(c: float, eta: float) -> float:
    """Unpolarised Fresnel reflectance, written from the Fresnel equations in terms of the angles."""
    s_t = math.sqrt(max(0.0, 1.0 - c * c)) / eta
    if s_t >= 1.0:
        return 1.0
    ti, tt = math.acos(c), math.asin(s_t)
    if ti == 0.0:
        return ((eta - 1.0) / (eta + 1.0)) ** 2
    return 0.5 * (math.sin(ti - tt) ** 2 / math.sin(ti + tt) ** 2 + math.tan(ti - tt) ** 2 / math.tan(ti + tt) ** 2)


def quad(f, a=0.0, b=1.0, points=None):
    return integrate.quad(f, a, b, points=points, epsabs=1e-13, epsrel=1e-12, limit=200)[0]


def smooth_albedo(rho: float, eta: float, nonlinear: bool = False) -> float:
    """rho Tbar^2 / (eta^2 (1 - F_int [rho])), both hemispherical Fresnel moments by scipy quad."""
    tbar = 2.0 * quad(lambda mu: (1.0 - fresnel(mu, eta)) * mu)
    crit = math.sqrt(max(0.0, 1.0 - 1.0 / eta ** 2))
    f_int = 2.0 * quad(lambda mu: fresnel(mu, 1.0 / eta) * mu, points=[crit] if 0 < crit < 1 else None)
    return rho * tbar ** 2 / (eta ** 2 * (1.0 - f_int * (rho if nonlinear else 1.0)))


def as_factor() -> float:
    s = 2.0 * quad(lambda mu: (1.0 - (1.0 - mu / 2.0) ** 5) * mu)
    return 28.0 / 23.0 * s * s


def schlick_q_midpoint(n: int = 240) -> float:
    """(1/pi^2) int int (1 - wi.h)^5 mu_i mu_o dwi dwo by a midpoint rule in (mu_i, mu_o, phi)."""
    mu = (np.arange(n) + 0.5) / n
    s = np.sqrt(1.0 - mu * mu)
    total = 0.0
    for phi in (np.arange(2 * n) + 0.5) * math.pi / (2 * n):
        cos_io = mu[:, None] * mu[None] + s[:, None] * s[None] * math.cos(phi)
        c_h = np.sqrt(0.5 * (1.0 + cos_io))
        total += float(np.sum((1.0 - c_h) ** 5 * mu[:, None] * mu[None]))
    return 4.0 / math.pi * total * (1.0 / n) ** 2 * (math.pi / (2 * n))


def test_the_lobe_factors_by_other_quadratures():
    assert plastic_fit.AS_FACTOR == pytest.approx(as_factor(), abs=1e-12)
    assert plastic_fit.schlick_q() == pytest.approx(schlick_q_midpoint(), abs=2e-6)
    assert plastic_fit.schlick_q() == pytest.approx(0.0036845, abs=1e-6)


@pytest.mark.parametrize("eta, nonlinear", [(ETA, False), (1.5, True), (1.33, False), (2.4, True), (100.0, False)])
def test_smooth_plastic_albedo_by_scipy(eta, nonlinear):
    for rho in (0.0, 0.1, 0.5, 1.0):
        assert float(plastic_fit.plastic_albedo(rho, eta, 0.0, "ggx", nonlinear)) == pytest.approx(
            smooth_albedo(rho, eta, nonlinear), rel=1e-9, abs=1e-12)


#: A glossy2 Kd is a canonical (FresnelBlend) Kd of K times it with the same diffuse albedo.
K = (1 - plastic_fit.schlick_q()) / (23 / 28)


def test_kd_for_the_sample_plastic_is_exact():
    """rho (0.1, 0.2, 0.5), eta 1.49/1.000277, smooth: Kd = A(rho) / (c (1 - F0)), c = 23/28 or 1 - Q."""
    f0 = ((ETA - 1.0) / (ETA + 1.0)) ** 2
    a = np.array([smooth_albedo(r, ETA) for r in (0.1, 0.2, 0.5)])
    out, detail = fb("plastic_to_substrate")(plastic(), {})
    assert out["type"] == "substrate" and out["params"]["specular_reflectance"] == pytest.approx(f0, abs=1e-15)
    assert out["params"]["diffuse_reflectance"]["rgb"] == pytest.approx(a / (as_factor() * (1 - f0)), rel=1e-9)
    assert "diffuse albedo matched" in detail and "23/28" in detail
    out, detail = fb("plastic_to_glossy2")(plastic(), {})
    # the canonical substrate's Kd is FresnelBlend's, so it keeps the albedo whatever glossy2's coat absorption:
    # divided by K = (1 - Q)/(23/28) it is the Kd a glossy2 without absorption would need (0.9499 rho) ...
    canonical_kd = np.asarray(out["params"]["diffuse_reflectance"]["rgb"])
    assert canonical_kd / K == pytest.approx(a / ((1 - schlick_q_midpoint()) * (1 - f0)), rel=3e-6)
    assert canonical_kd[0] / K / 0.1 == pytest.approx(0.9499, abs=1e-4)
    # ... and glossy2 is written with the absorption fitted to the coat's T(mu), tau 0.0880, and Kd 1.3129 rho
    tau = out["params"]["coat_absorption"]
    assert tau == pytest.approx(plastic_fit.plastic_tau(ETA), rel=1e-12) and tau == pytest.approx(0.0880, abs=1e-4)
    written = unwrap(plastic_fit.kd_to_schlick(out["params"]["diffuse_reflectance"], tau))[0]["rgb"]
    assert np.asarray(written) == pytest.approx(a / (plastic_fit.schlick_albedo(tau) * (1 - f0)), rel=3e-6)
    assert written[0] / 0.1 == pytest.approx(1.3129, abs=1e-4)
    out, _ = fb("plastic_to_substrate")(plastic(), {})
    assert out["params"]["diffuse_reflectance"]["rgb"][0] / 0.1 == pytest.approx(1.1521, abs=1e-4)


def rough_transmittance_midpoint(mu: float, eta: float, alpha: float, n: int = 1200) -> float:
    """GGX rough transmittance by a midpoint rule over (theta_m, phi_m) in solid angle, no slope mapping:
    int D(m) G1(wi, m) (wi.m)+ / mu (1 - F(wi.m)) G1(wt, m) dm."""
    th = (np.arange(n) + 0.5) * (math.pi / 2) / n
    ph = (np.arange(n) + 0.5) * math.pi / n
    T, P = np.meshgrid(th, ph, indexing="ij")
    m = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], -1)
    wi = np.array([math.sqrt(1 - mu * mu), 0.0, mu])
    c = m @ wi
    cz = m[..., 2]
    d = alpha ** 2 / (math.pi * (cz ** 2 * (alpha ** 2 - 1) + 1) ** 2)

    def g1(z):
        t2 = (1 - z * z) / (z * z)
        return 2 / (1 + np.sqrt(1 + alpha ** 2 * t2))

    cp = np.clip(c, 0, 1)
    sin2t = (1 - cp ** 2) / eta ** 2
    cos_t = np.sqrt(np.clip(1 - sin2t, 0, None))
    rs = (cp - eta * cos_t) / (cp + eta * cos_t + 1e-300)
    rp = (eta * cp - cos_t) / (eta * cp + cos_t + 1e-300)
    f = 0.5 * (rs ** 2 + rp ** 2)
    wt_z = -mu / eta + (cp / eta - cos_t) * cz
    val = np.where((c > 0) & (wt_z < 0), d * g1(mu) * cp / mu * (1 - f) * g1(wt_z), 0.0)
    return float(np.sum(val * np.sin(T)) * (math.pi / 2 / n) * (math.pi / n) * 2)


def test_rough_transmittance_by_a_midpoint_rule():
    mus = np.array([0.15, 0.4, 0.7, 0.95])
    ours = plastic_fit._rough(mus, 1.5, 0.3, "ggx", True)
    ref = [rough_transmittance_midpoint(m, 1.5, 0.3) for m in mus]
    assert ours == pytest.approx(ref, abs=2e-5)


def test_albedo_matches_mitsuba3s_own_plastics():
    """Mitsuba 3 evaluates its plastic and roughplastic (specular_reflectance 0 leaves the diffuse lobe):
    the cosine-weighted albedo by a 32 x 32 Gauss-Legendre rule agrees within 0.4% (its transmittance is a
    64-entry table, its smooth F_int a fit)."""
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    import drjit as dr

    x, w = np.polynomial.legendre.leggauss(32)
    mu, w = 0.5 * x + 0.5, 0.5 * w
    ctx = mi.BSDFContext()
    for rho, eta, alpha, dist, nl in [(0.5, 1.5, 0.0, "ggx", False), (0.5, ETA, 0.05, "ggx", False),
                                      (0.8, 1.5, 0.1, "beckmann", True), (0.5, 1.33, 0.5, "ggx", False),
                                      (0.3, 2.5, 0.2, "beckmann", False)]:
        props = {"type": "roughplastic" if alpha else "plastic", "specular_reflectance": 0.0, "int_ior": eta,
                 "ext_ior": 1.0, "nonlinear": nl, "diffuse_reflectance": {"type": "rgb", "value": [rho] * 3}}
        if alpha:
            props.update(alpha=alpha, distribution=dist)
        bsdf = mi.load_dict(props)
        total = 0.0
        for i in range(len(mu)):
            si = dr.zeros(mi.SurfaceInteraction3f)
            si.wi = mi.Vector3f(math.sqrt(1 - mu[i] ** 2), 0.0, mu[i])
            for j in range(len(mu)):  # the diffuse lobe does not depend on the azimuth
                v = bsdf.eval(ctx, si, mi.Vector3f(-math.sqrt(1 - mu[j] ** 2), 0.0, mu[j]))[0]
                total += v * mu[i] * w[i] * w[j]
        ref = 4.0 * math.pi * total  # (1/pi) (2 pi)^2 int int f cos_o mu_i
        assert float(plastic_fit.plastic_albedo(rho, eta, alpha, dist, nl)) == pytest.approx(ref, rel=4e-3)


@pytest.mark.parametrize("model, native", [("plastic_to_substrate", "pbrt-v3"), ("plastic_to_glossy2", "luxcore")])
@pytest.mark.parametrize("alpha, rgb", [(0.0, [0.1, 0.2, 0.5]), (0.2, [0.3, 0.05, 0.7]), (0.6, [0.0, 0.5, 0.75])])
def test_inverse_round_trip(model, native, alpha, rgb):
    e = plastic(diffuse_reflectance={"rgb": rgb}, specular_reflectance=0.8, int_ior=1.5, ext_ior=1.0, alpha=alpha)
    sub, _ = fb(model)(copy.deepcopy(e), {})
    sub["native"] = {"format": native, "type": "substrate"}
    back, detail = fb("substrate_to_plastic")(sub, {})
    assert back["type"] == "plastic" and back["params"]["int_ior"] == 1.5
    assert back["params"]["diffuse_reflectance"]["rgb"] == pytest.approx(rgb, abs=1e-6)
    assert back["params"]["specular_reflectance"] == pytest.approx(0.8, abs=1e-12)
    assert back["params"]["alpha"] == pytest.approx(alpha) and "diffuse albedo matched" in detail


def test_edges_rho_0_and_1():
    f0 = ((ETA - 1.0) / (ETA + 1.0)) ** 2
    out, _ = fb("plastic_to_glossy2")(plastic(diffuse_reflectance=0.0), {})
    assert out["params"]["diffuse_reflectance"] == 0.0
    out, detail = fb("plastic_to_glossy2")(plastic(diffuse_reflectance=1.0), {})
    assert out["params"]["diffuse_reflectance"] / K == pytest.approx(
        smooth_albedo(1.0, ETA) / ((1 - schlick_q_midpoint()) * (1 - f0)), rel=3e-6)
    assert "clamped" not in detail
    # FresnelBlend's lobe reflects 23/28 of Kd (1 - Ks): a white plastic needs Kd > 1, clamped and said so
    out, detail = fb("plastic_to_substrate")(plastic(diffuse_reflectance={"rgb": [1.0, 0.5, 0.0]}), {})
    assert out["params"]["diffuse_reflectance"]["rgb"][0] == 1.0 and "clamped" in detail
    assert out["params"]["diffuse_reflectance"]["rgb"][2] == 0.0


def test_eta_1_is_no_coat():
    """No interface: the plastic is a Lambertian of albedo rho, Ks = 0, and Kd = rho / c (what the
    FresnelBlend-family lobe needs to reflect rho; c < 1 because its Schlick factor still darkens
    grazing angles)."""
    for alpha in (0.0, 0.3):
        out, _ = fb("plastic_to_glossy2")(plastic(int_ior=1.0, ext_ior=1.0, alpha=alpha, diffuse_reflectance=0.5), {})
        assert out["params"]["specular_reflectance"] == 0.0
        if alpha == 0.0:
            assert out["params"]["diffuse_reflectance"] / K == pytest.approx(0.5 / (1 - schlick_q_midpoint()), rel=3e-6)
    out, _ = fb("plastic_to_substrate")(plastic(int_ior=1.0, ext_ior=1.0, diffuse_reflectance=0.5), {})
    assert out["params"]["diffuse_reflectance"] == pytest.approx(0.5 * 28 / 23, rel=1e-9)


@pytest.mark.parametrize("nonlinear", [False, True])
def test_a_large_eta_stays_finite(nonlinear):
    """eta 100: F0 = 0.9608 and Tbar = 0.0498; linear A = rho Tbar (reciprocity), so Kd = rho Tbar / (c (1 - F0))."""
    eta = 100.0
    f0 = ((eta - 1) / (eta + 1)) ** 2
    out, _ = fb("plastic_to_substrate")(plastic(int_ior=eta, ext_ior=1.0, diffuse_reflectance=0.2, nonlinear=nonlinear), {})
    kd = out["params"]["diffuse_reflectance"]
    assert out["params"]["specular_reflectance"] == pytest.approx(f0)
    assert kd == pytest.approx(min(1.0, smooth_albedo(0.2, eta, nonlinear) / (as_factor() * (1 - f0))), rel=1e-8)
    assert 0.0 < kd <= 1.0


def test_a_texture_keeps_its_texels_under_the_most_absorption_a_texel_of_1_allows():
    """A textured rho: glossy2's coat absorption is lowered until a texel of 1 needs Kd 1, so the texture is kept
    unscaled and still reaches the plastic's albedo (0.0377 here, below the falloff fit 0.0580)."""
    scene = {"textures": {"t": {"class": "texture", "type": "bitmap", "id": "t", "params": {"filename": "a.png"}}}}
    e = plastic(diffuse_reflectance={"texture": "t"}, alpha=0.1)
    out, detail = fb("plastic_to_glossy2")(e, scene)
    f0 = ((ETA - 1.0) / (ETA + 1.0)) ** 2
    tau = out["params"]["coat_absorption"]
    assert out["params"]["diffuse_reflectance"] == {"texture": "t"} and set(scene["textures"]) == {"t"}
    assert plastic_fit.schlick_albedo(tau) * (1 - f0) == pytest.approx(
        float(plastic_fit.plastic_albedo(1.0, ETA, 0.1, "ggx")), rel=1e-12)
    assert tau == pytest.approx(0.03771, abs=1e-5) and tau < plastic_fit.plastic_tau(ETA, 0.1, "ggx")


def test_a_texture_is_wrapped_in_a_scale_texture_when_no_absorption_can_carry_it():
    """A smooth coat of IOR 1 has no falloff to fit (tau 0): the texture is scaled by glossy2's Kd/rho, stored x K."""
    scene = {"textures": {"t": {"class": "texture", "type": "bitmap", "id": "t", "params": {"filename": "a.png"}}}}
    e = plastic(diffuse_reflectance={"texture": "t"}, int_ior=1.0, ext_ior=1.0)
    out, detail = fb("plastic_to_glossy2")(e, scene)
    tex = scene["textures"][out["params"]["diffuse_reflectance"]["texture"]]
    assert out["params"]["coat_absorption"] == 0.0
    assert tex["type"] == "scale" and tex["params"]["value"] == {"texture": "t"}
    assert tex["params"]["scale"] / K == pytest.approx(1.0 / plastic_fit.lobe_factor("schlick"))
    assert "scale texture" in detail


def test_pbrt_v3_output_carries_the_fitted_kd(tmp_path):
    import transpiler
    from conftest import SCENES

    out, _ = transpiler.convert(SCENES / "cornell-box.xml", tmp_path / "o", "pbrt-v3")
    line = next(ln for ln in out.read_text().splitlines() if '"plastic"' in ln and "substrate" in ln)
    kd = [float(x) for x in re.search(r'"rgb Kd" \[ ([^\]]+) \]', line).group(1).split()]
    f0 = ((ETA - 1.0) / (ETA + 1.0)) ** 2
    expect = np.array([float(plastic_fit.plastic_albedo(r, ETA, 0.05, "ggx")) for r in (0.1, 0.2, 0.5)])
    assert kd == pytest.approx(expect / (23 / 28 * (1 - f0)), rel=1e-12)


SPHERE = """<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="8"/></integrator>
  <sensor type="perspective"><float name="fov" value="28"/>
    <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
    <film type="hdrfilm"><integer name="width" value="48"/><integer name="height" value="48"/><rfilter type="box"/></film>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="1, 1, 1"/></emitter>
  <shape type="sphere"><float name="radius" value="1"/>
    <bsdf type="roughplastic"><rgb name="diffuse_reflectance" value="{rho}"/><float name="alpha" value="{alpha}"/>
      <string name="distribution" value="ggx"/><boolean name="nonlinear" value="{nonlinear}"/></bsdf></shape>
</scene>
"""


@pytest.mark.slow
@pytest.mark.parametrize("rho, alpha, nonlinear", [("0.1, 0.2, 0.5", 0.05, "false"), ("0.3, 0.5, 0.7", 0.1, "true")])
def test_plastic_sphere_renders_alike_in_luxcore_and_mitsuba3(rho, alpha, nonlinear, tmp_path):
    """The sample's rough plastic (and a nonlinear one) on a sphere under a constant white sky: the mean of
    the sphere's pixels, LuxCore from our glossy2 over Mitsuba 3 from our roughplastic, agrees within 2% per
    channel (specular included). Measured at 512 spp: -0.6%/-0.5%/-0.4% and -0.7% in every channel; with the
    old Kd = rho they were +3.2%/+4.9%/+7.0% and +56%/+55%/+42%. What remains is the specular part (glossy2's
    Schlick coat reflects 5% less than Mitsuba's Fresnel coat at alpha 0.05)."""
    from luxcore_render import HAVE_LUXCORE, render_luxcore

    if not HAVE_LUXCORE:
        pytest.skip("pyluxcore is not installed")
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    import transpiler

    src = tmp_path / "sphere.xml"
    src.write_text(SPHERE.format(rho=rho, alpha=alpha, nonlinear=nonlinear))
    mts, _ = transpiler.convert(src, tmp_path / "mts", "mitsuba-3")
    ref = np.asarray(mi.render(mi.load_file(str(mts)), spp=256), dtype=np.float64)[..., :3]
    lux, _ = transpiler.convert(src, tmp_path / "lux", "luxcore")
    img = render_luxcore(lux, tmp_path / "after.npy", 48, 48, 256).astype(np.float64)
    mask = np.all(ref < 0.995, axis=-1)  # the sky is exactly 1 in both
    assert 900 < mask.sum() < 1500
    after = img[mask].mean(axis=0) / ref[mask].mean(axis=0) - 1
    scn = lux.with_suffix(".scn")
    scn.write_text(re.sub(r"(\.kd = ).*", lambda m: m.group(1) + rho.replace(",", ""), scn.read_text()))
    img0 = render_luxcore(lux, tmp_path / "before.npy", 48, 48, 256).astype(np.float64)
    before = img0[mask].mean(axis=0) / ref[mask].mean(axis=0) - 1
    print(f"\nplastic sphere rho ({rho}) alpha {alpha} nonlinear {nonlinear}: mean RGB (LuxCore - Mitsuba 3) / "
          f"Mitsuba 3, Kd = rho (before) {np.round(before * 100, 2).tolist()}%, fitted Kd (after) "
          f"{np.round(after * 100, 2).tolist()}%")
    assert np.all(np.abs(after) < 0.02)
    assert np.all(np.abs(before) > 0.02)


def test_a_substrate_and_glossy2_keep_the_diffuse_albedo_both_ways(tmp_path):
    """pbrt-v3 substrate Kd written as LuxCore glossy2 and back: glossy2 gets FresnelBlend's grazing falloff as its
    coat absorption tau = 0.2262 (ka 0.2262, d 1), under which its diffuse albedo is P(tau) Kd (1 - Ks) against
    FresnelBlend's 23/28 Kd (1 - Ks), so Kd x (23/28)/P(tau) keeps it (they were copied once, a 21% difference in the
    diffuse light of every such material, and the falloff was lost)."""
    import transpiler

    (tmp_path / "s.pbrt").write_text(
        'LookAt 0 0 5 0 0 0 0 1 0\nCamera "perspective"\nWorldBegin\n'
        'Material "substrate" "rgb Kd" [ 0.5 0.25 0.1 ] "rgb Ks" [ 0.04 0.04 0.04 ]\nShape "sphere"\nWorldEnd\n')
    out, report = transpiler.convert(tmp_path / "s.pbrt", tmp_path / "lc", "luxcore")
    scn = (tmp_path / "lc" / "s.scn").read_text()
    kd = [float(x) for x in next(ln for ln in scn.splitlines() if ln.endswith(tuple("0123456789")) and ".kd = " in ln)
          .split("=")[1].split()]
    tau = plastic_fit.fresnelblend_tau()
    assert tau == pytest.approx(0.22618, abs=1e-5)
    factor = (23 / 28) / plastic_fit.schlick_albedo(tau)
    assert kd == pytest.approx([0.5 * factor, 0.25 * factor, 0.1 * factor], rel=1e-12)
    ka = next(ln for ln in scn.splitlines() if ".ka = " in ln).split("=")[1].split()
    assert [float(x) for x in ka] == pytest.approx([tau] * 3, rel=1e-12)
    assert next(ln for ln in scn.splitlines() if ln.split("=")[0].strip().endswith(".d")).split("=")[1].strip() == "1"
    back, _ = transpiler.convert(out, tmp_path / "v3", "pbrt-v3")
    assert '"rgb Kd" [ 0.5 0.25 0.1 ]' in back.read_text() or all(
        f"{v:.6g}" in back.read_text() for v in (0.5, 0.25, 0.1))
