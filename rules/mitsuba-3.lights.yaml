# Mitsuba 3 emitters (mitsuba-renderer/mitsuba3 src/emitters/*.cpp).
format: mitsuba-3
classes:
  light:
    rules:
      - native: point
        canonical: point
        params:
          to_world: {canonical: ~, type: matrix}
          position: {canonical: position, type: point, default: [0, 0, 0], converter: common.shape.mitsuba_point_position, args: [to_world]}
          intensity: {canonical: intensity, type: spectrum, default: 1}
          sampling_weight: {drop: "a sampling hint with no counterpart"}
      - native: spot
        canonical: spot
        params:
          to_world: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          intensity: {canonical: intensity, type: spectrum, default: 1}
          cutoff_angle: {canonical: cutoff_angle, type: float, default: 20}
          beam_width: {canonical: beam_width, type: float, default: ~, converter: common.spot.mitsuba_beam, args: [cutoff_angle]}
          texture: {drop: "projected spot textures are not converted"}
          sampling_weight: {drop: "a sampling hint with no counterpart"}
      - native: directional
        canonical: directional
        params:
          to_world: {canonical: ~, type: matrix}
          direction: {canonical: direction, type: vector, default: ~, converter: common.shape.mitsuba_direction, args: [to_world]}
          irradiance: {canonical: irradiance, type: spectrum, default: 1}
          sampling_weight: {drop: "a sampling hint with no counterpart"}
      - native: envmap
        canonical: envmap
        export_when: "(mapping == 'latlong' or not has_mapping) and not has_gamma"
        ignore: {mapping: "Mitsuba 3 reads lat-long maps only (export_when); others are resampled by the envmap fallback"}
        params:
          filename: {canonical: filename, type: image}
          scale: {canonical: scale, type: float, default: 1, converter: common.light.float_scale}
          to_world: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          mis_compensation: {drop: "a sampling option"}
          sampling_weight: {drop: "a sampling hint with no counterpart"}
      - native: constant
        canonical: constant
        params:
          radiance: {canonical: radiance, type: spectrum, default: 1}
          sampling_weight: {drop: "a sampling hint with no counterpart"}
      - native: area
        canonical: area
        params:
          radiance: {canonical: radiance, type: spectrum, default: 1}
          sampling_weight: {drop: "a sampling hint with no counterpart"}
        fixed:
          twosided: {value: false, reason: "Mitsuba area lights emit on the normal side only"}
      - native: sunsky
        canonical: sunsky
        params:
          turbidity: {canonical: turbidity, type: float, default: 3}
          albedo: {canonical: albedo, type: spectrum, default: 0.3, converter: mitsuba_3.mitsuba3_reflectance,
                   note: "Mitsuba 3's default is 0.3 (src/emitters/sunsky.cpp), 0.6's 0.15: always written"}
          year: {canonical: year, type: integer, default: 2010, export_when: "not has_sun_direction"}
          month: {canonical: month, type: integer, default: 7, export_when: "not has_sun_direction"}
          day: {canonical: day, type: integer, default: 10, export_when: "not has_sun_direction"}
          hour: {canonical: hour, type: float, default: 15, export_when: "not has_sun_direction"}
          minute: {canonical: minute, type: float, default: 0, export_when: "not has_sun_direction"}
          second: {canonical: second, type: float, default: 0, export_when: "not has_sun_direction"}
          latitude: {canonical: latitude, type: float, default: 35.6894, export_when: "not has_sun_direction"}
          longitude: {canonical: longitude, type: float, default: 139.6917, export_when: "not has_sun_direction"}
          timezone: {canonical: timezone, type: float, default: 9, export_when: "not has_sun_direction"}
          sun_direction: {canonical: sun_direction, type: vector,
                          note: "world space in both versions; when given, the date and place are not written (Mitsuba 3 refuses both)"}
          sun_scale: {canonical: sun_scale, type: float, default: 1}
          sky_scale: {canonical: sky_scale, type: float, default: 1}
          to_world: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                     converter: mitsuba_3.mitsuba3_sky_to_world,
                     note: "Mitsuba 3's sky is Z-up with X north, 0.6's (canonical) Y-up (src/emitters/sunsky.cpp)"}
          sun_aperture: {drop: "the sun's apparent size is not converted"}
          complex_sun: {drop: "the sun model option is not converted"}
        ignore: {stretch: "Mitsuba 3's sky ends at the horizon", resolution: "Mitsuba 3 evaluates the sky analytically",
                 sun_radius_scale: "the sun's apparent size is not converted", scale: "folded into sun_scale and sky_scale"}
    fallbacks:
      envmap: {converter: fallbacks.lights.envmap_to_latlong, accuracy: [envmap.resolution, envmap.supersample], reason: "Mitsuba 3 reads lat-long maps with no gamma only; the map is resampled and/or its gamma applied (texel^gamma) into a float EXR, same frame"}
      sky: {converter: fallbacks.lights.sky_to_sunsky, reason: "Mitsuba 3 has no sky emitter; a sunsky, with the sun of a matching sun emitter or none (src/emitters/sunsky.cpp)"}
      sun: {converter: fallbacks.lights.sun_to_sunsky, reason: "Mitsuba 3 has no sun emitter; a sunsky, with the sky of a matching sky emitter or none (src/emitters/sunsky.cpp)"}
    unknown:
      reason: "this Mitsuba 3 emitter is not converted yet"
