# Mitsuba 3 (scene versions 2.x and 3.x): values, sensor, film, sampler, rfilter, integrator.
# Facts: mitsuba-renderer/mitsuba3 v3.9.1 (files named per rule). Names are the snake_case
# forms of 0.6's (src/core/parser.cpp upgrade_from_v1). Plugins 3 removed (no longer under src/) get fallbacks
# (transpiler/converters/fallbacks/), each reported.
format: mitsuba-3
declare:
  order: 4
  description: "Mitsuba 3 XML"
  extensions: [.xml]
  family: xml
  detect: {head_regex: "<scene[^>]*version\\s*=\\s*[\"'](?:[2-9]|[1-9][0-9]+)\\."}
  read: {python: transpiler.readers.mitsuba.read_mitsuba}
  write: {template: mitsuba.xml.j2, vars: {version: "3.0.0", transform: to_world}}
  meshes: [ply, obj, serialized]
syntax:
  note: "Written by the generic template writer (templates/mitsuba.xml.j2 and this table): one element per property, its values in attributes"
  string:
    quote: '"'
    escape: table
    escapes: {"&": "&amp;", "<": "&lt;", ">": "&gt;", "\"": "&#34;", "'": "&#39;", "$": "\\$",
              "\t": "&#9;", "\n": "&#10;", "\r": "&#13;"}
    control: "_"
    note: "an attribute value, XML-escaped. $: Mitsuba substitutes $name in every attribute value; Mitsuba 3 reads \\$ as a plain $ (src/core/xml.cpp). XML 1.0 holds no C0 control character but tab, newline and return, and an attribute's newline, return or tab is read back as a space unless written as a character reference (XML 1.0 section 3.3.3): those three as references, any other as _"
  number: {in_arrays: repr}
  array: {open: "", sep: " ", close: ""}
  matrix: {layout: row-major, note: "<matrix value=...> is row-major"}
  bool: ["false", "true"]
  name: {format: ' name={string}', hidden: "@", note: "a property without a name (an unnamed nested reference) is written without the attribute"}
  param:
    values:
      texture: &ref '<ref{name} id={string}/>'
      ref: *ref
      medium: *ref
      rgb: '<rgb{name} value="{triple:, }"/>'
      spectrum: '<spectrum{name} value="{pairs:, }"/>'
      spectrum_file: '<spectrum{name} filename={string}/>'
      file: '<string{name} value={string}/>'
      blackbody: {pattern: '<spectrum{name} type="blackbody"><float name="temperature" value="{number}"/></spectrum>', fixed: {scale: 1},
                  note: "a spectrum plugin with a temperature and no scale (src/spectra/blackbody.cpp): a scaled blackbody is sampled into a spectrum by the value rules"}
    slots:
      object: '<ref id={string}/>'
      bool: '<boolean{name} value="{bool}"/>'
      string: &string '<string{name} value={string}/>'
      file: *string
      image: *string
      material: *string
      integer: '<integer{name} value="{integer}"/>'
      float: &float '<float{name} value="{number}"/>'
      float_texture: *float
      spectrum: &rgb '<rgb{name} value="{triple:, }"/>'
      rgb: *rgb
      point: '<point{name} x="{scalars[0]}" y="{scalars[1]}" z="{scalars[2]}"/>'
      vector: '<vector{name} x="{scalars[0]}" y="{scalars[1]}" z="{scalars[2]}"/>'
      matrix: "<transform{name}>\n{indent}\t<matrix value=\"{matrix}\"/>\n{indent}</transform>"
      texture: *ref
assets:
  images: [png, jpeg, exr, hdr, pfm, tga, bmp]
  note: "mitsuba3 src/core/bitmap.cpp"
values:
  spectrum_raw: {canonical: rgb, converter: common.values.raw_rgb}
  blackbody: {canonical: blackbody, converter: mitsuba_3.mitsuba3_blackbody,
              note: "<spectrum type=\"blackbody\"> has no scale and renders in spectral variants only (src/spectra/blackbody.cpp)"}
classes:
  camera:
    rules:
      - native: perspective
        canonical: perspective
        export_when: "lens_radius == 0 or not has_lens_radius"
        params: &sensor
          to_world: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                     note: "local +x is the image's left (include/mitsuba/core/transform.h look_at)"}
          fov_axis: {canonical: ~, type: string, default: x, export_value: x}
          focal_length: {canonical: fov, type: string, default: "50mm", export: false, converter: common.camera.mitsuba_focal_length_to_x,
                         args: ["film:width", "film:height"],
                         note: "without a fov, Mitsuba takes the 50mm focal length along the diagonal of 35 mm film; a given fov overrides it (Mitsuba refuses both)"}
          fov: {canonical: fov, type: float, converter: common.camera.mitsuba_fov_to_x,
                args: [fov_axis, "film:width", "film:height"]}
          shutter_open: {canonical: shutter_open, type: float, default: 0}
          shutter_close: {canonical: shutter_close, type: float, default: 0}
          near_clip: {canonical: near_clip, type: float, default: 0.01}
          far_clip: {canonical: far_clip, type: float, default: 10000}
          focus_distance: {canonical: focus_distance, type: float}
          principal_point_offset_x: {drop: "principal point offsets are not converted"}
          principal_point_offset_y: {drop: "principal point offsets are not converted"}
        fixed:
          lens_radius: {value: 0}
      - native: thinlens
        canonical: perspective
        params:
          <<: *sensor
          aperture_radius: {canonical: lens_radius, type: float}
          focus_distance: {canonical: focus_distance, type: float, default: 0}
      - native: orthographic
        canonical: orthographic
        params:
          to_world: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          near_clip: {canonical: near_clip, type: float, default: 0.01}
          far_clip: {canonical: far_clip, type: float, default: 10000}
    unknown:
      reason: "this Mitsuba 3 sensor type has no counterpart"
  film:
    absent: {native: hdrfilm, reason: "the sensor has no film: Mitsuba uses hdrfilm of 768 x 576 (src/render/sensor.cpp Sensor::Sensor; src/render/film.cpp Film::Film)"}
    rules:
      - native: hdrfilm
        canonical: image
        params:
          width: {canonical: width, type: integer, default: 768}
          height: {canonical: height, type: integer, default: 576}
          crop_offset_x: {canonical: crop_window, type: integer, default: 0, converter: common.film.mitsuba_crop_window,
                          args: [crop_offset_y, crop_width, crop_height, width, height]}
          crop_offset_y: {canonical: crop_window, type: integer, import: false, converter: common.film.crop_offset_y, args: [width, height]}
          crop_width: {canonical: crop_window, type: integer, import: false, converter: common.film.crop_width, args: [width, height]}
          crop_height: {canonical: crop_window, type: integer, import: false, converter: common.film.crop_height, args: [width, height]}
          file_format: {canonical: file_format, type: string, default: openexr, converter: mitsuba_3.mitsuba3_format,
                        note: "hdrfilm writes only openexr, rgbe and pfm (src/films/hdrfilm.cpp)"}
          pixel_format: {canonical: pixel_format, type: string, default: rgb}
          component_format: {drop: "the output precision is a file choice"}
          sample_border: {drop: "no counterpart"}
          banner: {drop: "ignored by Mitsuba 3 itself"}
        fixed:
          exposure_scale: {value: 1, reason: "hdrfilm has no exposure; the scale is not applied"}
  sampler:
    absent: {native: independent, reason: "the sensor has no sampler: Mitsuba uses independent with sample_count 4 (src/render/sensor.cpp Sensor::Sensor)"}
    rules:
      - {native: independent, canonical: independent, params: {sample_count: {canonical: sample_count, type: integer, default: 4},
                                                               seed: {canonical: seed, type: integer, default: 0}}}
      - native: stratified
        canonical: stratified
        params:
          sample_count: {canonical: sample_count, type: integer, default: 4}
          seed: {canonical: seed, type: integer, default: 0}
          jitter: {canonical: jitter, type: bool, default: true}
      - native: ldsampler
        canonical: lowdiscrepancy
        params:
          sample_count: {canonical: sample_count, type: integer, default: 4}
          seed: {canonical: seed, type: integer, default: 0}
      - native: multijitter
        canonical: multijitter
        params:
          sample_count: {canonical: sample_count, type: integer, default: 4}
          seed: {canonical: seed, type: integer, default: 0}
          jitter: {canonical: jitter, type: bool, default: true}
      - native: orthogonal
        canonical: orthogonal
        params:
          sample_count: {canonical: sample_count, type: integer, default: 4}
          seed: {canonical: seed, type: integer, default: 0}
          strength: {canonical: strength, type: integer, default: 2}
    fallbacks:
      halton: {converter: fallbacks.settings.sampler_to_mitsuba3, reason: "Mitsuba 3 has no Halton sampler (none in src/samplers)"}
      hammersley: {converter: fallbacks.settings.sampler_to_mitsuba3, reason: "Mitsuba 3 has no Hammersley sampler (none in src/samplers)"}
      sobol: {converter: fallbacks.settings.sampler_to_mitsuba3, reason: "Mitsuba 3 has no Sobol sampler (none in src/samplers)"}
      maxmindist: {converter: fallbacks.settings.sampler_to_mitsuba3, reason: "Mitsuba 3 has no max-min-distance sampler"}
  filter:
    absent: {native: gaussian, reason: "the film has no rfilter: Mitsuba uses gaussian of stddev 0.5 (src/render/film.cpp Film::Film)"}
    rules:
      - native: box
        canonical: box
        fixed:
          radius_x: {value: 0.5, reason: "Mitsuba 3's box filter has a fixed radius of 0.5 pixels"}
          radius_y: {value: 0.5, reason: "Mitsuba 3's box filter has a fixed radius of 0.5 pixels"}
      - native: tent
        canonical: tent
        params:
          radius: {canonical: [radius_x, radius_y], broadcast: true, type: float, default: 1}
      - native: gaussian
        canonical: gaussian
        params:
          stddev: {canonical: stddev, type: float, default: 0.5}
        fixed:
          radius_x: {expr: "4 * stddev", reason: "Mitsuba's gaussian radius is 4 standard deviations"}
          radius_y: {expr: "4 * stddev", reason: "Mitsuba's gaussian radius is 4 standard deviations"}
      - native: catmullrom
        canonical: mitchell
        export_when: "B == 0 and C == 0.5"
        fixed:
          B: {value: 0}
          C: {value: 0.5}
          radius_x: {value: 2}
          radius_y: {value: 2}
      - native: mitchell
        canonical: mitchell
        params:
          B: {canonical: B, type: float, default: 0.333333333333}
          C: {canonical: C, type: float, default: 0.333333333333}
        fixed:
          radius_x: {value: 2}
          radius_y: {value: 2}
      - native: lanczos
        canonical: lanczos
        params:
          lobes: {canonical: [radius_x, radius_y, tau], broadcast: true, type: integer, default: 3}
  integrator:
    rules:
      - native: path
        canonical: path
        params: &path
          max_depth: {canonical: max_bounces, type: integer, default: -1, converter: common.depth.mitsuba_to_bounces,
                      note: "Mitsuba counts path vertices: max_depth = bounces + 1 (src/integrators/path.cpp)"}
          rr_depth: {canonical: rr_depth, type: integer, default: 5}
          hide_emitters: {canonical: hide_emitters, type: bool, default: false}
      - {native: volpath, canonical: volpath, params: *path}
      - {native: volpathmis, canonical: volpath, export: false, params: *path}
      - {native: prb, canonical: path, export: false, params: *path}
      - {native: prbvolpath, canonical: volpath, export: false, params: *path}
      - native: direct
        canonical: direct
        params:
          shading_samples: {canonical: shading_samples, type: integer, default: 1}
          emitter_samples: {canonical: emitter_samples, type: integer}
          bsdf_samples: {canonical: bsdf_samples, type: integer}
          hide_emitters: {canonical: hide_emitters, type: bool, default: false}
      - native: ptracer
        canonical: ptracer
        params:
          max_depth: {canonical: max_bounces, type: integer, default: -1, converter: common.depth.mitsuba_to_bounces}
          rr_depth: {canonical: rr_depth, type: integer, default: 5}
          hide_emitters: {canonical: hide_emitters, type: bool, default: false}
          samples_per_pass: {drop: "a scheduling option"}
    fallbacks:
      bdpt: {converter: fallbacks.settings.integrator_to_mitsuba3, reason: "Mitsuba 3 has no bidirectional path tracer (none in src/integrators)"}
      mlt: {converter: fallbacks.settings.integrator_to_mitsuba3, reason: "Mitsuba 3 has no Metropolis light transport (none in src/integrators)"}
      pssmlt: {converter: fallbacks.settings.integrator_to_mitsuba3, reason: "Mitsuba 3 has no primary-sample-space MLT (none in src/integrators)"}
      erpt: {converter: fallbacks.settings.integrator_to_mitsuba3, reason: "Mitsuba 3 has no energy redistribution path tracer (none in src/integrators)"}
      sppm: {converter: fallbacks.settings.integrator_to_mitsuba3, reason: "Mitsuba 3 has no photon mapper (none in src/integrators)"}
      ppm: {converter: fallbacks.settings.integrator_to_mitsuba3, reason: "Mitsuba 3 has no photon mapper (none in src/integrators)"}
      photonmapper: {converter: fallbacks.settings.integrator_to_mitsuba3, reason: "Mitsuba 3 has no photon mapper (none in src/integrators)"}
      whitted: {converter: fallbacks.settings.integrator_to_mitsuba3, reason: "Mitsuba 3 has no Whitted integrator"}
      ao: {converter: fallbacks.settings.integrator_to_mitsuba3, reason: "Mitsuba 3 has no ambient occlusion integrator (none in src/integrators)"}
    unknown:
      canonical: path
      reason: "this Mitsuba 3 integrator has no counterpart; path tracing instead"
