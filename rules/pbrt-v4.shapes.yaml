# pbrt-v4 shapes and instances (mmp/pbrt-v4 src/pbrt/shapes.cpp). v4 has no cone, paraboloid,
# hyperboloid, heightfield or nurbs; `alpha` (float or float texture, stochastic) works on any shape.
format: pbrt-v4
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
        ignore: &noshadowalpha {shadow_alpha: "pbrt-v4 has no separate shadow alpha; alpha cuts shadows too"}
      - native: cylinder
        canonical: cylinder
        params:
          <<: *quadric_common
          zmin: {canonical: z_min, type: float, default: -1}
          zmax: {canonical: z_max, type: float, default: 1}
        ignore: *noshadowalpha
      - native: disk
        canonical: disk
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          "@reverse_orientation": {canonical: flip_normals, default: false}
          height: {canonical: height, type: float, default: 0}
          radius: {canonical: radius, type: float, default: 1}
          innerradius: {canonical: inner_radius, type: float, default: 0}
          phimax: {canonical: phi_max, type: float, default: 360}
          alpha: {canonical: alpha, type: float_texture}
        ignore: *noshadowalpha
      - native: trianglemesh
        canonical: trianglemesh
        export_when: "not has_indices or 3 * len(indices) < 500"
        note: "bigger meshes go to PLY files, as pbrt-v4's --toply does (500 or more indices)"
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          indices: {canonical: indices, type: integers, converter: common.values.rows3, note: "may be omitted for one triangle"}
          P: {canonical: positions, type: point, converter: common.values.rows3}
          N: {canonical: normals, type: normal, converter: common.values.rows3}
          S: {canonical: tangents, type: vector, converter: common.values.rows3}
          uv: {canonical: uvs, type: point2, converter: common.values.rows2, note: "v4 takes only point2 uv (shapes.cpp TriangleMesh)"}
          faceIndices: {canonical: face_indices, type: integers}
          alpha: {canonical: alpha, type: float_texture}
          "@flat_shading": {canonical: face_normals, type: bool, default: false, converter: common.shading.pbrt_flat_shading,
                            args: [N], export_args: [normals],
                            note: "pbrt shades a mesh without N flat; Mitsuba would smooth it (transpiler/converters/common/shading.py)"}
          "@reverse_orientation": {canonical: flip_normals, default: false, converter: common.shape.pbrt_mesh_orientation,
                                   args: ["@transform", N], note: "after N: a mirrored mesh without N faces the other way (util/mesh.cpp TriangleMesh transformSwapsHandedness)"}
        ignore: *noshadowalpha
      - native: bilinearmesh
        canonical: trianglemesh
        export: false
        note: "each patch p00 p10 p01 p11 becomes the triangles (p00 p10 p11), (p00 p11 p01) (meshio/bilinear.py)"
        approximate: "bilinear patches are split into two triangles each (exact for planar patches)"
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          indices: {canonical: indices, type: integers, default: [0, 1, 2, 3], converter: pbrt_v4.core.pbrt4_bilinear_indices}
          P: {canonical: positions, type: point, converter: common.values.rows3}
          N: {canonical: normals, type: normal, converter: common.values.rows3}
          uv: {canonical: uvs, type: point2, converter: common.values.rows2}
          faceIndices: {drop: "per-patch face indices are not kept when patches become triangles"}
          emissionfilename: {drop: "image-textured emission is not converted"}
          alpha: {canonical: alpha, type: float_texture}
          "@reverse_orientation": {canonical: flip_normals, default: false, converter: common.shape.pbrt_mesh_orientation,
                                   args: ["@transform", N]}
      - native: plymesh
        canonical: plymesh
        export_when: "uv_origin == 'bottom' or not has_uv_origin"
        fixed:
          uv_origin: {value: bottom, note: "pbrt puts uv (0,0) at the image's bottom-left (src/pbrt/textures.h ImageTexture Evaluate: st[1] = 1 - st[1])"}
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          filename: {canonical: filename, type: file}
          "@reverse_orientation": {canonical: flip_normals, default: false, converter: common.shape.pbrt_ply_orientation,
                                   args: ["@transform", filename]}
          alpha: {canonical: alpha, type: float_texture}
          displacement: {drop: "true displacement is not converted"}
          edgelength: {drop: "the displacement edge length is not converted"}
        ignore: *noshadowalpha
      - native: loopsubdiv
        canonical: loopsubdiv
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          "@reverse_orientation": {canonical: flip_normals, default: false}
          levels: {canonical: levels, type: integer, default: 3}
          indices: {canonical: indices, type: integers, converter: common.values.rows3}
          P: {canonical: positions, type: point, converter: common.values.rows3}
          scheme: {drop: "pbrt-v4 reads the subdivision scheme but only implements Loop"}
      - native: curve
        drop: "curves are not converted yet"
        note: "parameters pbrt-v4 reads (shapes.cpp Curve::Create), listed for pbrt4_check"
        params:
          P: {drop: "not converted", type: point}
          basis: {drop: "not converted", type: string}
          degree: {drop: "not converted", type: integer}
          type: {drop: "not converted", type: string}
          width: {drop: "not converted", type: float}
          width0: {drop: "not converted", type: float}
          width1: {drop: "not converted", type: float}
          N: {drop: "not converted", type: normal}
          splitdepth: {drop: "not converted", type: integer}
          alpha: {drop: "not converted", type: float_texture}
    fallbacks:
      trianglemesh: {exact: true, converter: fallbacks.shapes.mesh_to_ply_bottom, reason: "an inline mesh of 500 or more indices is written as a binary PLY file"}
      plymesh: {exact: true, converter: fallbacks.shapes.file_to_ply_bottom, reason: "the PLY's uvs count v from the image top; rewritten with pbrt's bottom-left origin"}
      objmesh: {exact: true, converter: fallbacks.shapes.file_to_ply_bottom, reason: "pbrt-v4 reads no OBJ; its groups written as one binary PLY"}
      wo3mesh: {exact: true, converter: fallbacks.shapes.file_to_ply_bottom, reason: "pbrt-v4 reads no .wo3; written as a binary PLY"}
      serialized: {exact: true, converter: fallbacks.shapes.file_to_ply_bottom, reason: "pbrt-v4 reads no Mitsuba .serialized; written as a binary PLY"}
      rectangle: {exact: true, converter: fallbacks.shapes.rectangle_to_mesh, reason: "pbrt-v4 has no rectangle; two triangles (exact)"}
      cube: {exact: true, converter: fallbacks.shapes.cube_to_mesh, reason: "pbrt-v4 has no cube; twelve triangles (exact)"}
      cone: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "pbrt-v4 has no cone; tessellated"}
      paraboloid: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "pbrt-v4 has no paraboloid; tessellated"}
      hyperboloid: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "pbrt-v4 has no hyperboloid; tessellated"}
  instance:
    rules:
      - native: instance
        canonical: instance
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          name: {canonical: object, type: string}
