# LuxCore shapes/objects (LuxCoreRender/LuxCore src/slg/scene/parseshapes.cpp, parseobjects.cpp), textures
# (parsetextures.cpp) and volumes (parsevolumes.cpp). An object is one shape node (the reader joins the
# object with its shape definition; @transform = object x shape transformation, local to world).
format: luxcore
classes:
  shape:
    rules:
      - native: mesh
        canonical: plymesh
        export_when: "st_uvs == True"
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          ply: {canonical: filename, type: file,
                note: "uvs are read from s/t properties only (src/luxrays/core/exttrianglemeshfile.cpp)"}
          "@flat_shading": {canonical: face_normals, type: bool, default: false, converter: luxcore.values.ply_flat_shading,
                            args: [ply], export_args: [filename],
                            note: "LuxCore shades a PLY without normals flat; Mitsuba would smooth it (transpiler/converters/common/shading.py)"}
          appliedtransformation: {drop: "a record of a baked transformation"}
          id: {drop: "object ids are not converted"}
          camerainvisible: {drop: "camera visibility is not converted"}
        fixed:
          uv_origin: {value: top, reason: "LuxCore's uv (0, 0) is the image's top-left (src/slg/imagemap/imagemap.cpp GetTexel)"}
          flip_normals: {value: false, reason: "LuxCore has no normal flip; the mesh is written as it is"}
        ignore: {st_uvs: "set by the mesh fallback"}
      - native: inlinedmesh
        canonical: trianglemesh
        export: false
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          vertices: {canonical: positions, type: floats, converter: luxcore.values.rows3}
          faces: {canonical: indices, type: integers, converter: luxcore.values.rows3_int}
          normals: {canonical: normals, type: floats, converter: luxcore.values.rows3}
          uvs: {canonical: uvs, type: floats, converter: luxcore.values.uvs_top}
          id: {drop: "object ids are not converted"}
        fixed:
          flip_normals: {value: false}
    fallbacks:
      trianglemesh: {exact: true, converter: fallbacks.shapes.mesh_to_luxcore_ply, reason: "LuxCore reads meshes from PLY files; written as binary PLY with s/t uvs, v = 0 at the top"}
      plymesh: {exact: true, converter: fallbacks.shapes.mesh_to_luxcore_ply, reason: "the PLY is rewritten with LuxCore's s/t uvs and top-row v origin"}
      objmesh: {exact: true, converter: fallbacks.shapes.mesh_to_luxcore_ply, reason: "LuxCore reads meshes from PLY files only; written as binary PLY"}
      wo3mesh: {exact: true, converter: fallbacks.shapes.mesh_to_luxcore_ply, reason: "LuxCore reads meshes from PLY files only; written as binary PLY"}
      serialized: {exact: true, converter: fallbacks.shapes.mesh_to_luxcore_ply, reason: "LuxCore reads meshes from PLY files only; written as binary PLY"}
      rectangle: {exact: true, converter: fallbacks.shapes.rectangle_to_mesh, reason: "LuxCore has no analytic shapes; the rectangle's two triangles"}
      cube: {exact: true, converter: fallbacks.shapes.cube_to_mesh, reason: "LuxCore has no analytic shapes; the cube's twelve triangles"}
      sphere: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "LuxCore has no analytic shapes; tessellated"}
      cylinder: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "LuxCore has no analytic shapes; tessellated"}
      disk: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "LuxCore has no analytic shapes; tessellated"}
      cone: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "LuxCore has no analytic shapes; tessellated"}
      paraboloid: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "LuxCore has no analytic shapes; tessellated"}
      hyperboloid: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "LuxCore has no analytic shapes; tessellated"}
      loopsubdiv: {converter: fallbacks.shapes.loopsubdiv_to_mesh, reason: "subdivision is not converted; the control mesh"}
    unknown:
      reason: "this LuxCore shape is not converted"
  texture:
    rules:
      - native: imagemap
        canonical: bitmap
        params:
          file: {canonical: filename, type: image}
          gamma: {canonical: gamma, type: float, default: 2.2, converter: luxcore.values.gamma,
                  note: "a pure power law on every image, EXR and HDR too (include/slg/imagemap/imagemap.h; default 2.2, src/slg/core/colorspace.cpp): written always"}
          gain: {canonical: scale, type: float, default: 1}
          wrap: {canonical: wrap, type: string, default: repeat, converter: luxcore.values.wrap_mode}
          filter: {canonical: filter, type: string, default: linear, converter: luxcore.values.filter_mode}
          mapping.type: {canonical: mapping, type: string, default: uvmapping2d, converter: luxcore.values.mapping}
          mapping.uvscale: {canonical: [uscale, vscale], type: floats, default: [1, 1], converter: luxcore.values.pair}
          mapping.uvdelta: {canonical: [uoffset, voffset], type: floats, default: [0, 0], converter: luxcore.values.pair_delta_in}
          mapping.rotation: {drop: "uv rotation is not converted"}
          mapping.uvindex: {drop: "extra uv sets are not converted"}
          storage: {drop: "an image storage option"}
          channel: {drop: "channel selection is not converted"}
          colorspace: {drop: "colour-space options other than gamma are not converted"}
          randomizedtiling.enable: {drop: "randomized tiling is not converted"}
        ignore: {max_anisotropy: "no counterpart", wrap_v: "one wrap mode for both axes"}
      - native: constfloat1
        canonical: constant
        export_when: "value == gray(value)"
        params:
          value: {canonical: value, type: float, default: 1, converter: luxcore.values.float_value}
      - native: constfloat3
        canonical: constant
        params:
          value: {canonical: value, type: spectrum, default: 1}
      - native: checkerboard2d
        canonical: checkerboard
        export_when: "dimension == 2 or not has_dimension"
        params:
          texture1: {canonical: color0, type: spectrum, default: 1}
          texture2: {canonical: color1, type: spectrum, default: 0}
          mapping.type: {canonical: mapping, type: string, default: uvmapping2d, converter: luxcore.values.mapping}
          mapping.uvscale: {canonical: [uscale, vscale], type: floats, default: [1, 1], converter: luxcore.values.checker_scale,
                            note: "LuxCore's checks are 1 uv wide, canonical ones 0.5"}
          mapping.uvdelta: {canonical: [uoffset, voffset], type: floats, default: [0, 0], converter: luxcore.values.pair_delta_in}
          mapping.rotation: {drop: "uv rotation is not converted"}
        fixed:
          dimension: {value: 2}
      - native: checkerboard3d
        canonical: checkerboard
        export_when: "dimension == 3"
        params:
          texture1: {canonical: color0, type: spectrum, default: 1}
          texture2: {canonical: color1, type: spectrum, default: 0}
          mapping.type: {drop: "3D texture mappings are not converted"}
          mapping.transformation: {drop: "3D texture mappings are not converted"}
        fixed:
          dimension: {value: 3}
        ignore: {mapping: "3D checks use the global mapping", uscale: "", vscale: "", uoffset: "", voffset: ""}
      - native: scale
        canonical: scale
        params:
          texture1: {canonical: value, type: spectrum, default: 1}
          texture2: {canonical: scale, type: spectrum, default: 1}
      - native: mix
        canonical: mix
        params:
          amount: {canonical: amount, type: float_texture, default: 0.5}
          texture1: {canonical: color0, type: spectrum, default: 0}
          texture2: {canonical: color1, type: spectrum, default: 1}
      - native: blackbody
        canonical: constant
        export: false
        approximate: "LuxCore's blackbody texture is scaled by its own normalisation, not the canonical Planck radiance"
        params:
          temperature: {canonical: value, type: float, default: 6500, converter: luxcore.values.blackbody}
          normalize: {drop: "the normalisation flag is not converted"}
      - native: band
        canonical: band
        note: "a colour ramp over amount in [0, 1] (src/slg/textures/band.cpp); up to 16 offsetN/valueN pairs are read"
        params:
          amount: {canonical: amount, type: float_texture, default: 0.5}
          interpolation: {canonical: [interpolation, offsets, values], type: string, default: linear, converter: luxcore.textures.band_in,
                          args: [offset0, value0, offset1, value1, offset2, value2, offset3, value3, offset4, value4, offset5, value5, offset6, value6, offset7, value7, offset8, value8, offset9, value9, offset10, value10, offset11, value11, offset12, value12, offset13, value13, offset14, value14, offset15, value15],
                          note: "offsetN/valueN from N = 0 until an offset is missing (parsetextures.cpp); export writes them back"}
          offset0: {canonical: ~, type: float}
          value0: {canonical: ~, type: spectrum}
          offset1: {canonical: ~, type: float}
          value1: {canonical: ~, type: spectrum}
          offset2: {canonical: ~, type: float}
          value2: {canonical: ~, type: spectrum}
          offset3: {canonical: ~, type: float}
          value3: {canonical: ~, type: spectrum}
          offset4: {canonical: ~, type: float}
          value4: {canonical: ~, type: spectrum}
          offset5: {canonical: ~, type: float}
          value5: {canonical: ~, type: spectrum}
          offset6: {canonical: ~, type: float}
          value6: {canonical: ~, type: spectrum}
          offset7: {canonical: ~, type: float}
          value7: {canonical: ~, type: spectrum}
          offset8: {canonical: ~, type: float}
          value8: {canonical: ~, type: spectrum}
          offset9: {canonical: ~, type: float}
          value9: {canonical: ~, type: spectrum}
          offset10: {canonical: ~, type: float}
          value10: {canonical: ~, type: spectrum}
          offset11: {canonical: ~, type: float}
          value11: {canonical: ~, type: spectrum}
          offset12: {canonical: ~, type: float}
          value12: {canonical: ~, type: spectrum}
          offset13: {canonical: ~, type: float}
          value13: {canonical: ~, type: spectrum}
          offset14: {canonical: ~, type: float}
          value14: {canonical: ~, type: spectrum}
          offset15: {canonical: ~, type: float}
          value15: {canonical: ~, type: spectrum}
      - native: fbm
        canonical: fbm
        params: &noise
          octaves: {canonical: octaves, type: integer, default: 8}
          roughness: {canonical: roughness, type: float, default: 0.5}
          mapping.type: &map3 {canonical: mapping, type: string, default: uvmapping3d, converter: luxcore.textures.mapping3d,
                                note: "3D mappings (parsetextures.cpp CreateTextureMapping3D)"}
          mapping.transformation: &map3t {canonical: to_world, type: floats, converter: luxcore.textures.texture_to_world,
                                          note: "world (or uv / local) to texture space; canonical to_world is its inverse"}
          mapping.uvindex: &uvindex {drop: "extra uv sets are not converted"}
      - {native: wrinkled, canonical: wrinkled, params: *noise}
      - native: windy
        canonical: windy
        params:
          mapping.type: *map3
          mapping.transformation: *map3t
          mapping.uvindex: *uvindex
      - native: marble
        canonical: marble
        params:
          octaves: {canonical: octaves, type: integer, default: 8}
          roughness: {canonical: roughness, type: float, default: 0.5}
          scale: {canonical: scale, type: float, default: 1}
          variation: {canonical: variation, type: float, default: 0.2}
          mapping.type: *map3
          mapping.transformation: *map3t
          mapping.uvindex: *uvindex
      - native: dots
        canonical: dots
        params:
          inside: {canonical: inside, type: spectrum, default: 1}
          outside: {canonical: outside, type: spectrum, default: 0}
          mapping.type: {canonical: mapping, type: string, default: uvmapping2d, converter: luxcore.values.mapping}
          mapping.uvscale: {canonical: [uscale, vscale], type: floats, default: [1, 1], converter: luxcore.values.pair}
          mapping.uvdelta: {canonical: [uoffset, voffset], type: floats, default: [0, 0], converter: luxcore.values.pair_delta_in}
          mapping.rotation: {drop: "uv rotation is not converted"}
          mapping.uvindex: *uvindex
      - native: brick
        canonical: brick
        params:
          bricktex: {canonical: brick, type: spectrum, default: [1, 1, 1]}
          mortartex: {canonical: mortar, type: spectrum, default: [0.2, 0.2, 0.2]}
          brickmodtex: {canonical: modulation, type: spectrum, default: [1, 1, 1]}
          brickmodbias: {canonical: modulation_bias, type: float, default: 0}
          brickbond: {canonical: bond, type: string, default: running}
          brickwidth: {canonical: width, type: float, default: 0.3}
          brickheight: {canonical: height, type: float, default: 0.1}
          brickdepth: {canonical: depth, type: float, default: 0.15}
          mortarsize: {canonical: mortar_size, type: float, default: 0.01}
          brickrun: {canonical: run, type: float, default: 0.75}
          mapping.type: *map3
          mapping.transformation: *map3t
          mapping.uvindex: *uvindex
      - native: fresnelpreset
        drop: &unused_fresnel "a fresnel texture becomes the eta and k of the metal2 that names it; no material names this one"
      - {native: fresnelconst, drop: *unused_fresnel}
      - {native: fresnelcolor, drop: *unused_fresnel}
      - {native: fresnelsopra, drop: *unused_fresnel}
      - {native: fresnelluxpop, drop: *unused_fresnel}
      - {native: fresnelcauchy, drop: *unused_fresnel}
      - {native: fresnelabbe, drop: *unused_fresnel}
    unknown:
      reason: "this LuxCore texture (a Blender procedural or a node texture) has no canonical counterpart; parameters using it take their default (reported)"
  medium:
    rules:
      - native: clear
        canonical: homogeneous
        export_when: "sigma_s == 0"
        params:
          absorption: {canonical: sigma_a, type: spectrum, default: 0, converter: luxcore.values.scaled_sigma}
          ior: {drop: "a volume's IOR is given to the glass materials that use it (reader)"}
          priority: {drop: "volume priorities are not converted"}
          emission: {drop: "volume emission is not converted"}
          id: {drop: "no counterpart"}
        fixed:
          sigma_s: {value: 0}
          g: {value: 0}
        ignore: {scale: "folded into the coefficients"}
      - native: homogeneous
        canonical: homogeneous
        when: "has_multiscattering and multiscattering in (1, 'true', '1', true)"
        note: "multiscattering is written on: without it LuxCore lets a path scatter only once in the volume
               (LuxCoreRender/LuxCore src/slg/volumes/homogenous.cpp HomogeneousVolume::Scatter, scatterAllowed),
               where pbrt and Mitsuba scatter at every order"
        params:
          absorption: {canonical: sigma_a, type: spectrum, default: 0, converter: luxcore.values.scaled_sigma, export_args: [scale]}
          scattering: {canonical: sigma_s, type: spectrum, default: 0, converter: luxcore.values.scaled_sigma, export_args: [scale]}
          asymmetry: {canonical: g, type: spectrum, default: 0, converter: luxcore.values.mean}
          multiscattering: {canonical: ~, type: bool, export_value: true}
          ior: {drop: "a volume's IOR is given to the glass materials that use it (reader)"}
          priority: {drop: "volume priorities are not converted"}
          emission: {drop: "volume emission is not converted"}
          id: {drop: "no counterpart"}
        ignore: {scale: "folded into absorption and scattering", emission: "volume emission is not converted",
                 preset: "no counterpart"}
      - native: homogeneous
        canonical: homogeneous
        export: false
        approximate: "LuxCore lets a path scatter only once in a volume whose multiscattering is off, its default
                      (src/slg/scene/parsevolumes.cpp; src/slg/volumes/homogenous.cpp HomogeneousVolume::Scatter);
                      the medium scatters at every order, so multiply scattered light is added"
        params:
          absorption: {canonical: sigma_a, type: spectrum, default: 0, converter: luxcore.values.scaled_sigma}
          scattering: {canonical: sigma_s, type: spectrum, default: 0, converter: luxcore.values.scaled_sigma}
          asymmetry: {canonical: g, type: spectrum, default: 0, converter: luxcore.values.mean}
          multiscattering: {drop: "single scattering, stated on the volume"}
          ior: {drop: "a volume's IOR is given to the glass materials that use it (reader)"}
          priority: {drop: "volume priorities are not converted"}
          emission: {drop: "volume emission is not converted"}
          id: {drop: "no counterpart"}
        ignore: {scale: "folded into absorption and scattering", emission: "volume emission is not converted",
                 preset: "no counterpart"}
      - native: heterogeneous
        canonical: homogeneous
        export: false
        approximate: "the density texture is not converted; the volume's coefficients as a homogeneous medium (which
                      scatters at every order, where LuxCore lets a path scatter once unless multiscattering is on:
                      src/slg/volumes/heterogenous.cpp HeterogeneousVolume::Scatter)"
        params:
          absorption: {canonical: sigma_a, type: spectrum, default: 0, converter: luxcore.values.scaled_sigma}
          scattering: {canonical: sigma_s, type: spectrum, default: 0, converter: luxcore.values.scaled_sigma}
          asymmetry: {canonical: g, type: spectrum, default: 0, converter: luxcore.values.mean}
          steps.size: {drop: "ray marching steps are not converted"}
          steps.maxcount: {drop: "ray marching steps are not converted"}
          multiscattering: {drop: "no counterpart"}
          ior: {drop: "a volume's IOR is given to the glass materials that use it (reader)"}
          priority: {drop: "volume priorities are not converted"}
          id: {drop: "no counterpart"}
    unknown:
      reason: "this LuxCore volume type is not converted"
