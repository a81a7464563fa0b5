# pbrt-v4 textures (settled against mmp/pbrt-v4 src/pbrt/textures.cpp, textures.h,
# util/mipmap.cpp, util/image.cpp). Canonical texture conventions: docs/canonical.md section 7.
# - 2D mapping (textures.cpp TextureMapping2D::Create): `mapping` uv (default), spherical, cylindrical, planar;
#   uv: s = uscale u + udelta, t = vscale v + vdelta, the canonical u' = u uscale + uoffset; planar adds v1, v2.
# - imagemap: `encoding` "sRGB" | "linear" | "gamma g" (pbrt-v4's replacement of v3's `gamma` bool), default sRGB
#   for .png, else linear, and only PNG honours it (util/image.cpp Image::Read): canonical `gamma` "srgb" or a number.
#   `filter` point | bilinear (default) | trilinear | ewa (canonical nearest bilinear trilinear ewa); `wrap` repeat |
#   black | clamp | octahedralsphere; `invert` (pbrt-v4 only: max(0, 1 - scale v)).
# - The CTM at `Texture` is texture space for 3D textures (fbm, wrinkled, windy, marble, checkerboard of
#   dimension 3): it is kept as canonical `to_world` for those only (a spherical/cylindrical/planar 2D mapping
#   loses it: the canonical 2D textures carry no frame, as in pbrt-v3.textures.yaml).
# - Float/spectrum: textures carry no data type; export derives it from the slot (exporter._deps). pbrt-v4 has
#   fbm, wrinkled and windy as float textures only and marble as a spectrum texture only (textures.cpp
#   SpectrumTexture::Create: "fbm: spectrum texture type unknown"): a spectrum use of the first three is a
#   spectrum scale of white by the float texture (fallbacks.textures.float_texture_as_spectrum).
# - Every spectrum texture is made as an albedo first (scene.cpp CreateTextures), which refuses an RGB component
#   > 1 (paramdict.cpp): pbrt_v4.materials.texture_operand_to_pbrt4 writes a brighter operand as a helper scale texture.
format: pbrt-v4
classes:
  texture:
    # Float and spectrum textures are apart (src/pbrt/scene.cpp BasicScene::AddFloatTexture/AddSpectrumTexture; textures.cpp FloatScaledTexture::Create reads a float `tex`): a float texture's
    # `spectrum` operands are float textures and numbers (exporter._build).
    typed: true
    rules:
      - native: imagemap
        canonical: bitmap
        export_when: "not has_wrap_v or wrap_v == wrap"
        params: &imagemap
          "@datatype": {canonical: ~}
          filename: {canonical: filename, type: image}
          wrap: {canonical: wrap, type: string, default: repeat, converter: pbrt_v4.materials.pbrt4_wrap}
          scale: {canonical: scale, type: float, default: 1}
          invert: {canonical: invert, type: bool, note: "pbrt-v4 only; not defaulted so other targets see it only when given"}
          encoding: {canonical: gamma, type: string, default: ~, converter: pbrt_v4.materials.pbrt4_encoding, args: [filename]}
          filter: {canonical: filter, type: string, default: bilinear, converter: pbrt_v4.materials.pbrt4_filter}
          maxanisotropy: {canonical: max_anisotropy, type: float, default: 8}
          mapping: &mapping {canonical: mapping, type: string, default: uv, converter: common.texture.pbrt_mapping2d}
          uscale: &uscale {canonical: uscale, type: float, default: 1}
          vscale: &vscale {canonical: vscale, type: float, default: 1}
          udelta: &udelta {canonical: uoffset, type: float, default: 0}
          vdelta: &vdelta {canonical: voffset, type: float, default: 0}
          v1: &v1 {canonical: v1, type: vector, note: "planar mapping only"}
          v2: &v2 {canonical: v2, type: vector}
        ignore: {wrap_v: "equal to wrap here (the rule below takes a different one)"}
      # Export only: a canonical bitmap whose v wrap mode differs from its u wrap mode (Mitsuba wrapModeV).
      - native: imagemap
        canonical: bitmap
        import: false
        export_when: "has_wrap_v and wrap_v != wrap"
        approximate: "pbrt-v4 has one wrap mode for both image axes; the v axis takes the u axis's mode"
        params: *imagemap
        ignore: {wrap_v: "pbrt-v4 has one wrap mode for both axes"}
      - native: checkerboard
        canonical: checkerboard
        when: "dimension == 3"
        export_when: "dimension == 3"
        params:
          "@datatype": {canonical: ~}
          "@transform": {canonical: to_world, type: matrix, note: "3D checks live in texture space (the CTM)"}
          tex1: {canonical: color0, type: spectrum, default: 1, converter: pbrt_v4.materials.pbrt4_texture_operand}
          tex2: {canonical: color1, type: spectrum, default: 0, converter: pbrt_v4.materials.pbrt4_texture_operand}
          dimension: {canonical: dimension, type: integer, default: 2}
      - native: checkerboard
        canonical: checkerboard
        params:
          "@datatype": {canonical: ~}
          tex1: {canonical: color0, type: spectrum, default: 1, converter: pbrt_v4.materials.pbrt4_texture_operand}
          tex2: {canonical: color1, type: spectrum, default: 0, converter: pbrt_v4.materials.pbrt4_texture_operand}
          dimension: {canonical: dimension, type: integer, default: 2}
          mapping: *mapping
          uscale: {canonical: uscale, type: float, default: 1, converter: common.values.half,
                   note: "Mitsuba's checks are 0.5 uv wide, pbrt's 1 uv (Mitsuba src/textures/checkerboard.cpp; textures.cpp Checkerboard)"}
          vscale: {canonical: vscale, type: float, default: 1, converter: common.values.half}
          udelta: {canonical: uoffset, type: float, default: 0, converter: common.values.half}
          vdelta: {canonical: voffset, type: float, default: 0, converter: common.values.half}
          v1: *v1
          v2: *v2
          aamode: {drop: "pbrt-v3's antialiasing mode; pbrt-v4 refuses it as unused"}
      - native: scale
        canonical: scale
        params:
          "@datatype": {canonical: ~}
          tex: {canonical: value, type: spectrum, default: 1, converter: pbrt_v4.materials.pbrt4_texture_operand}
          scale: {canonical: scale, type: float_texture, default: 1, converter: pbrt_v4.materials.pbrt4_gray,
                  note: "a float texture in pbrt-v4 (textures.cpp ScaledTexture); a coloured canonical scale becomes its mean"}
      - native: constant
        canonical: constant
        params:
          "@datatype": {canonical: ~}
          value: {canonical: value, type: spectrum, default: 1, converter: pbrt_v4.materials.pbrt4_texture_operand}
      - native: mix
        canonical: mix
        params:
          "@datatype": {canonical: ~}
          tex1: {canonical: color0, type: spectrum, default: 0, converter: pbrt_v4.materials.pbrt4_texture_operand}
          tex2: {canonical: color1, type: spectrum, default: 1, converter: pbrt_v4.materials.pbrt4_texture_operand}
          amount: {canonical: amount, type: float_texture, default: 0.5, note: "(1 - amount) tex1 + amount tex2 (textures.h MixTexture)"}
      # amt = |n . dir|; result amt tex1 + (1 - amt) tex2 (textures.h DirectionMixTexture): color1 = tex1, as for mix.
      - native: directionmix
        canonical: directionmix
        params:
          "@datatype": {canonical: ~}
          "@transform": {canonical: ~}
          tex1: {canonical: color1, type: spectrum, default: 0, converter: pbrt_v4.materials.pbrt4_texture_operand}
          tex2: {canonical: color0, type: spectrum, default: 1, converter: pbrt_v4.materials.pbrt4_texture_operand}
          dir: {canonical: direction, type: vector, default: [0, 1, 0], converter: pbrt_v4.materials.pbrt4_dir_to_world, args: ["@transform"],
                note: "a unit world direction: pbrt-v4 transforms dir by the CTM (textures.cpp DirectionMixTexture Create)"}
      - native: bilerp
        canonical: bilerp
        params:
          "@datatype": {canonical: ~}
          v00: {canonical: v00, type: spectrum, default: 0, converter: pbrt_v4.materials.pbrt4_texture_operand}
          v01: {canonical: v01, type: spectrum, default: 1, converter: pbrt_v4.materials.pbrt4_texture_operand}
          v10: {canonical: v10, type: spectrum, default: 0, converter: pbrt_v4.materials.pbrt4_texture_operand}
          v11: {canonical: v11, type: spectrum, default: 1, converter: pbrt_v4.materials.pbrt4_texture_operand}
          mapping: *mapping
          uscale: *uscale
          vscale: *vscale
          udelta: *udelta
          vdelta: *vdelta
          v1: *v1
          v2: *v2
      - native: dots
        canonical: dots
        params:
          "@datatype": {canonical: ~}
          inside: {canonical: inside, type: spectrum, default: 1, converter: pbrt_v4.materials.pbrt4_texture_operand}
          outside: {canonical: outside, type: spectrum, default: 0, converter: pbrt_v4.materials.pbrt4_texture_operand}
          mapping: *mapping
          uscale: *uscale
          vscale: *vscale
          udelta: *udelta
          vdelta: *vdelta
          v1: *v1
          v2: *v2
      - native: fbm
        canonical: fbm
        export_when: "datatype == 'float'"
        params:
          "@datatype": {canonical: ~}
          "@transform": &texspace {canonical: to_world, type: matrix, note: "texture space of a 3D texture: the CTM at Texture"}
          octaves: {canonical: octaves, type: integer, default: 8}
          roughness: {canonical: roughness, type: float, default: 0.5, note: "the noise's octave falloff, not a microfacet roughness"}
      - native: wrinkled
        canonical: wrinkled
        export_when: "datatype == 'float'"
        params:
          "@datatype": {canonical: ~}
          "@transform": *texspace
          octaves: {canonical: octaves, type: integer, default: 8}
          roughness: {canonical: roughness, type: float, default: 0.5}
      - native: windy
        canonical: windy
        export_when: "datatype == 'float'"
        params:
          "@datatype": {canonical: ~}
          "@transform": *texspace
      - native: marble
        canonical: marble
        params:
          "@datatype": {canonical: ~}
          "@transform": *texspace
          octaves: {canonical: octaves, type: integer, default: 8}
          roughness: {canonical: roughness, type: float, default: 0.5}
          scale: {canonical: scale, type: float, default: 1}
          variation: {canonical: variation, type: float, default: 0.2}
      - native: ptex
        canonical: ptex
        params:
          "@datatype": {canonical: ~}
          filename: {canonical: filename, type: file}
          encoding: {canonical: gamma, type: string, default: ~, converter: pbrt_v4.materials.pbrt4_ptex_encoding,
                     note: "default \"gamma 2.2\" (textures.cpp PtexTexture Create)"}
          scale: {canonical: scale, type: float, default: 1}
    fallbacks:
      fbm: &float_only {converter: fallbacks.textures.float_texture_as_spectrum, exact: true,
                        reason: "pbrt-v4's fbm, wrinkled and windy are float textures only (src/pbrt/textures.cpp SpectrumTexture::Create); a spectrum use is a spectrum scale of white by the float texture"}
      wrinkled: *float_only
      windy: *float_only
      band: {converter: fallbacks.textures.texture_to_constant, reason: "pbrt-v4 has no band (colour ramp) texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      brick: {converter: fallbacks.textures.texture_to_constant, reason: "pbrt-v4 has no brick texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
    unknown:
      reason: "pbrt-v4 refuses an unknown texture type (textures.cpp: fatal); parameters using it take their default (reported)"
