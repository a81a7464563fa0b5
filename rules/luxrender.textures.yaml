# LuxRender 1.x textures and volumes (LuxRender/Lux textures/*.cpp, volumes/*.cpp).
format: luxrender
classes:
  texture:
    rules:
      - native: imagemap
        canonical: bitmap
        params:
          "@datatype": {canonical: ~}
          filename: {canonical: filename, type: image}
          gamma: {canonical: gamma, type: float, default: 1, converter: luxrender.values.gamma,
                  note: "value = (gain * texel)^gamma; default 1 = linear (core/mipmap.h)"}
          gain: {canonical: scale, type: float, default: 1, converter: luxrender.values.gain_to_scale, args: [gamma],
                 note: "(gain t)^gamma = gain^gamma t^gamma"}
          wrap: {canonical: wrap, type: string, default: repeat, converter: luxrender.values.wrap}
          filtertype: {canonical: filter, type: string, default: bilinear, converter: luxrender.values.filtertype}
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
          uscale: {canonical: uscale, type: float, default: 1, converter: common.values.half,
                   note: "Lux's checks are 1 uv wide (pbrt's), Mitsuba's 0.5"}
          vscale: {canonical: vscale, type: float, default: 1, converter: common.values.half}
          udelta: {canonical: uoffset, type: float, default: 0, converter: common.values.half}
          vdelta: {canonical: voffset, type: float, default: 0, converter: common.values.half}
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
      - native: band
        canonical: band
        note: "a colour ramp over amount (textures/band.h): `offsets` and tex1..texN (not tex0); linear only"
        fixed:
          interpolation: {value: linear, reason: "Lux 1.x bands interpolate linearly (textures/band.h)"}
        params:
          "@datatype": {canonical: ~}
          amount: {canonical: amount, type: float_texture, default: 0}
          offsets: {canonical: [offsets, values], type: floats, converter: luxrender.textures.lux_band_in, args: [tex1, tex2, tex3, tex4, tex5, tex6, tex7, tex8, tex9, tex10, tex11, tex12, tex13, tex14, tex15, tex16],
                    note: "up to 16 entries are read; a texture entry is not evaluated"}
          tex1: {canonical: ~, type: spectrum}
          tex2: {canonical: ~, type: spectrum}
          tex3: {canonical: ~, type: spectrum}
          tex4: {canonical: ~, type: spectrum}
          tex5: {canonical: ~, type: spectrum}
          tex6: {canonical: ~, type: spectrum}
          tex7: {canonical: ~, type: spectrum}
          tex8: {canonical: ~, type: spectrum}
          tex9: {canonical: ~, type: spectrum}
          tex10: {canonical: ~, type: spectrum}
          tex11: {canonical: ~, type: spectrum}
          tex12: {canonical: ~, type: spectrum}
          tex13: {canonical: ~, type: spectrum}
          tex14: {canonical: ~, type: spectrum}
          tex15: {canonical: ~, type: spectrum}
          tex16: {canonical: ~, type: spectrum}
      - native: fbm
        canonical: fbm
        params: &lux_noise
          "@datatype": {canonical: ~}
          "@transform": &lux_texspace {canonical: to_world, type: matrix, note: "texture space of a 3D texture: the CTM at Texture"}
          octaves: {canonical: octaves, type: integer, default: 8}
          roughness: {canonical: roughness, type: float, default: 0.5}
          coordinates: &lux_coords {canonical: mapping, type: string, default: global,
                                    note: "3D coordinates global (default), local, uv, globalnormal, localnormal (Lux core/texture.cpp)"}
          scale: &lux_place {drop: "3D texture placement (scale, rotate, translate) is not converted; the CTM is"}
          rotate: *lux_place
          translate: *lux_place
      - {native: wrinkled, canonical: wrinkled, params: *lux_noise}
      - native: windy
        canonical: windy
        params:
          "@datatype": {canonical: ~}
          "@transform": *lux_texspace
          coordinates: *lux_coords
          scale: *lux_place
          rotate: *lux_place
          translate: *lux_place
      - native: marble
        canonical: marble
        params:
          "@datatype": {canonical: ~}
          "@transform": *lux_texspace
          octaves: {canonical: octaves, type: integer, default: 8}
          roughness: {canonical: roughness, type: float, default: 0.5}
          scale: {canonical: scale, type: float, default: 1, note: "marble's own scale (a float); the placement vector of the same name is not told apart"}
          variation: {canonical: variation, type: float, default: 0.2}
          coordinates: *lux_coords
          rotate: *lux_place
          translate: *lux_place
      - native: dots
        canonical: dots
        params:
          "@datatype": {canonical: ~}
          inside: {canonical: inside, type: spectrum, default: 1}
          outside: {canonical: outside, type: spectrum, default: 0}
          mapping: {canonical: mapping, type: string, default: uv}
          uscale: {canonical: uscale, type: float, default: 1}
          vscale: {canonical: vscale, type: float, default: 1}
          udelta: {canonical: uoffset, type: float, default: 0}
          vdelta: {canonical: voffset, type: float, default: 0}
      - native: brick
        canonical: brick
        params:
          "@datatype": {canonical: ~}
          "@transform": *lux_texspace
          bricktex: {canonical: brick, type: spectrum, default: [1, 1, 1]}
          mortartex: {canonical: mortar, type: spectrum, default: [0.2, 0.2, 0.2]}
          brickmodtex: {canonical: modulation, type: spectrum, default: [1, 1, 1]}
          brickbond: {canonical: bond, type: string, default: running}
          brickwidth: {canonical: width, type: float, default: 0.3}
          brickheight: {canonical: height, type: float, default: 0.1}
          brickdepth: {canonical: depth, type: float, default: 0.15}
          mortarsize: {canonical: mortar_size, type: float, default: 0.01}
          brickrun: {canonical: run, type: float, default: 0.75}
          brickbevel: {drop: "the brick bevel is not converted"}
          coordinates: *lux_coords
          scale: *lux_place
          rotate: *lux_place
          translate: *lux_place
        ignore: {modulation_bias: "LuxCore only"}
      # Lux's harlequin colours each primitive from a palette of 31 colours, (RadicalInverse(3i + 1, 2),
      # RadicalInverse(3i + 1, 3), RadicalInverse(3i + 1, 5)) for i < 31, picked by the primitive's address
      # (LuxRender/Lux textures/harlequin.h, HarlequinTexture). No other format has it: the palette's mean, the
      # value Lux's own Y() and Filter() average over, is the constant it becomes.
      - native: harlequin
        canonical: constant
        export: false
        approximate: "Lux's harlequin gives each primitive a colour of a 31-colour palette (textures/harlequin.h); the palette's mean colour instead"
        params:
          "@datatype": {canonical: ~}
        fixed:
          value: {value: {rgb: [0.49243951612903225, 0.48559670781893, 0.479483870967742]}}
    unknown:
      reason: "this Lux texture type (a Blender procedural or spectral data) is not converted yet; parameters using it take their default (reported)"
  medium:
    rules:
      - native: homogeneous
        canonical: homogeneous
        fixed:
          scale: {value: 1}
        params:
          "@transform": {canonical: ~}
          sigma_a: {canonical: sigma_a, type: spectrum, default: 0, converter: luxrender.values.sigma, export_args: [scale]}
          sigma_s: {canonical: sigma_s, type: spectrum, default: 0, converter: luxrender.values.sigma, export_args: [scale]}
          g: {canonical: g, type: spectrum, default: 0, converter: luxrender.values.mean, note: "Lux's g is a colour; its mean"}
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
