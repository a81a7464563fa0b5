# pbrt-v4 materials (settled against mmp/pbrt-v4 src/pbrt/materials.cpp,
# materials.h, bxdfs.h, util/scattering.h, util/spectrum.cpp and parser.cpp upgradeMaterial).
#
# Sidedness: every reflective pbrt-v4 BxDF works from both sides (DiffuseBxDF::f tests SameHemisphere only,
# bxdfs.h; CoatedDiffuseBxDF/CoatedConductorBxDF are LayeredBxDF<..., twoSided = true>, bxdfs.h;
# MeasuredBxDF::f flips wo/wi below the surface, bxdfs.cpp), so import wraps diffuse, conductor, coateddiffuse,
# coatedconductor and measured in a canonical `twosided` and export unwraps it. Dielectrics, diffuse
# transmission, subsurface, hair, mix and interface are not wrapped (as pbrt-v3's glass and mix).
#
# Roughness: pbrt-v4 is Trowbridge-Reitz (GGX) only; alpha = sqrt(roughness) with remaproughness true (the
# default), alpha = roughness with it false (util/scattering.h RoughnessToAlpha; checked by
# rendering: docs/canonical.md section 6.2). EXPORT CONVENTION: remaproughness true with roughness = alpha^2 when every roughness slot of the
# material is a number; remaproughness false with roughness = alpha when one is a texture
# (pbrt_v4.roughness.pbrt4_remap_ok, converters/pbrt_v4/roughness.py). pbrt-v3's polynomial remap is never applied to v4
# values: a v3 plastic's default roughness 0.1 is canonical alpha 0.4621 and is written as v4 roughness
# 0.2135 (pbrt-v4 --upgrade writes nothing and so renders roughness 0; parser.cpp upgradeMaterial).
#
# Other conventions: `displacement` (bump mapping, materials.h BumpMap, as v3's bumpmap) becomes the canonical
# `bumpmap` wrapper; `normalmap` (an image file, tangent space, read as linear: scene.cpp) a canonical
# `normalmap` wrapper with `filename`. A named glass `eta` keeps the name in `int_ior_spectrum` next to a
# representative number in `int_ior` (n_d). mix: `"string materials" [A B]` picks materials[1] with
# probability `amount` (materials.h MixMaterial::ChooseMaterial: `amt < u ? materials[0] : materials[1]`), so
# A = bsdf_a, B = bsdf_b and amount = the canonical blend weight, with no swap (pbrt-v3's mix is the other way
# round; parser.cpp upgradeMaterial swaps the names).
format: pbrt-v4
classes:
  material:
    rules:
      - native: diffuse
        canonical: diffuse
        wrap: [twosided]
        fixed:
          sigma: {value: 0, reason: "pbrt-v4 diffuse is Lambertian: DiffuseMaterial::Create reads no Oren-Nayar sigma (materials.cpp); --upgrade drops it silently"}
        params:
          reflectance: {canonical: reflectance, type: spectrum, default: 0.5, converter: pbrt_v4.materials.pbrt4_albedo}
          displacement: {wrap: bumpmap, canonical: map, type: float_texture}
          normalmap: {wrap: normalmap, canonical: filename, type: image}
        ignore: {fast_approx: "Mitsuba's Oren-Nayar speed switch; pbrt-v4 diffuse is Lambertian"}

      # A canonical mirror (eta 0, k 1) with a reflectance factor (pbrt-v3 mirror Kr 0.9): pbrt-v4's
      # `reflectance` form has exactly that reflectance at normal incidence (eta 1, k = 2 sqrt(r)/sqrt(1-r),
      # materials.h ConductorMaterial::GetBxDF). Export only.
      - native: conductor
        canonical: conductor
        import: false
        wrap: [twosided]
        export_when: "eta == 0 and k == 1 and has_specular_reflectance and specular_reflectance != 1"
        approximate: "a mirror scaled by a reflectance is written as pbrt-v4's reflectance form: equal at normal incidence, its Fresnel rises toward 1 at grazing angles"
        fixed:
          eta: {value: 0}
          k: {value: 1}
          distribution: {value: ggx, reason: "pbrt-v4 conductors are Trowbridge-Reitz (GGX) only; the Beckmann alpha is used as the GGX alpha"}
          ext_ior: {value: 1.0, tolerance: 0.001, reason: "pbrt-v4 conductors sit in vacuum"}
        params: &conductor_roughness_after_reflectance
          reflectance: {canonical: specular_reflectance, type: spectrum, converter: pbrt_v4.materials.pbrt4_albedo}
          remaproughness: {canonical: ~, type: bool, default: true, converter: pbrt_v4.roughness.pbrt4_remap_ok, export_args: [alpha_u, alpha_v]}
          roughness: {canonical: [alpha_u, alpha_v], broadcast: true, type: float_texture, default: 0,
                      converter: pbrt_v4.roughness.pbrt4_to_alpha, args: [remaproughness]}
          uroughness: {canonical: alpha_u, type: float_texture, converter: pbrt_v4.roughness.pbrt4_to_alpha, args: [remaproughness],
                       export_when: "alpha_u != alpha_v"}
          vroughness: {canonical: alpha_v, type: float_texture, converter: pbrt_v4.roughness.pbrt4_to_alpha, args: [remaproughness],
                       export_when: "alpha_u != alpha_v"}
      - native: conductor
        canonical: conductor
        wrap: [twosided]
        fixed:
          distribution: {value: ggx, reason: "pbrt-v4 conductors are Trowbridge-Reitz (GGX) only; the Beckmann alpha is used as the GGX alpha"}
          specular_reflectance: {value: 1, reason: "pbrt-v4 conductor eta/k have no reflectance factor (materials.cpp ConductorMaterial::Create)"}
          ext_ior: {value: 1.0, tolerance: 0.001, reason: "pbrt-v4 conductors sit in vacuum"}
        params:
          eta: {canonical: eta, type: spectrum, default: {named: metal-Cu-eta}, converter: pbrt_v4.materials.pbrt4_conductor_eta, export_args: [k],
                note: "default copper, metal-Cu-eta / metal-Cu-k (materials.cpp ConductorMaterial::Create); an RGB eta/k within 2% of one of
                       pbrt-v4's named metals is written as that metal's spectrum (transpiler/converters/common/spectrum.py, conductor_to_named)"}
          k: {canonical: k, type: spectrum, default: {named: metal-Cu-k}, converter: pbrt_v4.materials.pbrt4_conductor_k, export_args: [eta]}
          reflectance: {canonical: [eta, k, specular_reflectance], type: spectrum, converter: pbrt_v4.materials.pbrt4_reflectance,
                        export: false, note: "eta 1, k = 2 sqrt(r)/sqrt(1-r), r <= 0.9999 (materials.h); given with eta/k it is fatal in pbrt-v4"}
          remaproughness: {canonical: ~, type: bool, default: true, converter: pbrt_v4.roughness.pbrt4_remap_ok, export_args: [alpha_u, alpha_v]}
          roughness: {canonical: [alpha_u, alpha_v], broadcast: true, type: float_texture, default: 0,
                      converter: pbrt_v4.roughness.pbrt4_to_alpha, args: [remaproughness],
                      note: "v4 default 0 (pbrt-v3 metal's was 0.01, which canonical carries as alpha 0.139)"}
          uroughness: {canonical: alpha_u, type: float_texture, converter: pbrt_v4.roughness.pbrt4_to_alpha, args: [remaproughness],
                       export_when: "alpha_u != alpha_v"}
          vroughness: {canonical: alpha_v, type: float_texture, converter: pbrt_v4.roughness.pbrt4_to_alpha, args: [remaproughness],
                       export_when: "alpha_u != alpha_v"}
          displacement: {wrap: bumpmap, canonical: map, type: float_texture}
          normalmap: {wrap: normalmap, canonical: filename, type: image}

      # Layered plastic: a diffuse base under a dielectric interface = canonical `plastic` (Mitsuba's).
      - native: coateddiffuse
        canonical: plastic
        wrap: [twosided]
        fixed:
          specular_reflectance: {value: 1, reason: "pbrt-v4 coateddiffuse has no specular factor: the coat's Fresnel sets the highlight"}
          ext_ior: {value: 1.0, tolerance: 0.001, reason: "pbrt-v4 surfaces sit in vacuum"}
          distribution: {value: ggx, reason: "pbrt-v4's coat is Trowbridge-Reitz (GGX) only; the Beckmann alpha is used as the GGX alpha"}
          nonlinear: {value: true, reason: "pbrt-v4 simulates the bounces inside the coat (LayeredBxDF random walk, bxdfs.h): the colour shift that Mitsuba's nonlinear=false removes stays"}
          layer_model: {value: random_walk, reason: "pbrt-v4's coateddiffuse follows light through the coat by a random walk (LayeredBxDF::f, src/pbrt/bxdfs.h); a closed-form plastic (Mitsuba, Tungsten) gives another colour and highlight"}
        params:
          reflectance: {canonical: diffuse_reflectance, type: spectrum, default: 0.5, converter: pbrt_v4.materials.pbrt4_albedo}
          eta: {canonical: int_ior, type: float, default: 1.5, converter: pbrt_v4.materials.pbrt4_eta, export_args: [ext_ior]}
          remaproughness: {canonical: ~, type: bool, default: true, converter: pbrt_v4.roughness.pbrt4_remap_ok, export_args: [alpha, alpha_u, alpha_v]}
          roughness: {canonical: alpha, type: float_texture, default: 0, converter: pbrt_v4.roughness.pbrt4_to_alpha, args: [remaproughness],
                      export_when: "not (has_alpha_u and has_alpha_v)", note: "v4 default 0 (pbrt-v3 plastic's was 0.1)"}
          uroughness: {canonical: [alpha, alpha_u, alpha_v], type: float_texture, converter: pbrt_v4.roughness.pbrt4_u_to_alphas,
                       args: [vroughness, roughness, remaproughness], export_when: "has_alpha_u and has_alpha_v",
                       note: "u and v fall back to roughness (materials.cpp CoatedDiffuseMaterial::Create); the canonical
                              plastic's alpha is their value, or their geometric mean with alpha_u/alpha_v kept"}
          vroughness: {canonical: [alpha, alpha_u, alpha_v], type: float_texture, converter: pbrt_v4.roughness.pbrt4_v_to_alphas,
                       args: [uroughness, roughness, remaproughness], export_when: "has_alpha_u and has_alpha_v"}
          thickness: {canonical: thickness, type: float_texture, note: "pbrt-v4 only (default 0.01); absent: pbrt-v4's default applies"}
          albedo: {canonical: albedo, type: spectrum, converter: pbrt_v4.materials.pbrt4_albedo, note: "albedo of the medium inside the coat (default 0)"}
          g: {canonical: g, type: float_texture}
          maxdepth: {canonical: max_depth, type: integer}
          nsamples: {canonical: nsamples, type: integer}
          displacement: {wrap: bumpmap, canonical: map, type: float_texture}
          normalmap: {wrap: normalmap, canonical: filename, type: image}

      - native: coatedconductor
        canonical: coatedconductor
        wrap: [twosided]
        fixed:
          distribution: {value: ggx, reason: "pbrt-v4 is Trowbridge-Reitz (GGX) only"}
        params:
          interface.eta: {canonical: interface_eta, type: float, default: 1.5, converter: pbrt_v4.materials.pbrt4_eta}
          thickness: {canonical: thickness, type: float_texture, default: 0.01}
          remaproughness: {canonical: ~, type: bool, default: true, converter: pbrt_v4.roughness.pbrt4_remap_ok,
                           export_args: [interface_alpha_u, interface_alpha_v, conductor_alpha_u, conductor_alpha_v]}
          interface.roughness: {canonical: [interface_alpha_u, interface_alpha_v], broadcast: true, type: float_texture, default: 0,
                                converter: pbrt_v4.roughness.pbrt4_to_alpha, args: [remaproughness]}
          interface.uroughness: {canonical: interface_alpha_u, type: float_texture, converter: pbrt_v4.roughness.pbrt4_to_alpha,
                                 args: [remaproughness], export_when: "interface_alpha_u != interface_alpha_v"}
          interface.vroughness: {canonical: interface_alpha_v, type: float_texture, converter: pbrt_v4.roughness.pbrt4_to_alpha,
                                 args: [remaproughness], export_when: "interface_alpha_u != interface_alpha_v"}
          conductor.eta: {canonical: conductor_eta, type: spectrum, default: {named: metal-Cu-eta}, converter: pbrt_v4.materials.pbrt4_conductor_eta,
                          export_args: [conductor_k], export_when: "not has_reflectance", note: "divided by interface.eta inside pbrt-v4 (materials.cpp)"}
          conductor.k: {canonical: conductor_k, type: spectrum, default: {named: metal-Cu-k}, converter: pbrt_v4.materials.pbrt4_conductor_k,
                        export_args: [conductor_eta], export_when: "not has_reflectance"}
          reflectance: {canonical: reflectance, type: spectrum, converter: pbrt_v4.materials.pbrt4_albedo, note: "instead of conductor.eta/k; both are fatal"}
          conductor.roughness: {canonical: [conductor_alpha_u, conductor_alpha_v], broadcast: true, type: float_texture, default: 0,
                                converter: pbrt_v4.roughness.pbrt4_to_alpha, args: [remaproughness]}
          conductor.uroughness: {canonical: conductor_alpha_u, type: float_texture, converter: pbrt_v4.roughness.pbrt4_to_alpha,
                                 args: [remaproughness], export_when: "conductor_alpha_u != conductor_alpha_v"}
          conductor.vroughness: {canonical: conductor_alpha_v, type: float_texture, converter: pbrt_v4.roughness.pbrt4_to_alpha,
                                 args: [remaproughness], export_when: "conductor_alpha_u != conductor_alpha_v"}
          albedo: {canonical: albedo, type: spectrum, converter: pbrt_v4.materials.pbrt4_albedo}
          g: {canonical: g, type: float_texture}
          maxdepth: {canonical: max_depth, type: integer}
          nsamples: {canonical: nsamples, type: integer}
          displacement: {wrap: bumpmap, canonical: map, type: float_texture}
          normalmap: {wrap: normalmap, canonical: filename, type: image}

      # A named glass keeps its dispersion for pbrt-v4 in int_ior_spectrum; int_ior is its n_d.
      - native: dielectric
        canonical: dielectric
        when: "eta in ['glass-BK7', 'glass-BAF10', 'glass-FK51A', 'glass-LASF9', 'glass-F5', 'glass-F10', 'glass-F11']"
        export_when: "has_int_ior_spectrum"
        fixed:
          distribution: &dielectric_ggx {value: ggx, reason: "pbrt-v4 dielectrics are Trowbridge-Reitz (GGX) only; the Beckmann alpha is used as the GGX alpha"}
          specular_reflectance: &dielectric_r {value: 1, reason: "pbrt-v4 dielectric has no reflectance factor"}
          specular_transmittance: &dielectric_t {value: 1, reason: "pbrt-v4 dielectric has no transmittance factor"}
          ext_ior: {value: 1.0, tolerance: 0.001, reason: "a named glass is written relative to vacuum"}
        params:
          eta: {canonical: [int_ior, int_ior_spectrum], type: spectrum, converter: pbrt_v4.materials.pbrt4_glass_eta,
                note: "named glasses of src/pbrt/util/spectrum.cpp; int_ior = catalogue n_d"}
          remaproughness: &rough_remap {canonical: ~, type: bool, default: true, converter: pbrt_v4.roughness.pbrt4_remap_ok, export_args: [alpha_u, alpha_v]}
          roughness: &rough_iso {canonical: [alpha_u, alpha_v], broadcast: true, type: float_texture, default: 0,
                                 converter: pbrt_v4.roughness.pbrt4_to_alpha, args: [remaproughness]}
          uroughness: &rough_u {canonical: alpha_u, type: float_texture, converter: pbrt_v4.roughness.pbrt4_to_alpha, args: [remaproughness],
                                export_when: "alpha_u != alpha_v"}
          vroughness: &rough_v {canonical: alpha_v, type: float_texture, converter: pbrt_v4.roughness.pbrt4_to_alpha, args: [remaproughness],
                                export_when: "alpha_u != alpha_v"}
          displacement: {wrap: bumpmap, canonical: map, type: float_texture}
          normalmap: {wrap: normalmap, canonical: filename, type: image}
      - native: dielectric
        canonical: dielectric
        fixed:
          distribution: *dielectric_ggx
          specular_reflectance: *dielectric_r
          specular_transmittance: *dielectric_t
        params:
          "@ext_ior": {canonical: ext_ior, default: 1.0, export: false, note: "pbrt-v4's dielectrics sit in vacuum"}
          eta: {canonical: int_ior, type: float, default: 1.5, converter: pbrt_v4.materials.pbrt4_eta, export_args: [ext_ior],
                note: "relative IOR; eta 1 is an index-matched (invisible) boundary"}
          remaproughness: *rough_remap
          roughness: *rough_iso
          uroughness: *rough_u
          vroughness: *rough_v
          displacement: {wrap: bumpmap, canonical: map, type: float_texture}
          normalmap: {wrap: normalmap, canonical: filename, type: image}
        ignore: {int_ior_spectrum: "only a named glass pbrt-v4 lacks gets here; the number int_ior is written"}
      - native: thindielectric
        canonical: thindielectric
        fixed:
          specular_reflectance: {value: 1, reason: "pbrt-v4 thindielectric has no reflectance factor"}
          specular_transmittance: {value: 1, reason: "pbrt-v4 thindielectric has no transmittance factor"}
        params:
          "@ext_ior": {canonical: ext_ior, default: 1.0, export: false}
          eta: {canonical: int_ior, type: float, default: 1.5, converter: pbrt_v4.materials.pbrt4_eta, export_args: [ext_ior]}
          displacement: {wrap: bumpmap, canonical: map, type: float_texture}
          normalmap: {wrap: normalmap, canonical: filename, type: image}

      # Lambertian reflection and transmission; `scale` multiplies both (materials.cpp): folded into constant
      # values; kept as canonical `scale` when one of them is a texture (the product cannot be written).
      - native: diffusetransmission
        canonical: difftrans
        when: "is_texture(reflectance) or is_texture(transmittance)"
        export_when: "has_scale"
        params:
          scale: {canonical: scale, type: float, default: 1}
          reflectance: {canonical: reflectance, type: spectrum, default: 0.25, converter: pbrt_v4.materials.pbrt4_albedo}
          transmittance: {canonical: transmittance, type: spectrum, default: 0.25, converter: pbrt_v4.materials.pbrt4_albedo}
          displacement: {wrap: bumpmap, canonical: map, type: float_texture}
          normalmap: {wrap: normalmap, canonical: filename, type: image}
      - native: diffusetransmission
        canonical: difftrans
        export_when: "has_reflectance"
        params:
          scale: {canonical: ~, type: float, default: 1, export_value: 1}
          reflectance: {canonical: reflectance, type: spectrum, default: 0.25, converter: pbrt_v4.materials.pbrt4_scaled_albedo, args: [scale]}
          transmittance: {canonical: transmittance, type: spectrum, default: 0.25, converter: pbrt_v4.materials.pbrt4_scaled_albedo, args: [scale]}
          displacement: {wrap: bumpmap, canonical: map, type: float_texture}
          normalmap: {wrap: normalmap, canonical: filename, type: image}
      - native: diffusetransmission
        canonical: difftrans
        import: false
        note: "Mitsuba's difftrans only transmits: reflectance 0 must be written (pbrt-v4's default is 0.25)"
        params:
          reflectance: {canonical: ~, type: spectrum, export_value: 0}
          transmittance: {canonical: transmittance, type: spectrum, converter: pbrt_v4.materials.pbrt4_albedo}

      - native: mix
        canonical: blend
        export_when: "not (bsdf_a_type == 'null' or bsdf_b_type == 'null')"
        note: "an interface cannot be an element of a mix (materials.cpp MixMaterial::Create): fallbacks.materials.blend_null_operand"
        params:
          materials: {canonical: [bsdf_a, bsdf_b], type: material, converter: pbrt_v4.materials.pbrt4_mix_pair,
                      note: "materials[1] is chosen with probability amount (materials.h MixMaterial::ChooseMaterial)"}
          amount: {canonical: weight, type: float_texture, default: 0.5, converter: pbrt_v4.materials.pbrt4_gray,
                   note: "a float texture in pbrt-v4; a coloured canonical weight becomes its mean"}

      - native: measured
        canonical: measured
        wrap: [twosided]
        params:
          filename: {canonical: filename, type: file, note: "an RGL .bsdf file (materials.cpp MeasuredMaterial::Create)"}
          displacement: {wrap: bumpmap, canonical: map, type: float_texture}
          normalmap: {wrap: normalmap, canonical: filename, type: image}

      - native: hair
        canonical: hair
        note: "pbrt-v4 uses one of sigma_a, reflectance (alias color) or eumelanin/pheomelanin (default eumelanin 1.3, materials.cpp HairMaterial::Create); none is defaulted here so the choice stays pbrt-v4's"
        params:
          sigma_a: {canonical: sigma_a, type: spectrum}
          reflectance: {canonical: reflectance, type: spectrum, converter: pbrt_v4.materials.pbrt4_albedo}
          color: {canonical: reflectance, type: spectrum, export: false}
          eumelanin: {canonical: eumelanin, type: float_texture}
          pheomelanin: {canonical: pheomelanin, type: float_texture}
          eta: {canonical: eta, type: float_texture, default: 1.55}
          beta_m: {canonical: beta_m, type: float_texture, default: 0.3}
          beta_n: {canonical: beta_n, type: float_texture, default: 0.3}
          alpha: {canonical: scale_angle, type: float_texture, default: 2, note: "cuticle scale tilt in degrees"}

      - native: subsurface
        canonical: subsurface
        note: "scattering from exactly one of: name (preset), sigma_a + sigma_s, reflectance + mfp; none given: pbrt-v4's skin-like defaults (materials.cpp SubsurfaceMaterial::Create), so none is defaulted here"
        fixed:
          distribution: {value: ggx, reason: "pbrt-v4 is Trowbridge-Reitz (GGX) only"}
        params:
          name: {canonical: preset, type: string}
          sigma_a: {canonical: sigma_a, type: spectrum}
          sigma_s: {canonical: sigma_s, type: spectrum}
          reflectance: {canonical: reflectance, type: spectrum, converter: pbrt_v4.materials.pbrt4_albedo}
          mfp: {canonical: mfp, type: spectrum}
          scale: {canonical: scale, type: float, default: 1}
          eta: {canonical: eta, type: float, default: 1.33}
          g: {canonical: g, type: float, default: 0}
          remaproughness: *rough_remap
          roughness: *rough_iso
          uroughness: *rough_u
          vroughness: *rough_v
          displacement: {wrap: bumpmap, canonical: map, type: float_texture}
          normalmap: {wrap: normalmap, canonical: filename, type: image}

      - native: interface
        canonical: "null"
      - native: none
        canonical: "null"
        export: false
        note: "deprecated in pbrt-v4 (materials.cpp Material::Create warns); written back as interface"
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
        merge: {param: displacement, from: map, type: float_texture}
      - native: __normalmap
        canonical: normalmap
        import: false
        unwrap: bsdf
        merge: {param: normalmap, from: filename, type: image}

      # pbrt-v3 names are fatal in pbrt-v4 ("material type unknown"); a file that uses them is not pbrt-v4.
    unknown:
      reason: "pbrt-v4 refuses an unknown material type (materials.cpp Material::Create: fatal); it is dropped"
    fallbacks:
      layered: {converter: fallbacks.materials.layered_to_blend, reason: "pbrt-v4 has no layered material; nested blends front to back, layer i weighted by its opacity times the transparency of the layers in front, the last one masked by its opacity (light passing between layers is not followed)"}
      plastic_additive: {converter: fallbacks.materials.plastic_additive_to_coateddiffuse, reason: "pbrt-v4 has no additive plastic; coateddiffuse with Kd, IOR 1.5 and the same alpha (Ks has no counterpart)"}
      substrate: {converter: fallbacks.materials.substrate_to_coateddiffuse, reason: "pbrt-v4 has no FresnelBlend; coateddiffuse whose coat F0 equals Ks"}
      uber: {converter: fallbacks.materials.uber_to_coateddiffuse, reason: "pbrt-v4 has no uber material; coateddiffuse with its Kd, eta and alpha"}
      translucent: {converter: fallbacks.materials.translucent_to_pbrt4_difftrans, reason: "pbrt-v4 has no translucent material; diffusetransmission keeps its two Lambertian lobes"}
      coating: {converter: fallbacks.materials.coating_to_coated, reason: "pbrt-v4 has no coating wrapper; coateddiffuse or coatedconductor carry the coat over a diffuse or conductor base"}
      mask: {converter: fallbacks.materials.mask_to_base, reason: "pbrt-v4 materials have no opacity (a shape's alpha would carry it)"}
      blend: {converter: fallbacks.materials.blend_null_operand, reason: "pbrt-v4's mix cannot hold an interface material (src/pbrt/materials.cpp MixMaterial::Create); two interfaces are an interface, one becomes a smooth dielectric of eta 1"}
      mixture: {converter: fallbacks.materials.mixture_to_blend, reason: "an N-way mixture becomes nested two-way mixes"}
      phong: {converter: fallbacks.materials.phong_to_plastic, reason: "pbrt-v4 has no Phong BRDF; coateddiffuse with alpha = sqrt(2/(n+2))"}
      ward: {converter: fallbacks.materials.ward_to_plastic, reason: "pbrt-v4 has no Ward BRDF; coateddiffuse with the geometric-mean alpha"}
