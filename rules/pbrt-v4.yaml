# pbrt-v4: values, camera, film, sampler, filter, integrator, accelerator.
# Facts: settled against mmp/pbrt-v4
# src/pbrt/{cameras,film,samplers,filters,scene}.cpp and src/pbrt/cpu/integrators.cpp.
# pbrt-v4 refuses any parameter it does not use, so every parameter it reads is listed here
# (transpiler/pbrt4_check.py derives the accepted set from these tables).
format: pbrt-v4
declare:
  order: 2
  description: "pbrt-v4 .pbrt"
  extensions: [.pbrt, .pbrt.gz]
  family: pbrt
  detect: {python: transpiler.formats.pbrt_dialect_of}
  read: {python: transpiler.readers.pbrt.read_pbrt, kwargs: {dialect: pbrt-v4}}
  write: {template: pbrt-v4.pbrt.j2}
  meshes: [ply]
syntax:
  note: "Written by the generic template writer (templates/pbrt-v4.pbrt.j2 and this table)"
  string:
    quote: '"'
    escape: table
    escapes: {"\\": "\\\\", "\"": "\\\"", "\n": "\\n", "\r": "\\r", "\t": "\\t", "\b": "\\b", "\f": "\\f"}
    control: "_"
    note: "the escapes pbrt-v4 src/pbrt/parser.cpp decodes; another control character, which pbrt cannot read in a string, as _"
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
      bool: '"bool {name}" {bool}'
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
      point: {numbers: '"point3 {name}" [ {numbers} ]', other: '"point3 {name}" [ {number} ]', note: "pbrt-v4 knows only point3/vector3 of the geometric types (src/pbrt/paramdict.cpp ParameterTypeTraits)"}
      vector: {numbers: '"vector3 {name}" [ {numbers} ]', other: '"vector3 {name}" [ {number} ]'}
      normal: {numbers: '"normal {name}" [ {numbers} ]', other: '"normal {name}" [ {number} ]'}
assets:
  images: [exr, png, pfm, hdr, tga, bmp, jpeg]
  note: "pbrt-v4 src/pbrt/util/image.cpp Image::Read: EXR, PNG, PFM, HDR, and stb's TGA/BMP/JPEG"
values:
  blackbody:
    canonical: blackbody
    converter: pbrt_v4.core.pbrt4_blackbody
    note: "v4 blackbody [T] is peak-normalised (src/pbrt/util/spectrum.h BlackbodySpectrum); lights renormalise it"
  named:
    canonical: named
    converter: pbrt_v4.core.pbrt4_named
    note: "a spectrum given by name (src/pbrt/util/spectrum.cpp GetNamedSpectrum); the reader types it `named`"
classes:
  camera:
    rules:
      - native: perspective
        canonical: perspective
        fixed: &noclip
          near_clip: {value: 0.01, tolerance: 0.5, reason: "pbrt-v4 cameras have no near clipping plane"}
          far_clip: {value: 10000, tolerance: 0.5, reason: "pbrt-v4 cameras have no far clipping plane"}
        params:
          "@transform": {canonical: to_world, type: matrix, converter: common.camera.pbrt_to_world,
                         note: "CTM at Camera is world-to-camera; camera space is left-handed (src/pbrt/util/transform.cpp LookAt; docs/canonical.md section 4)"}
          fov: {canonical: fov, type: float, default: 90, converter: common.camera.smaller_fov_to_x,
                args: ["film:xresolution", "film:yresolution"], note: "fov spans the shorter image side (cameras.cpp PerspectiveCamera::Create)"}
          lensradius: {canonical: lens_radius, type: float, default: 0}
          focaldistance: {canonical: focus_distance, type: float, default: 1000000}
          shutteropen: &shutteropen
            {canonical: shutter_open, type: float, default: 0, converter: pbrt_v4.core.pbrt4_shutter_open,
             export_args: [shutter_close],
             note: "written ordered, and left out (pbrt-v4's 0..1) for a shutter that does not open, which pbrt-v4 refuses (scene.cpp BasicScene::SetOptions)"}
          shutterclose: &shutterclose
            {canonical: shutter_close, type: float, default: 1, converter: pbrt_v4.core.pbrt4_shutter_close,
             export_args: [shutter_open],
             note: "the interval also scales the image brightness (film.cpp imagingRatio; see film iso)"}
          frameaspectratio: {drop: "the frame aspect ratio follows the film resolution"}
          screenwindow: {drop: "a custom screen window is not converted"}
      - native: orthographic
        canonical: orthographic
        fixed: *noclip
        params:
          "@transform": {canonical: to_world, type: matrix, converter: common.camera.pbrt_to_world}
          lensradius: {canonical: lens_radius, type: float, default: 0}
          focaldistance: {canonical: focus_distance, type: float, default: 1000000}
          shutteropen: *shutteropen
          shutterclose: *shutterclose
          frameaspectratio: {drop: "the frame aspect ratio follows the film resolution"}
          screenwindow: {drop: "a custom screen window is not converted"}
      - native: realistic
        drop: "realistic (lens-system) cameras are not converted"
        note: "parameters pbrt-v4 reads (cameras.cpp RealisticCamera::Create), listed for pbrt4_check"
        params:
          lensfile: {drop: "not converted"}
          aperturediameter: {drop: "not converted"}
          focusdistance: {drop: "not converted"}
          aperture: {drop: "not converted"}
          shutteropen: {drop: "not converted", type: float}
          shutterclose: {drop: "not converted", type: float}
      - native: spherical
        drop: "spherical (environment) cameras are not converted"
        note: "parameters pbrt-v4 reads (cameras.cpp SphericalCamera::Create), listed for pbrt4_check"
        params:
          mapping: {drop: "not converted", type: string}
          shutteropen: {drop: "not converted", type: float}
          shutterclose: {drop: "not converted", type: float}
  film:
    absent: {native: rgb, reason: "the file has no Film: pbrt-v4 uses rgb (src/pbrt/scene.cpp BasicSceneBuilder::BasicSceneBuilder) at its defaults, 1280 x 720 (src/pbrt/film.cpp FilmBaseParameters)"}
    rules:
      - &rgbfilm
        native: rgb
        canonical: image
        params: &filmparams
          xresolution: {canonical: width, type: integer, default: 1280}
          yresolution: {canonical: height, type: integer, default: 720}
          cropwindow: {canonical: crop_window, type: floats, default: [0, 1, 0, 1]}
          filename: {canonical: file_format, type: string, default: pbrt.exr, converter: pbrt_v4.core.pbrt4_filename_to_format}
          iso: {canonical: exposure_scale, type: float, default: 100, converter: pbrt_v4.core.pbrt4_iso_to_scale,
                args: ["camera:shutteropen", "camera:shutterclose"],
                note: "brightness x (shutterclose - shutteropen) x iso/100 (film.cpp PixelSensor::Create imagingRatio)"}
          diagonal: {canonical: diagonal_mm, type: float, default: 35}
          maxcomponentvalue: {canonical: max_sample_luminance, type: float,
                              note: "pbrt-v4 clamps each RGB component, pbrt-v3 the sample luminance (--upgrade maps one to the other)"}
          pixelbounds: {drop: "pixel bounds are not converted; the crop window is"}
          sensor: {drop: "camera sensor responses are not converted (the cie1931 default is the canonical one)"}
          whitebalance: {drop: "white balancing is not converted"}
          savefp16: {drop: "an EXR precision option with no counterpart"}
        fixed:
          pixel_format: {value: rgb, reason: "pbrt-v4 rgb film writes RGB images"}
      - <<: *rgbfilm
        native: gbuffer
        export: false
        approximate: "a gbuffer film's extra channels (depth, normals, albedo) are not converted; the RGB image is"
        params:
          <<: *filmparams
          coordinatesystem: {drop: "gbuffer coordinate system has no counterpart"}
      - native: spectral
        canonical: image
        export: false
        approximate: "a spectral film is converted as an RGB image film"
        params:
          <<: *filmparams
          nbuckets: {drop: "spectral buckets have no counterpart"}
          lambdamin: {drop: "spectral range has no counterpart"}
          lambdamax: {drop: "spectral range has no counterpart"}
  sampler:
    absent: {native: zsobol, reason: "the file has no Sampler: pbrt-v4 uses zsobol (src/pbrt/scene.cpp BasicSceneBuilder::BasicSceneBuilder) with 16 samples a pixel (src/pbrt/samplers.cpp ZSobolSampler::Create)"}
    rules:
      - native: sobol
        canonical: sobol
        params: &sobolparams
          pixelsamples: {canonical: sample_count, type: integer, default: 16}
          seed: {canonical: seed, type: integer}
          randomization: {canonical: ~, type: string, drop: "the scrambling of the sequence has no counterpart"}
      - native: zsobol
        canonical: sobol
        export: false
        params: *sobolparams
        approximate: "zsobol (pbrt-v4's default) is the Sobol' sequence in Morton order with blue-noise pixel decorrelation; it imports as Sobol' and is written back as sobol"
      - native: paddedsobol
        canonical: lowdiscrepancy
        params: *sobolparams
        note: "the padded (0,2)-sequence; --upgrade maps lowdiscrepancy/02sequence to it (parser.cpp)"
      - native: halton
        canonical: halton
        params:
          pixelsamples: {canonical: sample_count, type: integer, default: 16}
          seed: {canonical: seed, type: integer}
          randomization: {canonical: ~, type: string, drop: "the scrambling of the sequence has no counterpart"}
      - native: pmj02bn
        canonical: maxmindist
        approximate: "progressive multi-jittered (0,2) points with blue noise; the closest canonical type is pbrt-v3's maxmindist (--upgrade maps it here)"
        params:
          pixelsamples: {canonical: sample_count, type: integer, default: 16}
          seed: {canonical: seed, type: integer}
      - native: independent
        canonical: independent
        params:
          pixelsamples: {canonical: sample_count, type: integer, default: 4}
          seed: {canonical: seed, type: integer}
      - native: stratified
        canonical: stratified
        params:
          xsamples: {canonical: sample_count, type: integer, default: 4, converter: common.sampler.stratified_count, args: [ysamples]}
          ysamples: {canonical: ~, type: integer, default: 4, converter: common.sampler.count_to_ysamples, export_args: [sample_count]}
          jitter: {canonical: jitter, type: bool, default: true}
          seed: {canonical: seed, type: integer}
    fallbacks:
      hammersley: {converter: fallbacks.settings.sampler_to_halton, reason: "pbrt-v4 has no Hammersley sampler; Halton is the closest low-discrepancy sequence"}
  filter:
    absent: {native: gaussian, reason: "the file has no PixelFilter: pbrt-v4 uses gaussian (src/pbrt/scene.cpp BasicSceneBuilder::BasicSceneBuilder) at its defaults (src/pbrt/filters.cpp GaussianFilter::Create)"}
    rules:
      - native: box
        canonical: box
        params:
          xradius: {canonical: radius_x, type: float, default: 0.5}
          yradius: {canonical: radius_y, type: float, default: 0.5}
      - native: gaussian
        canonical: gaussian
        params:
          xradius: {canonical: radius_x, type: float, default: 1.5}
          yradius: {canonical: radius_y, type: float, default: 1.5}
          sigma: {canonical: stddev, type: float, default: 0.5, note: "the standard deviation in pixels (filters.cpp GaussianFilter::Create)"}
      - native: mitchell
        canonical: mitchell
        params:
          xradius: {canonical: radius_x, type: float, default: 2}
          yradius: {canonical: radius_y, type: float, default: 2}
          B: {canonical: B, type: float, default: 0.333333333333}
          C: {canonical: C, type: float, default: 0.333333333333}
      - native: sinc
        canonical: lanczos
        params:
          xradius: {canonical: radius_x, type: float, default: 4}
          yradius: {canonical: radius_y, type: float, default: 4}
          tau: {canonical: tau, type: float, default: 3}
      - native: triangle
        canonical: tent
        params:
          xradius: {canonical: radius_x, type: float, default: 2}
          yradius: {canonical: radius_y, type: float, default: 2}
  integrator:
    absent: {native: volpath, reason: "the file has no Integrator: pbrt-v4 renders with volpath (src/pbrt/scene.cpp BasicSceneBuilder::BasicSceneBuilder) and its maxdepth 5 (src/pbrt/cpu/integrators.cpp VolPathIntegrator::Create)"}
    rules:
      - &path
        native: volpath
        canonical: volpath
        params: &path_params
          # volpath ends a path at `depth++ >= maxDepth` (src/pbrt/cpu/integrators.cpp): a negative maxdepth is 0
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
          lightsampler: {canonical: light_sample_strategy, type: string, default: bvh, converter: pbrt_v4.core.pbrt4_light_sampler,
                         note: "bvh, power, uniform or exhaustive (cpu/integrators.cpp); v3 spatial = v4 bvh"}
          regularize: {canonical: regularize, type: bool, default: false}
        fixed:
          hide_emitters: {value: false, reason: "pbrt-v4 cannot hide directly visible emitters"}
        ignore: {rr_depth: "pbrt-v4 starts Russian roulette by its own rule", rr_threshold: "pbrt-v4 has no Russian roulette threshold"}
      - <<: *path
        native: path
        canonical: path
        params:
          <<: *path_params
          # path ends a path at `depth++ == maxDepth` (src/pbrt/cpu/integrators.cpp): a negative maxdepth is unlimited
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: pbrt_v4.core.pbrt4_to_bounces}
      - native: simplevolpath
        canonical: volpath
        export: false
        approximate: "simplevolpath is a reference volumetric path tracer without MIS; volpath converges to the same image"
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
      - native: simplepath
        canonical: path
        export: false
        approximate: "simplepath is a reference path tracer; path converges to the same image"
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: pbrt_v4.core.pbrt4_to_bounces}
          samplelights: {drop: "a light-sampling switch of the reference integrator"}
          samplebsdf: {drop: "a BSDF-sampling switch of the reference integrator"}
      - native: randomwalk
        canonical: path
        export: false
        approximate: "randomwalk samples directions uniformly without light sampling; path converges to the same image"
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
      - native: lightpath
        canonical: ptracer
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: pbrt_v4.core.pbrt4_to_bounces}
        ignore: {rr_depth: "pbrt-v4 lightpath sets its own Russian roulette", hide_emitters: "pbrt-v4 lightpath has no such switch",
                 sample_direct: "no counterpart", samples: "no counterpart"}
      - native: bdpt
        canonical: bdpt
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
          visualizestrategies: {canonical: visualize_strategies, type: bool, default: false}
          visualizeweights: {canonical: visualize_weights, type: bool, default: false}
          regularize: {canonical: regularize, type: bool, default: false}
        ignore: {rr_depth: "pbrt-v4 bdpt sets its own Russian roulette",
                 light_sample_strategy: "pbrt-v4 bdpt always samples lights by power"}
      - native: mlt
        canonical: mlt
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
          bootstrapsamples: {canonical: bootstrap_samples, type: integer, default: 100000}
          chains: {canonical: chains, type: integer, default: 1000}
          mutationsperpixel: {canonical: mutations_per_pixel, type: integer, default: 100}
          largestepprobability: {canonical: large_step_probability, type: float, default: 0.3}
          sigma: {canonical: sigma, type: float, default: 0.01}
          regularize: {canonical: regularize, type: bool, default: false}
        ignore: {rr_depth: "pbrt-v4 mlt has no Russian roulette depth"}
      - native: sppm
        canonical: sppm
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
          photonsperiteration: {canonical: photons_per_iteration, type: integer, default: -1}
          radius: {canonical: initial_radius, type: float, default: 1}
          seed: {canonical: seed, type: integer}
        ignore: {rr_depth: "pbrt-v4 sppm has no Russian roulette depth",
                 iterations: "pbrt-v4 takes the SPPM iteration count from the sampler's pixelsamples (cpu/integrators.cpp SPPMIntegrator)"}
      - native: ambientocclusion
        canonical: ao
        params:
          cossample: {canonical: cosine_sampling, type: bool, default: true}
          maxdistance: {canonical: ray_length, type: float}
        ignore: {shading_samples: "pbrt-v4 ambientocclusion takes one ray per sample; use pixelsamples"}
      - native: function
        drop: "the function integrator integrates a test function, not a scene"
    fallbacks:
      whitted: {converter: fallbacks.settings.integrator_to_path, reason: "pbrt-v4 has no Whitted integrator; path tracing converges to the reference image"}
      direct: {converter: fallbacks.settings.direct_to_path_depth1, reason: "pbrt-v4 has no direct-lighting integrator; a path tracer with maxdepth 1, as --upgrade does"}
      pssmlt: {converter: fallbacks.settings.integrator_to_mlt, reason: "pbrt-v4 mlt is primary-sample-space MLT over bdpt"}
      erpt: {converter: fallbacks.settings.integrator_to_mlt, reason: "pbrt-v4 has no ERPT; mlt is the nearest Markov-chain integrator"}
      photonmapper: {converter: fallbacks.settings.integrator_to_sppm, reason: "pbrt-v4 has no plain photon mapper; sppm is the progressive variant"}
      ppm: {converter: fallbacks.settings.integrator_to_sppm, reason: "pbrt-v4 has no PPM; sppm is its stochastic variant"}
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
          intersectcost: {canonical: intersect_cost, type: integer, default: 5,
                          note: "5 in pbrt-v4 src/pbrt/cpu/aggregates.cpp KdTreeAggregate::Create (pbrt-v3 used 80)"}
          traversalcost: {canonical: traversal_cost, type: integer, default: 1}
          emptybonus: {canonical: empty_bonus, type: float, default: 0.5}
          maxprims: {canonical: max_prims, type: integer, default: 1}
          maxdepth: {canonical: max_depth, type: integer, default: -1}
