# LuxRender 1.x textures and volumes (lux.md 5; Lux textures/*.cpp, volumes/*.cpp).
format: luxrender
classes:
  texture:
    rules:
      - native: imagemap
        canonical: bitmap
        params:
          "@datatype": {canonical: ~}
          filename: {canonical: filename, type: image}
          gamma: {canonical: gamma, type: float, default: 1, note: "value = (gain * texel)^gamma; default 1 = linear (core/mipmap.h)"}
          gain: {canonical: scale, type: float, default: 1, converter: lux.gain_to_scale, args: [gamma],
                 note: "(gain t)^gamma = gain^gamma t^gamma"}
          wrap: {canonical: wrap, type: string, default: repeat, converter: lux.wrap}
          filtertype: {canonical: filter, type: string, default: bilinear, converter: lux.filtertype}
          maxanisotropy: {canonical: max_anisotropy, type: float, default: 8}
          mapping: {canonical: mapping, type: string, default: uv}
          uscale: {canonical: uscale, type: float, default: 1}
          vscale: {canonical: vscale, type: float, default: 1}
          udelta: {canonical: uoffset, type: float, default: 0}
          vdelta: {canonical: voffset, type: float, default: 0}
          channel: {drop: "the float channel selection is not converted"}
          discardmipmaps: {drop: "a memory option with no counterpart"}
      - native: checkerboard
        canonical: checkerboard
        params:
          "@datatype": {canonical: ~}
          tex1: {canonical: color0, type: spectrum, default: 1}
          tex2: {canonical: color1, type: spectrum, default: 0}
          dimension: {canonical: dimension, type: integer, default: 2}
          aamode: {drop: "the antialiasing mode is not converted"}
          mapping: {canonical: mapping, type: string, default: uv}
          uscale: {canonical: uscale, type: float, default: 1, converter: value.half,
                   note: "Lux's checks are 1 uv wide (pbrt's), Mitsuba's 0.5"}
          vscale: {canonical: vscale, type: float, default: 1, converter: value.half}
          udelta: {canonical: uoffset, type: float, default: 0, converter: value.half}
          vdelta: {canonical: voffset, type: float, default: 0, converter: value.half}
          coordinates: {drop: "3D texture coordinates are not converted"}
          scale: {drop: "3D texture mapping is not converted"}
          rotate: {drop: "3D texture mapping is not converted"}
          translate: {drop: "3D texture mapping is not converted"}
      - native: scale
        canonical: scale
        params:
          "@datatype": {canonical: ~}
          tex1: {canonical: value, type: spectrum, default: 1}
          tex2: {canonical: scale, type: spectrum, default: 1}
      - native: constant
        canonical: constant
        params:
          "@datatype": {canonical: ~}
          value: {canonical: value, type: spectrum, default: 1}
      - native: mix
        canonical: mix
        params:
          "@datatype": {canonical: ~}
          tex1: {canonical: color0, type: spectrum, default: 0}
          tex2: {canonical: color1, type: spectrum, default: 1}
          amount: {canonical: amount, type: float_texture, default: 0.5}
    unknown:
      reason: "this Lux texture type (procedural, spectral or fresnel data) is not converted yet; parameters using it are dropped"
  medium:
    rules:
      - native: homogeneous
        canonical: homogeneous
        fixed:
          scale: {value: 1}
        params:
          "@transform": {canonical: ~}
          sigma_a: {canonical: sigma_a, type: spectrum, default: 0, converter: lux.sigma, export_args: [scale]}
          sigma_s: {canonical: sigma_s, type: spectrum, default: 0, converter: lux.sigma, export_args: [scale]}
          g: {canonical: g, type: spectrum, default: 0, converter: lux.mean, note: "Lux's g is a colour; its mean"}
          fresnel: {drop: "a volume's IOR (fresnel) is read by glass2 in Lux; not converted"}
        ignore: {emission: "Lux 1.x homogeneous volumes do not emit", preset: "no counterpart"}
      - native: clear
        canonical: homogeneous
        export: false
        fixed:
          sigma_s: {value: 0}
          g: {value: 0}
          scale: {value: 1}
        params:
          "@transform": {canonical: ~}
          absorption: {canonical: sigma_a, type: spectrum, default: 0}
          fresnel: {drop: "a volume's IOR (fresnel) is read by glass2 in Lux; not converted"}
      - native: heterogeneous
        drop: "heterogeneous volumes (density textures) are not converted yet"
