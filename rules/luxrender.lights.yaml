# LuxRender 1.x lights (LuxRender/Lux lights/*.cpp). Directions and positions are transformed by the
# CTM at the LightSource directive. Area lights are power-normalised by default (100 W at 17 lm/W):
# Le = L * gain * P * efficacy / (pi * A * Y(L)) unless power or efficacy is 0 (lights/area.cpp); export
# writes power 0 and gain 1, so L is the canonical radiance itself.
format: luxrender
classes:
  light:
    rules:
      - native: area
        canonical: area
        params:
          gain: {canonical: ~, type: float, default: 1, export_value: 1}
          power: {canonical: ~, type: float, default: 100, export_value: 0}
          efficacy: {canonical: ~, type: float, default: 17, export_value: 17}
          L: {canonical: radiance, type: spectrum, default: 1, converter: luxrender.values.area_radiance,
              args: [gain, power, efficacy, "@shape", "@textures"], note: "Lux lights/area.cpp; the area is the whole shape's, world space"}
          nsamples: {drop: "a sampling hint with no counterpart"}
          importance: {drop: "a light sampling weight with no counterpart"}
          iesname: {drop: "IES profiles are not converted"}
          mapname: {drop: "goniometric maps are not converted"}
          flipz: {drop: "IES orientation is not converted"}
        fixed:
          twosided: {value: false, reason: "Lux area lights emit on the normal side only (ReverseOrientation flips it)"}
      - native: point
        canonical: point
        params:
          gain: {canonical: ~, type: float, default: 1, export_value: 1}
          power: {canonical: ~, type: float, default: 0, export_value: 0}
          efficacy: {canonical: ~, type: float, default: 0, export_value: 0}
          L: {canonical: intensity, type: spectrum, default: 1, converter: luxrender.values.point_intensity, args: [gain, power, efficacy, "@textures"],
              note: "I = L * gain (Lux lights/pointlight.cpp)"}
          "@transform": {canonical: ~}
          from: {canonical: position, type: point, default: [0, 0, 0], converter: common.light.pbrt3_point_position,
                 args: ["@transform"], note: "light-to-world = CTM * Translate(from), as pbrt"}
          iesname: {drop: "IES profiles are not converted"}
          mapname: {drop: "goniometric maps are not converted"}
          flipz: {drop: "IES orientation is not converted"}
      - native: spot
        canonical: spot
        approximate: "Lux's spot falloff is delta^4 (pbrt-v3's), Mitsuba's linear in angle"
        params:
          gain: {canonical: ~, type: float, default: 1, export_value: 1}
          power: {canonical: ~, type: float, default: 0, export_value: 0}
          efficacy: {canonical: ~, type: float, default: 0, export_value: 0}
          coneangle: {canonical: cutoff_angle, type: float, default: 30}
          conedeltaangle: {canonical: beam_width, type: float, default: 5, converter: common.spot.pbrt_delta_to_beam, args: [coneangle]}
          L: {canonical: intensity, type: spectrum, default: 1, converter: luxrender.values.spot_intensity,
              args: [gain, power, efficacy, coneangle, conedeltaangle, "@textures"]}
          "@transform": {canonical: to_world, import: false}
          from: {canonical: to_world, type: point, default: [0, 0, 0], converter: common.light.pbrt_spot_to_world,
                 args: [to, "@transform"], export_value: [0, 0, 0]}
          to: {canonical: ~, type: point, default: [0, 0, 1], export_value: [0, 0, 1]}
      - native: distant
        canonical: directional
        params:
          gain: {canonical: ~, type: float, default: 1, export_value: 1}
          L: {canonical: irradiance, type: spectrum, default: 1, converter: luxrender.values.gain, args: [gain]}
          "@transform": {canonical: ~}
          from: {canonical: direction, type: point, default: [0, 0, 0], converter: common.light.pbrt_distant_direction,
                 args: [to, "@transform"], export_value: [0, 0, 0], note: "the light travels from -> to (Lux lights/distant.cpp)"}
          to: {canonical: direction, type: point, default: [0, 0, 1], import: false}
          theta: {drop: "a soft distant light's cone (theta) is not converted"}
      - native: infinite
        canonical: envmap
        when: "has_mapname"
        export_when: "mapping == 'latlong' or not has_mapping"
        note: "u = atan2(y, x) / 2pi, v = acos(z) / pi in light space, top row +Z: pbrt-v3's lat-long (Lux core/texture.cpp LatLongMapping, lights/infinite.cpp)"
        ignore: {mapping: "written only for lat-long maps (export_when)"}
        params: &infinite_map
          gain: {canonical: ~, type: float, default: 1, export_value: 1}
          L: {canonical: scale, type: spectrum, default: 1, converter: luxrender.values.gain, args: [gain]}
          mapname: {canonical: [filename, gamma], type: image, converter: common.envmap.file_gamma_in, args: [gamma],
                    note: "the map is read as texel^gamma, the gain applied to the light (lights/infinite.cpp)"}
          gamma: {canonical: filename, type: float, default: 1, import: false, converter: common.envmap.gamma_consumed,
                  export_args: [gamma], note: "Lux's default is 1, also for 8-bit maps: written always"}
          mapping: {drop: "angular and vcross environment maps are not converted; read as lat-long"}
          "@transform": {canonical: to_world, type: matrix, converter: common.envmap.pbrt_to_canonical, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          nsamples: {drop: "a sampling hint with no counterpart"}
          imapmaxresolution: {drop: "importance map resolution is a sampling hint"}
      - native: infinitesample
        canonical: envmap
        export: false
        when: "has_mapname"
        params: *infinite_map
      - native: infinite
        canonical: constant
        params:
          gain: {canonical: ~, type: float, default: 1, export_value: 1}
          L: {canonical: radiance, type: spectrum, default: 1, converter: luxrender.values.gain, args: [gain]}
          "@transform": {canonical: ~}
          nsamples: {drop: "a sampling hint with no counterpart"}
          gamma: {drop: "no image to apply gamma to"}
      - native: sunsky
        canonical: sunsky
        approximate: "Lux's Preetham sun and sky in Lux's units become the canonical sun and sky model; absolute brightness differs between renderers"
        params: &sky
          gain: {canonical: scale, type: float, default: 1}
          "@transform": {canonical: to_world, type: matrix, converter: luxrender.values.sky_to_world, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                         note: "Lux sky zenith = local +Z (Lux lights/sky.cpp); canonical (Mitsuba 0.6) zenith = +Y"}
          sundir: {canonical: sun_direction, type: vector, default: [0, 0, 1], converter: luxrender.values.sun_direction, args: ["@transform"],
                   note: "towards the sun, world space after the CTM"}
          turbidity: {canonical: turbidity, type: float, default: 2}
          relsize: {canonical: sun_radius_scale, type: float, default: 1}
          nsamples: {drop: "a sampling hint with no counterpart"}
          L: {drop: "sky lights take no L in Lux 1.x"}
          aconst: {drop: "Preetham coefficient scales are not converted"}
          bconst: {drop: "Preetham coefficient scales are not converted"}
          cconst: {drop: "Preetham coefficient scales are not converted"}
          dconst: {drop: "Preetham coefficient scales are not converted"}
          econst: {drop: "Preetham coefficient scales are not converted"}
      - {native: sunsky2, canonical: sunsky, export: false, params: *sky,
         approximate: "the Hosek-Wilkie sky (sky2) becomes the canonical Preetham-style sky"}
      - native: sky
        canonical: sky
        approximate: "Lux's Preetham sky in Lux's units; absolute brightness differs between renderers"
        params: *sky
      - {native: sky2, canonical: sky, export: false, params: *sky,
         approximate: "the Hosek-Wilkie sky (sky2) becomes the canonical Preetham-style sky"}
      - native: sun
        canonical: sun
        approximate: "Lux's sun in Lux's units; absolute brightness differs between renderers"
        params:
          <<: *sky
          sundir: {canonical: sun_direction, type: vector, default: [0, 0, -1], converter: luxrender.values.sun_direction, args: ["@transform"],
                   note: "default (0, 0, -1) (Lux lights/sun.cpp)"}
      - native: goniometric
        drop: "goniometric lights are not converted yet"
      - native: projection
        drop: "projection lights are not converted yet"
    fallbacks:
      envmap: {converter: fallbacks.lights.envmap_to_latlong, accuracy: [envmap.resolution, envmap.supersample], reason: "Lux 1.x reads lat-long environment maps; the map is resampled, same light transform"}
