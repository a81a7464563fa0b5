# LuxCore lights (LuxCoreRender/LuxCore src/slg/scene/parselights.cpp, src/slg/lights/*.cpp) and material emission
# (src/slg/materials/material.cpp UpdateEmittedFactor), which the reader turns into an `area`
# emitter of each object using the material. `transformation` is light to world (@transform).
format: luxcore
classes:
  light:
    rules:
      - native: point
        canonical: point
        params:
          "@transform": {canonical: ~}
          position: {canonical: position, type: point, default: [0, 0, 0], converter: luxcore.values.transformed_point,
                     args: ["@transform"]}
          color: {canonical: intensity, type: spectrum, default: 1, converter: luxcore.values.point_intensity,
                  args: [gain, power, efficiency],
                  note: "I = color x gain / (4 pi) W/sr (src/slg/lights/pointlight.cpp)"}
          gain: {canonical: ~, type: spectrum, default: 1, export_value: [1, 1, 1]}
          power: {canonical: ~, type: float}
          efficiency: {canonical: ~, type: float}
          efficency: {drop: "the legacy power spelling is not converted"}
          importance: {drop: "a sampling hint"}
          id: {drop: "light groups are not converted"}
          temperature: {drop: "white-balance temperatures are not converted"}
          normalizebycolor: {drop: "no counterpart"}
      - native: sphere
        canonical: point
        export: false
        approximate: "a sphere light of radius r as a point light of the same intensity"
        params:
          "@transform": {canonical: ~}
          position: {canonical: position, type: point, default: [0, 0, 0], converter: luxcore.values.transformed_point,
                     args: ["@transform"]}
          color: {canonical: intensity, type: spectrum, default: 1, converter: luxcore.values.point_intensity,
                  args: [gain, power, efficiency]}
          gain: {canonical: ~, type: spectrum, default: 1}
          power: {canonical: ~, type: float}
          efficiency: {canonical: ~, type: float}
          radius: {drop: "the sphere's radius is not kept"}
          importance: {drop: "a sampling hint"}
          id: {drop: "light groups are not converted"}
      - native: spot
        canonical: spot
        approximate: "LuxCore's spot falls off as pbrt-v3's (src/slg/lights/spotlight.cpp), not linearly as Mitsuba's"
        params:
          "@transform": {canonical: to_world, import: false}
          position: {canonical: to_world, type: point, default: [0, 0, 0], converter: common.light.pbrt_spot_to_world,
                     args: [target, "@transform"], export_value: [0, 0, 0]}
          target: {canonical: ~, type: point, default: [0, 0, 1], export_value: [0, 0, 1]}
          color: {canonical: intensity, type: spectrum, default: 1, converter: luxcore.values.gained, args: [gain, power, efficiency],
                  note: "I(axis) = color x gain, no 4 pi (src/slg/lights/spotlight.cpp)"}
          gain: {canonical: ~, type: spectrum, default: 1, export_value: [1, 1, 1]}
          power: {canonical: ~, type: float}
          efficiency: {canonical: ~, type: float}
          coneangle: {canonical: cutoff_angle, type: float, default: 30}
          conedeltaangle: {canonical: beam_width, type: float, default: 5, converter: common.spot.pbrt_delta_to_beam, args: [coneangle]}
          importance: {drop: "a sampling hint"}
          id: {drop: "light groups are not converted"}
      - native: sharpdistant
        canonical: directional
        params: &distant
          "@transform": {canonical: ~}
          direction: {canonical: direction, type: vector, default: [0, 0, 1], converter: luxcore.values.transformed_direction,
                      args: ["@transform"], note: "the direction the light travels (src/slg/lights/sharpdistantlight.cpp)"}
          color: {canonical: irradiance, type: spectrum, default: 1, converter: luxcore.values.gained, args: [gain, power, efficiency],
                  note: "irradiance across the beam = color x gain (src/slg/lights/sharpdistantlight.cpp)"}
          gain: {canonical: ~, type: spectrum, default: 1, export_value: [1, 1, 1]}
          power: {canonical: ~, type: float}
          efficiency: {canonical: ~, type: float}
          importance: {drop: "a sampling hint"}
          id: {drop: "light groups are not converted"}
      - native: distant
        canonical: directional
        export: false
        approximate: "a distant light spread over a cone of half-angle theta (default 10 degrees) as a sharp directional light"
        params:
          <<: *distant
          theta: {drop: "the cone half-angle is not kept"}
      - native: infinite
        canonical: envmap
        export_when: "mapping == 'latlong' or not has_mapping"
        ignore: {mapping: "LuxCore reads lat-long maps only (export_when); others are resampled by the envmap fallback"}
        params:
          file: {canonical: [filename, gamma], type: image, converter: common.envmap.file_gamma_in, args: [gamma],
                 note: "radiance = gain x texel^gamma on every format (include/slg/imagemap/imagemap.h)"}
          gamma: {canonical: filename, type: float, default: 2.2, import: false, converter: common.envmap.gamma_consumed,
                  export_args: [gamma],
                  note: "LuxCore applies gamma 2.2 by default, also to HDR maps (src/slg/core/colorspace.cpp): written always"}
          gain: {canonical: scale, type: float, default: 1, converter: luxcore.values.mean}
          "@transform": {canonical: to_world, type: matrix, converter: common.envmap.pbrt_to_canonical,
                         default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                         note: "LuxCore's lat-long is pbrt-v3's (u = atan2(y, x)/2pi, v = acos(z)/pi; src/slg/lights/light.cpp ToLatLongMapping): the same frame change"}
          sampleupperhemisphereonly: {drop: "no counterpart"}
          storage: {drop: "an image storage option"}
          importance: {drop: "a sampling hint"}
          id: {drop: "light groups are not converted"}
          visibilitymapcache.enable: {drop: "a sampling cache"}
      - native: constantinfinite
        canonical: constant
        params:
          color: {canonical: radiance, type: spectrum, default: 1, converter: luxcore.values.gained, args: [gain]}
          gain: {canonical: ~, type: spectrum, default: 1, export_value: [1, 1, 1]}
          importance: {drop: "a sampling hint"}
          id: {drop: "light groups are not converted"}
          visibilitymapcache.enable: {drop: "a sampling cache"}
      - native: sun
        canonical: sun
        approximate: "LuxCore's sun (gain-scaled, its own spectral model) as Mitsuba 0.6's sun; brightness units differ"
        params:
          "@transform": {canonical: to_world, type: matrix, converter: luxcore.sky.sky_frame_to_world,
                         default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                         note: "LuxCore's sky and sun are Z-up in light space, the canonical sky Y-up (transpiler/converters/luxcore/sky.py)"}
          dir: {canonical: sun_direction, type: vector, default: [0, 0, 1], converter: luxcore.sky.sky_dir_in,
                args: ["@transform"], export_args: [to_world], note: "towards the sun (src/slg/lights/sunlight.cpp)"}
          turbidity: {canonical: turbidity, type: float, default: 2.2}
          relsize: {canonical: sun_radius_scale, type: float, default: 1}
          gain: {canonical: scale, type: float, default: 1, converter: luxcore.values.mean}
          importance: {drop: "a sampling hint"}
          id: {drop: "light groups are not converted"}
      - native: sky2
        canonical: sky
        approximate: "LuxCore's Hosek-Wilkie sky2 as Mitsuba's sky (Mitsuba 3 uses Hosek-Wilkie too; 0.6 Preetham), its brightness calibrated"
        params:
          "@transform": {canonical: to_world, type: matrix, converter: luxcore.sky.sky_frame_to_world,
                         default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                         note: "LuxCore's sky and sun are Z-up in light space, the canonical sky Y-up (transpiler/converters/luxcore/sky.py)"}
          dir: {canonical: sun_direction, type: vector, default: [0, 0, 1], converter: luxcore.sky.sky_dir_in,
                args: ["@transform"], export_args: [to_world]}
          turbidity: {canonical: turbidity, type: float, default: 2.2}
          groundalbedo: {canonical: albedo, type: spectrum}
          gain: {canonical: scale, type: float, default: 1, converter: luxcore.sky.sky2_gain,
                 note: "brightness calibrated against Mitsuba 3's sunsky by rendering (transpiler/converters/luxcore/sky.py)"}
          ground.enable: {drop: "the ground disk is not converted"}
          ground.color: {drop: "the ground disk is not converted"}
          ground.autoscale: {drop: "the ground disk is not converted"}
          importance: {drop: "a sampling hint"}
          id: {drop: "light groups are not converted"}
          visibilitymapcache.enable: {drop: "a sampling cache"}
        ignore: {stretch: "no counterpart", resolution: "no counterpart", year: "LuxCore's sky takes a direction",
                 month: "", day: "", hour: "", minute: "", second: "", latitude: "", longitude: "", timezone: "",
                 sun_scale: "", sky_scale: "", sun_radius_scale: ""}
      - native: area
        canonical: area
        params:
          emission: {canonical: radiance, type: spectrum, default: 0, converter: luxcore.values.emission_radiance,
                     args: [emission.gain, emission.power, emission.efficiency, emission.normalizebycolor,
                            emission.gain.normalizebycolor, emission.theta, "@parent"],
                     note: "Le = emission x gain, and with power x efficiency > 0 x P x efficiency / (pi A Y(emission)),
                            A the world area of the object's whole mesh (src/slg/materials/material.cpp
                            UpdateEmittedFactor, src/slg/lights/trianglelight.cpp Preprocess)"}
          emission.gain: {canonical: ~, type: spectrum, default: 1, export_value: [1, 1, 1]}
          emission.power: {canonical: ~, type: float, default: 0, export_value: 0}
          emission.efficiency: {canonical: ~, type: float, default: 0, export_value: 0,
                                note: "legacy spelling efficency, read when efficiency is absent (parsematerials.cpp)"}
          emission.efficency: {drop: "LuxCore reads emission.efficiency when both spellings are given"}
          emission.normalizebycolor: {canonical: ~, type: bool, default: true}
          emission.gain.normalizebycolor: {canonical: ~, type: bool, default: false}
          emission.theta: {canonical: ~, type: float, default: 90,
                           note: "the emission cone's half-angle: it changes the normalisation; a cone under 90 is approximated"}
          emission.id: {drop: "light groups are not converted"}
          emission.importance: {drop: "a sampling hint"}
          emission.samples: {drop: "a sampling hint"}
          emission.temperature: {drop: "white-balance temperatures are not converted"}
          emission.mapfile: {drop: "emission maps are not converted"}
          emission.iesfile: {drop: "IES profiles are not converted"}
          emission.directlightsampling.type: {canonical: ~, type: string, default: AUTO, export_value: ENABLED,
                                              note: "written ENABLED: LuxCore's AUTO turns direct light sampling off for an emitting mesh of more
                                                     than 256 triangles (src/slg/lights/trianglelight.cpp TriangleLight::IsDirectLightSamplingEnabled),
                                                     so a tessellated sphere light reaches surfaces by BSDF-sampled rays alone (fireflies), where every
                                                     other renderer samples it; a sampling choice, the same image in expectation"}
        fixed:
          twosided: {value: false, reason: "LuxCore emission is one-sided (the front face; src/slg/lights/trianglelight.cpp Illuminate)"}
    fallbacks:
      envmap: {converter: fallbacks.lights.envmap_to_latlong, accuracy: [envmap.resolution, envmap.supersample], reason: "LuxCore reads lat-long environment maps only; the map is resampled, same frame"}
      sunsky: {converter: fallbacks.lights.sky_to_constant, reason: "a combined sun and sky is not converted; a constant environment"}
    unknown:
      reason: "this LuxCore light is not converted"
