# pbrt-v3: values, camera, film, sampler, filter, integrator.
# Facts: mmp/pbrt-v3 (files named per rule).
format: pbrt-v3
declare:
  order: 1
  description: "pbrt-v3 .pbrt"
  extensions: [.pbrt, .pbrt.gz]
  family: pbrt
  detect: {python: transpiler.formats.pbrt_dialect_of}
  read: {python: transpiler.readers.pbrt.read_pbrt, kwargs: {dialect: pbrt-v3}}
  write: {template: pbrt-v3.pbrt.j2}
  meshes: [ply]
syntax:
  note: "Written by the generic template writer (templates/pbrt-v3.pbrt.j2 and this table)"
  string:
    quote: '"'
    escape: table
    escapes: {"\\": "\\\\", "\"": "\\\"", "\n": "\\n", "\r": "\\r", "\t": "\\t", "\b": "\\b", "\f": "\\f"}
    control: "_"
    note: "the escapes pbrt-v3 src/core/parser.cpp decodeEscaped decodes; another control character, which pbrt cannot read in a string, as _"
  number: {in_arrays: repr}
  array: {open: "[ ", sep: " ", close: " ]"}
  matrix: {layout: column-major, note: "Transform [ m00 m10 m20 m30 ... ]: pbrt reads the 16 numbers column by column"}
  bool: ["false", "true"]
  param:
    note: "a parameter list is \"type name\" [ values ]; blackbody and named spectra are converted by the value rules first"
    values:
      texture: '"texture {name}" {string}'
      ref: '"string {name}" {string}'
      rgb: '"rgb {name}" [ {numbers} ]'
      spectrum: '"spectrum {name}" [ {numbers} ]'
      spectrum_file: '"spectrum {name}" {string}'
      file: '"string {name}" {string}'
    slots:
      bool: '"bool {name}" "{bool}"'
      string: &strings {strings: '"string {name}" [ {strings} ]', other: '"string {name}" {string}'}
      file: *strings
      image: *strings
      material: *strings
      object: *strings
      texture: '"texture {name}" {string}'
      spectrum: &rgb '"rgb {name}" [ {triple} ]'
      rgb: *rgb
      float_texture: '"float {name}" [ {number} ]'
      blackbody: '"blackbody {name}" [ {numbers} ]'
      integer: &integers '"integer {name}" [ {integers} ]'
      integers: *integers
      floats: '"float {name}" [ {numbers} ]'
      named: '"spectrum {name}" {string}'
      float: {numbers: '"float {name}" [ {numbers} ]', other: '"float {name}" [ {number} ]'}
      point2: {numbers: '"point2 {name}" [ {numbers} ]', other: '"point2 {name}" [ {number} ]'}
      point: {numbers: '"point {name}" [ {numbers} ]', other: '"point {name}" [ {number} ]'}
      vector: {numbers: '"vector {name}" [ {numbers} ]', other: '"vector {name}" [ {number} ]'}
      normal: {numbers: '"normal {name}" [ {numbers} ]', other: '"normal {name}" [ {number} ]'}
assets:
  images: [exr, tga, png, pfm]
  note: "pbrt-v3 src/core/imageio.cpp ReadImage"
values:
  xyz: {canonical: rgb, converter: pbrt_v3.xyz_to_rgb}
  blackbody:
    canonical: blackbody
    converter: pbrt_v3.pbrt3_blackbody_to_planck
    note: "v3 blackbody [T s] is peak-normalised (src/core/spectrum.cpp BlackbodyNormalized)"
classes:
  camera:
    rules:
      - native: perspective
        canonical: perspective
        fixed: &noclip
          near_clip: {value: 0.01, tolerance: 0.5, reason: "pbrt-v3 cameras have no near clipping plane"}
          far_clip: {value: 10000, tolerance: 0.5, reason: "pbrt-v3 cameras have no far clipping plane"}
        params:
          "@transform": {canonical: to_world, type: matrix, converter: common.camera.pbrt_to_world,
                         note: "CTM at Camera is world-to-camera; camera space is left-handed (src/core/transform.cpp LookAt)"}
          fov: {canonical: fov, type: float, default: 90, converter: common.camera.smaller_fov_to_x,
                args: ["film:xresolution", "film:yresolution"], note: "fov spans the shorter image side (src/cameras/perspective.cpp CreatePerspectiveCamera)"}
          lensradius: {canonical: lens_radius, type: float, default: 0}
          focaldistance: {canonical: focus_distance, type: float, default: 1000000}
          shutteropen: {canonical: shutter_open, type: float, default: 0}
          shutterclose: {canonical: shutter_close, type: float, default: 1}
          halffov: {drop: "halffov is not converted; give fov"}
          frameaspectratio: {drop: "the frame aspect ratio follows the film resolution"}
          screenwindow: {drop: "a custom screen window is not converted"}
      - native: orthographic
        canonical: orthographic
        fixed: *noclip
        params:
          "@transform": {canonical: to_world, type: matrix, converter: common.camera.pbrt_to_world}
          lensradius: {canonical: lens_radius, type: float, default: 0}
          focaldistance: {canonical: focus_distance, type: float, default: 1000000}
          shutteropen: {canonical: shutter_open, type: float, default: 0}
          shutterclose: {canonical: shutter_close, type: float, default: 1}
          frameaspectratio: {drop: "the frame aspect ratio follows the film resolution"}
          screenwindow: {drop: "a custom screen window is not converted"}
  film:
    absent: {native: image, reason: "the file has no Film: pbrt-v3 uses image (src/core/api.cpp RenderOptions::FilmName) at its defaults, 1280 x 720 (src/core/film.cpp CreateFilm)"}
    rules:
      - native: image
        canonical: image
        params:
          xresolution: {canonical: width, type: integer, default: 1280}
          yresolution: {canonical: height, type: integer, default: 720}
          cropwindow: {canonical: crop_window, type: floats, default: [0, 1, 0, 1]}
          filename: {canonical: file_format, type: string, default: pbrt.exr, converter: common.film.filename_to_format}
          scale: {canonical: exposure_scale, type: float, default: 1}
          diagonal: {canonical: diagonal_mm, type: float, default: 35}
          maxsampleluminance: {canonical: max_sample_luminance, type: float}
        fixed:
          pixel_format: {value: rgb, reason: "pbrt-v3 writes RGB images"}
  sampler:
    absent: {native: halton, reason: "the file has no Sampler: pbrt-v3 uses halton (src/core/api.cpp RenderOptions::SamplerName) with its 16 samples a pixel (src/samplers/halton.cpp CreateHaltonSampler)"}
    rules:
      - {native: halton, canonical: halton, params: {pixelsamples: {canonical: sample_count, type: integer, default: 16},
                                                     samplepixelcenter: {drop: "no counterpart"}}}
      - {native: sobol, canonical: sobol, params: {pixelsamples: {canonical: sample_count, type: integer, default: 16}}}
      - native: lowdiscrepancy
        canonical: lowdiscrepancy
        params:
          pixelsamples: {canonical: sample_count, type: integer, default: 16}
          dimensions: {drop: "the number of precomputed dimensions has no counterpart"}
      - native: "02sequence"
        canonical: lowdiscrepancy
        export: false
        params:
          pixelsamples: {canonical: sample_count, type: integer, default: 16}
          dimensions: {drop: "the number of precomputed dimensions has no counterpart"}
      - native: maxmindist
        canonical: maxmindist
        params:
          pixelsamples: {canonical: sample_count, type: integer, default: 16}
          dimensions: {drop: "the number of precomputed dimensions has no counterpart"}
      - {native: random, canonical: independent, params: {pixelsamples: {canonical: sample_count, type: integer, default: 4}}}
      - native: stratified
        canonical: stratified
        params:
          xsamples: {canonical: sample_count, type: integer, default: 4, converter: common.sampler.stratified_count, args: [ysamples]}
          ysamples: {canonical: ~, type: integer, default: 4, converter: common.sampler.count_to_ysamples, export_args: [sample_count]}
          jitter: {canonical: jitter, type: bool, default: true}
          dimensions: {drop: "the number of precomputed dimensions has no counterpart"}
    fallbacks:
      hammersley: {converter: fallbacks.settings.sampler_to_halton, reason: "pbrt-v3 has no Hammersley sampler; Halton is the closest low-discrepancy sequence"}
  filter:
    absent: {native: box, reason: "the file has no PixelFilter: pbrt-v3 uses box (src/core/api.cpp RenderOptions::FilterName) of width 0.5 (src/filters/box.cpp CreateBoxFilter)"}
    rules:
      - native: box
        canonical: box
        params:
          xwidth: {canonical: radius_x, type: float, default: 0.5}
          ywidth: {canonical: radius_y, type: float, default: 0.5}
      - native: gaussian
        canonical: gaussian
        params:
          xwidth: {canonical: radius_x, type: float, default: 2}
          ywidth: {canonical: radius_y, type: float, default: 2}
          alpha: {canonical: stddev, type: float, default: 2, converter: common.filter.pbrt3_gaussian_alpha_to_stddev}
      - native: mitchell
        canonical: mitchell
        params:
          xwidth: {canonical: radius_x, type: float, default: 2}
          ywidth: {canonical: radius_y, type: float, default: 2}
          B: {canonical: B, type: float, default: 0.333333333333}
          C: {canonical: C, type: float, default: 0.333333333333}
      - native: sinc
        canonical: lanczos
        params:
          xwidth: {canonical: radius_x, type: float, default: 4}
          ywidth: {canonical: radius_y, type: float, default: 4}
          tau: {canonical: tau, type: float, default: 3}
      - native: triangle
        canonical: tent
        params:
          xwidth: {canonical: radius_x, type: float, default: 2}
          ywidth: {canonical: radius_y, type: float, default: 2}
  integrator:
    absent: {native: path, reason: "the file has no Integrator: pbrt-v3 uses path (src/core/api.cpp RenderOptions::IntegratorName) with maxdepth 5 (src/integrators/path.cpp CreatePathIntegrator)"}
    rules:
      - &path
        native: path
        canonical: path
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
          rrthreshold: {canonical: rr_threshold, type: float, default: 1}
          lightsamplestrategy: {canonical: light_sample_strategy, type: string, default: spatial}
          pixelbounds: {drop: "pixel bounds are not converted"}
        fixed:
          hide_emitters: {value: false, reason: "pbrt-v3 cannot hide directly visible emitters"}
        ignore: {rr_depth: "pbrt-v3 starts Russian roulette by rrthreshold, not at a fixed depth"}
      - {<<: *path, native: volpath, canonical: volpath}
      - native: bdpt
        canonical: bdpt
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
          lightsamplestrategy: {canonical: light_sample_strategy, type: string, default: power}
          visualizestrategies: {canonical: visualize_strategies, type: bool, default: false}
          visualizeweights: {canonical: visualize_weights, type: bool, default: false}
          pixelbounds: {drop: "pixel bounds are not converted"}
        ignore: {rr_depth: "pbrt-v3 bdpt sets its own Russian roulette"}
      - native: mlt
        canonical: mlt
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
          bootstrapsamples: {canonical: bootstrap_samples, type: integer, default: 100000}
          chains: {canonical: chains, type: integer, default: 1000}
          mutationsperpixel: {canonical: mutations_per_pixel, type: integer, default: 100}
          largestepprobability: {canonical: large_step_probability, type: float, default: 0.3}
          sigma: {canonical: sigma, type: float, default: 0.01}
        ignore: {rr_depth: "pbrt-v3 mlt has no Russian roulette depth"}
      - native: sppm
        canonical: sppm
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
          numiterations: {canonical: iterations, type: integer, default: 64}
          iterations: {canonical: iterations, type: integer, export: false}
          photonsperiteration: {canonical: photons_per_iteration, type: integer, default: -1}
          imagewritefrequency: {drop: "image write frequency is a run-time option"}
          radius: {canonical: initial_radius, type: float, default: 1}
        ignore: {rr_depth: "pbrt-v3 sppm has no Russian roulette depth"}
      - native: whitted
        canonical: whitted
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
          pixelbounds: {drop: "pixel bounds are not converted"}
      - native: directlighting
        canonical: direct
        params:
          maxdepth: {canonical: max_specular_bounces, type: integer, default: 5}
          strategy: {canonical: strategy, type: string, default: all}
          pixelbounds: {drop: "pixel bounds are not converted"}
        ignore: {emitter_samples: "pbrt-v3 sets light samples per light", bsdf_samples: "no counterpart",
                 hide_emitters: "pbrt-v3 cannot hide emitters"}
      - native: ambientocclusion
        canonical: ao
        params:
          cossample: {canonical: cosine_sampling, type: bool, default: true}
          nsamples: {canonical: shading_samples, type: integer, default: 64}
          pixelbounds: {drop: "pixel bounds are not converted"}
    fallbacks:
      pssmlt: {converter: fallbacks.settings.integrator_to_mlt, reason: "pbrt-v3 has no PSSMLT; its mlt is primary-sample-space MLT over bdpt"}
      erpt: {converter: fallbacks.settings.integrator_to_mlt, reason: "pbrt-v3 has no ERPT; mlt is the nearest Markov-chain integrator"}
      ptracer: {converter: fallbacks.settings.integrator_to_path, reason: "pbrt-v3 has no light tracer; path tracing converges to the same image"}
      photonmapper: {converter: fallbacks.settings.integrator_to_sppm, reason: "pbrt-v3 has no plain photon mapper; sppm is the progressive variant"}
      ppm: {converter: fallbacks.settings.integrator_to_sppm, reason: "pbrt-v3 has no PPM; sppm is its stochastic variant"}
  accelerator:
    rules:
      - native: bvh
        canonical: bvh
        params:
          maxnodeprims: {canonical: max_node_prims, type: integer, default: 4}
          splitmethod: {canonical: split_method, type: string, default: sah}
      - native: kdtree
        canonical: kdtree
        params:
          intersectcost: {canonical: intersect_cost, type: integer, default: 80,
                          note: "80 in pbrt-v3 src/accelerators/kdtreeaccel.cpp CreateKdTreeAccelerator"}
          traversalcost: {canonical: traversal_cost, type: integer, default: 1}
          emptybonus: {canonical: empty_bonus, type: float, default: 0.5}
          maxprims: {canonical: max_prims, type: integer, default: 1}
          maxdepth: {canonical: max_depth, type: integer, default: -1}
