# Mitsuba 3 BSDFs (mitsuba-renderer/mitsuba3 v3.9.1 src/bsdfs). One-sided like 0.6; `twosided` maps to the wrapper.
format: mitsuba-3
classes:
  material:
    rules:
      - native: diffuse
        canonical: diffuse
        params:
          reflectance: {canonical: reflectance, type: spectrum, default: 0.5, converter: mitsuba_3.mitsuba3_reflectance}
        fixed:
          sigma: {value: 0, reason: "Mitsuba 3's diffuse is Lambertian (roughdiffuse was removed)"}
      - native: conductor
        canonical: conductor
        export_when: "alpha_u == 0 and alpha_v == 0"
        params: &conductor
          material: {canonical: [eta, k], type: string, default: none, converter: common.spectrum.mitsuba_material,
                     export_when: "named(eta, 'metal-') or (eta == 0 and k == 1) or near_named(eta, k)",
                     note: "Mitsuba 3 defaults to a perfect mirror, 0.6 to copper (src/bsdfs/conductor.cpp in both); an RGB eta/k that is a preset's own RGB reduction is written as the preset (spectrum.py picks_named)"}
          eta: {canonical: eta, type: spectrum, export_when: "not named(eta, 'metal-') and not (eta == 0 and k == 1) and not near_named(eta, k)"}
          k: {canonical: k, type: spectrum, export_when: "not named(eta, 'metal-') and not (eta == 0 and k == 1) and not near_named(eta, k)"}
          specular_reflectance: {canonical: specular_reflectance, type: spectrum, default: 1, converter: mitsuba_3.mitsuba3_reflectance}
        fixed:
          alpha_u: {value: 0}
          alpha_v: {value: 0}
          ext_ior: {value: 1.0, tolerance: 0.001, reason: "Mitsuba 3 conductors have no exterior IOR"}
        ignore: {distribution: "a smooth conductor has no microfacet distribution"}
      - native: roughconductor
        canonical: conductor
        params:
          <<: *conductor
          distribution: {canonical: distribution, type: string, default: beckmann}
          alpha: {canonical: [alpha_u, alpha_v], broadcast: true, type: float_texture, default: 0.1, export_when: "alpha_u == alpha_v"}
          alpha_u: {canonical: alpha_u, type: float_texture, export_when: "alpha_u != alpha_v"}
          alpha_v: {canonical: alpha_v, type: float_texture, export_when: "alpha_u != alpha_v"}
          sample_visible: {canonical: ~, type: bool}
        fixed:
          ext_ior: {value: 1.0, tolerance: 0.001, reason: "Mitsuba 3 conductors have no exterior IOR"}
      - native: dielectric
        canonical: dielectric
        export_when: "alpha_u == 0 and alpha_v == 0"
        params: &dielectric
          int_ior: {canonical: int_ior, type: float, default: bk7, converter: common.values.mitsuba_ior}
          ext_ior: {canonical: ext_ior, type: float, default: air, converter: common.values.mitsuba_ior}
          specular_reflectance: {canonical: specular_reflectance, type: spectrum, default: 1, converter: mitsuba_3.mitsuba3_reflectance}
          specular_transmittance: {canonical: specular_transmittance, type: spectrum, default: 1, converter: mitsuba_3.mitsuba3_reflectance}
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
          alpha_u: {canonical: alpha_u, type: float_texture, export_when: "alpha_u != alpha_v"}
          alpha_v: {canonical: alpha_v, type: float_texture, export_when: "alpha_u != alpha_v"}
          sample_visible: {canonical: ~, type: bool}
      - native: thindielectric
        canonical: thindielectric
        params: *dielectric
      - native: plastic
        canonical: plastic
        export_when: "alpha == 0"
        params: &plastic
          int_ior: {canonical: int_ior, type: float, default: polypropylene, converter: common.values.mitsuba_ior}
          ext_ior: {canonical: ext_ior, type: float, default: air, converter: common.values.mitsuba_ior}
          specular_reflectance: {canonical: specular_reflectance, type: spectrum, default: 1, converter: mitsuba_3.mitsuba3_reflectance}
          diffuse_reflectance: {canonical: diffuse_reflectance, type: spectrum, default: 0.5, converter: mitsuba_3.mitsuba3_reflectance}
          nonlinear: {canonical: nonlinear, type: bool, default: false}
          "@anisotropy": {canonical: [alpha_u, alpha_v], import: false, converter: common.roughness.isotropic_in,
                          note: "Mitsuba's plastic is isotropic: unequal u/v alphas (pbrt-v4 coateddiffuse) are written as
                                 the canonical alpha, their geometric mean, reported"}
        fixed:
          alpha: {value: 0}
          layer_model: &closed_form_plastic
            value: closed_form
            reason: "Mitsuba's plastic sums the light reflected inside the coat in closed form (the internal diffuse
                     Fresnel reflectance, mitsuba-renderer/mitsuba3 src/bsdfs/roughplastic.cpp); pbrt-v4's coateddiffuse random walk gives another colour and highlight"
        ignore: {distribution: "a smooth plastic has no microfacet distribution"}
      - native: roughplastic
        canonical: plastic
        params:
          <<: *plastic
          distribution: {canonical: distribution, type: string, default: beckmann}
          alpha: {canonical: alpha, type: float, default: 0.1, note: "a scalar only (src/bsdfs/roughplastic.cpp)"}
          sample_visible: {canonical: ~, type: bool}
        fixed:
          layer_model: *closed_form_plastic
      - native: twosided
        canonical: twosided
        params:
          "@bsdf0": {canonical: bsdf, type: material}
          "@bsdf1": {canonical: bsdf_back, type: material}
      - native: bumpmap
        canonical: bumpmap
        requires: {"@texture0": bsdf}
        note: "Mitsuba 3 refuses a bumpmap without its texture ([BumpMap] Exactly one Texture child)"
        params:
          "@texture0": {canonical: map, type: float_texture}
          map: {canonical: map, type: float_texture, export: false}
          scale: {canonical: scale, type: float, default: 1}
          "@bsdf0": {canonical: bsdf, type: material}
          flip_invalid_normals: {drop: "no counterpart"}
          use_shadowing_function: {drop: "no counterpart"}
      - native: mask
        canonical: mask
        params:
          opacity: {canonical: opacity, type: spectrum, default: 0.5, converter: mitsuba_3.mitsuba3_reflectance}
          "@bsdf0": {canonical: bsdf, type: material}
      - native: blendbsdf
        canonical: blend
        params:
          weight: {canonical: weight, type: float_texture, default: 0.5}
          "@bsdf0": {canonical: bsdf_a, type: material}
          "@bsdf1": {canonical: bsdf_b, type: material}
      - native: "null"
        canonical: "null"
      - native: hair
        canonical: hair
        export_when: "not has_reflectance and ((has_sigma_a and not has_eumelanin and not has_pheomelanin) or (not has_sigma_a and has_eumelanin and has_pheomelanin))"
        note: "the Chiang et al. hair model of pbrt-v4, with pbrt's names renamed (src/bsdfs/hair.cpp); one absorption description only"
        params:
          sigma_a: {canonical: sigma_a, type: spectrum}
          eumelanin: {canonical: eumelanin, type: float}
          pheomelanin: {canonical: pheomelanin, type: float}
          int_ior: {canonical: eta, type: float, default: amber, converter: common.values.mitsuba_ior}
          ext_ior: {canonical: ~, type: float, export_value: 1.0,
                    note: "pbrt's eta is relative to vacuum; Mitsuba 3 divides int_ior by ext_ior (default air)"}
          longitudinal_roughness: {canonical: beta_m, type: float, default: 0.3}
          azimuthal_roughness: {canonical: beta_n, type: float, default: 0.3}
          scale_tilt: {canonical: scale_angle, type: float, default: 2}
      - native: principledthin
        canonical: difftrans
        import: false
        approximate: "Mitsuba 3 has no diffuse transmitter (none in src/bsdfs); principledthin with diff_trans 2 sends all its diffuse light through, and adds a dielectric (IOR 1.5) specular reflection"
        params:
          base_color: {canonical: transmittance, type: spectrum, default: 0.5, converter: mitsuba_3.mitsuba3_reflectance}
          diff_trans: {canonical: ~, type: float, export_value: 2}
          roughness: {canonical: ~, type: float, export_value: 1}
    unknown:
      canonical: diffuse
      params: {reflectance: 0.5}
      reason: "this Mitsuba 3 BSDF has no counterpart yet; a gray diffuse keeps the geometry visible"
    fallbacks:
      layered: {converter: fallbacks.materials.layered_to_blend, reason: "Mitsuba 3 has no layered material; nested blends front to back, layer i weighted by its opacity times the transparency of the layers in front, the last one masked by its opacity (light passing between layers is not followed)"}
      coatedconductor: {converter: fallbacks.materials.coatedconductor_to_conductor, reason: "Mitsuba 3 has no coated conductor; the conductor alone (the clear coat is lost)"}
      measured: {converter: fallbacks.materials.measured_to_diffuse, reason: "pbrt-v4's measured BSDFs are not converted; a gray diffuse keeps the geometry visible"}
      subsurface: {converter: fallbacks.materials.subsurface_to_diffuse, reason: "Mitsuba 3's subsurface scattering needs a medium inside every shape; a diffuse surface of the material's albedo"}
      hair: {exact: true, converter: fallbacks.materials.hair_to_mitsuba3, reason: "Mitsuba 3's hair takes exactly one absorption description; pbrt-v4's choice among them made explicit"}
      phong: {converter: fallbacks.materials.phong_to_plastic, reason: "Mitsuba 3 has no phong; rough plastic with alpha = sqrt(2/(n+2)) matches the lobe width (none in src/bsdfs)"}
      ward: {converter: fallbacks.materials.ward_to_plastic, reason: "Mitsuba 3 has no ward; rough plastic with the geometric-mean alpha (anisotropy lost; none in src/bsdfs)"}
      coating: {converter: fallbacks.materials.coating_to_base, reason: "Mitsuba 3 has no coating; over a diffuse base it is plastic, over any other base the base is kept uncoated (none in src/bsdfs)"}
      mixture: {converter: fallbacks.materials.mixture_to_blend, reason: "Mitsuba 3 has no mixturebsdf; nested blendbsdfs whose weights multiply out to the mixture's (none in src/bsdfs)"}
      plastic_additive: {converter: fallbacks.materials.plastic_additive_to_plastic, reason: "pbrt-v3's plastic adds a Lambert and a microfacet lobe; Mitsuba's plastic couples them through a dielectric layer (IOR 1.5)"}
      substrate: {converter: fallbacks.materials.substrate_to_plastic, reason: "Mitsuba 3 has no FresnelBlend; rough plastic with IOR 1.5, the mean alpha and the substrate's diffuse albedo (transpiler/converters/common/plastic_fit.py)"}
      translucent: {converter: fallbacks.materials.translucent_to_difftrans, reason: "Mitsuba 3 has no translucent material; its reflection lobes are lost"}
      uber: {converter: fallbacks.materials.uber_to_plastic, reason: "Mitsuba 3 has no uber material; rough plastic with its Kd, Ks and eta"}
