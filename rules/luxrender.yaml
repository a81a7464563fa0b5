# LuxRender 1.x (.lxs + .lxm/.lxo): camera, film, sampler, filter, integrator, accelerator.
# Facts: LuxRender/Lux @3550ad33 (files named per rule);
# the Lux -> LuxCore translator LuxCoreRender/LuxCore src/luxcore/luxparser/luxparse.y was checked for names.
format: luxrender
declare:
  order: 5
  description: "LuxRender 1.x .lxs (+ .lxm/.lxo)"
  extensions: [.lxs, .lxm, .lxo]
  family: pbrt
  read: {python: transpiler.readers.pbrt.read_pbrt, kwargs: {dialect: luxrender}}
  write:
    files:
      - {suffix: .lxs, template: luxrender.lxs.j2}
      - {suffix: -Materials.lxm, template: luxrender.lxs.j2}
      - {suffix: -Geometry.lxo, template: luxrender.lxs.j2}
  file_stem:
    unsafe: '[^-a-zA-Z_.0-9/ ]'
    empty: scene
    note: "an Include names two of the files, and takes its file name raw, of these characters only (core/pbrtlex.l and core/luxlex.l, INCL_FILE; the later lexer adds ' \\ and :)"
  meshes: [ply]
syntax:
  note: "Written by the generic template writer (templates/luxrender.lxs.j2, once per file, and this table): Lux's color type, quoted bools, texture references, no rgb/spectrum/blackbody types (core/paramset.cpp)"
  string:
    quote: '"'
    escape: table
    escapes: {"\\": "\\\\", "\"": "\\\"", "\n": "\\n", "\t": "\\t", "\r": "\\r", "\b": "\\b", "\f": "\\f"}
    control: '\{code:03d}'
    note: "the escapes of LuxRender 1.x (core/luxlex.l) and of LuxCore's .lxs parser (src/luxcore/luxparser/luxlex.l): \\n \\t \\r \\b \\f \\\" \\\\ and \\ddd, three decimal digits"
  number: {in_arrays: repr}
  array: {open: "[ ", sep: " ", close: " ]"}
  matrix: {layout: column-major}
  bool: ["false", "true"]
  param:
    note: "a parameter list is \"type name\" [values]"
    values:
      texture: '"texture {name}" [{string}]'
      ref: '"string {name}" [{string}]'
      rgb: '"color {name}" [{numbers}]'
      file: '"string {name}" [{string}]'
      bool: '"bool {name}" ["{bool}"]'
      integer: '"integer {name}" [{integer}]'
      float: '"float {name}" [{number}]'
    slots:
      bool: '"bool {name}" ["{bool}"]'
      string: &strings {strings: '"string {name}" [{strings}]', other: '"string {name}" [{string}]'}
      file: *strings
      image: *strings
      material: *strings
      object: *strings
      texture: '"texture {name}" [{string}]'
      spectrum: &color '"color {name}" [{triple}]'
      rgb: *color
      blackbody_color: *color
      spectrum_color: *color
      integer: &integers '"integer {name}" [{integers}]'
      integers: *integers
      float_texture: &floats {numbers: '"float {name}" [{numbers}]', other: '"float {name}" [{number}]'}
      float: *floats
      floats: *floats
      point: '"point {name}" [{numbers}]'
      vector: '"vector {name}" [{numbers}]'
      normal: '"normal {name}" [{numbers}]'
assets:
  images: [png, exr, tga, hdr, pfm, jpeg, bmp]
  note: "Lux 1.x reads images through FreeImage/OpenImageIO (Lux textures/imagemap.cpp)"
values:
  blackbody_color:
    canonical: blackbody
    converter: luxrender.values.color_to_blackbody
    note: "export only: Lux 1.x has no blackbody parameter type (Lux core/paramset.cpp); blackbodies are written as colours"
  spectrum_color:
    canonical: spectrum
    converter: luxrender.values.color_to_spectrum
    note: "export only: Lux 1.x has no spectrum parameter type; sampled spectra are written as colours"
classes:
  camera:
    rules:
      - native: perspective
        canonical: perspective
        note: >-
          The reader builds Lux's LookAt (camera x = cross(dir, up), Lux core/context.cpp Context::LookAt) into the CTM; camera space
          itself is pbrt's (x = image right, raster (0,0) top-left, Lux cameras/perspective.cpp), so to_world is pbrt's formula.
        params:
          "@transform": {canonical: to_world, type: matrix, converter: common.camera.pbrt_to_world,
                         note: "CTM at Camera is world-to-camera (Lux core/context.cpp); +x = image right"}
          screenwindow: {canonical: ~, type: floats}
          fov: {canonical: fov, type: float, default: 90, converter: luxrender.values.fov_to_x,
                args: [screenwindow, "film:xresolution", "film:yresolution"],
                note: "+-1 of the screen window maps to tan(fov/2); default window: shorter side (Lux cameras/perspective.cpp)"}
          hither: {canonical: near_clip, type: float, default: 0.001}
          yon: {canonical: far_clip, type: float, default: 1.0e+30}
          lensradius: {canonical: lens_radius, type: float, default: 0}
          focaldistance: {canonical: focus_distance, type: float, default: 1.0e+30}
          shutteropen: {canonical: shutter_open, type: float, default: 0}
          shutterclose: {canonical: shutter_close, type: float, default: 1}
          frameaspectratio: {drop: "the frame aspect ratio follows the film resolution"}
          autofocus: {drop: "autofocus is not converted; focaldistance is kept"}
          blades: {drop: "polygonal bokeh is not converted"}
          power: {drop: "the bokeh power is not converted"}
          distribution: {drop: "the lens sampling distribution is not converted"}
          shutterdistribution: {drop: "the shutter distribution is not converted"}
          endtransform: {drop: "camera motion blur is not converted"}
      - native: orthographic
        canonical: orthographic
        params:
          "@transform": {canonical: to_world, type: matrix, converter: common.camera.pbrt_to_world}
          hither: {canonical: near_clip, type: float, default: 0.001}
          yon: {canonical: far_clip, type: float, default: 1.0e+30}
          lensradius: {canonical: lens_radius, type: float, default: 0}
          focaldistance: {canonical: focus_distance, type: float, default: 1.0e+30}
          shutteropen: {canonical: shutter_open, type: float, default: 0}
          shutterclose: {canonical: shutter_close, type: float, default: 1}
          screenwindow: {drop: "a custom screen window is not converted"}
      - native: environment
        drop: "environment (panoramic) cameras have no canonical counterpart"
      - native: realistic
        drop: "realistic (lens system) cameras have no canonical counterpart"
  film:
    rules:
      - native: fleximage
        canonical: image
        params: &fleximage
          xresolution: {canonical: width, type: integer, default: 800}
          yresolution: {canonical: height, type: integer, default: 600}
          cropwindow: {canonical: crop_window, type: floats, default: [0, 1, 0, 1]}
          write_exr: {canonical: file_format, type: bool, default: false, converter: luxrender.values.exr_to_format}
          haltspp: {canonical: ~, type: integer, converter: luxrender.values.haltspp, args: ["sampler:pixelsamples"],
                    note: "read by the sampler rule as the samples per pixel; written from it"}
          gamma: {drop: "the display gamma of fleximage's tone-mapped output is not converted"}
          tonemapkernel: {drop: "Lux's tone mapping (autolinear, linear, reinhard...) is not converted"}
          linear_sensitivity: {drop: "tone mapping is not converted"}
          linear_exposure: {drop: "tone mapping is not converted"}
          linear_fstop: {drop: "tone mapping is not converted"}
          reinhard_prescale: {drop: "tone mapping is not converted"}
          reinhard_postscale: {drop: "tone mapping is not converted"}
          reinhard_burn: {drop: "tone mapping is not converted"}
          halttime: {drop: "a time limit has no counterpart"}
          filename: {drop: "output file names are chosen by the target renderer's command line"}
        fixed:
          pixel_format: {value: rgb, reason: "fleximage writes RGB images"}
      - native: multiimage
        canonical: image
        export: false
        params: *fleximage
  sampler:
    rules:
      - native: lowdiscrepancy
        canonical: lowdiscrepancy
        params: &pixelsamples
          pixelsamples: {canonical: sample_count, type: integer, default: 4, converter: luxrender.values.sample_count, args: ["film:haltspp"]}
          pixelsampler: {drop: "the pixel sampling pattern (hilbert, linear, vegas...) is not converted"}
      - native: sobol
        canonical: sobol
        params: *pixelsamples
      - native: random
        canonical: independent
        params:
          <<: *pixelsamples
          xsamples: {drop: "random sampler strata are not converted"}
          ysamples: {drop: "random sampler strata are not converted"}
      - native: metropolis
        canonical: independent
        export: false
        approximate: "Lux's Metropolis sampler (Kelemen MLT over the sample space) becomes an independent sampler"
        params:
          <<: *pixelsamples
          largemutationprob: {drop: "Metropolis mutation settings are not converted"}
          maxconsecrejects: {drop: "Metropolis mutation settings are not converted"}
          usevariance: {drop: "Metropolis mutation settings are not converted"}
          mutationrange: {drop: "Metropolis mutation settings are not converted"}
      - native: erpt
        canonical: independent
        export: false
        approximate: "Lux's ERPT sampler becomes an independent sampler"
        params:
          <<: *pixelsamples
          chainlength: {drop: "ERPT settings are not converted"}
    fallbacks:
      stratified: {converter: fallbacks.settings.sampler_to_lowdiscrepancy, reason: "Lux 1.x has no stratified sampler; a low-discrepancy one"}
      halton: {converter: fallbacks.settings.sampler_to_lowdiscrepancy, reason: "Lux 1.x has no Halton sampler; its (0,2)-sequence low-discrepancy sampler"}
      hammersley: {converter: fallbacks.settings.sampler_to_lowdiscrepancy, reason: "Lux 1.x has no Hammersley sampler; its low-discrepancy sampler"}
      maxmindist: {converter: fallbacks.settings.sampler_to_lowdiscrepancy, reason: "Lux 1.x has no max-min-distance sampler; its low-discrepancy sampler"}
  filter:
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
          alpha: {canonical: stddev, type: float, default: 2, converter: common.filter.pbrt3_gaussian_alpha_to_stddev,
                  note: "pbrt's gaussian, exp(-alpha x^2) - exp(-alpha w^2) (Lux filters/gaussian.cpp)"}
      - native: mitchell
        canonical: mitchell
        params:
          xwidth: {canonical: radius_x, type: float, default: 2}
          ywidth: {canonical: radius_y, type: float, default: 2}
          B: {canonical: B, type: float, default: 0.333333333333}
          C: {canonical: C, type: float, default: 0.333333333333}
          supersample: {drop: "Lux's supersampled Mitchell evaluation has no counterpart"}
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
      - native: blackmanharris
        canonical: gaussian
        export: false
        approximate: "the Blackman-Harris window becomes a Gaussian of similar width (stddev = radius / 4)"
        params:
          xwidth: {canonical: radius_x, type: float, default: 2}
          ywidth: {canonical: radius_y, type: float, default: 2}
        fixed:
          stddev: {value: 0.5}
      - native: catmullrom
        canonical: mitchell
        export: false
        params:
          xwidth: {canonical: radius_x, type: float, default: 2}
          ywidth: {canonical: radius_y, type: float, default: 2}
        fixed:
          B: {value: 0}
          C: {value: 0.5}
  integrator:
    rules:
      - native: path
        canonical: volpath
        when: "has_volumeintegrator and volumeintegrator != 'none' and volumeintegrator != 'emission'"
        params: &lux_path
          maxdepth: {canonical: max_bounces, type: integer, default: 16, converter: common.depth.pbrt_to_bounces,
                     note: "Lux path maxdepth counts bounces like pbrt's (integrators/path.cpp)"}
          volumeintegrator: {canonical: ~, type: string, export_value: multi}
          rrstrategy: {drop: "Russian roulette strategy is not converted"}
          rrcontinueprob: {drop: "Russian roulette probability is not converted"}
          lightstrategy: {drop: "the light sampling strategy is not converted"}
          includeenvironment: {drop: "environment visibility is not converted"}
          directlightsampling: {drop: "direct light sampling switch is not converted"}
          shadowraycount: {drop: "shadow ray count is not converted"}
        ignore: {rr_depth: "Lux sets Russian roulette by rrstrategy", hide_emitters: "no counterpart", rr_threshold: "no counterpart"}
      - native: path
        canonical: path
        params:
          <<: *lux_path
          volumeintegrator: {canonical: ~, type: string}
        ignore: {rr_depth: "Lux sets Russian roulette by rrstrategy", hide_emitters: "no counterpart", rr_threshold: "no counterpart",
                 light_sample_strategy: "no counterpart"}
      - native: bidirectional
        canonical: bdpt
        params:
          eyedepth: {canonical: max_bounces, type: integer, default: 8, converter: common.depth.pbrt_to_bounces}
          lightdepth: {canonical: ~, type: integer, default: 8, export_value: 8}
          volumeintegrator: {canonical: ~, type: string}
          lightstrategy: {drop: "the light sampling strategy is not converted"}
          eyerrthreshold: {drop: "Russian roulette thresholds are not converted"}
          lightrrthreshold: {drop: "Russian roulette thresholds are not converted"}
        ignore: {rr_depth: "no counterpart", light_sample_strategy: "no counterpart", visualize_strategies: "no counterpart",
                 visualize_weights: "no counterpart"}
      - native: directlighting
        canonical: direct
        params:
          maxdepth: {canonical: max_specular_bounces, type: integer, default: 5}
          volumeintegrator: {canonical: ~, type: string}
          lightstrategy: {drop: "the light sampling strategy is not converted"}
        ignore: {emitter_samples: "no counterpart", bsdf_samples: "no counterpart", hide_emitters: "no counterpart", strategy: "no counterpart"}
      - native: sppm
        canonical: sppm
        params:
          maxeyedepth: {canonical: max_bounces, type: integer, default: 48, converter: common.depth.pbrt_to_bounces}
          photonperpass: {canonical: photons_per_iteration, type: integer, default: 1000000}
          startradius: {canonical: initial_radius, type: float, default: 2}
          volumeintegrator: {canonical: ~, type: string}
        ignore: {iterations: "Lux sppm runs until stopped", rr_depth: "no counterpart"}
      - native: exphotonmap
        canonical: photonmapper
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
          volumeintegrator: {canonical: ~, type: string}
        ignore: {rr_depth: "no counterpart"}
      - native: particletracing
        canonical: ptracer
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
          volumeintegrator: {canonical: ~, type: string}
        ignore: {rr_depth: "no counterpart", sample_direct: "no counterpart", hide_emitters: "no counterpart"}
      - native: distributedpath
        canonical: path
        export: false
        approximate: "Lux's distributed path tracer (per-lobe sample counts) becomes a path tracer"
        params:
          diffusereflectdepth: {canonical: max_bounces, type: integer, default: 3, converter: common.depth.pbrt_to_bounces}
          volumeintegrator: {canonical: ~, type: string}
      - native: igi
        canonical: path
        export: false
        approximate: "Lux's instant global illumination becomes a path tracer"
        params:
          maxdepth: {canonical: max_bounces, type: integer, default: 5, converter: common.depth.pbrt_to_bounces}
          volumeintegrator: {canonical: ~, type: string}
    fallbacks:
      mlt: {converter: fallbacks.settings.integrator_to_bdpt, reason: "Lux 1.x does Metropolis in its sampler; bidirectional path tracing is the integrator under it"}
      pssmlt: {converter: fallbacks.settings.integrator_to_bdpt, reason: "Lux 1.x does Metropolis in its sampler; bidirectional path tracing is the integrator under it"}
      erpt: {converter: fallbacks.settings.integrator_to_path, reason: "Lux 1.x's ERPT is a sampler; path tracing instead"}
      whitted: {converter: fallbacks.settings.integrator_to_path, reason: "Lux 1.x has no Whitted integrator; path tracing"}
      ao: {converter: fallbacks.settings.integrator_to_path, reason: "Lux 1.x has no ambient occlusion integrator; path tracing"}
      ppm: {converter: fallbacks.settings.integrator_to_sppm, reason: "Lux 1.x has SPPM, the stochastic variant of PPM"}
  accelerator:
    rules:
      - {native: qbvh, canonical: bvh, ignore: {max_node_prims: "qbvh sets its own leaf size", split_method: "qbvh splits by SAH"}}
      - {native: sqbvh, canonical: bvh, export: false}
      - native: bvh
        canonical: bvh
        export: false
      - native: kdtree
        canonical: kdtree
        params: &kd
          intersectcost: {canonical: intersect_cost, type: integer, default: 80}
          traversalcost: {canonical: traversal_cost, type: integer, default: 1}
          emptybonus: {canonical: empty_bonus, type: float, default: 0.5}
          maxprims: {canonical: max_prims, type: integer, default: 1}
          maxdepth: {canonical: max_depth, type: integer, default: -1}
      - {native: tabreckdtree, canonical: kdtree, export: false, params: *kd}
      - {native: unsafekdtree, canonical: kdtree, export: false, params: *kd}
      - {native: bruteforce, drop: "no acceleration structure has no counterpart"}
      - {native: none, drop: "no acceleration structure has no counterpart"}
