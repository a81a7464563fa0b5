# Mitsuba 0.5/0.6 BSDFs (mitsuba-renderer/mitsuba src/bsdfs/*.cpp). Reflective BSDFs are one-sided here;
# Mitsuba scenes wrap them in `twosided`, which maps to the canonical wrapper.
format: mitsuba-0.6
classes:
  material:
    rules:
      - native: diffuse
        canonical: diffuse
        export_when: "sigma == 0 or not has_sigma"
        params:
          reflectance: {canonical: reflectance, type: spectrum, default: 0.5}
          diffuseReflectance: {canonical: reflectance, type: spectrum, export: false}
        fixed:
          sigma: {value: 0, reason: "Lambertian"}
      - native: roughdiffuse
        canonical: diffuse
        params:
          reflectance: {canonical: reflectance, type: spectrum, default: 0.5}
          diffuseReflectance: {canonical: reflectance, type: spectrum, export: false}
          alpha: {canonical: sigma, type: float_texture, default: 0.2, converter: common.roughness.mitsuba_alpha_to_oren_nayar_sigma,
                  note: "Oren-Nayar sigma = alpha / sqrt(2) radians (src/bsdfs/roughdiffuse.cpp)"}
          useFastApprox: {canonical: fast_approx, type: bool, default: false}
      - native: conductor
        canonical: conductor
        export_when: "alpha_u == 0 and alpha_v == 0"
        params: &conductor
          material: {canonical: [eta, k], type: string, default: Cu, converter: common.spectrum.mitsuba_material,
                     export_when: "named(eta, 'metal-') or (eta == 0 and k == 1) or near_named(eta, k)",
                     note: "0.6 default copper; Mitsuba 3 defaults to a perfect mirror (src/bsdfs/conductor.cpp in both); an RGB eta/k that is a preset's own RGB reduction is written as the preset (spectrum.py picks_named)"}
          eta: {canonical: eta, type: spectrum, export_when: "not named(eta, 'metal-') and not (eta == 0 and k == 1) and not near_named(eta, k)"}
          k: {canonical: k, type: spectrum, export_when: "not named(eta, 'metal-') and not (eta == 0 and k == 1) and not near_named(eta, k)"}
          extEta: {canonical: ext_ior, type: float, default: 1.000277, converter: common.values.mitsuba_ior, export: false}
          specularReflectance: {canonical: specular_reflectance, type: spectrum, default: 1}
        fixed:
          alpha_u: {value: 0}
          alpha_v: {value: 0}
        ignore: {distribution: "a smooth conductor has no microfacet distribution", ext_ior: "air; pbrt's vacuum is 1"}
      - native: roughconductor
        canonical: conductor
        params:
          <<: *conductor
          distribution: {canonical: distribution, type: string, default: beckmann}
          alpha: {canonical: [alpha_u, alpha_v], broadcast: true, type: float_texture, default: 0.1, export_when: "alpha_u == alpha_v"}
          alphaU: {canonical: alpha_u, type: float_texture, export_when: "alpha_u != alpha_v"}
          alphaV: {canonical: alpha_v, type: float_texture, export_when: "alpha_u != alpha_v"}
          sampleVisible: {canonical: ~, type: bool}
        ignore: {ext_ior: "air; pbrt's vacuum is 1"}
      - native: dielectric
        canonical: dielectric
        export_when: "alpha_u == 0 and alpha_v == 0"
        params: &dielectric
          intIOR: {canonical: int_ior, type: float, default: bk7, converter: common.values.mitsuba_ior}
          extIOR: {canonical: ext_ior, type: float, default: air, converter: common.values.mitsuba_ior}
          specularReflectance: {canonical: specular_reflectance, type: spectrum, default: 1}
          specularTransmittance: {canonical: specular_transmittance, type: spectrum, default: 1}
        fixed:
          alpha_u: {value: 0}
          alpha_v: {value: 0}
        ignore: {distribution: "a smooth dielectric has no microfacet distribution"}
      - native: roughdielectric
        canonical: dielectric
        params:
          <<: *dielectric
          distribution: {canonical: distribution, type: string, default: beckmann}
          alpha: {canonical: [alpha_u, alpha_v], broadcast: true, type: float_texture, default: 0.1, export_when: "alpha_u == alpha_v"}
          alphaU: {canonical: alpha_u, type: float_texture, export_when: "alpha_u != alpha_v"}
          alphaV: {canonical: alpha_v, type: float_texture, export_when: "alpha_u != alpha_v"}
          sampleVisible: {canonical: ~, type: bool}
      - native: thindielectric
        canonical: thindielectric
        params: *dielectric
      - native: plastic
        canonical: plastic
        export_when: "alpha == 0"
        params: &plastic
          intIOR: {canonical: int_ior, type: float, default: polypropylene, converter: common.values.mitsuba_ior}
          extIOR: {canonical: ext_ior, type: float, default: air, converter: common.values.mitsuba_ior}
          specularReflectance: {canonical: specular_reflectance, type: spectrum, default: 1}
          diffuseReflectance: {canonical: diffuse_reflectance, type: spectrum, default: 0.5}
          nonlinear: {canonical: nonlinear, type: bool, default: false}
          "@anisotropy": {canonical: [alpha_u, alpha_v], import: false, converter: common.roughness.isotropic_in,
                          note: "Mitsuba's plastic is isotropic: unequal u/v alphas (pbrt-v4 coateddiffuse) are written as
                                 the canonical alpha, their geometric mean, reported"}
        fixed:
          alpha: {value: 0}
          layer_model: &closed_form_plastic
            value: closed_form
            reason: "Mitsuba's plastic sums the light reflected inside the coat in closed form (the internal diffuse
                     Fresnel reflectance, mitsuba-renderer/mitsuba src/bsdfs/roughplastic.cpp); pbrt-v4's coateddiffuse random walk gives another colour and highlight"
        ignore: {distribution: "a smooth plastic has no microfacet distribution"}
      - native: roughplastic
        canonical: plastic
        params:
          <<: *plastic
          distribution: {canonical: distribution, type: string, default: beckmann}
          alpha: {canonical: alpha, type: float_texture, default: 0.1}
          sampleVisible: {canonical: ~, type: bool}
        fixed:
          layer_model: *closed_form_plastic
      - native: coating
        canonical: coating
        export_when: "alpha == 0"
        params: &coating
          intIOR: {canonical: int_ior, type: float, default: bk7, converter: common.values.mitsuba_ior}
          extIOR: {canonical: ext_ior, type: float, default: air, converter: common.values.mitsuba_ior}
          thickness: {canonical: thickness, type: float, default: 1}
          sigmaA: {canonical: sigma_a, type: spectrum, default: 0}
          specularReflectance: {canonical: specular_reflectance, type: spectrum, default: 1}
          "@bsdf0": {canonical: bsdf, type: material}
        fixed:
          alpha: {value: 0}
      - native: roughcoating
        canonical: coating
        params:
          <<: *coating
          distribution: {canonical: distribution, type: string, default: beckmann}
          alpha: {canonical: alpha, type: float_texture, default: 0.1}
          sampleVisible: {canonical: ~, type: bool}
      - native: phong
        canonical: phong
        params:
          exponent: {canonical: exponent, type: float_texture, default: 30}
          specularReflectance: {canonical: specular_reflectance, type: spectrum, default: 0.2}
          diffuseReflectance: {canonical: diffuse_reflectance, type: spectrum, default: 0.5}
      - native: ward
        canonical: ward
        params:
          variant: {canonical: variant, type: string, default: balanced}
          alpha: {canonical: [alpha_u, alpha_v], broadcast: true, type: float_texture, export_when: "alpha_u == alpha_v"}
          alphaU: {canonical: alpha_u, type: float_texture, default: 0.1}
          alphaV: {canonical: alpha_v, type: float_texture, default: 0.1}
          specularReflectance: {canonical: specular_reflectance, type: spectrum, default: 0.2}
          diffuseReflectance: {canonical: diffuse_reflectance, type: spectrum, default: 0.5}
      - native: difftrans
        canonical: difftrans
        params:
          transmittance: {canonical: transmittance, type: spectrum, default: 0.5}
      - native: twosided
        canonical: twosided
        params:
          "@bsdf0": {canonical: bsdf, type: material}
          "@bsdf1": {canonical: bsdf_back, type: material}
      - native: bumpmap
        canonical: bumpmap
        params:
          map: {canonical: map, type: float_texture}
          "@texture0": {canonical: map, type: float_texture, export: false}
          "@bsdf0": {canonical: bsdf, type: material}
      - native: mask
        canonical: mask
        params:
          opacity: {canonical: opacity, type: spectrum, default: 0.5}
          "@bsdf0": {canonical: bsdf, type: material}
      - native: blendbsdf
        canonical: blend
        params:
          weight: {canonical: weight, type: float_texture, default: 0.5, note: "weight of the second BSDF (src/bsdfs/blendbsdf.cpp)"}
          "@bsdf0": {canonical: bsdf_a, type: material}
          "@bsdf1": {canonical: bsdf_b, type: material}
      - native: mixturebsdf
        canonical: mixture
        params:
          weights: {canonical: weights, type: string, converter: mitsuba_0_6.numbers}
          "@bsdf0": {canonical: bsdf_0, type: material}
          "@bsdf1": {canonical: bsdf_1, type: material}
          "@bsdf2": {canonical: bsdf_2, type: material}
          "@bsdf3": {canonical: bsdf_3, type: material}
          "@bsdf4": {canonical: bsdf_4, type: material}
          "@bsdf5": {canonical: bsdf_5, type: material}
          "@bsdf6": {canonical: bsdf_6, type: material}
          "@bsdf7": {canonical: bsdf_7, type: material}
      - native: "null"
        canonical: "null"
    unknown:
      canonical: diffuse
      params: {reflectance: 0.5}
      reason: "this Mitsuba BSDF has no counterpart; a gray diffuse keeps the geometry visible"
    fallbacks:
      layered: {converter: fallbacks.materials.layered_to_blend, reason: "Mitsuba 0.6 has no layered material; nested blends front to back, layer i weighted by its opacity times the transparency of the layers in front, the last one masked by its opacity (light passing between layers is not followed)"}
      coatedconductor: {converter: fallbacks.materials.coatedconductor_to_coating, reason: "Mitsuba 0.6 has no coated conductor; a dielectric coating over the conductor"}
      measured: {converter: fallbacks.materials.measured_to_diffuse, reason: "pbrt-v4's measured BSDFs are not converted; a gray diffuse keeps the geometry visible"}
      subsurface: {converter: fallbacks.materials.subsurface_to_diffuse, reason: "subsurface scattering is not converted to Mitsuba 0.6's dipole; a diffuse surface of the material's albedo"}
      hair: {converter: fallbacks.materials.hair_to_diffuse, reason: "Mitsuba 0.6 has no hair BSDF; a diffuse surface of the hair's colour"}
      plastic_additive: {converter: fallbacks.materials.plastic_additive_to_plastic, reason: "pbrt-v3's plastic adds a Lambert and a microfacet lobe; Mitsuba's plastic couples them through a dielectric layer (IOR 1.5)"}
      substrate: {converter: fallbacks.materials.substrate_to_plastic, reason: "Mitsuba 0.6 has no FresnelBlend; rough plastic with IOR 1.5, the mean alpha and the substrate's diffuse albedo (transpiler/converters/common/plastic_fit.py)"}
      translucent: {converter: fallbacks.materials.translucent_to_difftrans, reason: "Mitsuba 0.6 has no translucent material; its reflection lobes are lost"}
      uber: {converter: fallbacks.materials.uber_to_plastic, reason: "Mitsuba 0.6 has no uber material; rough plastic with its Kd, Ks and eta"}
