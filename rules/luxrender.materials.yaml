# LuxRender 1.x materials (LuxRender/Lux materials/*.cpp). Lux BSDFs reflect on both sides like pbrt's,
# so reflective materials import wrapped in `twosided` and export unwraps it. Roughness (`uroughness`,
# `vroughness`) drives a Schlick distribution equal to GGX with alpha^2 = u*v: it is the GGX alpha already
# (core/reflection/microfacetdistribution/schlickdistribution.h).
format: luxrender
classes:
  material:
    rules:
      - native: matte
        canonical: diffuse
        wrap: [twosided]
        params:
          Kd: {canonical: reflectance, type: spectrum, default: 0.9}
          sigma: {canonical: sigma, type: float_texture, default: 0, note: "Oren-Nayar sigma in degrees (orennayar.h)"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
          bumpmapsampledistance: {drop: "the bump sampling distance is not converted"}
      - native: mattetranslucent
        canonical: translucent
        note: "diffuse reflection Kr plus diffuse transmission Kt (materials/mattetranslucent.cpp)"
        fixed:
          diffuse: {value: 1, reason: "Lux mattetranslucent has no separate diffuse colour"}
          specular: {value: 0, reason: "Lux mattetranslucent has no specular lobe"}
          alpha: {value: 0.1}
        params:
          Kr: {canonical: reflect, type: spectrum, default: 1}
          Kt: {canonical: transmit, type: spectrum, default: 1}
          sigma: {drop: "the Oren-Nayar roughness of mattetranslucent is not converted"}
          energyconserving: {drop: "energy conservation of Kr + Kt is not converted"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: glossy
        canonical: substrate
        wrap: [twosided]
        note: "Lux 1.x 'glossy' is the Glossy2 class: a diffuse base under a Schlick-Fresnel glossy coat, pbrt's FresnelBlend family (materials/glossy2.cpp)"
        params: &glossy
          index: {canonical: ~, type: float, default: 0, export_value: 0}
          Kd: {canonical: [diffuse_reflectance, coat_absorption], type: spectrum, default: 1, converter: common.plastic_fit.schlick_kd,
               args: [Ka, d],
               note: "the canonical substrate's Kd is FresnelBlend's: x P(tau)/(23/28) keeps the diffuse albedo, tau = Ka d the coat absorption (schlickbsdf.cpp CoatingAbsorption; canonical.md 6.4)"}
          Ks: {canonical: specular_reflectance, type: spectrum, default: 1, converter: luxrender.values.glossy_ks, args: [index],
               note: "index > 0 scales Ks by ((n-1)/(n+1))^2 (glossy2.cpp)"}
          uroughness: {canonical: alpha_u, type: float_texture, default: 0.1}
          vroughness: {canonical: alpha_v, type: float_texture, default: 0.1}
          Ka: {canonical: ~, type: spectrum, default: 0, converter: common.plastic_fit.coat_ka, export_args: [coat_absorption, diffuse_reflectance],
               note: "read into coat_absorption with d; written as the coat absorption, or FresnelBlend's falloff stand-in (canonical.md 6.4)"}
          d: {canonical: ~, type: float, default: 0, converter: common.plastic_fit.coat_d, export_args: [coat_absorption, diffuse_reflectance]}
          multibounce: {drop: "multiple-bounce coating simulation is not converted"}
          separable: {drop: "the separable coating model switch is not converted"}
          sigma: {drop: "the base's Oren-Nayar roughness is not converted"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - {native: glossy2, canonical: substrate, wrap: [twosided], export: false, params: *glossy,
         note: "not a Lux 1.x name (Lux materials/glossy2.cpp registers it as glossy) but LuxCore's; read as glossy"}
      - {native: glossy_lossy, canonical: substrate, wrap: [twosided], export: false, params: *glossy}
      - native: substrate
        canonical: substrate
        wrap: [twosided]
        export: false
        note: "an alias of glossy_lossy (Lux materials/glossy.cpp)"
        params: *glossy
      - native: plastic
        canonical: substrate
        wrap: [twosided]
        export: false
        note: "an alias of glossy_lossy (Lux materials/glossy.cpp); pbrt's `roughness` is not a Lux parameter"
        params:
          <<: *glossy
          roughness: {drop: "not a Lux 1.x parameter: Lux's plastic (glossy_lossy) ignores it and uses uroughness/vroughness"}
      - native: glossycoating
        canonical: coating
        note: "a Schlick glossy coat over `basematerial` (materials/glossycoating.cpp)"
        fixed:
          distribution: {value: ggx}
          ext_ior: {value: 1.0, tolerance: 0.001}
          specular_reflectance: {value: 1}
        params:
          basematerial: {canonical: bsdf, type: material}
          Ks: {canonical: ~, type: spectrum, default: 1, export_value: 1}
          index: {canonical: int_ior, type: float, default: 0, converter: luxrender.values.coating_ior, args: [Ks]}
          uroughness: {canonical: alpha, type: float_texture, default: 0.1}
          vroughness: {canonical: ~, type: float_texture, default: 0.1}
          Ka: {drop: "coating absorption is not converted"}
          d: {drop: "coating absorption depth is not converted"}
          multibounce: {drop: "multiple-bounce coating simulation is not converted"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
        ignore: {thickness: "Lux coats have no thickness", sigma_a: "coating absorption is not written"}
      - native: glass
        canonical: thindielectric
        when: "has_architectural and architectural == true"
        export_when: "true"
        params: &glass
          Kr: {canonical: specular_reflectance, type: spectrum, default: 1}
          Kt: {canonical: specular_transmittance, type: spectrum, default: 1}
          "@ext_ior": {canonical: ext_ior, default: 1.0, export: false, note: "Lux glass sits in vacuum (the exterior volume is not read)"}
          index: {canonical: int_ior, type: float_texture, default: 1.5, converter: luxrender.values.index, export_args: [ext_ior]}
          architectural: {canonical: ~, type: bool, default: false, export_value: true}
          cauchyb: {drop: "dispersion (Cauchy B) is not converted"}
          film: {drop: "thin-film interference is not converted"}
          filmindex: {drop: "thin-film interference is not converted"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: roughglass
        canonical: dielectric
        export_when: "(has_alpha_u and alpha_u != 0) or (has_alpha_v and alpha_v != 0)"
        fixed:
          distribution: {value: ggx, reason: "Lux's Schlick distribution is GGX-like (core/reflection/microfacetdistribution/schlickdistribution.h); a Beckmann alpha is used as the GGX alpha"}
        params:
          Kr: {canonical: specular_reflectance, type: spectrum, default: 1}
          Kt: {canonical: specular_transmittance, type: spectrum, default: 1}
          "@ext_ior": {canonical: ext_ior, default: 1.0, export: false}
          index: {canonical: int_ior, type: float_texture, default: 1.5, converter: luxrender.values.index, export_args: [ext_ior]}
          uroughness: {canonical: alpha_u, type: float_texture, default: 0.001}
          vroughness: {canonical: alpha_v, type: float_texture, default: 0.001}
          cauchyb: {drop: "dispersion (Cauchy B) is not converted"}
          dispersion: {drop: "dispersion is not converted"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: glass
        canonical: dielectric
        params:
          <<: *glass
          architectural: {canonical: ~, type: bool, default: false}
        ignore: {alpha_u: "smooth glass (export_when of roughglass)", alpha_v: "smooth glass", distribution: "smooth glass"}
      - native: glass2
        canonical: dielectric
        export: false
        approximate: "glass2 takes its IOR from the Interior/Exterior volumes' fresnel (Lux materials/glass2.cpp, volumes/*.cpp); Lux's default 1.5 is assumed"
        fixed:
          int_ior: {value: 1.5}
          ext_ior: {value: 1.0}
        params:
          architectural: {drop: "architectural glass2 is not converted"}
          dispersion: {drop: "dispersion is not converted"}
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
          Kr: {canonical: specular_reflectance, type: spectrum, default: 1}
          film: {drop: "thin-film interference is not converted"}
          filmindex: {drop: "thin-film interference is not converted"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: metal
        canonical: conductor
        wrap: [twosided]
        export_when: "named(eta, 'metal-Al-') or named(eta, 'metal-Ag-') or named(eta, 'metal-Au-') or named(eta, 'metal-Cu-')"
        note: "`name` is a SOPRA .nk / LuxPop file or a preset (materials/metal.cpp); default aluminium"
        fixed:
          distribution: {value: ggx, reason: "Lux's Schlick distribution is GGX-like (core/reflection/microfacetdistribution/schlickdistribution.h)"}
          specular_reflectance: {value: 1, reason: "Lux metal has no reflectance factor"}
          ext_ior: {value: 1.0, tolerance: 0.001, reason: "Lux conductors sit in vacuum"}
        params:
          name: {canonical: eta, type: string, default: aluminium, converter: luxrender.values.metal_eta}
          "@k": {canonical: k, default: ~, converter: luxrender.values.metal_k, args: [name], export: false}
          filename: {drop: "metal data files (SOPRA .nk, LuxPop) are not read; the `name` preset (aluminium by default) is used"}
          uroughness: {canonical: alpha_u, type: float_texture, default: 0.1}
          vroughness: {canonical: alpha_v, type: float_texture, default: 0.1}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
        ignore: {k: "the preset names eta and k together"}
      - native: metal2
        canonical: conductor
        wrap: [twosided]
        export_when: "not is_texture(eta) and not is_texture(k)"
        note: "the fresnel texture's complex IOR becomes eta and k (transpiler/converters/luxrender/fresnel.py: fresnelcolor by Lux's n, k
               approximation of its Kr, constant = a dielectric IOR (k 0), preset as the named spectrum, sopra / luxpop /
               fresnelname files as sampled spectra); export writes `preset` for Al/Ag/Au/Cu named spectra (after the
               `metal` rule), else fresnelcolor with the Kr that keeps the normal reflectance (Lux 1.x has no n, k constant)"
        fixed:
          distribution: {value: ggx, reason: "Lux's Schlick distribution is GGX-like (core/reflection/microfacetdistribution/schlickdistribution.h)"}
          specular_reflectance: {value: 1, reason: "Lux metal2 has no reflectance factor"}
          ext_ior: {value: 1.0, tolerance: 0.001, reason: "Lux conductors sit in vacuum"}
        params:
          fresnel: {canonical: [eta, k], type: texture, default: 5, converter: luxrender.fresnel.lux_nk, export_args: ["@textures"],
                    note: "default: a constant fresnel 5, i.e. eta 5, k 0 (materials/metal2.cpp, textures/constant.h)"}
          uroughness: {canonical: alpha_u, type: float_texture, default: 0.1}
          vroughness: {canonical: alpha_v, type: float_texture, default: 0.1}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: shinymetal
        canonical: conductor
        wrap: [twosided]
        export: false
        approximate: "shinymetal's specular (Kr) and glossy (Ks) colours become one conductor whose complex IOR reflects Ks at normal incidence"
        fixed:
          distribution: {value: ggx}
        params:
          Ks: {canonical: [eta, k], type: spectrum, default: 1, converter: luxrender.values.shinymetal_nk}
          Kr: {canonical: specular_reflectance, type: spectrum, default: 1}
          uroughness: {canonical: alpha_u, type: float_texture, default: 0.1}
          vroughness: {canonical: alpha_v, type: float_texture, default: 0.1}
          roughness: {drop: "not a Lux 1.x shinymetal parameter (ignored by Lux)"}
          film: {drop: "thin-film interference is not converted"}
          filmindex: {drop: "thin-film interference is not converted"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: carpaint
        canonical: plastic
        wrap: [twosided]
        export: false
        approximate: "car paint (three Cook-Torrance lobes over a base) becomes a layered plastic of its base colour"
        fixed:
          int_ior: {value: 1.5}
          ext_ior: {value: 1.0}
          alpha: {value: 0.1}
          distribution: {value: ggx}
          specular_reflectance: {value: 1}
        params:
          Kd: {canonical: diffuse_reflectance, type: spectrum, default: [0.0012, 0.0015, 0.0018], note: "the 'ford f8' base colour"}
          name: {drop: "car paint presets are not converted"}
          Ks1: {drop: "car paint lobes are not converted"}
          Ks2: {drop: "car paint lobes are not converted"}
          Ks3: {drop: "car paint lobes are not converted"}
          R1: {drop: "car paint lobes are not converted"}
          R2: {drop: "car paint lobes are not converted"}
          R3: {drop: "car paint lobes are not converted"}
          M1: {drop: "car paint lobes are not converted"}
          M2: {drop: "car paint lobes are not converted"}
          M3: {drop: "car paint lobes are not converted"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: velvet
        canonical: diffuse
        wrap: [twosided]
        export: false
        approximate: "velvet (a retro-reflective fibre BRDF) becomes a diffuse surface of its colour"
        params:
          Kd: {canonical: reflectance, type: spectrum, default: 0.3}
          p1: {drop: "velvet's fibre parameters are not converted"}
          p2: {drop: "velvet's fibre parameters are not converted"}
          p3: {drop: "velvet's fibre parameters are not converted"}
          thickness: {drop: "velvet's fibre parameters are not converted"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: cloth
        canonical: diffuse
        wrap: [twosided]
        export: false
        approximate: "cloth (woven yarn model) becomes a diffuse surface of its warp colour"
        params:
          warp_Kd: {canonical: reflectance, type: spectrum, default: 0.5}
          presetname: {drop: "cloth presets are not converted"}
          warp_Ks: {drop: "cloth yarn lobes are not converted"}
          weft_Kd: {drop: "cloth yarn lobes are not converted"}
          weft_Ks: {drop: "cloth yarn lobes are not converted"}
          repeat_u: {drop: "cloth repeat is not converted"}
          repeat_v: {drop: "cloth repeat is not converted"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: scatter
        canonical: diffuse
        wrap: [twosided]
        export: false
        approximate: "scatter (a phase-function surface for volumes) becomes a diffuse surface of its colour"
        params:
          Kd: {canonical: reflectance, type: spectrum, default: 0.9}
          g: {drop: "the phase function's asymmetry is not converted"}
      - native: glossytranslucent
        canonical: translucent
        export: false
        approximate: "glossytranslucent becomes pbrt-style translucent: diffuse Kd, specular Ks, transmission Kt"
        fixed:
          reflect: {value: 1}
        params:
          Kd: {canonical: diffuse, type: spectrum, default: 1}
          Ks: {canonical: specular, type: spectrum, default: 1}
          Kt: {canonical: transmit, type: spectrum, default: 1}
          uroughness: {canonical: alpha, type: float_texture, default: 0.1}
          vroughness: {drop: "anisotropic roughness is not converted"}
          index: {drop: "the coat index is not converted"}
          Ka: {drop: "coating absorption is not converted"}
          d: {drop: "coating absorption depth is not converted"}
          multibounce: {drop: "not converted"}
          onesided: {drop: "back-face coating settings are not converted"}
          bumpmap: {wrap: bumpmap, canonical: map, type: float_texture}
      - native: mix
        canonical: blend
        params:
          amount: {canonical: weight, type: float_texture, default: 0.5, converter: common.values.to_gray,
                   note: "(1 - amount) m1 + amount m2 (materials/mixmaterial.cpp): m2 is the blend's second"}
          namedmaterial1: {canonical: bsdf_a, type: material}
          namedmaterial2: {canonical: bsdf_b, type: material}
      - native: doubleside
        canonical: twosided
        export_when: "has_bsdf_back"
        params:
          frontnamedmaterial: {canonical: bsdf, type: material}
          backnamedmaterial: {canonical: bsdf_back, type: material}
          usefrontforfront: {drop: "not converted"}
          usefrontforback: {drop: "not converted"}
      - native: layered
        canonical: layered
        note: "up to four materials stacked front (namedmaterial1) to back, each mixed with a null by its opacity
               (materials/layeredmaterial.cpp, core/reflection/bsdf/layeredbsdf.cpp); targets without it get nested
               blends (fallbacks.materials.layered_to_blend)"
        params:
          namedmaterial1: {canonical: bsdf_0, type: material}
          namedmaterial2: {canonical: bsdf_1, type: material}
          namedmaterial3: {canonical: bsdf_2, type: material}
          namedmaterial4: {canonical: bsdf_3, type: material}
          opacity1: {canonical: opacity_0, type: float_texture, default: 1}
          opacity2: {canonical: opacity_1, type: float_texture, default: 1}
          opacity3: {canonical: opacity_2, type: float_texture, default: 1}
          opacity4: {canonical: opacity_3, type: float_texture, default: 1}
      - native: "null"
        canonical: "null"
      - native: __twosided
        canonical: twosided
        import: false
        export_when: "not has_bsdf_back"
        unwrap: bsdf
      - native: __bumpmap
        canonical: bumpmap
        import: false
        unwrap: bsdf
        merge: {param: bumpmap, from: map, type: float_texture}
    unknown:
      canonical: diffuse
      params: {reflectance: 0.9}
      reason: "an unknown Lux material type: a matte of Lux's default colour instead"
    fallbacks:
      plastic: {converter: fallbacks.materials.plastic_to_glossy2, accuracy: [fit.quadrature], reason: "Lux glossy is a Schlick coat over a Lambert base (schlickbsdf.cpp); Ks = F0(IOR) x specular and Kd matching the plastic's diffuse albedo, its coat absorption Ka d fitted to the coat's grazing falloff (transpiler/converters/common/plastic_fit.py)"}
      plastic_additive: {converter: fallbacks.materials.plastic_additive_to_plastic, reason: "the additive plastic becomes a layered plastic, then Lux glossy"}
      uber: {converter: fallbacks.materials.uber_to_plastic, reason: "Lux 1.x has no uber material; a plastic of its diffuse and specular colours"}
      phong: {converter: fallbacks.materials.phong_to_plastic, reason: "Lux 1.x has no Phong BRDF; alpha = sqrt(2/(n+2))"}
      ward: {converter: fallbacks.materials.ward_to_plastic, reason: "Lux 1.x has no Ward BRDF"}
      conductor: {converter: fallbacks.materials.conductor_to_preset, reason: "a textured eta or k has no Lux fresnel texture; the metal preset of nearest normal reflectance (aluminium, silver, gold, copper)"}
      coatedconductor: {converter: fallbacks.materials.coatedconductor_to_conductor, reason: "Lux 1.x has no coated conductor; the conductor alone"}
      measured: {converter: fallbacks.materials.measured_to_diffuse, reason: "Lux cannot read measured BSDFs; a gray diffuse"}
      subsurface: {converter: fallbacks.materials.subsurface_to_diffuse, reason: "Lux 1.x subsurface is a volume; a diffuse surface of the material's albedo"}
      difftrans: {converter: fallbacks.materials.difftrans_to_translucent, reason: "diffuse transmission as mattetranslucent with Kr = 0"}
      mask: {converter: fallbacks.materials.mask_to_lux_base, reason: "Lux 1.x has no opacity wrapper (only null + mix); the base material, opacity lost"}
      mixture: {converter: fallbacks.materials.mixture_to_blend, reason: "an N-way mixture becomes nested two-way mixes"}
      hair: {converter: fallbacks.materials.to_diffuse, reason: "Lux 1.x has no hair BSDF; a gray diffuse"}
      normalmap: {converter: fallbacks.materials.unwrap_bsdf, reason: "Lux 1.x normal maps are float textures used as bumpmap; the map is lost"}
