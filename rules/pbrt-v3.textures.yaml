# pbrt-v3 textures and media (mmp/pbrt-v3 src/textures/*.cpp, src/media/*.cpp).
format: pbrt-v3
classes:
  texture:
    # Float and spectrum textures are apart (src/core/api.cpp pbrtTexture makes a float or a spectrum texture; src/textures/scale.cpp CreateScaleFloatTexture reads float tex1/tex2): a float texture's
    # `spectrum` operands are float textures and numbers (exporter._build).
    typed: true
    rules:
      - native: imagemap
        canonical: bitmap
        params: &mapping2d
          "@datatype": {canonical: ~}
          filename: {canonical: filename, type: image}
          wrap: {canonical: wrap, type: string, default: repeat, converter: pbrt_v3.pbrt_wrap}
          scale: {canonical: scale, type: float, default: 1}
          gamma: {canonical: gamma, type: bool, default: ~, converter: pbrt_v3.pbrt3_gamma, args: [filename]}
          trilinear: {canonical: filter, type: bool, default: false, converter: pbrt_v3.pbrt3_filter}
          maxanisotropy: {canonical: max_anisotropy, type: float, default: 8}
          mapping: {canonical: mapping, type: string, default: uv, converter: common.texture.pbrt_mapping2d}
          uscale: {canonical: uscale, type: float, default: 1}
          vscale: {canonical: vscale, type: float, default: 1}
          udelta: {canonical: uoffset, type: float, default: 0}
          vdelta: {canonical: voffset, type: float, default: 0}
        ignore: {}
      - native: checkerboard
        canonical: checkerboard
        params:
          "@datatype": {canonical: ~}
          tex1: {canonical: color0, type: spectrum, default: 1}
          tex2: {canonical: color1, type: spectrum, default: 0}
          dimension: {canonical: dimension, type: integer, default: 2}
          aamode: {canonical: ~, type: string}
          mapping: {canonical: mapping, type: string, default: uv, converter: common.texture.pbrt_mapping2d}
          uscale: {canonical: uscale, type: float, default: 1, converter: common.values.half,
                   note: "Mitsuba's checks are 0.5 uv wide (Mitsuba src/textures/checkerboard.cpp), pbrt's 1 uv (src/textures/checkerboard.h)"}
          vscale: {canonical: vscale, type: float, default: 1, converter: common.values.half}
          udelta: {canonical: uoffset, type: float, default: 0, converter: common.values.half}
          vdelta: {canonical: voffset, type: float, default: 0, converter: common.values.half}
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
    fallbacks:
      band: {converter: fallbacks.textures.texture_to_constant, reason: "pbrt-v3 has no band (colour ramp) texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      fbm: {converter: fallbacks.textures.texture_to_constant, reason: "pbrt-v3's fbm texture has no rule in this table yet; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      wrinkled: {converter: fallbacks.textures.texture_to_constant, reason: "pbrt-v3's wrinkled texture has no rule in this table yet; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      windy: {converter: fallbacks.textures.texture_to_constant, reason: "pbrt-v3's windy texture has no rule in this table yet; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      marble: {converter: fallbacks.textures.texture_to_constant, reason: "pbrt-v3's marble texture has no rule in this table yet; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      dots: {converter: fallbacks.textures.texture_to_constant, reason: "pbrt-v3's dots texture has no rule in this table yet; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      brick: {converter: fallbacks.textures.texture_to_constant, reason: "pbrt-v3 has no brick texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
    unknown:
      reason: "this pbrt-v3 texture type is not converted yet; parameters using it take their default (reported)"
  medium:
    rules:
      - native: homogeneous
        canonical: homogeneous
        params:
          "@transform": {canonical: ~}
          sigma_a: {canonical: sigma_a, type: spectrum, default: [0.0011, 0.0024, 0.014]}
          sigma_s: {canonical: sigma_s, type: spectrum, default: [2.55, 3.21, 3.77]}
          scale: {canonical: scale, type: float, default: 1}
          g: {canonical: g, type: float, default: 0}
          preset: {drop: "named medium presets are not converted yet"}
      - native: heterogeneous
        drop: "grid media are not converted yet"
