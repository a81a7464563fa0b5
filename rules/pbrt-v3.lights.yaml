# pbrt-v3 lights (mmp/pbrt-v3 src/lights/*.cpp). Every v3 light multiplies its
# value by a `scale` spectrum; canonical emission is the product, written back with scale 1.
format: pbrt-v3
classes:
  light:
    rules:
      - native: point
        canonical: point
        params:
          scale: {canonical: ~, type: spectrum, default: 1, export_value: [1, 1, 1]}
          I: {canonical: intensity, type: spectrum, default: 1, converter: common.light.scaled, args: [scale]}
          "@transform": {canonical: ~}
          from: {canonical: position, type: point, default: [0, 0, 0], converter: common.light.pbrt3_point_position,
                 args: ["@transform"], note: "v3 light-to-world = Translate(from) * CTM"}
      - native: spot
        canonical: spot
        params:
          scale: {canonical: ~, type: spectrum, default: 1, export_value: [1, 1, 1]}
          I: {canonical: intensity, type: spectrum, default: 1, converter: common.light.scaled, args: [scale]}
          "@transform": {canonical: to_world, import: false}
          from: {canonical: to_world, type: point, default: [0, 0, 0], converter: common.light.pbrt_spot_to_world,
                 args: [to, "@transform"], export_value: [0, 0, 0]}
          to: {canonical: ~, type: point, default: [0, 0, 1], export_value: [0, 0, 1]}
          coneangle: {canonical: cutoff_angle, type: float, default: 30}
          conedeltaangle: {canonical: beam_width, type: float, default: 5, converter: common.spot.pbrt_delta_to_beam, args: [coneangle]}
        approximate: "pbrt's spot falloff is smoothstep-like, Mitsuba's linear in angle (equal means by rendering: docs/canonical.md section 9)"
      - native: distant
        canonical: directional
        params:
          scale: {canonical: ~, type: spectrum, default: 1, export_value: [1, 1, 1]}
          L: {canonical: irradiance, type: spectrum, default: 1, converter: common.light.scaled, args: [scale]}
          "@transform": {canonical: ~}
          from: {canonical: direction, type: point, default: [0, 0, 0], converter: common.light.pbrt_distant_direction,
                 args: [to, "@transform"], export_value: [0, 0, 0]}
          to: {canonical: direction, type: point, default: [0, 0, 1], import: false}
      - native: infinite
        canonical: envmap
        when: "has_mapname"
        export_when: "(mapping == 'latlong' or not has_mapping) and not has_gamma"
        ignore: {mapping: "pbrt-v3 reads lat-long maps only (export_when); others are resampled by the envmap fallback"}
        params:
          scale: {canonical: ~, type: spectrum, default: 1, export_value: [1, 1, 1]}
          L: {canonical: scale, type: spectrum, default: 1, converter: common.light.scaled, args: [scale]}
          mapname: {canonical: filename, type: image}
          "@transform": {canonical: to_world, type: matrix, converter: common.envmap.pbrt_to_canonical, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                         note: "lat-long z-up to Mitsuba's y-up frame, det -1 (src/lights/infinite.cpp; docs/canonical.md section 9)"}
          samples: {drop: "a sampling hint with no counterpart"}
          nsamples: {drop: "a sampling hint with no counterpart"}
      - native: infinite
        canonical: constant
        params:
          scale: {canonical: ~, type: spectrum, default: 1, export_value: [1, 1, 1]}
          L: {canonical: radiance, type: spectrum, default: 1, converter: common.light.scaled, args: [scale]}
          "@transform": {canonical: ~}
          samples: {drop: "a sampling hint with no counterpart"}
          nsamples: {drop: "a sampling hint with no counterpart"}
      - native: exinfinite
        canonical: envmap
        export: false
        when: "has_mapname"
        params:
          scale: {canonical: ~, type: spectrum, default: 1}
          L: {canonical: scale, type: spectrum, default: 1, converter: common.light.scaled, args: [scale]}
          mapname: {canonical: filename, type: image}
          "@transform": {canonical: to_world, type: matrix, converter: common.envmap.pbrt_to_canonical, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
      - native: diffuse
        canonical: area
        params:
          scale: {canonical: ~, type: spectrum, default: 1, export_value: [1, 1, 1]}
          L: {canonical: radiance, type: spectrum, default: 1, converter: common.light.scaled, args: [scale]}
          twosided: {canonical: twosided, type: bool, default: false}
          samples: {drop: "a sampling hint with no counterpart"}
          nsamples: {drop: "a sampling hint with no counterpart"}
      - native: area
        canonical: area
        export: false
        params:
          scale: {canonical: ~, type: spectrum, default: 1}
          L: {canonical: radiance, type: spectrum, default: 1, converter: common.light.scaled, args: [scale]}
          twosided: {canonical: twosided, type: bool, default: false}
          samples: {drop: "a sampling hint with no counterpart"}
          nsamples: {drop: "a sampling hint with no counterpart"}
      - native: goniometric
        drop: "goniometric lights are not converted yet"
      - native: projection
        drop: "projection lights are not converted yet"
    fallbacks:
      sky: {converter: fallbacks.lights.sky_to_constant, reason: "pbrt-v3 has no analytic sky; a constant environment of the sky's scale"}
      sunsky: {converter: fallbacks.lights.sky_to_constant, reason: "pbrt-v3 has no analytic sun and sky; a constant environment (the sun is lost)"}
      sun: {converter: fallbacks.lights.sun_to_directional, reason: "pbrt-v3 has no sun model; a distant light along the sun direction"}
      envmap: {converter: fallbacks.lights.envmap_to_latlong, accuracy: [envmap.resolution, envmap.supersample], reason: "pbrt-v3 reads lat-long maps with no gamma only; the map is resampled and/or its gamma applied (texel^gamma) into a float EXR, same light transform"}
