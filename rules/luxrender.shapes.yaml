# LuxRender 1.x shapes and instances (LuxRender/Lux shapes/*.cpp). Quadrics are pbrt's; meshes take
# `triindices` (or `indices`) and `quadindices`; uv (0,0) is the image's top-left (textures/imagemap.cpp), so
# inline uvs are flipped into the canonical bottom-left origin and PLY files keep uv_origin top.
format: luxrender
classes:
  shape:
    rules:
      - native: sphere
        canonical: sphere
        params: &quadric
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          "@reverse_orientation": {canonical: flip_normals, default: false}
          radius: {canonical: radius, type: float, default: 1}
          zmin: {canonical: z_min, type: float}
          zmax: {canonical: z_max, type: float}
          phimax: {canonical: phi_max, type: float, default: 360}
          name: {drop: "object names are not kept"}
        ignore: {alpha: "Lux quadrics have no alpha", shadow_alpha: "Lux quadrics have no alpha"}
      - native: cylinder
        canonical: cylinder
        params:
          <<: *quadric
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
          name: {drop: "object names are not kept"}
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
      - native: trianglemesh
        canonical: trianglemesh
        export_when: "not has_indices or 3 * len(indices) < 500"
        note: "bigger meshes go to PLY files (500 or more indices), as for pbrt"
        params: &mesh
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          indices: {canonical: indices, type: integers, converter: common.values.rows3, import: false}
          triindices: {canonical: indices, type: integers, default: [], converter: luxrender.values.mesh_indices, args: [indices, quadindices],
                       export: false, note: "triindices (or indices) plus quadindices split in two"}
          quadindices: {canonical: ~, type: integers}
          P: {canonical: positions, type: point, converter: common.values.rows3}
          N: {canonical: normals, type: normal, converter: common.values.rows3}
          uv: {canonical: uvs, type: floats, converter: luxrender.values.uv_flip, note: "Lux t = 0 is the image's top row"}
          st: {canonical: uvs, type: floats, converter: luxrender.values.uv_flip, export: false}
          "@reverse_orientation": {canonical: flip_normals, default: false, converter: common.shape.pbrt_mesh_orientation,
                                   args: ["@transform", N], note: "Lux keeps pbrt's orientation rules (shapes/mesh.cpp)"}
          C: {drop: "vertex colours are not converted"}
          A: {drop: "vertex alpha is not converted"}
          tritype: {drop: "the triangle intersection type is an implementation choice"}
          quadtype: {drop: "the quad intersection type is an implementation choice"}
          acceltype: {drop: "the mesh accelerator is an implementation choice"}
          subdivscheme: {drop: "subdivision is not converted"}
          nsubdivlevels: {drop: "subdivision is not converted"}
          displacementmap: {drop: "displacement is not converted"}
          dmscale: {drop: "displacement is not converted"}
          dmoffset: {drop: "displacement is not converted"}
          dmnormalsmooth: {drop: "displacement is not converted"}
          dmsharpboundary: {drop: "displacement is not converted"}
          dmnormalsplit: {drop: "displacement is not converted"}
          generatetangents: {drop: "tangent generation is not converted"}
          name: {drop: "object names are not kept"}
        ignore: {tangents: "Lux meshes take no tangents", face_indices: "no counterpart", alpha: "no counterpart", shadow_alpha: "no counterpart"}
      - {native: mesh, canonical: trianglemesh, export: false, params: *mesh}
      - {native: waldtrianglemesh, canonical: trianglemesh, export: false, params: *mesh}
      - {native: barytrianglemesh, canonical: trianglemesh, export: false, params: *mesh}
      - native: plymesh
        canonical: plymesh
        export_when: "uv_origin == 'top'"
        fixed:
          uv_origin: {value: top, note: "Lux puts uv (0,0) at the image's top-left (Lux textures/imagemap.cpp)"}
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          filename: {canonical: filename, type: file}
          "@reverse_orientation": {canonical: flip_normals, default: false, converter: common.shape.pbrt_ply_orientation,
                                   args: ["@transform", filename]}
          smooth: {drop: "normal smoothing of PLY meshes is not converted"}
          subdivscheme: {drop: "subdivision is not converted"}
          nsubdivlevels: {drop: "subdivision is not converted"}
          displacementmap: {drop: "displacement is not converted"}
          name: {drop: "object names are not kept"}
        ignore: {face_normals: "no counterpart", alpha: "no counterpart", shadow_alpha: "no counterpart"}
      - native: loopsubdiv
        drop: "Lux's loopsubdiv is a mesh with subdivision; not converted yet"
      - native: torus
        drop: "tori are not converted yet"
      - native: heightfield
        drop: "height fields are not converted yet"
      - native: nurbs
        drop: "NURBS are not converted yet"
      - native: stlmesh
        drop: "STL meshes are not converted yet"
      - native: hairfile
        drop: "hair files are not converted yet"
    fallbacks:
      trianglemesh: {exact: true, converter: fallbacks.shapes.mesh_to_ply_top, reason: "an inline mesh of 500 or more indices is written as a binary PLY file"}
      plymesh: {exact: true, converter: fallbacks.shapes.file_to_ply_top, reason: "the PLY's uvs count v from the image bottom; rewritten with Lux's top-left origin"}
      objmesh: {exact: true, converter: fallbacks.shapes.file_to_ply_top, reason: "Lux 1.x reads no OBJ; written as one binary PLY"}
      wo3mesh: {exact: true, converter: fallbacks.shapes.file_to_ply_top, reason: "Lux 1.x reads no .wo3; written as a binary PLY"}
      serialized: {exact: true, converter: fallbacks.shapes.file_to_ply_top, reason: "Lux 1.x reads no Mitsuba .serialized; written as a binary PLY"}
      rectangle: {exact: true, converter: fallbacks.shapes.rectangle_to_mesh, reason: "Lux 1.x has no rectangle; two triangles (exact)"}
      cube: {exact: true, converter: fallbacks.shapes.cube_to_mesh, reason: "Lux 1.x has no cube; twelve triangles (exact)"}
      loopsubdiv: {converter: fallbacks.shapes.loopsubdiv_to_mesh, reason: "the control mesh is subdivided before writing"}
  instance:
    rules:
      - native: instance
        canonical: instance
        params:
          "@transform": {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          name: {canonical: object, type: string}
