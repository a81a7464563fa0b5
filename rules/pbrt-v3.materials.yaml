# pbrt-v3 materials (mmp/pbrt-v3 src/materials/*.cpp).
# Every pbrt-v3 material reflects on both sides, so import wraps reflective ones
# in a canonical `twosided` and export unwraps it. Roughness goes through the
# v3 polynomial (src/core/microfacet.h RoughnessToAlpha) unless remaproughness is
# false; on export remaproughness is true when the alpha is reachable, else false.
format: pbrt-v3
classes:
  material:
    rules:
      - native: matte
        canonical: diffuse
        wrap: [twosided]
        params:
          Kd: {canonical: reflectance, type: spectrum, default: 0.5}
          sigma: {canonical: sigma, type: float_texture, default: 0, note: "Oren-Nayar sigma in degrees"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: plastic
        canonical: plastic_additive
        wrap: [twosided]
        params:
          Kd: {canonical: diffuse_reflectance, type: spectrum, default: 0.25}
          Ks: {canonical: specular_reflectance, type: spectrum, default: 0.25}
          remaproughness: {canonical: ~, type: bool, default: true, converter: common.roughness.pbrt3_remap_ok, export_args: [alpha]}
          roughness: {canonical: alpha, type: float_texture, default: 0.1, converter: common.roughness.pbrt3_to_alpha, args: [remaproughness]}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: substrate
        canonical: substrate
        wrap: [twosided]
        params:
          Kd: {canonical: diffuse_reflectance, type: spectrum, default: 0.5}
          Ks: {canonical: specular_reflectance, type: spectrum, default: 0.5}
          remaproughness: {canonical: ~, type: bool, default: true, converter: common.roughness.pbrt3_remap_ok, export_args: [alpha_u, alpha_v]}
          uroughness: {canonical: alpha_u, type: float_texture, default: 0.1, converter: common.roughness.pbrt3_to_alpha, args: [remaproughness]}
          vroughness: {canonical: alpha_v, type: float_texture, default: 0.1, converter: common.roughness.pbrt3_to_alpha, args: [remaproughness]}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: mirror
        canonical: conductor
        wrap: [twosided]
        export_when: "eta == 0 and k == 1 and alpha_u == 0 and alpha_v == 0"
        fixed:
          eta: {value: 0}
          k: {value: 1}
          alpha_u: {value: 0}
          alpha_v: {value: 0}
          distribution: {value: ggx}
        params:
          Kr: {canonical: specular_reflectance, type: spectrum, default: 0.9}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: metal
        canonical: conductor
        wrap: [twosided]
        fixed:
          distribution: {value: ggx, reason: "pbrt-v3 metal is Trowbridge-Reitz (GGX) only; the Beckmann alpha is used as the GGX alpha"}
          specular_reflectance: {value: 1, reason: "pbrt-v3 metal has no specular reflectance factor"}
          ext_ior: {value: 1.0, tolerance: 0.001, reason: "pbrt-v3 conductors sit in vacuum"}
        params:
          eta: {canonical: eta, type: spectrum, default: {named: metal-Cu-eta}, converter: common.spectrum.named_conductor,
                note: "default copper (src/materials/metal.cpp CopperN)"}
          k: {canonical: k, type: spectrum, default: {named: metal-Cu-k}, converter: common.spectrum.named_conductor}
          remaproughness: {canonical: ~, type: bool, default: true, converter: common.roughness.pbrt3_remap_ok, export_args: [alpha_u, alpha_v]}
          roughness: {canonical: [alpha_u, alpha_v], broadcast: true, type: float_texture, default: 0.01,
                      converter: common.roughness.pbrt3_to_alpha, args: [remaproughness]}
          uroughness: {canonical: alpha_u, type: float_texture, converter: common.roughness.pbrt3_to_alpha, args: [remaproughness],
                       export_when: "alpha_u != alpha_v"}
          vroughness: {canonical: alpha_v, type: float_texture, converter: common.roughness.pbrt3_to_alpha, args: [remaproughness],
                       export_when: "alpha_u != alpha_v"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: glass
        canonical: dielectric
        fixed:
          distribution: {value: ggx, reason: "pbrt-v3 glass is Trowbridge-Reitz (GGX) only; the Beckmann alpha is used as the GGX alpha"}
        params:
          Kr: {canonical: specular_reflectance, type: spectrum, default: 1}
          Kt: {canonical: specular_transmittance, type: spectrum, default: 1}
          "@ext_ior": {canonical: ext_ior, default: 1.0, export: false, note: "pbrt's glass sits in vacuum"}
          eta: {canonical: int_ior, type: float_texture, default: 1.5, converter: pbrt_v3.pbrt_eta, export_args: [ext_ior]}
          index: {canonical: int_ior, type: float_texture, export: false}
          remaproughness: {canonical: ~, type: bool, default: true, converter: common.roughness.pbrt3_remap_ok, export_args: [alpha_u, alpha_v]}
          uroughness: {canonical: alpha_u, type: float_texture, default: 0, converter: pbrt_v3.pbrt3_dielectric_to_alpha, args: [remaproughness]}
          vroughness: {canonical: alpha_v, type: float_texture, default: 0, converter: pbrt_v3.pbrt3_dielectric_to_alpha, args: [remaproughness]}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: translucent
        canonical: translucent
        wrap: [twosided]
        params:
          Kd: {canonical: diffuse, type: spectrum, default: 0.25}
          Ks: {canonical: specular, type: spectrum, default: 0.25}
          reflect: {canonical: reflect, type: spectrum, default: 0.5}
          transmit: {canonical: transmit, type: spectrum, default: 0.5}
          remaproughness: {canonical: ~, type: bool, default: true, converter: common.roughness.pbrt3_remap_ok, export_args: [alpha]}
          roughness: {canonical: alpha, type: float_texture, default: 0.1, converter: common.roughness.pbrt3_to_alpha, args: [remaproughness]}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: uber
        canonical: uber
        wrap: [twosided]
        params:
          Kd: {canonical: diffuse_reflectance, type: spectrum, default: 0.25}
          Ks: {canonical: specular_reflectance, type: spectrum, default: 0.25}
          Kr: {canonical: mirror_reflectance, type: spectrum, default: 0}
          Kt: {canonical: transmittance, type: spectrum, default: 0}
          remaproughness: {canonical: ~, type: bool, default: true, converter: common.roughness.pbrt3_remap_ok, export_args: [alpha_u, alpha_v]}
          roughness: {canonical: [alpha_u, alpha_v], broadcast: true, type: float_texture, default: 0.1,
                      converter: common.roughness.pbrt3_to_alpha, args: [remaproughness]}
          uroughness: {canonical: alpha_u, type: float_texture, converter: common.roughness.pbrt3_to_alpha, args: [remaproughness],
                       export_when: "alpha_u != alpha_v"}
          vroughness: {canonical: alpha_v, type: float_texture, converter: common.roughness.pbrt3_to_alpha, args: [remaproughness],
                       export_when: "alpha_u != alpha_v"}
          eta: {canonical: eta, type: float_texture, default: 1.5}
          index: {canonical: eta, type: float_texture, export: false}
          opacity: {canonical: opacity, type: spectrum, default: 1}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: mix
        canonical: blend
        export_when: "not (bsdf_a_type == 'null' or bsdf_b_type == 'null')"
        note: "a none material in a mix crashes pbrt-v3 (mixmat.cpp calls the null material): fallbacks.materials.blend_null_operand"
        params:
          amount: {canonical: weight, type: spectrum, default: 0.5, converter: common.values.to_gray,
                   note: "v3 mix = amount*m1 + (1-amount)*m2 (src/materials/mixmat.cpp): m1 is the blend's second"}
          namedmaterial1: {canonical: bsdf_b, type: material}
          namedmaterial2: {canonical: bsdf_a, type: material}
      - native: none
        canonical: "null"
      - native: ""
        canonical: "null"
        export: false
      - native: __twosided
        canonical: twosided
        import: false
        unwrap: bsdf
      - native: __bumpmap
        canonical: bumpmap
        import: false
        unwrap: bsdf
        merge: {param: bumpmap, from: map, type: float_texture}
      - native: disney
        drop: "the Disney material has no counterpart yet"
      - native: fourier
        drop: "measured Fourier BSDFs have no counterpart"
      - native: kdsubsurface
        drop: "subsurface scattering materials are not converted yet"
      - native: subsurface
        drop: "subsurface scattering materials are not converted yet"
      - native: hair
        canonical: hair
        note: "Chiang et al. hair, the model and precedence pbrt-v4 kept (sigma_a, else color, else melanin; src/materials/hair.cpp); none is defaulted here so the choice stays pbrt's"
        params:
          sigma_a: {canonical: sigma_a, type: spectrum}
          color: {canonical: reflectance, type: spectrum}
          eumelanin: {canonical: eumelanin, type: float_texture}
          pheomelanin: {canonical: pheomelanin, type: float_texture}
          eta: {canonical: eta, type: float_texture, default: 1.55}
          beta_m: {canonical: beta_m, type: float_texture, default: 0.3}
          beta_n: {canonical: beta_n, type: float_texture, default: 0.3}
          alpha: {canonical: scale_angle, type: float_texture, default: 2, note: "cuticle scale tilt in degrees"}
    unknown:
      canonical: diffuse
      params: {reflectance: 0.5}
      reason: "pbrt-v3 falls back to matte for an unknown material type (src/core/api.cpp MakeMaterial)"
    fallbacks:
      layered: {converter: fallbacks.materials.layered_to_blend, reason: "pbrt-v3 has no layered material; nested blends front to back, layer i weighted by its opacity times the transparency of the layers in front, the last one masked by its opacity (light passing between layers is not followed)"}
      coatedconductor: {converter: fallbacks.materials.coatedconductor_to_conductor, reason: "pbrt-v3 has no coated conductor; the conductor alone (the clear coat is lost)"}
      measured: {converter: fallbacks.materials.measured_to_diffuse, reason: "pbrt-v3 cannot read pbrt-v4's measured BSDFs; a gray diffuse keeps the geometry visible"}
      subsurface: {converter: fallbacks.materials.subsurface_to_diffuse, reason: "pbrt-v4's subsurface parameters are not converted to pbrt-v3's; a diffuse surface of the material's albedo"}
      plastic: {converter: fallbacks.materials.plastic_to_substrate, accuracy: [fit.quadrature], reason: "pbrt-v3's plastic is not energy-conserving; substrate (FresnelBlend) with Ks = F0(IOR) x specular and Kd matching the plastic's diffuse albedo (23/28 Kd (1-Ks); transpiler/converters/common/plastic_fit.py) is the closer layered model"}
      thindielectric: {converter: fallbacks.materials.thin_to_dielectric, reason: "pbrt-v3 has no thin dielectric; a solid dielectric refracts where the sheet would not"}
      coating: {converter: fallbacks.materials.coating_to_base, reason: "pbrt-v3 has no coating layer"}
      phong: {converter: fallbacks.materials.phong_to_plastic, reason: "pbrt-v3 has no Phong BRDF; alpha = sqrt(2/(n+2))"}
      ward: {converter: fallbacks.materials.ward_to_plastic, reason: "pbrt-v3 has no Ward BRDF"}
      difftrans: {converter: fallbacks.materials.difftrans_to_translucent, reason: "diffuse transmission as translucent with Ks = 0, reflect = 0, transmit = 1"}
      mask: {converter: fallbacks.materials.mask_to_uber, reason: "pbrt-v3 has no opacity wrapper; uber carries the opacity over a diffuse base (as Bitterli's pbrt exports do), any other base loses it"}
      blend: {converter: fallbacks.materials.blend_null_operand, reason: "pbrt-v3's mix crashes on a none material (src/core/api.cpp MakeMaterial makes it a null pointer, src/materials/mixmat.cpp calls it); two nulls are none, one becomes a smooth glass of eta 1"}
      mixture: {converter: fallbacks.materials.mixture_to_blend, reason: "an N-way mixture becomes nested two-way mixes"}
