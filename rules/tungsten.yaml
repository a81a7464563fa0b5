# Tungsten (tunabrain/tungsten, commit 88ea020): JSON scenes. Facts from its own source, cited per rule:
# src/core/io/Scene.cpp (the top-level keys), src/core/io/JsonPtr.cpp JsonPtr::get(Mat4f &) (a transform is 16
# numbers in rows, or an object: position, rotation (degrees, Mat4f::rotYXZ), scale, look_at, up),
# src/core/primitives/*.cpp (unit primitives), src/core/bsdfs/*.cpp, src/core/cameras/*.cpp.
# Written by the generic template writer (templates/tungsten.json.j2 and the syntax table below), read by the
# generic JSON reader (transpiler/readers/syntax.py, shaped by declare.read).
format: tungsten
declare:
  order: 7
  description: "Tungsten JSON scene"
  extensions: [.json]
  family: json
  detect: {head_regex: '"(?:primitives|bsdfs)"\s*:'}
  read:
    syntax: json
    type_key: type
    id_key: name
    note: "Scene::fromJson reads media, bsdfs, primitives, camera, integrator, renderer (src/core/io/Scene.cpp)"
    sections:
      media: {kind: medium}
      bsdfs: {kind: material}
      primitives: {kind: shape, kinds: {infinite_sphere: light, infinite_sphere_cap: light, skydome: light}}
      camera:
        - {kind: camera}
        - {kind: film, type: film, keys: [resolution, tonemap]}
        - {kind: filter, type: filter, keys: [reconstruction_filter]}
      integrator: {kind: integrator}
      renderer: {kind: sampler, type: renderer}
    emitter: {keys: [emission, power], type: area, note: "Primitive::fromJson: emission (radiance) or power on a primitive"}
    children:
      bsdf: {role: bsdf, kind: material}
      int_medium: {role: interior, kind: medium}
      ext_medium: {role: exterior, kind: medium}
    params: {bsdf0: material, bsdf1: material}
    textures: [albedo, roughness, bump, ratio, emission]
    files: {infinite_sphere: [emission]}
    files_note: "an infinite_sphere's emission string is its lat-long map, read as the envmap's file"
    image_texture: bitmap
    image_key: file
  write: {template: tungsten.json.j2}
  meshes: [obj, wo3]
  note: "TriangleMesh::fromJson reads OBJ and .wo3 files (src/core/io/MeshIO.cpp load)"
syntax:
  bool: ["false", "true"]
  string: {quote: '"', escape: json}
  array: {open: "[", sep: ", ", close: "]"}
  rgb: array
  note: "rgb: array writes every colour as three numbers, a grey one too"
  spectrum: refuse
  matrix: {layout: row-major, note: "JsonPtr::get(Mat4f &): dst[i] = the i-th of 16 numbers; Mat4f stores rows"}
  reference: string
  file: string
  texture: inline
values:
  spectrum: {canonical: spectrum, converter: common.spectrum.spectrum_in, accuracy: [spectrum.step_nm],
             note: "Tungsten's values are RGB (Vec3f): spectra are reduced on export"}
  blackbody: {canonical: blackbody, converter: common.spectrum.blackbody_in, accuracy: [spectrum.step_nm],
              note: "a blackbody value is reduced to RGB on export"}
assets:
  images: [png, jpeg, hdr, pfm, tga, bmp]
  note: "src/core/io/ImageIO.cpp loadLdr (stb_image) and loadHdr (HDR, PFM; EXR only when built with OpenEXR)"
classes:
  camera:
    rules:
      - native: pinhole
        canonical: perspective
        export_when: "lens_radius == 0 or not has_lens_radius"
        params:
          transform: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                      expr: "(matrix(transform) if is_list(transform) else translate(transform.position or 0) @ euler((transform.rotation or 0) * [1, -1, 1], 'yxz') @ (frame((transform.look_at or 0) - (transform.position or 0), transform.up or [0, 1, 0]) if transform.look_at else scale(1)) @ scale(transform.scale or 1))",
                      note: "Camera::fromJson: local +z looks along look_at - position, x = cross(up, z), then setRight(-x): +x is the image's left, as the canonical frame"}
          fov: {canonical: fov, type: float, default: 60, note: "PinholeCamera: _planeDist = 1/tan(fov/2) spans image x (sampleDirection)"}
        fixed:
          lens_radius: {value: 0}
        ignore: &camera_ignore
          near_clip: "Tungsten's cameras have no clipping planes"
          far_clip: "Tungsten's cameras have no clipping planes"
          shutter_open: "Tungsten renders an instant"
          shutter_close: "Tungsten renders an instant"
          focus_distance: "a pinhole camera has no focus"
      - native: thinlens
        canonical: perspective
        params:
          transform: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], expr: "(matrix(transform) if is_list(transform) else translate(transform.position or 0) @ euler((transform.rotation or 0) * [1, -1, 1], 'yxz') @ (frame((transform.look_at or 0) - (transform.position or 0), transform.up or [0, 1, 0]) if transform.look_at else scale(1)) @ scale(transform.scale or 1))"}
          fov: {canonical: fov, type: float, default: 60}
          aperture_size: {canonical: lens_radius, type: float, default: 0.001,
                          note: "ThinlensCamera::samplePosition: lens points (2 xi - 1) * aperture_size on a disk: a radius"}
          focus_distance: {canonical: focus_distance, type: float, default: 1}
          cateye: {drop: "cat's-eye vignetting is not converted"}
          focus_pivot: {drop: "a focus pivot is not converted"}
          aperture: {drop: "aperture shapes are not converted (a disk is)"}
        ignore:
          near_clip: "Tungsten's cameras have no clipping planes"
          far_clip: "Tungsten's cameras have no clipping planes"
          shutter_open: "Tungsten renders an instant"
          shutter_close: "Tungsten renders an instant"
  film:
    rules:
      - native: film
        canonical: image
        params:
          resolution: {canonical: width, type: integer, expr: "item(resolution, 0)", export_expr: "[width, height]",
                       note: "Camera::fromJson: resolution [x, y]; the default is 1000 x 563 (Camera::Camera)"}
          "@height": {canonical: height, type: integer, expr: "item(resolution, 1)", export: false}
          tonemap: {drop: "Tungsten's tonemap applies to its LDR output only"}
        ignore:
          file_format: "the renderer block names the output files (the template writes .png and .pfm)"
          pixel_format: "Tungsten writes RGB"
          crop_window: "Tungsten renders the whole image"
          exposure_scale: "Tungsten's output is not scaled"
          diagonal_mm: "no physical film"
  filter:
    rules:
      - native: filter
        canonical: tent
        when: "reconstruction_filter == 'tent'"
        params:
          reconstruction_filter: {canonical: ~, type: string, export_value: tent}
        fixed:
          radius_x: {value: 1, reason: "ReconstructionFilter: the tent filter spans one pixel each way"}
          radius_y: {value: 1, reason: "ReconstructionFilter: the tent filter spans one pixel each way"}
      - native: filter
        canonical: box
        params:
          reconstruction_filter: {canonical: ~, type: string, export_value: box}
        fixed:
          radius_x: {value: 0.5, reason: "ReconstructionFilter: the box filter covers its pixel"}
          radius_y: {value: 0.5, reason: "ReconstructionFilter: the box filter covers its pixel"}
  sampler:
    rules:
      - native: renderer
        canonical: independent
        params:
          spp: {canonical: sample_count, type: integer, default: 32, note: "RendererSettings: spp"}
          output_file: {drop: "an output setting"}
          hdr_output_file: {drop: "an output setting"}
          resume_render_file: {drop: "an output setting"}
          overwrite_output_files: {drop: "an output setting"}
          adaptive_sampling: {drop: "Tungsten's adaptive sampling has no counterpart"}
          enable_resume_render: {drop: "an output setting"}
          stratified_sampler: {drop: "Tungsten's sampler choice is not converted"}
          scene_bvh: {drop: "an acceleration setting"}
          spp_step: {drop: "a progressive rendering setting"}
          checkpoint_interval: {drop: "an output setting"}
          timeout: {drop: "a time limit"}
        ignore: &sampler_ignore
          seed: "the seed is a command-line option (--seed)"
      - native: renderer
        canonical: stratified
        import: false
        approximate: "Tungsten samples with its own (stratified or uniform) sampler; the sample count is kept"
        params: &spp
          spp: {canonical: sample_count, type: integer, default: 32}
        ignore: {seed: "the seed is a command-line option (--seed)", jitter: "Tungsten's own sampler"}
      - {native: renderer, canonical: halton, import: false, params: *spp, ignore: *sampler_ignore,
         approximate: "Tungsten samples with its own (stratified or uniform) sampler; the sample count is kept"}
      - {native: renderer, canonical: sobol, import: false, params: *spp, ignore: *sampler_ignore,
         approximate: "Tungsten samples with its own (stratified or uniform) sampler; the sample count is kept"}
      - {native: renderer, canonical: lowdiscrepancy, import: false, params: *spp, ignore: *sampler_ignore,
         approximate: "Tungsten samples with its own (stratified or uniform) sampler; the sample count is kept"}
  integrator:
    rules:
      - native: path_tracer
        canonical: path
        params:
          max_bounces: {canonical: max_bounces, type: integer, expr: "max_bounces - 1 if has_max_bounces else 63",
                        export_expr: "max_bounces + 1 if max_bounces >= 0 else 1024",
                        note: "PathTracer::traceSample stops at bounce max_bounces and TraceBase::handleSurface samples lights only below max_bounces - 1: max_bounces counts path segments, one more than the scattering events (TraceSettings: 64 by default; no unlimited value)"}
          min_bounces: {canonical: ~, type: integer, note: "TraceSettings: bounces before Russian roulette"}
          enable_two_sided_shading: {canonical: ~, type: bool, export_value: true,
                                     note: "TraceSettings: on by default, every surface shades both sides (so lambert imports as twosided)"}
          enable_consistency_checks: {drop: "a debugging option"}
          enable_light_sampling: {drop: "a sampling option"}
          enable_volume_light_sampling: {drop: "a sampling option"}
        ignore:
          rr_depth: "TraceSettings: Russian roulette starts after min_bounces"
          hide_emitters: "Tungsten always shows emitters"
          rr_threshold: "TraceSettings: Russian roulette starts after min_bounces"
          light_sample_strategy: "a sampling option"
  material:
    rules:
      - native: lambert
        canonical: diffuse
        wrap: [twosided]
        params:
          albedo: {canonical: reflectance, type: spectrum, default: 1, note: "Bsdf::_defaultAlbedo is 1"}
        fixed:
          sigma: {value: 0, reason: "LambertBsdf is Lambertian (Oren-Nayar is Tungsten's oren_nayar bsdf)"}
      - native: "null"
        canonical: "null"
        params:
          albedo: {canonical: ~, type: spectrum, note: "NullBsdf passes light through; its albedo is unused"}
      - native: mirror
        canonical: conductor
        wrap: [twosided]
        export_when: "eta == 0 and k == 1 and alpha_u == 0 and alpha_v == 0"
        params:
          albedo: {canonical: specular_reflectance, type: spectrum, default: 1}
        fixed:
          eta: {value: 0}
          k: {value: 1}
          alpha_u: {value: 0}
          alpha_v: {value: 0}
      - native: conductor
        canonical: conductor
        wrap: [twosided]
        export_when: "(alpha_u == 0 or not has_alpha_u) and (alpha_v == 0 or not has_alpha_v)"
        params:
          eta: {canonical: eta, type: spectrum, default: [0.200438, 0.924033, 1.10221], export_when: "not named(eta, 'metal-')",
                note: "ConductorBsdf: Cu by default"}
          k: {canonical: k, type: spectrum, default: [3.91295, 2.45285, 2.14219], export_when: "not named(eta, 'metal-')"}
          albedo: {canonical: specular_reflectance, type: spectrum, default: 1}
          material: {canonical: [eta, k], type: string, converter: common.spectrum.mitsuba_material, export_when: "named(eta, 'metal-')",
                     note: "ConductorBsdf::lookupMaterial: Mitsuba's preset names (ComplexIorData.hpp), as RGB eta and k"}
        ignore: {distribution: "a smooth conductor (export_when)"}
        fixed:
          ext_ior: {value: 1, tolerance: 0.001, reason: "ConductorBsdf: the outside is air"}
          alpha_u: {value: 0}
          alpha_v: {value: 0}
      - native: rough_conductor
        canonical: conductor
        wrap: [twosided]
        params:
          eta: {canonical: eta, type: spectrum, default: [0.200438, 0.924033, 1.10221], export_when: "not named(eta, 'metal-')"}
          k: {canonical: k, type: spectrum, default: [3.91295, 2.45285, 2.14219], export_when: "not named(eta, 'metal-')"}
          albedo: {canonical: specular_reflectance, type: spectrum, default: 1}
          distribution: {canonical: distribution, type: string, default: ggx}
          roughness: {canonical: [alpha_u, alpha_v], broadcast: true, type: float_texture, default: 0.1,
                      note: "Microfacet::roughnessToAlpha: alpha = roughness for ggx and beckmann"}
          material: {canonical: [eta, k], type: string, converter: common.spectrum.mitsuba_material, export_when: "named(eta, 'metal-')",
                     note: "ConductorBsdf::lookupMaterial: Mitsuba's preset names (ComplexIorData.hpp), as RGB eta and k"}
        fixed:
          ext_ior: {value: 1, tolerance: 0.001, reason: "RoughConductorBsdf: the outside is air"}
      - native: dielectric
        canonical: dielectric
        export_when: "(alpha_u == 0 or not has_alpha_u) and (alpha_v == 0 or not has_alpha_v)"
        params:
          ior: {canonical: int_ior, type: float, default: 1.5}
          albedo: {canonical: specular_reflectance, type: spectrum, default: 1}
          enable_refraction: {canonical: ~, type: bool}
        fixed:
          ext_ior: {value: 1, tolerance: 0.001}
        ignore: {alpha_u: "a smooth dielectric (export_when)", alpha_v: "a smooth dielectric (export_when)",
                 distribution: "a smooth dielectric (export_when)"}
      - native: rough_dielectric
        canonical: dielectric
        params:
          ior: {canonical: int_ior, type: float, default: 1.5}
          albedo: {canonical: specular_reflectance, type: spectrum, default: 1}
          distribution: {canonical: distribution, type: string, default: ggx}
          roughness: {canonical: [alpha_u, alpha_v], broadcast: true, type: float_texture, default: 0.1}
          enable_refraction: {canonical: ~, type: bool}
        fixed:
          ext_ior: {value: 1, tolerance: 0.001}
      - native: plastic
        canonical: plastic
        wrap: [twosided]
        export_when: "alpha == 0 or not has_alpha"
        params:
          ior: {canonical: int_ior, type: float, default: 1.5}
          albedo: &plastic_albedo
            canonical: diffuse_reflectance
            type: spectrum
            default: 1
            export_expr: "diffuse_reflectance if nonlinear or rgb(diffuse_reflectance) is missing else rgb(diffuse_reflectance) / (1 - diffuse_fresnel(int_ior or 1.5)) / (1 + rgb(diffuse_reflectance) / (1 - diffuse_fresnel(int_ior or 1.5)) * diffuse_fresnel(int_ior or 1.5))"
            note: "a linear plastic's albedo rho becomes the nonlinear one with the same diffuse lobe: x / (1 + x F), x = rho / (1 - F), F the internal diffuse Fresnel reflectance (Tungsten's computeDiffuseFresnel)"
          "@nonlinear": {canonical: nonlinear, type: bool, default: true, export: false,
                         note: "PlasticBsdf::eval and RoughPlasticBsdf::eval: albedo / (1 - albedo * diffuseFresnel), Mitsuba's nonlinear plastic"}
          thickness: {canonical: ~, type: float, note: "PlasticBsdf: the coat's thickness, for sigma_a"}
          sigma_a: {canonical: ~, type: spectrum, note: "PlasticBsdf: no coat absorption by default"}
        fixed: &plastic_fixed
          ext_ior: {value: 1, tolerance: 0.001}
          specular_reflectance: {value: 1, reason: "Tungsten's plastic coat has no specular tint"}
          layer_model: {value: closed_form, reason: "Tungsten's plastic sums the light reflected inside the coat in closed form (the internal diffuse Fresnel reflectance, PlasticBsdf::eval); pbrt-v4's coateddiffuse random walk gives another colour and highlight"}
      - native: rough_plastic
        canonical: plastic
        wrap: [twosided]
        params:
          ior: {canonical: int_ior, type: float, default: 1.5}
          albedo: *plastic_albedo
          "@nonlinear": {canonical: nonlinear, type: bool, default: true, export: false}
          distribution: {canonical: distribution, type: string, default: ggx}
          roughness: {canonical: alpha, type: float, default: 0.02, note: "RoughPlasticBsdf: roughness 0.02 by default"}
          thickness: {canonical: ~, type: float}
          sigma_a: {canonical: ~, type: spectrum}
        fixed: *plastic_fixed
      - native: mixed
        canonical: blend
        params:
          ratio: {canonical: weight, type: float, expr: "1 - ratio if has_ratio else 0.5", export_expr: "1 - weight",
                  note: "MixedBsdf: ratio weighs bsdf0 (0.5 by default); the canonical weight weighs bsdf_b"}
          bsdf0: {canonical: bsdf_a, type: material}
          bsdf1: {canonical: bsdf_b, type: material}
      - native: __twosided
        canonical: twosided
        import: false
        unwrap: bsdf
      - native: __bumpmap
        canonical: bumpmap
        import: false
        unwrap: bsdf
        merge: {param: bump, from: map, type: float_texture}
        note: "Bsdf::fromJson: bump, a height texture of any bsdf"
    unknown:
      reason: "this Tungsten bsdf has no counterpart"
    fallbacks:
      thindielectric: {converter: fallbacks.materials.thin_to_dielectric, reason: "Tungsten has no thin dielectric; a solid dielectric refracts where the sheet would not"}
      coating: {converter: fallbacks.materials.coating_to_base, reason: "Tungsten has no coating layer over any bsdf"}
      phong: {converter: fallbacks.materials.phong_to_plastic, reason: "Tungsten's phong is not converted; a rough plastic with alpha = sqrt(2/(n+2))"}
      ward: {converter: fallbacks.materials.ward_to_plastic, reason: "Tungsten has no Ward BRDF"}
      mixture: {converter: fallbacks.materials.mixture_to_blend, reason: "an N-way mixture becomes nested two-way mixed bsdfs"}
      plastic_additive: {converter: fallbacks.materials.plastic_additive_to_plastic, reason: "pbrt-v3's plastic adds a Lambert and a microfacet lobe; Tungsten's plastic couples them through a dielectric layer"}
      substrate: {converter: fallbacks.materials.substrate_to_plastic, reason: "Tungsten has no FresnelBlend; rough plastic with the mean alpha and the substrate's diffuse albedo"}
  texture:
    rules:
      - native: bitmap
        canonical: bitmap
        params:
          file: {canonical: filename, type: image}
          gamma_correct: {canonical: ~, type: bool, note: "BitmapTexture: 8-bit images are sRGB-decoded by default"}
          interpolate: {canonical: ~, type: bool}
          clamp: {canonical: ~, type: bool}
  light:
    rules:
      - native: area
        canonical: area
        params:
          emission: {canonical: radiance, type: spectrum, default: 1, note: "Primitive::fromJson: emission is radiance"}
          power: {drop: "emitted power is not converted; give emission"}
        fixed:
          twosided: {value: false, reason: "Tungsten's emitters emit on the normal side only (Quad::evalDirect)"}
      # InfiniteSphere (src/core/primitives/InfiniteSphere.cpp): local direction w -> u = atan2(w.z, w.x)/2pi + 1/2,
      # v = acos(-w.y)/pi, and BitmapTexture reads row (1 - v) h: the top row is +y, as in Mitsuba's lat-long map,
      # whose u = atan2(w.x, -w.z)/2pi (mitsuba3 src/emitters/envmap.cpp). The same texel lies at Q w_mitsuba,
      # Q = rotation about y taking x to -z and z to x, so to_world = transform @ Q. Only the transform's
      # rotation is used (InfiniteSphere::prepareForRender: extractRotation).
      - native: infinite_sphere
        canonical: envmap
        when: "suffix(emission) in ['.hdr', '.pfm', '.exr', '.png', '.jpg', '.jpeg', '.tga', '.bmp']"
        export_when: "(mapping == 'latlong' or not has_mapping) and not has_gamma"
        ignore: {mapping: "Tungsten reads lat-long maps only (export_when); others are resampled by the envmap fallback"}
        params:
          emission: {canonical: filename, type: image}
          transform: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                      expr: "(matrix(transform) if is_list(transform) else translate(transform.position or 0) @ euler((transform.rotation or 0) * [1, -1, 1], 'yxz') @ (frame((transform.look_at or 0) - (transform.position or 0), transform.up or [0, 1, 0]) if transform.look_at else scale(1)) @ scale(transform.scale or 1)) @ matrix([0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 0, 1])",
                      export_expr: "to_world @ matrix([0, 0, -1, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1])"}
          sample: {canonical: ~, type: bool, note: "importance sampling of the map (default true)"}
          bump_strength: {canonical: ~, type: float, note: "a primitive's bump scale: an emitter has no bsdf to bump"}
          bsdf: {canonical: ~, type: string, note: "the null bsdf of an emitter"}
        fixed:
          scale: {value: 1, reason: "a lat-long map written as Tungsten's emission file name has no scale: the map renders at scale 1"}
      - native: infinite_sphere
        canonical: constant
        when: "not is_texture(emission)"
        params:
          emission: {canonical: radiance, type: spectrum, default: 1}
          transform: {canonical: ~, type: matrix, note: "a constant radiance is the same in every direction"}
          sample: {canonical: ~, type: bool}
          bump_strength: {canonical: ~, type: float, note: "a primitive's bump scale: an emitter has no bsdf to bump"}
          bsdf: {canonical: ~, type: string, note: "the null bsdf of an emitter"}
    fallbacks:
      envmap: {converter: fallbacks.lights.envmap_to_latlong, accuracy: [envmap.resolution, envmap.supersample], reason: "Tungsten reads lat-long maps with no gamma only; the map is resampled and/or its gamma applied (texel^gamma) into a float EXR, same frame"}
    unknown:
      reason: "this Tungsten emitter has no counterpart"
  shape:
    rules:
      - native: quad
        canonical: rectangle
        fixed: &unflipped
          flip_normals: {value: false, reason: "a Tungsten primitive's normals cannot be flipped"}
        params:
          transform: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                      expr: "(matrix(transform) if is_list(transform) else translate(transform.position or 0) @ euler((transform.rotation or 0) * [1, -1, 1], 'yxz') @ (frame((transform.look_at or 0) - (transform.position or 0), transform.up or [0, 1, 0]) if transform.look_at else scale(1)) @ scale(transform.scale or 1)) @ matrix([0.5, 0, 0, 0, 0, 0, 1, 0, 0, -0.5, 0, 0, 0, 0, 0, 1])",
                      note: "Quad::prepareForRender: the unit square [-0.5, 0.5] in local x and z, normal cross(z, x) = +y"}
      - native: cube
        canonical: cube
        fixed: *unflipped
        params:
          transform: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                      expr: "(matrix(transform) if is_list(transform) else translate(transform.position or 0) @ euler((transform.rotation or 0) * [1, -1, 1], 'yxz') @ (frame((transform.look_at or 0) - (transform.position or 0), transform.up or [0, 1, 0]) if transform.look_at else scale(1)) @ scale(transform.scale or 1)) @ scale(0.5)",
                      note: "Cube::prepareForRender: half extents = scale / 2, the unit cube [-0.5, 0.5]^3"}
      - native: sphere
        canonical: sphere
        fixed: *unflipped
        ignore: {phi_max: "whole spheres only (export_when)", z_min: "whole spheres only (export_when)",
                 z_max: "whole spheres only (export_when)"}
        export_when: "(not has_phi_max or phi_max >= 360) and (not has_z_min or z_min <= 0 - radius) and (not has_z_max or z_max >= radius)"
        params:
          transform: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                      expr: "(matrix(transform) if is_list(transform) else translate(transform.position or 0) @ euler((transform.rotation or 0) * [1, -1, 1], 'yxz') @ (frame((transform.look_at or 0) - (transform.position or 0), transform.up or [0, 1, 0]) if transform.look_at else scale(1)) @ scale(transform.scale or 1))", export_expr: "to_world @ scale(radius or 1)",
                      note: "Sphere::prepareForRender: radius 1 at the origin, scaled by the transform"}
          "@radius": {canonical: radius, type: float, default: 1, export: false}
      - native: disk
        canonical: disk
        fixed: *unflipped
        export_when: "(not has_inner_radius or inner_radius == 0) and (not has_phi_max or phi_max >= 360) and (not has_height or height == 0)"
        params:
          transform: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                      expr: "(matrix(transform) if is_list(transform) else translate(transform.position or 0) @ euler((transform.rotation or 0) * [1, -1, 1], 'yxz') @ (frame((transform.look_at or 0) - (transform.position or 0), transform.up or [0, 1, 0]) if transform.look_at else scale(1)) @ scale(transform.scale or 1)) @ matrix([1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1])", export_expr: "to_world @ scale(radius or 1) @ matrix([1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1])",
                      note: "Disk::prepareForRender: radius 1 in local x and z, normal +y"}
          "@radius": {canonical: radius, type: float, default: 1, export: false}
      - native: mesh
        canonical: wo3mesh
        when: "suffix(file) == '.wo3'"
        params: &mesh
          transform: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], expr: "(matrix(transform) if is_list(transform) else translate(transform.position or 0) @ euler((transform.rotation or 0) * [1, -1, 1], 'yxz') @ (frame((transform.look_at or 0) - (transform.position or 0), transform.up or [0, 1, 0]) if transform.look_at else scale(1)) @ scale(transform.scale or 1))"}
          file: {canonical: filename, type: file, note: "MeshIO::load: .wo3 or .obj by the file's extension"}
          smooth: {canonical: face_normals, type: bool, expr: "not smooth if has_smooth else true", export_expr: "not face_normals",
                   note: "TriangleMesh: smooth (false by default) shades with the file's normals, else with the faces'"}
          backface_culling: {canonical: ~, type: bool}
          recompute_normals: {canonical: ~, type: bool}
        fixed: &uv
          uv_origin: {value: bottom, reason: "BitmapTexture::operator[]: row (1 - v) * height, v = 0 at the image bottom"}
          flip_normals: {value: false, reason: "a Tungsten primitive's normals cannot be flipped"}
      - native: mesh
        canonical: objmesh
        params: *mesh
        fixed: *uv
    fallbacks:
      sphere: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "Tungsten spheres are whole (Sphere); the partial sphere is tessellated"}
      disk: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "Tungsten disks have no hole and are whole (Disk); the disk is tessellated"}
      cylinder: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "Tungsten has no cylinder primitive; tessellated"}
      cone: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "Tungsten has no cone; tessellated"}
      paraboloid: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "Tungsten has no paraboloid; tessellated"}
      hyperboloid: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "Tungsten has no hyperboloid; tessellated"}
      loopsubdiv: {converter: fallbacks.shapes.loopsubdiv_to_mesh, reason: "Tungsten has no subdivision surfaces; the control mesh is used"}
      trianglemesh: {exact: true, converter: fallbacks.shapes.mesh_to_obj, reason: "Tungsten reads meshes from OBJ or .wo3 files; written as OBJ"}
      plymesh: {exact: true, converter: fallbacks.shapes.file_to_obj, reason: "Tungsten reads no PLY; written as OBJ"}
      serialized: {exact: true, converter: fallbacks.shapes.file_to_obj, reason: "Tungsten reads no .serialized; written as OBJ"}
    unknown:
      reason: "this Tungsten primitive has no counterpart"
