# LuxCore materials (LuxCoreRender/LuxCore src/slg/scene/parsematerials.cpp, src/slg/materials/*.cpp).
# LuxCore's BSDFs shade both faces of a surface (the shading normal is turned towards the ray), so import wraps
# the reflective ones in a canonical `twosided` and export unwraps it (as for pbrt-v3). Roughness uroughness /
# vroughness drives a Schlick distribution equal to GGX with alpha^2 = u v: it is the GGX alpha
# (src/slg/materials/material.cpp SchlickDistribution_D).
# Emission (`emission*`) and volumes (`volume.interior/exterior`) are moved by the reader onto the objects that
# use the material (an area emitter and the shape's media).
format: luxcore
classes:
  material:
    rules:
      - native: matte
        canonical: diffuse
        wrap: [twosided]
        export_when: "not has_sigma or sigma == 0"
        params:
          kd: {canonical: reflectance, type: spectrum, default: 0.75}
          bumptex: {wrap: bumpmap, canonical: map, type: float_texture}
        fixed:
          sigma: {value: 0}
        ignore: {fast_approx: "no counterpart"}
      - native: roughmatte
        canonical: diffuse
        wrap: [twosided]
        params:
          kd: {canonical: reflectance, type: spectrum, default: 0.75}
          sigma: {canonical: sigma, type: float, default: 0, converter: luxcore.values.sigma_to_degrees,
                  note: "used as radians by LuxCore (src/slg/materials/roughmatte.cpp); canonical sigma is in degrees"}
        ignore: {fast_approx: "no counterpart"}
      - native: mirror
        canonical: conductor
        wrap: [twosided]
        export_when: "eta == 0 and k == 1 and (alpha_u == 0 or not has_alpha_u)"
        params:
          kr: {canonical: specular_reflectance, type: spectrum, default: 1}
        fixed:
          eta: {value: 0}
          k: {value: 1}
          alpha_u: {value: 0}
          alpha_v: {value: 0}
        ignore: {distribution: "a mirror is smooth", ext_ior: "a mirror reflects everything"}
      - native: metal2
        canonical: conductor
        wrap: [twosided]
        approximate: &luxcore_conductor_fresnel "LuxCore's conductor Fresnel (src/slg/textures/fresnel/fresneltexture.cpp FresnelTexture::GeneralEvaluate, Lux's approximation, with sin^2 t = sin^2 i / eta^2 clamped at 0 only) is exact at normal incidence and brighter at oblique angles where eta < 1.5: copper's green 0.714 against 0.626 at 60 degrees and 0.825 against 0.683 at 75 (pyluxcore 2.11.2, rendered: a near-mirror plane under a white constant light)"
        when: "has_preset"
        export: false
        params:
          preset: {canonical: [eta, k], type: string, converter: luxcore.values.metal_preset,
                   note: "LuxCore's spectral presets reduced to RGB as pyluxcore 2.11.2 prints them (src/slg/textures/fresnel/fresnelpreset.cpp)"}
          uroughness: {canonical: alpha_u, type: float_texture, default: 0.1}
          vroughness: {canonical: alpha_v, type: float_texture, default: 0.1}
          fresnel: {drop: "LuxCore uses the preset when both are given (parsematerials.cpp); the fresnel texture is not read"}
          name: {drop: "LuxCore reads `preset` before the legacy `name` (parsematerials.cpp)"}
        fixed:
          distribution: {value: ggx}
      - native: metal2
        canonical: conductor
        wrap: [twosided]
        approximate: *luxcore_conductor_fresnel
        when: "has_name"
        export: false
        note: "`name` is the legacy spelling of `preset` (src/slg/scene/parsematerials.cpp)"
        params:
          name: {canonical: [eta, k], type: string, converter: luxcore.values.metal_preset}
          uroughness: {canonical: alpha_u, type: float_texture, default: 0.1}
          vroughness: {canonical: alpha_v, type: float_texture, default: 0.1}
          fresnel: {drop: "LuxCore uses the preset when both are given (parsematerials.cpp); the fresnel texture is not read"}
        fixed:
          distribution: {value: ggx}
      - native: metal2
        canonical: conductor
        wrap: [twosided]
        approximate: *luxcore_conductor_fresnel
        when: "has_fresnel"
        export_when: "not is_texture(eta) and not is_texture(k)"
        note: "the fresnel texture's complex IOR becomes eta and k (transpiler/converters/luxcore/fresnel.py: fresnelcolor by LuxCore's
               n, k approximation of its kr, fresnelconst n k, fresnelpreset as the RGB n, k LuxCore renders it with,
               fresnelsopra / fresnelluxpop files as sampled spectra); export writes fresnelconst (RGB n, k)"
        params:
          fresnel: {canonical: [eta, k], type: texture, converter: luxcore.fresnel.luxcore_nk, export_args: ["@textures"]}
          uroughness: {canonical: alpha_u, type: float_texture, default: 0.1}
          vroughness: {canonical: alpha_v, type: float_texture, default: 0.1}
          n: {drop: "LuxCore uses the fresnel texture when both are given (parsematerials.cpp)"}
          k: {drop: "LuxCore uses the fresnel texture when both are given (parsematerials.cpp)"}
        fixed:
          distribution: {value: ggx, reason: "LuxCore's Schlick distribution is GGX-like (src/slg/materials/material.cpp SchlickDistribution_D)"}
        ignore: {specular_reflectance: "metal2 has no reflectance scale", ext_ior: "metal2 has no exterior IOR"}
      - native: metal2
        canonical: conductor
        wrap: [twosided]
        approximate: *luxcore_conductor_fresnel
        params:
          n: {canonical: eta, type: spectrum, default: 0.5, converter: luxcore.values.conductor_n,
              note: "named and sampled spectra are reduced to RGB on export (common.spectrum.conductor_rgb)"}
          k: {canonical: k, type: spectrum, default: 0.5, converter: luxcore.values.conductor_k}
          uroughness: {canonical: alpha_u, type: float_texture, default: 0.1}
          vroughness: {canonical: alpha_v, type: float_texture, default: 0.1}
        fixed:
          distribution: {value: ggx, reason: "LuxCore's Schlick distribution is GGX-like (src/slg/materials/material.cpp SchlickDistribution_D)"}
        ignore: {specular_reflectance: "metal2 has no reflectance scale", ext_ior: "metal2 has no exterior IOR"}
      - native: glass
        canonical: dielectric
        export_when: "(alpha_u == 0 or not has_alpha_u) and (alpha_v == 0 or not has_alpha_v)"
        params: &glass
          kr: {canonical: specular_reflectance, type: spectrum, default: 1}
          kt: {canonical: specular_transmittance, type: spectrum, default: 1}
          interiorior: {canonical: int_ior, type: float, default: 1.0,
                        note: "absent: the interior volume's ior (the reader copies it), else 1 (src/slg/materials/material.cpp ExtractInteriorIors)"}
          exteriorior: {canonical: ext_ior, type: float, default: 1.0}
          cauchyb: {drop: "dispersion is not converted"}
          filmthickness: {drop: "thin films are not converted"}
          filmior: {drop: "thin films are not converted"}
        fixed:
          alpha_u: {value: 0}
          alpha_v: {value: 0}
        ignore: {distribution: "a smooth dielectric has no microfacet distribution"}
      - native: roughglass
        canonical: dielectric
        params:
          <<: *glass
          uroughness: {canonical: alpha_u, type: float_texture, default: 0.1}
          vroughness: {canonical: alpha_v, type: float_texture, default: 0.1}
        fixed:
          distribution: {value: ggx, reason: "LuxCore's Schlick distribution is GGX-like (src/slg/materials/material.cpp SchlickDistribution_D)"}
      - native: archglass
        canonical: thindielectric
        params:
          kr: {canonical: specular_reflectance, type: spectrum, default: 1}
          kt: {canonical: specular_transmittance, type: spectrum, default: 1}
          interiorior: {canonical: int_ior, type: float, default: 1.5,
                        note: "absent in the file and no volume: LuxCore uses 1 (src/slg/materials/material.cpp ExtractInteriorIors); written always"}
          exteriorior: {canonical: ext_ior, type: float, default: 1.0}
          filmthickness: {drop: "thin films are not converted"}
          filmior: {drop: "thin films are not converted"}
      - native: glossy2
        canonical: substrate
        wrap: [twosided]
        approximate: "LuxCore's glossy2 is a Schlick coat over a Lambert base (glossy2.cpp): its diffuse Kd/pi (1 - Schlick(ks, wi.h)) exp(-ka d (1/mu_i + 1/mu_o)) is not FresnelBlend's Ashikhmin-Shirley lobe (canonical.md 6.4), and its Schlick distribution and extras differ; kd is scaled to keep the diffuse albedo, ka d kept as the coat absorption (written to stand in for FresnelBlend's falloff), ks copied"
        params:
          kd: {canonical: [diffuse_reflectance, coat_absorption], type: spectrum, default: 0.5, converter: common.plastic_fit.schlick_kd,
               args: [ka, d],
               note: "the canonical substrate's Kd is FresnelBlend's: x P(tau)/(23/28) keeps the diffuse albedo, tau = ka d the coat absorption (material.cpp CoatingAbsorption; canonical.md 6.4)"}
          bumptex: {wrap: bumpmap, canonical: map, type: float_texture}
          ks: {canonical: specular_reflectance, type: spectrum, default: 0.5, converter: luxcore.values.glossy_ks, args: [index]}
          index: {canonical: ~, type: float, export_value: 0}
          uroughness: {canonical: alpha_u, type: float_texture, default: 0.1}
          vroughness: {canonical: alpha_v, type: float_texture, default: 0.1}
          ka: {canonical: ~, type: spectrum, default: 0, converter: common.plastic_fit.coat_ka, export_args: [coat_absorption, diffuse_reflectance],
               note: "read into coat_absorption with d; written as the coat absorption, or FresnelBlend's falloff stand-in (canonical.md 6.4)"}
          d: {canonical: ~, type: float, default: 0, converter: common.plastic_fit.coat_d, export_args: [coat_absorption, diffuse_reflectance]}
          multibounce: {drop: "no counterpart"}
          doublesided: {drop: "no counterpart"}
      - native: glossycoating
        canonical: coating
        wrap: [twosided]
        approximate: "LuxCore's glossy coating (Schlick) as a dielectric coat of the IOR with the same normal reflectance"
        params:
          base: {canonical: bsdf, type: material}
          ks: {canonical: int_ior, type: spectrum, default: 0.5, converter: luxcore.values.ks_to_ior, args: [index]}
          index: {canonical: ~, type: float, export_value: 0}
          uroughness: {canonical: alpha, type: float_texture, default: 0.1}
          vroughness: {canonical: ~, type: float_texture, default: 0.1}
          ka: {drop: "coating absorption is not converted"}
          d: {drop: "coating absorption is not converted"}
          multibounce: {drop: "no counterpart"}
        fixed:
          distribution: {value: ggx}
        ignore: {ext_ior: "the coat faces air", thickness: "folded into ka/d, not converted",
                 sigma_a: "coating absorption is not converted", specular_reflectance: "no counterpart"}
      - native: glossytranslucent
        canonical: translucent
        approximate: "LuxCore's glossy translucent as pbrt-v3's translucent: a diffuse transmission and a glossy reflection"
        params:
          kd: {canonical: diffuse, type: spectrum, default: 0.5}
          kt: {canonical: transmit, type: spectrum, default: 0.5}
          ks: {canonical: specular, type: spectrum, default: 0.5}
          uroughness: {canonical: alpha, type: float_texture, default: 0.1}
          vroughness: {canonical: ~, type: float_texture}
          ks_bf: {drop: "back-face parameters are not converted"}
          uroughness_bf: {drop: "back-face parameters are not converted"}
          vroughness_bf: {drop: "back-face parameters are not converted"}
          ka: {drop: "absorption is not converted"}
          d: {drop: "absorption is not converted"}
          index: {drop: "the index is not converted"}
          multibounce: {drop: "no counterpart"}
        fixed:
          reflect: {value: 1}
        ignore: {reflect: "glossytranslucent reflects kd"}
      - native: mattetranslucent
        canonical: translucent
        export: false
        approximate: "LuxCore's matte translucent as pbrt-v3's translucent without its glossy lobe"
        params:
          kr: {canonical: diffuse, type: spectrum, default: 0.5}
          kt: {canonical: transmit, type: spectrum, default: 0.5}
        fixed:
          specular: {value: 0}
          reflect: {value: 1}
        ignore: {alpha: "no glossy lobe"}
      - native: roughmattetranslucent
        canonical: translucent
        export: false
        approximate: "LuxCore's rough matte translucent as pbrt-v3's translucent (Oren-Nayar sigma lost)"
        params:
          kr: {canonical: diffuse, type: spectrum, default: 0.5}
          kt: {canonical: transmit, type: spectrum, default: 0.5}
          sigma: {drop: "the Oren-Nayar roughness of a translucent surface is not converted"}
        fixed:
          specular: {value: 0}
          reflect: {value: 1}
      - native: mix
        canonical: blend
        params:
          material1: {canonical: bsdf_a, type: material}
          material2: {canonical: bsdf_b, type: material}
          amount: {canonical: weight, type: float_texture, default: 0.5, note: "the weight of material2 (src/slg/materials/mixmat.cpp)"}
      - native: "null"
        canonical: "null"
      - native: twosided
        canonical: twosided
        export_when: "has_bsdf_back"
        params:
          frontmaterial: {canonical: bsdf, type: material}
          backmaterial: {canonical: bsdf_back, type: material}
      - native: __twosided
        canonical: twosided
        import: false
        unwrap: bsdf
      - native: __bumpmap
        canonical: bumpmap
        import: false
        unwrap: bsdf
        merge: {param: bumptex, from: map, type: float_texture}
      - native: carpaint
        canonical: diffuse
        wrap: [twosided]
        export: false
        approximate: "car paint has no canonical counterpart; its diffuse base colour"
        params:
          kd: {canonical: reflectance, type: spectrum, default: 0.5}
          preset: {drop: "car paint presets are not converted"}
          ks1: {drop: "car paint lobes are not converted"}
          ks2: {drop: "car paint lobes are not converted"}
          ks3: {drop: "car paint lobes are not converted"}
          r1: {drop: "car paint lobes are not converted"}
          r2: {drop: "car paint lobes are not converted"}
          r3: {drop: "car paint lobes are not converted"}
          m1: {drop: "car paint lobes are not converted"}
          m2: {drop: "car paint lobes are not converted"}
          m3: {drop: "car paint lobes are not converted"}
          ka: {drop: "absorption is not converted"}
          d: {drop: "absorption is not converted"}
      - native: velvet
        canonical: diffuse
        wrap: [twosided]
        export: false
        approximate: "velvet has no canonical counterpart; a diffuse of its colour"
        params:
          kd: {canonical: reflectance, type: spectrum, default: 0.5}
          p1: {drop: "velvet's falloff is not converted"}
          p2: {drop: "velvet's falloff is not converted"}
          p3: {drop: "velvet's falloff is not converted"}
          thickness: {drop: "velvet's thickness is not converted"}
      - native: cloth
        canonical: diffuse
        wrap: [twosided]
        export: false
        approximate: "cloth has no canonical counterpart; a diffuse of its warp colour"
        params:
          warp_kd: {canonical: reflectance, type: spectrum, default: 0.5}
          preset: {drop: "cloth presets are not converted"}
          weft_kd: {drop: "cloth yarns are not converted"}
          weft_ks: {drop: "cloth yarns are not converted"}
          warp_ks: {drop: "cloth yarns are not converted"}
          repeat_u: {drop: "cloth repeats are not converted"}
          repeat_v: {drop: "cloth repeats are not converted"}
      - native: disney
        canonical: diffuse
        wrap: [twosided]
        export: false
        approximate: "the Disney BRDF has no canonical counterpart yet; a diffuse of its base colour"
        params:
          basecolor: {canonical: reflectance, type: spectrum, default: 0.5}
          subsurface: {drop: "Disney lobes are not converted"}
          roughness: {drop: "Disney lobes are not converted"}
          metallic: {drop: "Disney lobes are not converted"}
          specular: {drop: "Disney lobes are not converted"}
          speculartint: {drop: "Disney lobes are not converted"}
          clearcoat: {drop: "Disney lobes are not converted"}
          clearcoatgloss: {drop: "Disney lobes are not converted"}
          anisotropic: {drop: "Disney lobes are not converted"}
          sheen: {drop: "Disney lobes are not converted"}
          sheentint: {drop: "Disney lobes are not converted"}
    unknown:
      canonical: diffuse
      params: {reflectance: 0.5}
      reason: "this LuxCore material has no counterpart yet; a gray diffuse keeps the geometry visible"
    fallbacks:
      layered: {converter: fallbacks.materials.layered_to_blend, reason: "LuxCore has no layered material; nested blends front to back, layer i weighted by its opacity times the transparency of the layers in front, the last one masked by its opacity (light passing between layers is not followed)"}
      plastic: {converter: fallbacks.materials.plastic_to_glossy2, accuracy: [fit.quadrature], reason: "LuxCore has no layered plastic; glossy2 with Ks = F0(IOR) x specular (Bitterli's mapping) and Kd matching the plastic's diffuse albedo under glossy2's Kd/pi (1 - Schlick(Ks, wi.h)) lobe, its coat absorption ka d fitted to the coat's grazing falloff T(mu) (transpiler/converters/common/plastic_fit.py)"}
      plastic_additive: {converter: fallbacks.materials.plastic_additive_to_plastic, reason: "pbrt-v3's additive plastic via a layered plastic to glossy2"}
      uber: {converter: fallbacks.materials.uber_to_plastic, reason: "LuxCore has no uber material; its Kd, Ks and eta as glossy2"}
      phong: {converter: fallbacks.materials.phong_to_plastic, reason: "LuxCore has no phong; glossy2 with alpha = sqrt(2/(n+2))"}
      ward: {converter: fallbacks.materials.ward_to_plastic, reason: "LuxCore has no ward; glossy2 with the geometric-mean alpha"}
      mixture: {converter: fallbacks.materials.mixture_to_blend, reason: "LuxCore mixes two materials at a time; nested mix materials whose weights multiply out"}
      difftrans: {converter: fallbacks.materials.difftrans_to_translucent, reason: "LuxCore's matte translucent stands in for a diffuse transmitter"}
      coatedconductor: {converter: fallbacks.materials.coatedconductor_to_conductor, reason: "no coated conductor here; the conductor alone (the clear coat is lost)"}
      measured: {converter: fallbacks.materials.measured_to_diffuse, reason: "measured BSDFs are not converted; a gray diffuse"}
      subsurface: {converter: fallbacks.materials.subsurface_to_diffuse, reason: "subsurface scattering needs volumes; a diffuse of the material's albedo"}
      hair: {converter: fallbacks.materials.measured_to_diffuse, reason: "LuxCore's hair is a strands shape; a gray diffuse"}
      mask: {converter: fallbacks.materials.wrapper_to_base, reason: "opacity masks are not converted (LuxCore's transparency differs); the base material"}
      normalmap: {converter: fallbacks.materials.wrapper_to_base, reason: "normal map files are not converted; the base material"}
