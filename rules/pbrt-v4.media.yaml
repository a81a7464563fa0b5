# pbrt-v4 media (settled against mmp/pbrt-v4 src/pbrt/media.cpp, media.h).
# Canonical medium conventions: docs/canonical.md section 10.
# - sigma_a, sigma_s per scene length unit, `scale` multiplies both, `g` Henyey-Greenstein.
#   pbrt-v4's defaults are sigma_a = sigma_s = 1 (media.cpp HomogeneousMedium::Create, GridMedium::Create,
#   CloudMedium::Create), not pbrt-v3's (.0011, .0024, .014) / (2.55, 3.21, 3.77): canonical values from pbrt-v3
#   carry v3's defaults explicitly and are written as such (pbrt-v3 src/core/api.cpp MakeMedium).
# - Emission `Le` (homogeneous, uniformgrid): pbrt-v4 divides Lescale by SpectrumToPhotometric(Le), as for lights,
#   so canonical `emission` is the radiance per unit length read the way rules/pbrt-v4.lights.yaml reads L
#   (pbrt_v4.core.pbrt4_normalized: rgb x Lescale; a blackbody or spectrum rescaled to luminance Lescale).
# - `preset` names a measured medium (mm^-1, media.cpp GetMediumScatteringProperties); sigma_a/sigma_s given next
#   to a known preset are ignored by pbrt-v4. The preset table is not in this repository, so canonical keeps the name.
# - Grids (uniformgrid = canonical `heterogeneous`, pbrt-v3's heterogeneous): density nx*ny*nz floats, x fastest
#   (index (z ny + y) nx + x), mapped to [p0, p1] in medium space (the CTM at MakeNamedMedium, canonical to_world).
#   pbrt-v4's --upgrade misses v3's heterogeneous (it compares the medium's name, not its type: parser.cpp
#   MakeNamedMedium); this table maps the type.
format: pbrt-v4
classes:
  medium:
    rules:
      - native: homogeneous
        canonical: homogeneous
        when: "has_preset"
        export_when: "has_preset"
        params:
          "@transform": {canonical: ~}
          preset: {canonical: preset, type: string, note: "sigma_a/sigma_s of the named measured medium, in mm^-1"}
          sigma_a: {drop: "pbrt-v4 ignores sigma_a when the preset is found (media.cpp HomogeneousMedium::Create)"}
          sigma_s: {drop: "pbrt-v4 ignores sigma_s when the preset is found (media.cpp HomogeneousMedium::Create)"}
          scale: {canonical: scale, type: float, default: 1}
          g: {canonical: g, type: float, default: 0}
          Lescale: &lescale {canonical: ~, type: float, default: 1, converter: pbrt_v4.core.pbrt4_light_scale, export_args: [emission]}
          Le: &le {canonical: emission, type: spectrum, converter: pbrt_v4.core.pbrt4_normalized, args: [Lescale],
                   note: "Lescale /= SpectrumToPhotometric(Le) (media.cpp), as for lights"}
        ignore: {sigma_a: "given by the preset", sigma_s: "given by the preset"}
      - native: homogeneous
        canonical: homogeneous
        params:
          "@transform": {canonical: ~, note: "a homogeneous medium has no frame"}
          sigma_a: {canonical: sigma_a, type: spectrum, default: 1, note: "pbrt-v4 default 1 (pbrt-v3: .0011 .0024 .014)"}
          sigma_s: {canonical: sigma_s, type: spectrum, default: 1, note: "pbrt-v4 default 1 (pbrt-v3: 2.55 3.21 3.77)"}
          scale: {canonical: scale, type: float, default: 1}
          g: {canonical: g, type: float, default: 0}
          Lescale: *lescale
          Le: *le
      - native: uniformgrid
        canonical: heterogeneous
        params:
          "@transform": {canonical: to_world, type: matrix}
          density: {canonical: density, type: floats, note: "nx*ny*nz values, x fastest (media.cpp GridMedium::Create)"}
          temperature: {canonical: temperature, type: floats, note: "kelvin per voxel: blackbody emission (pbrt-v4 only)"}
          nx: {canonical: nx, type: integer, default: 1}
          ny: {canonical: ny, type: integer, default: 1}
          nz: {canonical: nz, type: integer, default: 1}
          p0: {canonical: p0, type: point, default: [0, 0, 0]}
          p1: {canonical: p1, type: point, default: [1, 1, 1]}
          sigma_a: {canonical: sigma_a, type: spectrum, default: 1}
          sigma_s: {canonical: sigma_s, type: spectrum, default: 1}
          scale: {canonical: scale, type: float, default: 1}
          g: {canonical: g, type: float, default: 0}
          Le: {canonical: emission, type: spectrum, converter: pbrt_v4.core.pbrt4_normalized,
               note: "normalised to luminance 1 (media.cpp LeNorm); Lescale is kept apart, it may be a grid"}
          Lescale: {canonical: emission_scale, type: floats, note: "one value or nx*ny*nz values"}
          temperatureoffset: {canonical: temperature_offset, type: float}
          temperaturecutoff: {canonical: temperature_offset, type: float, export: false, note: "older name of temperatureoffset"}
          temperaturescale: {canonical: temperature_scale, type: float}
      - native: rgbgrid
        canonical: rgbgrid
        params:
          "@transform": {canonical: to_world, type: matrix}
          sigma_a: {canonical: sigma_a, type: rgb, note: "3 values per voxel (media.cpp RGBGridMedium::Create)"}
          sigma_s: {canonical: sigma_s, type: rgb}
          Le: {canonical: emission, type: rgb}
          Lescale: {canonical: emission_scale, type: float, default: 1}
          nx: {canonical: nx, type: integer, default: 1}
          ny: {canonical: ny, type: integer, default: 1}
          nz: {canonical: nz, type: integer, default: 1}
          p0: {canonical: p0, type: point, default: [0, 0, 0]}
          p1: {canonical: p1, type: point, default: [1, 1, 1]}
          scale: {canonical: scale, type: float, default: 1}
          g: {canonical: g, type: float, default: 0}
      - native: cloud
        canonical: cloud
        params:
          "@transform": {canonical: to_world, type: matrix}
          density: {canonical: density, type: float, default: 1}
          wispiness: {canonical: wispiness, type: float, default: 1}
          frequency: {canonical: frequency, type: float, default: 5}
          g: {canonical: g, type: float, default: 0}
          sigma_a: {canonical: sigma_a, type: spectrum, default: 1}
          sigma_s: {canonical: sigma_s, type: spectrum, default: 1}
          p0: {canonical: p0, type: point, default: [0, 0, 0]}
          p1: {canonical: p1, type: point, default: [1, 1, 1]}
      - native: nanovdb
        canonical: nanovdb
        note: "a NanoVDB file; targets without one report it as not convertible (no fallback)"
        params:
          "@transform": {canonical: to_world, type: matrix}
          filename: {canonical: filename, type: file}
          gridname: {canonical: grid_name, type: string, default: density}
          temperaturename: {canonical: temperature_name, type: string, default: temperature}
          Lescale: {canonical: emission_scale, type: float, default: 1}
          temperatureoffset: {canonical: temperature_offset, type: float, default: 0}
          temperaturecutoff: {canonical: temperature_offset, type: float, export: false}
          temperaturescale: {canonical: temperature_scale, type: float, default: 1}
          sigma_a: {canonical: sigma_a, type: spectrum, default: 1}
          sigma_s: {canonical: sigma_s, type: spectrum, default: 1}
          scale: {canonical: scale, type: float, default: 1}
          g: {canonical: g, type: float, default: 0}
    unknown:
      reason: "pbrt-v4 refuses an unknown medium type (media.cpp Medium::Create: fatal); it is dropped"
