# pbrt-v4 lights (mmp/pbrt-v4 src/pbrt/lights.cpp). Every v4 light takes a float `scale`;
# a blackbody or sampled spectrum is normalised to luminance 1 before it (pbrt_v4.core.pbrt4_normalized),
# an rgb value is not (only its illuminant is divided out), so rgb values read as in pbrt-v3.
# On export the spectrum's shape goes to I/L and its luminance to `scale` (pbrt_v4.core.pbrt4_light_scale).
format: pbrt-v4
classes:
  light:
    rules:
      - native: point
        canonical: point
        params:
          scale: {canonical: ~, type: float, default: 1, converter: pbrt_v4.core.pbrt4_light_scale, export_args: [intensity]}
          I: {canonical: intensity, type: spectrum, default: 1, converter: pbrt_v4.core.pbrt4_point_power, args: [scale, power],
              note: "default: the colour space's illuminant, rgb (1, 1, 1) as rendered"}
          "@transform": {canonical: ~}
          from: {canonical: position, type: point, default: [0, 0, 0], converter: pbrt_v4.core.pbrt4_point_position,
                 args: ["@transform"], note: "v4 light-to-world = CTM * Translate(from) (lights.cpp PointLight::Create)"}
          power: {canonical: ~, type: float, note: "folded into the intensity (pbrt_v4.core.pbrt4_point_power); never written"}
      - native: spot
        canonical: spot
        params:
          scale: {canonical: ~, type: float, default: 1, converter: pbrt_v4.core.pbrt4_light_scale, export_args: [intensity]}
          I: {canonical: intensity, type: spectrum, default: 1, converter: pbrt_v4.core.pbrt4_spot_power,
              args: [scale, power, coneangle, conedeltaangle]}
          "@transform": {canonical: to_world, import: false}
          from: {canonical: to_world, type: point, default: [0, 0, 0], converter: common.light.pbrt_spot_to_world,
                 args: [to, "@transform"], export_value: [0, 0, 0],
                 note: "CTM * Translate(from) * Inverse(dirToZ) as in v3 (lights.cpp SpotLight::Create)"}
          to: {canonical: ~, type: point, default: [0, 0, 1], export_value: [0, 0, 1]}
          coneangle: {canonical: cutoff_angle, type: float, default: 30}
          conedeltaangle: {canonical: beam_width, type: float, default: 5, converter: common.spot.pbrt_delta_to_beam, args: [coneangle]}
          power: {canonical: ~, type: float, note: "folded into the intensity (pbrt_v4.core.pbrt4_spot_power); never written"}
        approximate: "pbrt's spot falloff is smoothstep in cos, the canonical (Mitsuba) one linear in angle (equal means by rendering: docs/canonical.md section 9)"
      - native: distant
        canonical: directional
        params:
          scale: {canonical: ~, type: float, default: 1, converter: pbrt_v4.core.pbrt4_light_scale, export_args: [irradiance]}
          L: {canonical: irradiance, type: spectrum, default: 1, converter: pbrt_v4.core.pbrt4_distant_illuminance, args: [scale, illuminance]}
          "@transform": {canonical: ~}
          from: {canonical: direction, type: point, default: [0, 0, 0], converter: common.light.pbrt_distant_direction,
                 args: [to, "@transform"], export_value: [0, 0, 0], note: "direction = CTM (to - from), as v3 (lights.cpp DistantLight::Create)"}
          to: {canonical: direction, type: point, default: [0, 0, 1], import: false}
          illuminance: {canonical: ~, type: float, note: "folded into the irradiance (pbrt_v4.core.pbrt4_distant_illuminance); never written"}
      - native: infinite
        canonical: envmap
        when: "has_filename"
        export_when: "mapping == 'equal_area' and not has_gamma"
        note: "pbrt-v4 reads only square equal-area octahedral maps (lights.cpp ImageInfiniteLight)"
        fixed:
          mapping: {value: equal_area, reason: "pbrt-v4 environment maps are equal-area octahedral images"}
        params:
          scale: {canonical: scale, type: float, default: 1, converter: common.light.float_scale,
                  note: "image lights divide by the image colour space's illuminant only: pixel values pass through (lights.cpp ImageInfiniteLight)"}
          filename: {canonical: filename, type: image}
          "@transform": {canonical: to_world, type: matrix, converter: common.envmap.pbrt_to_canonical, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                         note: "the light frame of pbrt-v3's lat-long, which imgtool makeequiarea keeps (src/pbrt/cmd/imgtool.cpp makeequiarea; docs/canonical.md section 9)"}
          illuminance: {drop: "a target illuminance is not converted (lights.cpp)"}
          portal: {drop: "portals are a sampling aid with no counterpart"}
      - native: infinite
        canonical: constant
        params:
          scale: {canonical: ~, type: float, default: 1, converter: pbrt_v4.core.pbrt4_light_scale, export_args: [radiance]}
          L: {canonical: radiance, type: spectrum, default: 1, converter: pbrt_v4.core.pbrt4_uniform_illuminance, args: [scale, illuminance]}
          "@transform": {canonical: ~}
          illuminance: {canonical: ~, type: float, note: "folded into the radiance (pbrt_v4.core.pbrt4_uniform_illuminance); never written"}
          portal: {drop: "portals are a sampling aid with no counterpart"}
      - native: diffuse
        canonical: area
        params:
          scale: {canonical: ~, type: float, default: 1, converter: pbrt_v4.core.pbrt4_light_scale, export_args: [radiance]}
          L: {canonical: radiance, type: spectrum, default: 1, converter: pbrt_v4.core.pbrt4_normalized, args: [scale]}
          twosided: {canonical: twosided, type: bool, default: false}
          filename: {drop: "image-textured area lights are not converted"}
          power: {drop: "a target power is not converted (it needs the shape's area, lights.cpp DiffuseAreaLight::Create)"}
      - native: goniometric
        drop: "goniometric lights are not converted yet"
        note: "parameters pbrt-v4 reads (lights.cpp GoniometricLight::Create), listed for pbrt4_check"
        params:
          I: {drop: "not converted", type: spectrum}
          scale: {drop: "not converted", type: float}
          power: {drop: "not converted", type: float}
          filename: {drop: "not converted", type: string}
      - native: projection
        drop: "projection lights are not converted yet"
        note: "parameters pbrt-v4 reads (lights.cpp ProjectionLight::Create), listed for pbrt4_check"
        params:
          scale: {drop: "not converted", type: float}
          power: {drop: "not converted", type: float}
          fov: {drop: "not converted", type: float}
          filename: {drop: "not converted", type: string}
    fallbacks:
      envmap: {converter: fallbacks.lights.envmap_to_equal_area, accuracy: [envmap.resolution, envmap.supersample],
               reason: "pbrt-v4 reads square equal-area maps with no gamma only; a lat-long map is resampled as imgtool makeequiarea does, a gamma applied (texel^gamma) into a float EXR, same light transform (src/pbrt/cmd/imgtool.cpp makeequiarea; docs/canonical.md section 9)"}
      sky: {converter: fallbacks.lights.sky_to_constant, reason: "pbrt-v4 has no analytic sky; a constant environment of the sky's scale"}
      sunsky: {converter: fallbacks.lights.sky_to_constant, reason: "pbrt-v4 has no analytic sun and sky; a constant environment (the sun is lost)"}
      sun: {converter: fallbacks.lights.sun_to_directional, reason: "pbrt-v4 has no sun model; a distant light along the sun direction"}
