# Mitsuba 3 emitters (mitsuba.md 6).
format: mitsuba-3
classes:
  light:
    rules:
      - native: point
        canonical: point
        params:
          to_world: {canonical: ~, type: matrix}
          position: {canonical: position, type: point, default: [0, 0, 0], converter: shape.mitsuba_point_position, args: [to_world]}
          intensity: {canonical: intensity, type: spectrum, default: 1}
          sampling_weight: {drop: "a sampling hint with no counterpart"}
      - native: spot
        canonical: spot
        params:
          to_world: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          intensity: {canonical: intensity, type: spectrum, default: 1}
          cutoff_angle: {canonical: cutoff_angle, type: float, default: 20}
          beam_width: {canonical: beam_width, type: float, default: ~, converter: spot.mitsuba_beam, args: [cutoff_angle]}
          texture: {drop: "projected spot textures are not converted"}
          sampling_weight: {drop: "a sampling hint with no counterpart"}
      - native: directional
        canonical: directional
        params:
          to_world: {canonical: ~, type: matrix}
          direction: {canonical: direction, type: vector, default: ~, converter: shape.mitsuba_direction, args: [to_world]}
          irradiance: {canonical: irradiance, type: spectrum, default: 1}
          sampling_weight: {drop: "a sampling hint with no counterpart"}
      - native: envmap
        canonical: envmap
        params:
          filename: {canonical: filename, type: image}
          scale: {canonical: scale, type: float, default: 1, converter: emission.float_scale}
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
    unknown:
      reason: "this Mitsuba 3 emitter is not converted yet"
