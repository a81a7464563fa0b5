# pbrt-v3 shapes and instances (mmp/pbrt-v3 src/shapes/*.cpp).
format: pbrt-v3
classes:
  shape:
    rules:
      - native: sphere
        canonical: sphere
        params: &quadric_common
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          "@reverse_orientation": {canonical: flip_normals, default: false}
          radius: {canonical: radius, type: float, default: 1}
          zmin: {canonical: z_min, type: float}
          zmax: {canonical: z_max, type: float}
          phimax: {canonical: phi_max, type: float, default: 360}
          alpha: {canonical: alpha, type: float_texture}
          shadowalpha: {canonical: shadow_alpha, type: float_texture}
      - native: cylinder
        canonical: cylinder
        params:
          <<: *quadric_common
          zmin: {canonical: z_min, type: float, default: -1}
          zmax: {canonical: z_max, type: float, default: 1}
      - native: disk
        canonical: disk
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          "@reverse_orientation": {canonical: flip_normals, default: false}
          height: {canonical: height, type: float, default: 0}
          radius: {canonical: radius, type: float, default: 1}
          innerradius: {canonical: inner_radius, type: float, default: 0}
          phimax: {canonical: phi_max, type: float, default: 360}
      - native: trianglemesh
        canonical: trianglemesh
        export_when: "not has_indices or 3 * len(indices) < 500"
        note: "bigger meshes go to PLY files, as pbrt-v4's --toply does (500 or more indices)"
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          indices: {canonical: indices, type: integers, converter: common.values.rows3, note: "canonical meshes are N x 3 / N x 2 arrays"}
          P: {canonical: positions, type: point, converter: common.values.rows3}
          N: {canonical: normals, type: normal, converter: common.values.rows3}
          S: {canonical: tangents, type: vector, converter: common.values.rows3}
          uv: {canonical: uvs, type: floats, converter: common.values.rows2}
          st: {canonical: uvs, type: floats, export: false, converter: common.values.rows2}
          faceIndices: {canonical: face_indices, type: integers}
          alpha: {canonical: alpha, type: float_texture}
          shadowalpha: {canonical: shadow_alpha, type: float_texture}
          discarddegenerateUVs: {drop: "a v3 loader option with no counterpart"}
          "@flat_shading": {canonical: face_normals, type: bool, default: false, converter: common.shading.pbrt_flat_shading,
                            args: [N], export_args: [normals],
                            note: "pbrt shades a mesh without N flat; Mitsuba would smooth it (transpiler/converters/common/shading.py)"}
          "@reverse_orientation": {canonical: flip_normals, default: false, converter: common.shape.pbrt_mesh_orientation,
                                   args: ["@transform", N], note: "after N: a mirrored mesh without N faces the other way"}
      - native: plymesh
        canonical: plymesh
        export_when: "uv_origin == 'bottom' or not has_uv_origin"
        fixed:
          uv_origin: {value: bottom, note: "pbrt puts uv (0,0) at the image's bottom-left (src/textures/imagemap.cpp flips the image in y)"}
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          filename: {canonical: filename, type: file}
          "@reverse_orientation": {canonical: flip_normals, default: false, converter: common.shape.pbrt_ply_orientation,
                                   args: ["@transform", filename]}
          alpha: {canonical: alpha, type: float_texture}
          shadowalpha: {canonical: shadow_alpha, type: float_texture}
      - native: loopsubdiv
        canonical: loopsubdiv
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          "@reverse_orientation": {canonical: flip_normals, default: false}
          levels: {canonical: levels, type: integer, default: 3}
          nlevels: {canonical: levels, type: integer, export: false}
          indices: {canonical: indices, type: integers, converter: common.values.rows3}
          P: {canonical: positions, type: point, converter: common.values.rows3}
      - native: cone
        canonical: cone
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          "@reverse_orientation": {canonical: flip_normals, default: false}
          radius: {canonical: radius, type: float, default: 1}
          height: {canonical: height, type: float, default: 1}
          phimax: {canonical: phi_max, type: float, default: 360}
      - native: paraboloid
        canonical: paraboloid
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          "@reverse_orientation": {canonical: flip_normals, default: false}
          radius: {canonical: radius, type: float, default: 1}
          zmin: {canonical: z_min, type: float, default: 0}
          zmax: {canonical: z_max, type: float, default: 1}
          phimax: {canonical: phi_max, type: float, default: 360}
      - native: hyperboloid
        canonical: hyperboloid
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          "@reverse_orientation": {canonical: flip_normals, default: false}
          p1: {canonical: p1, type: point, default: [0, 0, 0]}
          p2: {canonical: p2, type: point, default: [1, 1, 1]}
          phimax: {canonical: phi_max, type: float, default: 360}
      - native: heightfield
        drop: "height fields are not converted yet"
      - native: nurbs
        drop: "NURBS are not converted yet"
      - native: curve
        drop: "curves are not converted yet"
    fallbacks:
      trianglemesh: {exact: true, converter: fallbacks.shapes.mesh_to_ply_bottom, reason: "an inline mesh of 500 or more indices is written as a binary PLY file"}
      plymesh: {exact: true, converter: fallbacks.shapes.file_to_ply_bottom, reason: "the PLY's uvs count v from the image top; rewritten with pbrt's bottom-left origin"}
      objmesh: {exact: true, converter: fallbacks.shapes.file_to_ply_bottom, reason: "pbrt-v3 reads no OBJ; its groups written as one binary PLY"}
      wo3mesh: {exact: true, converter: fallbacks.shapes.file_to_ply_bottom, reason: "pbrt-v3 reads no .wo3; written as a binary PLY"}
      serialized: {exact: true, converter: fallbacks.shapes.file_to_ply_bottom, reason: "pbrt-v3 reads no Mitsuba .serialized; written as a binary PLY"}
      rectangle: {exact: true, converter: fallbacks.shapes.rectangle_to_mesh, reason: "pbrt-v3 has no rectangle; two triangles (exact)"}
      cube: {exact: true, converter: fallbacks.shapes.cube_to_mesh, reason: "pbrt-v3 has no cube; twelve triangles (exact)"}
  instance:
    rules:
      - native: instance
        canonical: instance
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          name: {canonical: object, type: string}
