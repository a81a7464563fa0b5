# Mitsuba 0.5/0.6 emitters (mitsuba-renderer/mitsuba src/emitters/*.cpp).
format: mitsuba-0.6
classes:
  light:
    rules:
      - native: point
        canonical: point
        params:
          toWorld: {canonical: ~, type: matrix}
          position: {canonical: position, type: point, default: [0, 0, 0], converter: common.shape.mitsuba_point_position, args: [toWorld]}
          intensity: {canonical: intensity, type: spectrum, default: 1}
          samplingWeight: {drop: "a sampling hint with no counterpart"}
      - native: spot
        canonical: spot
        params:
          toWorld: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          intensity: {canonical: intensity, type: spectrum, default: 1}
          cutoffAngle: {canonical: cutoff_angle, type: float, default: 20}
          beamWidth: {canonical: beam_width, type: float, default: ~, converter: common.spot.mitsuba_beam, args: [cutoffAngle]}
          texture: {drop: "projected spot textures are not converted"}
          samplingWeight: {drop: "a sampling hint with no counterpart"}
      - native: directional
        canonical: directional
        params:
          toWorld: {canonical: ~, type: matrix}
          direction: {canonical: direction, type: vector, default: ~, converter: common.shape.mitsuba_direction, args: [toWorld]}
          irradiance: {canonical: irradiance, type: spectrum, default: 1}
          samplingWeight: {drop: "a sampling hint with no counterpart"}
      - native: envmap
        canonical: envmap
        export_when: "(mapping == 'latlong' or not has_mapping) and not has_gamma"
        ignore: {mapping: "Mitsuba 0.6 reads lat-long maps only (export_when); others are resampled by the envmap fallback"}
        params:
          filename: {canonical: filename, type: image}
          scale: {canonical: scale, type: float, default: 1, converter: common.light.float_scale}
          toWorld: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          gamma: {drop: "the environment map's gamma override is not converted"}
          cache: {drop: "a loader option"}
          samplingWeight: {drop: "a sampling hint with no counterpart"}
      - native: constant
        canonical: constant
        params:
          radiance: {canonical: radiance, type: spectrum, default: 1}
          samplingWeight: {drop: "a sampling hint with no counterpart"}
      - native: area
        canonical: area
        params:
          radiance: {canonical: radiance, type: spectrum, default: 1}
          samplingWeight: {drop: "a sampling hint with no counterpart"}
        fixed:
          twosided: {value: false, reason: "Mitsuba 0.6 area lights emit on the normal side only"}
      - native: sky
        canonical: sky
        params: &sky
          turbidity: {canonical: turbidity, type: float, default: 3}
          albedo: {canonical: albedo, type: spectrum, default: 0.15}
          year: {canonical: year, type: integer, default: 2010}
          month: {canonical: month, type: integer, default: 7}
          day: {canonical: day, type: integer, default: 10}
          hour: {canonical: hour, type: float, default: 15}
          minute: {canonical: minute, type: float, default: 0}
          second: {canonical: second, type: float, default: 0}
          latitude: {canonical: latitude, type: float, default: 35.6894}
          longitude: {canonical: longitude, type: float, default: 139.6917}
          timezone: {canonical: timezone, type: float, default: 9}
          sunDirection: {canonical: sun_direction, type: vector}
          stretch: {canonical: stretch, type: float, default: 1}
          resolution: {canonical: resolution, type: integer, default: 512}
          scale: {canonical: scale, type: float, default: 1}
          sunRadiusScale: {canonical: sun_radius_scale, type: float, default: 1}
          sunScale: {canonical: sun_scale, type: float, default: 1}
          skyScale: {canonical: sky_scale, type: float, default: 1}
          toWorld: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          samplingWeight: {drop: "a sampling hint with no counterpart"}
      - {native: sun, canonical: sun, params: *sky}
      - {native: sunsky, canonical: sunsky, params: *sky}
      - native: collimated
        drop: "collimated beams have no counterpart"
    fallbacks:
      envmap: {converter: fallbacks.lights.envmap_to_latlong, accuracy: [envmap.resolution, envmap.supersample], reason: "Mitsuba 0.6 reads lat-long maps with no gamma only; the map is resampled and/or its gamma applied (texel^gamma) into a float EXR, same frame"}
