# LuxCoreRender 2.x SDL: camera (.scn) and render settings (.cfg). Facts: LuxCoreRender/LuxCore
# src/slg/scene/parsecamera.cpp, src/slg/cameras/projective.cpp, src/slg/film/filmparse.cpp, src/slg/engines/*;
# the camera frame checked by rendering (docs/canonical.md section 12;
# tests/formats/luxcore/test_luxcore_writer.py::test_probe_luxcore_matches_mitsuba3). Native parameter names are the keys after `scene.camera.`
# for the camera and the whole cfg key for film, filter, sampler and integrator (transpiler/readers/luxcore.py).
format: luxcore
declare:
  order: 6
  description: "LuxCoreRender 2.x SDL .cfg + .scn"
  extensions: [.cfg, .scn]
  family: luxcore
  read: {python: transpiler.readers.luxcore.read_luxcore}
  write:
    files:
      - {suffix: .cfg, template: luxcore.cfg.j2}
      - {suffix: .scn, template: luxcore.scn.j2}
  file_stem: {unsafe: '[\x00-\x1f]', note: "a control character, which a one-line property cannot hold"}
  meshes: [ply]
syntax:
  note: "Written by the generic template writer (templates/luxcore.cfg.j2, luxcore.scn.j2 and this table): one `key = value` property a line (src/luxrays/utils/properties.cpp)"
  string:
    quote: '"'
    escape: table
    escapes: {"\\": "\\\\", "\"": "\\\""}
    control: "_"
    note: "backslash and quote escaped, as transpiler/readers/luxcore.py reads them; a control character, which a one-line property cannot hold, as _"
  number: {in_arrays: repr}
  array: {open: "", sep: " ", close: ""}
  matrix: {layout: column-major, note: "properties.cpp Property::Get<Matrix4x4> reads the 16 numbers column by column"}
  bool: ["0", "1"]
  name: {hidden: "@"}
  names: {unsafe: '[^A-Za-z0-9_\-]', note: "a name is one part of a dotted key: no `.`, no spaces (src/luxrays/utils/properties.cpp)"}
  param:
    values:
      rgb: "{numbers}"
      texture: "{ref:textures}"
      ref: "{ref:materials}"
      medium: "{ref:volumes}"
      file: "{string}"
      bool: "{bool}"
      string: "{string}"
      number: "{number}"
      strings: "{strings}"
      numbers: "{numbers}"
    slots:
      material: {string: "{ref:materials}"}
      texture: {string: "{ref:textures}"}
      spectrum: {number: "{triple}", note: "a colour property takes three numbers (light colours refuse one)"}
assets:
  images: [png, jpeg, exr, hdr, tga, bmp]
  note: "LuxCore reads images through OpenImageIO (src/slg/imagemap/imagemapcache.cpp)"
values:
  spectrum: {canonical: spectrum, converter: common.spectrum.spectrum_in, accuracy: [spectrum.step_nm],
             note: "LuxCore values are RGB: spectra are reduced on export"}
  blackbody: {canonical: blackbody, converter: common.spectrum.blackbody_in, accuracy: [spectrum.step_nm],
              note: "a blackbody value is reduced to RGB on export"}
classes:
  camera:
    rules:
      - native: perspective
        canonical: perspective
        params:
          lookat.orig: {canonical: to_world, type: point, default: [0, 0, 0], converter: luxcore.values.lookat_to_world,
                        args: [lookat.target, up, screenwindow, fieldofview, "film:film.width", "film:film.height"],
                        note: "no mirror between LuxCore and Mitsuba look-ats (checked by rendering: docs/canonical.md section 12); orig = target is the identity;
                               LuxCore's one-pixel raster offset is folded in as a tilt (transpiler/converters/luxcore/values.py, lookat_to_world)"}
          lookat.target: {canonical: to_world, type: point, import: false, converter: luxcore.values.camera_target}
          up: {canonical: to_world, type: vector, import: false, converter: luxcore.values.camera_up}
          screenwindow: {canonical: to_world, type: floats, import: false, converter: luxcore.values.screenwindow,
                         args: ["film:film.width", "film:film.height"],
                         note: "always written: one pixel lower than LuxCore's default (its raster y is one pixel off,
                                src/slg/cameras/perspective.cpp InitRay), x bounds swapped for a mirrored camera (measured)"}
          fieldofview: {canonical: fov, type: float, default: 45, converter: luxcore.values.fov_to_x,
                        args: ["film:film.width", "film:film.height"], note: "spans the longer image side (src/slg/cameras/projective.cpp ProjectiveCamera::Update)"}
          lensradius: {canonical: lens_radius, type: float, default: 0}
          focaldistance: {canonical: focus_distance, type: float, default: 10}
          cliphither: {canonical: near_clip, type: float}
          clipyon: {canonical: far_clip, type: float}
          shutteropen: {canonical: shutter_open, type: float}
          shutterclose: {canonical: shutter_close, type: float}
          autofocus.enable: {drop: "autofocus is not converted"}
          autovolume.enable: {drop: "camera volumes are not converted"}
          volume: {drop: "camera volumes are not converted"}
          bokeh.blades: {drop: "bokeh shapes are not converted"}
          bokeh.power: {drop: "bokeh shapes are not converted"}
          bokeh.distribution.type: {drop: "bokeh shapes are not converted"}
          bokeh.distribution.image: {drop: "bokeh shapes are not converted"}
          bokeh.scale.x: {drop: "bokeh shapes are not converted"}
          bokeh.scale.y: {drop: "bokeh shapes are not converted"}
          clippingplane.enable: {drop: "clipping planes are not converted"}
          clippingplane.center: {drop: "clipping planes are not converted"}
          clippingplane.normal: {drop: "clipping planes are not converted"}
          lookat: {drop: "the legacy 6-number lookat is not converted; use lookat.orig/target"}
      - native: orthographic
        canonical: orthographic
        approximate: "orthographic extents are not converted (docs/canonical.md open question 4)"
        params:
          lookat.orig: {canonical: to_world, type: point, default: [0, 0, 0], converter: luxcore.values.lookat_to_world,
                        args: [lookat.target, up]}
          lookat.target: {canonical: to_world, type: point, import: false, converter: luxcore.values.camera_target}
          up: {canonical: to_world, type: vector, import: false, converter: luxcore.values.camera_up}
          cliphither: {canonical: near_clip, type: float}
          clipyon: {canonical: far_clip, type: float}
          screenwindow: {drop: "orthographic extents are not converted"}
    unknown:
      reason: "LuxCore environment and stereo cameras have no canonical counterpart"
  film:
    rules:
      - native: film
        canonical: image
        params:
          film.width: {canonical: width, type: integer, default: 640}
          film.height: {canonical: height, type: integer, default: 480}
        ignore: {file_format: "outputs are written by the render script (film.outputs)", exposure_scale: "no film scale",
                 crop_window: "film.subregion is not written", diagonal_mm: "no counterpart",
                 max_sample_luminance: "no counterpart", pixel_format: "the output type is RGB"}
  # Filters agree inside the image but not on its outermost pixels. LuxCore importance-samples the filter
  # around each pixel centre (src/slg/engines/pathtracer.cpp GenerateEyeRay: filmX = pixel + 0.5 + a filter
  # offset), so a border pixel averages rays up to the filter width beyond the frame; Mitsuba 3 (and pbrt)
  # draw samples inside the film only and splat them with the filter (src/render/integrator.cpp,
  # imageblock.cpp), so a border pixel is weighted towards the inside. No parameter of either renderer
  # changes this: it is a renderer difference, not converted. Measured on the sample Cornell box at 48x48,
  # 1024 spp, gaussian width 2 (tests/formats/luxcore/test_luxcore_writer.py): the one-pixel ring is 16-17% darker in
  # LuxCore (the frame's black surroundings enter it), every inner tile within 3.2%; with a box filter of
  # width 0.5 the ring agrees within 0.8%.
  filter:
    rules:
      - native: BOX
        canonical: box
        params:
          film.filter.width: {canonical: [radius_x, radius_y], broadcast: true, type: float, default: 0.5}
      - native: GAUSSIAN
        canonical: gaussian
        params:
          film.filter.width: {canonical: [radius_x, radius_y], broadcast: true, type: float, default: 1.5}
          film.filter.gaussian.alpha: {drop: "LuxCore's gaussian falloff is not converted to a standard deviation"}
        ignore: {stddev: "LuxCore's gaussian has a width, not a standard deviation"}
      - native: MITCHELL
        canonical: mitchell
        params:
          film.filter.width: {canonical: [radius_x, radius_y], broadcast: true, type: float, default: 1.5}
          film.filter.mitchell.b: {canonical: B, type: float, default: 0.333333333333}
          film.filter.mitchell.c: {canonical: C, type: float, default: 0.333333333333}
      - native: BLACKMANHARRIS
        canonical: gaussian
        export: false
        approximate: "no Blackman-Harris filter elsewhere; a gaussian of the same width"
        params:
          film.filter.width: {canonical: [radius_x, radius_y], broadcast: true, type: float, default: 1.5}
      - native: NONE
        canonical: box
        export: false
        params:
          film.filter.width: {canonical: [radius_x, radius_y], broadcast: true, type: float, default: 0.5}
    unknown:
      reason: "this LuxCore pixel filter has no canonical counterpart"
  sampler:
    rules:
      - native: SOBOL
        canonical: sobol
        params: &sampler
          batch.haltspp: {canonical: sample_count, type: integer, converter: luxcore.values.haltspp,
                          note: "samples per pixel: LuxCore stops there (filmparse.cpp); 0 = no limit; two values are eye- and light-path limits (filmparse.cpp)"}
          batch.halttime: {drop: "a time limit has no canonical counterpart"}
          sampler.sobol.adaptive.strength: {drop: "adaptive sampling is not converted"}
          sampler.random.adaptive.strength: {drop: "adaptive sampling is not converted"}
      - native: RANDOM
        canonical: independent
        params: *sampler
      - native: METROPOLIS
        canonical: independent
        export: false
        approximate: "Metropolis sampling has no canonical counterpart; independent samples"
        params: *sampler
    fallbacks:
      stratified: {converter: fallbacks.settings.sampler_to_luxcore, reason: "LuxCore samples with SOBOL or RANDOM; SOBOL with the same samples per pixel"}
      lowdiscrepancy: {converter: fallbacks.settings.sampler_to_luxcore, reason: "LuxCore samples with SOBOL or RANDOM; SOBOL with the same samples per pixel"}
      halton: {converter: fallbacks.settings.sampler_to_luxcore, reason: "LuxCore has no Halton sampler; SOBOL with the same samples per pixel"}
      hammersley: {converter: fallbacks.settings.sampler_to_luxcore, reason: "LuxCore has no Hammersley sampler; SOBOL"}
      maxmindist: {converter: fallbacks.settings.sampler_to_luxcore, reason: "LuxCore has no max-min-distance sampler; SOBOL"}
      multijitter: {converter: fallbacks.settings.sampler_to_luxcore, reason: "LuxCore has no multi-jitter sampler; SOBOL"}
      orthogonal: {converter: fallbacks.settings.sampler_to_luxcore, reason: "LuxCore has no orthogonal-array sampler; SOBOL"}
    unknown:
      canonical: sobol
      reason: "this LuxCore sampler has no canonical counterpart; Sobol"
  integrator:
    rules:
      - native: PATHCPU
        canonical: path
        params: &path
          path.pathdepth.total: {canonical: max_bounces, type: integer, default: 6, converter: luxcore.values.depth_to_bounces,
                                 args: [path.pathdepth.diffuse, path.pathdepth.glossy, path.pathdepth.specular]}
          path.pathdepth.diffuse: {canonical: max_bounces, type: integer, import: false, converter: luxcore.values.lobe_depth}
          path.pathdepth.glossy: {canonical: max_bounces, type: integer, import: false, converter: luxcore.values.lobe_depth}
          path.pathdepth.specular: {canonical: max_bounces, type: integer, import: false, converter: luxcore.values.lobe_depth}
          path.russianroulette.depth: {canonical: rr_depth, type: integer, default: 3}
          path.russianroulette.cap: {drop: "the Russian roulette cap has no canonical counterpart"}
          path.clamping.variance.maxvalue: {drop: "variance clamping is not converted"}
          path.forceblackbackground.enable: {drop: "no counterpart"}
          path.hybridbackforward.enable: {drop: "LuxCore's light-tracing caustics are not converted"}
          path.photongi.indirect.enabled: {drop: "PhotonGI caches are not converted"}
          path.photongi.caustic.enabled: {drop: "PhotonGI caches are not converted"}
          path.photongi.sampler.type: {drop: "PhotonGI caches are not converted"}
          path.maxdepth: {drop: "the legacy path.maxdepth is not converted (path.pathdepth.total is)"}
          light.maxdepth: {drop: "light path depths are not converted"}
        ignore: {hide_emitters: "LuxCore shows emitters", light_sample_strategy: "lightstrategy is not written"}
      - {native: PATHOCL, canonical: path, export: false, params: *path}
      - {native: TILEPATHCPU, canonical: path, export: false, params: *path}
      - {native: TILEPATHOCL, canonical: path, export: false, params: *path}
      - {native: RTPATHCPU, canonical: path, export: false, params: *path}
      - {native: RTPATHOCL, canonical: path, export: false, params: *path}
      - native: BIDIRCPU
        canonical: bdpt
        params:
          path.maxdepth: {canonical: max_bounces, type: integer, default: 10}
          light.maxdepth: {drop: "the light path depth is not converted"}
      - native: BIDIRVMCPU
        canonical: bdpt
        export: false
        approximate: "vertex merging is not converted; bidirectional path tracing"
        params:
          path.maxdepth: {canonical: max_bounces, type: integer, default: 10}
          light.maxdepth: {drop: "the light path depth is not converted"}
      - native: LIGHTCPU
        canonical: ptracer
        params:
          light.maxdepth: {canonical: max_bounces, type: integer, default: 5}
    fallbacks:
      volpath: {exact: true, converter: fallbacks.settings.integrator_to_luxcore, reason: "LuxCore's path tracer renders volumes itself"}
      direct: {converter: fallbacks.settings.integrator_to_luxcore, reason: "LuxCore has no direct-lighting integrator; a path tracer"}
      mlt: {converter: fallbacks.settings.integrator_to_luxcore, reason: "LuxCore's Metropolis is a sampler; a path tracer"}
      pssmlt: {converter: fallbacks.settings.integrator_to_luxcore, reason: "LuxCore's Metropolis is a sampler; a path tracer"}
      erpt: {converter: fallbacks.settings.integrator_to_luxcore, reason: "no ERPT in LuxCore; a path tracer"}
      sppm: {converter: fallbacks.settings.integrator_to_luxcore, reason: "no SPPM in LuxCore 2.x; a path tracer"}
      ppm: {converter: fallbacks.settings.integrator_to_luxcore, reason: "no photon mapper in LuxCore; a path tracer"}
      photonmapper: {converter: fallbacks.settings.integrator_to_luxcore, reason: "no photon mapper in LuxCore; a path tracer"}
      whitted: {converter: fallbacks.settings.integrator_to_luxcore, reason: "no Whitted integrator in LuxCore; a path tracer"}
      ao: {converter: fallbacks.settings.integrator_to_luxcore, reason: "no ambient occlusion integrator in LuxCore; a path tracer"}
    unknown:
      canonical: path
      reason: "this LuxCore render engine has no canonical counterpart; path tracing"
