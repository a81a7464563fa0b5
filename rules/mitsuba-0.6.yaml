# Mitsuba 0.5/0.6: values, sensor, film, sampler, rfilter, integrator.
# Facts: mitsuba-renderer/mitsuba 0.6 (files named per rule).
format: mitsuba-0.6
declare:
  order: 3
  description: "Mitsuba 0.5/0.6 XML"
  extensions: [.xml]
  family: xml
  detect: {default: true}
  read: {python: transpiler.readers.mitsuba.read_mitsuba}
  write: {template: mitsuba.xml.j2, vars: {version: "0.6.0", transform: toWorld}}
  meshes: [ply, obj, serialized]
syntax:
  note: "Written by the generic template writer (templates/mitsuba.xml.j2 and this table): one element per property, its values in attributes"
  string:
    quote: '"'
    escape: table
    escapes: {"&": "&amp;", "<": "&lt;", ">": "&gt;", "\"": "&#34;", "'": "&#39;", "$": "_",
              "\t": "&#9;", "\n": "&#10;", "\r": "&#13;"}
    control: "_"
    note: "an attribute value, XML-escaped. $: Mitsuba substitutes $name in every attribute value; Mitsuba 0.6 has no escape for it and refuses any $ left after substitution (src/librender/scenehandler.cpp), so it is written as _. XML 1.0 holds no C0 control character but tab, newline and return, and an attribute's newline, return or tab is read back as a space unless written as a character reference (XML 1.0 section 3.3.3): those three as references, any other as _"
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
      blackbody: '<blackbody{name} temperature="{number}" scale="{scale}"/>'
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
  note: "mitsuba src/libcore/bitmap.cpp"
values:
  srgb: {canonical: rgb, converter: mitsuba_0_6.srgb, note: "sRGB-encoded, linearised (src/librender/scenehandler.cpp)"}
  blackbody: {canonical: blackbody, converter: mitsuba_0_6.mitsuba_blackbody}
  spectrum_raw: {canonical: rgb, converter: common.values.raw_rgb}
classes:
  camera:
    rules:
      - native: perspective
        canonical: perspective
        export_when: "lens_radius == 0 or not has_lens_radius"
        params: &sensor
          toWorld: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                    note: "local +x is the image's left (src/sensors/perspective.cpp)"}
          fovAxis: {canonical: ~, type: string, default: x, export_value: x}
          focalLength: {canonical: fov, type: string, default: "50mm", export: false, converter: common.camera.mitsuba_focal_length_to_x,
                        args: ["film:width", "film:height"],
                        note: "without a fov, Mitsuba takes the 50mm focal length along the diagonal of 35 mm film; a given fov overrides it (Mitsuba refuses both)"}
          fov: {canonical: fov, type: float, converter: common.camera.mitsuba_fov_to_x,
                args: [fovAxis, "film:width", "film:height"]}
          shutterOpen: {canonical: shutter_open, type: float, default: 0}
          shutterOpenTime: {drop: "motion blur is not converted"}
          nearClip: {canonical: near_clip, type: float, default: 0.01}
          farClip: {canonical: far_clip, type: float, default: 10000}
        fixed:
          lens_radius: {value: 0}
        ignore: {focus_distance: "a pinhole camera has no focus", shutter_close: "motion blur is not converted"}
      - native: thinlens
        canonical: perspective
        params:
          <<: *sensor
          apertureRadius: {canonical: lens_radius, type: float, default: 0.03}
          focusDistance: {canonical: focus_distance, type: float, default: 0}
        ignore: {shutter_close: "the shutter interval is not written"}
      - native: orthographic
        canonical: orthographic
        params:
          toWorld: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          nearClip: {canonical: near_clip, type: float, default: 0.01}
          farClip: {canonical: far_clip, type: float, default: 10000}
        ignore: {lens_radius: "no lens", focus_distance: "no lens", shutter_open: "not written", shutter_close: "not written"}
    unknown:
      reason: "this Mitsuba sensor type has no counterpart"
  film:
    absent: {native: hdrfilm, reason: "the sensor has no film: Mitsuba uses hdrfilm of 768 x 576 (src/librender/sensor.cpp Sensor::Sensor; src/librender/film.cpp Film::Film)"}
    rules:
      - native: ldrfilm
        canonical: image
        export_when: "file_format in ['png', 'jpeg']"
        params: &film
          width: {canonical: width, type: integer, default: 768}
          height: {canonical: height, type: integer, default: 576}
          cropOffsetX: {canonical: crop_window, type: integer, default: 0, converter: common.film.mitsuba_crop_window,
                        args: [cropOffsetY, cropWidth, cropHeight, width, height]}
          cropOffsetY: {canonical: crop_window, type: integer, import: false, converter: common.film.crop_offset_y, args: [width, height]}
          cropWidth: {canonical: crop_window, type: integer, import: false, converter: common.film.crop_width, args: [width, height]}
          cropHeight: {canonical: crop_window, type: integer, import: false, converter: common.film.crop_height, args: [width, height]}
          fileFormat: {canonical: file_format, type: string, default: png, converter: mitsuba_0_6.mitsuba_format}
          pixelFormat: {canonical: pixel_format, type: string, default: rgb}
          exposure: {canonical: exposure_scale, type: float, default: 0, converter: mitsuba_0_6.stops_to_scale}
          gamma: {drop: "the output gamma is a display choice; pbrt writes sRGB PNGs"}
          tonemapMethod: {drop: "tone mapping is a display choice"}
          banner: {drop: "the banner is a display choice"}
          highQualityEdges: {drop: "no counterpart"}
          attachLog: {drop: "no counterpart"}
          componentFormat: {drop: "the output precision is a file choice"}
        ignore: {diagonal_mm: "only realistic cameras use the film diagonal", max_sample_luminance: "no counterpart"}
      - native: hdrfilm
        canonical: image
        params:
          <<: *film
          fileFormat: {canonical: file_format, type: string, default: openexr, converter: mitsuba_0_6.mitsuba_format}
          exposure: {canonical: exposure_scale, type: float, export: false, converter: mitsuba_0_6.stops_to_scale}
        fixed:
          exposure_scale: {value: 1, reason: "hdrfilm has no exposure; the scale is not applied"}
      - native: tiledhdrfilm
        canonical: image
        export: false
        params:
          width: {canonical: width, type: integer, default: 768}
          height: {canonical: height, type: integer, default: 576}
          pixelFormat: {canonical: pixel_format, type: string, default: rgb}
          componentFormat: {drop: "the output precision is a file choice"}
  sampler:
    absent: {native: independent, reason: "the sensor has no sampler: Mitsuba uses independent with sampleCount 4 (src/librender/sensor.cpp Sensor::Sensor)"}
    rules:
      - {native: independent, canonical: independent, params: {sampleCount: {canonical: sample_count, type: integer, default: 4}}}
      - native: stratified
        canonical: stratified
        params:
          sampleCount: {canonical: sample_count, type: integer, default: 4}
          dimension: {drop: "the number of precomputed dimensions has no counterpart"}
        ignore: {jitter: "Mitsuba's stratified sampler always jitters"}
      - native: ldsampler
        canonical: lowdiscrepancy
        params:
          sampleCount: {canonical: sample_count, type: integer, default: 4}
          dimension: {drop: "the number of precomputed dimensions has no counterpart"}
      - native: halton
        canonical: halton
        params:
          sampleCount: {canonical: sample_count, type: integer, default: 4}
          scramble: {drop: "scrambling has no counterpart"}
      - native: hammersley
        canonical: hammersley
        params:
          sampleCount: {canonical: sample_count, type: integer, default: 4}
          scramble: {drop: "scrambling has no counterpart"}
      - native: sobol
        canonical: sobol
        params:
          sampleCount: {canonical: sample_count, type: integer, default: 4}
          scramble: {drop: "scrambling has no counterpart"}
    fallbacks:
      maxmindist: {converter: fallbacks.settings.sampler_to_lowdiscrepancy, reason: "Mitsuba 0.6 has no max-min-distance sampler; ldsampler is the nearest"}
  filter:
    absent: {native: gaussian, reason: "the film has no rfilter: Mitsuba uses gaussian of stddev 0.5 (src/librender/film.cpp Film::Film)"}
    rules:
      - native: box
        canonical: box
        fixed:
          radius_x: {value: 0.5, reason: "Mitsuba's box filter has a fixed radius of 0.5 pixels"}
          radius_y: {value: 0.5, reason: "Mitsuba's box filter has a fixed radius of 0.5 pixels"}
      - native: tent
        canonical: tent
        fixed:
          radius_x: {value: 1, reason: "Mitsuba 0.6's tent filter has a fixed radius of 1 pixel"}
          radius_y: {value: 1, reason: "Mitsuba 0.6's tent filter has a fixed radius of 1 pixel"}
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
          radius_x: {value: 2, reason: "Mitsuba's Mitchell filter has a fixed radius of 2 pixels"}
          radius_y: {value: 2, reason: "Mitsuba's Mitchell filter has a fixed radius of 2 pixels"}
      - native: lanczos
        canonical: lanczos
        params:
          lobes: {canonical: [radius_x, radius_y, tau], broadcast: true, type: integer, default: 3}
  integrator:
    rules:
      - native: path
        canonical: path
        params: &path
          maxDepth: {canonical: max_bounces, type: integer, default: -1, converter: common.depth.mitsuba_to_bounces,
                     note: "Mitsuba counts path vertices: max_depth = bounces + 1 (src/integrators/path/path.cpp)"}
          rrDepth: {canonical: rr_depth, type: integer, default: 5}
          hideEmitters: {canonical: hide_emitters, type: bool, default: false}
          strictNormals: {drop: "no counterpart (and Mitsuba 3 rejects it)"}
        ignore: {rr_threshold: "Mitsuba starts Russian roulette at rrDepth", light_sample_strategy: "Mitsuba samples lights by power"}
      - {native: volpath, canonical: volpath, params: *path,
         ignore: {rr_threshold: "Mitsuba starts Russian roulette at rrDepth", light_sample_strategy: "Mitsuba samples lights by power"}}
      - {native: volpath_simple, canonical: volpath, export: false, params: *path}
      - native: direct
        canonical: direct
        params:
          shadingSamples: {canonical: shading_samples, type: integer, default: 1}
          emitterSamples: {canonical: emitter_samples, type: integer}
          bsdfSamples: {canonical: bsdf_samples, type: integer}
          hideEmitters: {canonical: hide_emitters, type: bool, default: false}
          strictNormals: {drop: "no counterpart (and Mitsuba 3 rejects it)"}
      - native: bdpt
        canonical: bdpt
        params:
          maxDepth: {canonical: max_bounces, type: integer, default: -1, converter: common.depth.mitsuba_to_bounces}
          rrDepth: {canonical: rr_depth, type: integer, default: 5}
          lightImage: {canonical: light_image, type: bool, default: true}
          sampleDirect: {canonical: sample_direct, type: bool, default: true}
        ignore: {light_sample_strategy: "no counterpart", visualize_strategies: "no counterpart", visualize_weights: "no counterpart"}
      - native: pssmlt
        canonical: pssmlt
        params:
          maxDepth: {canonical: max_bounces, type: integer, default: -1, converter: common.depth.mitsuba_to_bounces}
          rrDepth: {canonical: rr_depth, type: integer, default: 5}
          bidirectional: {canonical: bidirectional, type: bool, default: true}
          directSamples: {canonical: direct_samples, type: integer, default: 16}
          luminanceSamples: {canonical: bootstrap_samples, type: integer, default: 100000}
          twoStage: {canonical: two_stage, type: bool, default: false}
          pLarge: {canonical: large_step_probability, type: float, default: 0.3}
      - native: mlt
        canonical: mlt
        params:
          maxDepth: {canonical: max_bounces, type: integer, default: -1, converter: common.depth.mitsuba_to_bounces}
          luminanceSamples: {canonical: bootstrap_samples, type: integer, default: 100000}
        approximate: "Mitsuba's mlt is Veach-style path-space MLT, pbrt's is primary-sample-space MLT"
      - native: erpt
        canonical: erpt
        params:
          maxDepth: {canonical: max_bounces, type: integer, default: -1, converter: common.depth.mitsuba_to_bounces}
      - native: ptracer
        canonical: ptracer
        params:
          maxDepth: {canonical: max_bounces, type: integer, default: -1, converter: common.depth.mitsuba_to_bounces}
          rrDepth: {canonical: rr_depth, type: integer, default: 5}
      - native: photonmapper
        canonical: photonmapper
        params:
          maxDepth: {canonical: max_bounces, type: integer, default: -1, converter: common.depth.mitsuba_to_bounces}
      - native: sppm
        canonical: sppm
        params:
          maxDepth: {canonical: max_bounces, type: integer, default: -1, converter: common.depth.mitsuba_to_bounces}
          photonCount: {canonical: photons_per_iteration, type: integer, default: 250000}
          initialRadius: {canonical: initial_radius, type: float, default: 0}
          maxPasses: {canonical: iterations, type: integer, default: -1}
      - native: ppm
        canonical: ppm
        params:
          maxDepth: {canonical: max_bounces, type: integer, default: -1, converter: common.depth.mitsuba_to_bounces}
      - native: ao
        canonical: ao
        params:
          shadingSamples: {canonical: shading_samples, type: integer, default: 1}
          rayLength: {canonical: ray_length, type: float, default: -1}
        ignore: {cosine_sampling: "Mitsuba's ao always samples the cosine"}
    fallbacks:
      whitted: {converter: fallbacks.settings.integrator_to_direct, reason: "Mitsuba 0.6 has no Whitted integrator; direct illumination instead"}
    unknown:
      canonical: path
      reason: "this Mitsuba integrator has no counterpart; path tracing instead"
