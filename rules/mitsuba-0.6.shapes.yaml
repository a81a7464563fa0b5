# Mitsuba 0.5/0.6 shapes, textures and media (mitsuba-renderer/mitsuba src/shapes, src/textures, src/medium).
format: mitsuba-0.6
classes:
  shape:
    rules:
      - native: sphere
        canonical: sphere
        export_when: "(not has_phi_max or phi_max >= 360) and (not has_z_min or z_min <= 0 - radius) and (not has_z_max or z_max >= radius)"
        params:
          center: {canonical: ~, type: point, export_value: [0, 0, 0]}
          toWorld: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                    converter: common.shape.mitsuba_sphere_to_world, args: [center]}
          radius: {canonical: radius, type: float, default: 1}
          flipNormals: {canonical: flip_normals, type: bool, default: false}
        fixed:
          z_min: {expr: "0 - radius", reason: "Mitsuba spheres are whole"}
          z_max: {expr: "radius", reason: "Mitsuba spheres are whole"}
          phi_max: {value: 360, reason: "Mitsuba spheres are whole"}
      - native: cylinder
        canonical: cylinder
        export_when: "not has_phi_max or phi_max >= 360"
        params:
          toWorld: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], import: false}
          p0: {canonical: [to_world, z_min, z_max], type: point, default: [0, 0, 0], converter: common.shape.mitsuba_cylinder, args: [p1, toWorld]}
          p1: {canonical: z_max, type: point, import: false, converter: common.shape.cylinder_p1}
          radius: {canonical: radius, type: float, default: 1}
          flipNormals: {canonical: flip_normals, type: bool, default: false}
        fixed:
          phi_max: {value: 360, reason: "Mitsuba cylinders are whole"}
      - native: disk
        canonical: disk
        export_when: "(not has_phi_max or phi_max >= 360) and (not has_inner_radius or inner_radius == 0)"
        params:
          toWorld: {canonical: [to_world, radius, height], type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                    converter: common.shape.mitsuba_disk}
          flipNormals: {canonical: flip_normals, type: bool, default: false}
        fixed:
          inner_radius: {value: 0, reason: "Mitsuba disks have no hole"}
          phi_max: {value: 360, reason: "Mitsuba disks are whole"}
      - native: rectangle
        canonical: rectangle
        params: &common
          toWorld: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          flipNormals: {canonical: flip_normals, type: bool, default: false}
      - {native: cube, canonical: cube, params: *common}
      - native: ply
        canonical: plymesh
        export_when: "uv_origin == 'top' or not has_uv_origin"
        fixed: &top
          uv_origin: {value: top, note: "Mitsuba's ply keeps v, and Mitsuba images put v = 0 on the top row (src/textures/bitmap.cpp)"}
        params:
          <<: *common
          filename: {canonical: filename, type: file}
          faceNormals: {canonical: face_normals, type: bool, default: false}
          maxSmoothAngle: {drop: "normal re-smoothing is not converted"}
          srgb: {drop: "vertex colours are not converted"}
        ignore: {alpha: "shape alpha is not written", shadow_alpha: "not written"}
      - native: obj
        canonical: objmesh
        params:
          <<: *common
          filename: {canonical: filename, type: file}
          faceNormals: {canonical: face_normals, type: bool, default: false}
          flipTexCoords: {canonical: uv_origin, type: bool, default: true, converter: common.shape.flip_to_uv_origin}
          maxSmoothAngle: {drop: "normal re-smoothing is not converted"}
          shapeIndex: {drop: "OBJ sub-mesh selection is not converted"}
          collapse: {drop: "a loader option"}
          loadMaterials: {drop: "OBJ .mtl materials are not imported"}
      - native: serialized
        canonical: serialized
        export_when: "uv_origin == 'top' or not has_uv_origin"
        fixed: *top
        params:
          <<: *common
          filename: {canonical: filename, type: file}
          shapeIndex: {canonical: shape_index, type: integer, default: 0}
          faceNormals: {canonical: face_normals, type: bool, default: false}
          maxSmoothAngle: {drop: "normal re-smoothing is not converted"}
      - native: hair
        drop: "hair curves are not converted yet"
      - native: heightfield
        drop: "height fields are not converted yet"
    fallbacks:
      sphere: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "Mitsuba spheres are whole; the partial sphere is tessellated"}
      cylinder: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "Mitsuba cylinders are whole; the partial cylinder is tessellated"}
      disk: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "Mitsuba disks have no hole and are whole; the disk is tessellated"}
      cone: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "Mitsuba has no cone; tessellated"}
      paraboloid: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "Mitsuba has no paraboloid; tessellated"}
      hyperboloid: {converter: fallbacks.shapes.tessellate_shape, accuracy: [tessellation.segments], reason: "Mitsuba has no hyperboloid; tessellated"}
      trianglemesh: {exact: true, converter: fallbacks.shapes.mesh_to_ply_top, reason: "Mitsuba has no inline meshes; written as a binary PLY file (exact, tangents dropped)"}
      plymesh: {exact: true, converter: fallbacks.shapes.file_to_ply_top, reason: "the PLY's uvs count v from the image bottom; rewritten with Mitsuba's top-row origin"}
      wo3mesh: {exact: true, converter: fallbacks.shapes.file_to_ply_top, reason: "Mitsuba reads no .wo3; written as a binary PLY"}
      loopsubdiv: {converter: fallbacks.shapes.loopsubdiv_to_mesh, reason: "Mitsuba has no subdivision surfaces; the control mesh is used"}
  instance:
    rules:
      - native: instance
        canonical: instance
        params:
          toWorld: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          object: {canonical: object, type: object, note: "the shapegroup, written as <ref id>"}
  texture:
    rules:
      - native: bitmap
        canonical: bitmap
        params:
          filename: {canonical: filename, type: image}
          wrapMode: {canonical: wrap, type: string, default: repeat, converter: mitsuba_0_6.mitsuba_wrap}
          wrapModeU: {canonical: wrap, type: string, export: false, converter: mitsuba_0_6.mitsuba_wrap}
          wrapModeV: {canonical: wrap_v, type: string, export: false, converter: mitsuba_0_6.mitsuba_wrap}
          gamma: {canonical: gamma, type: float, default: ~, converter: mitsuba_0_6.mitsuba_gamma, args: [filename]}
          filterType: {canonical: filter, type: string, default: ewa}
          maxAnisotropy: {canonical: max_anisotropy, type: float, default: 20}
          uscale: {canonical: uscale, type: float, default: 1}
          vscale: {canonical: vscale, type: float, default: 1}
          uoffset: {canonical: uoffset, type: float, default: 0}
          voffset: {canonical: voffset, type: float, default: 0}
          cache: {drop: "a loader option"}
          channel: {drop: "single-channel selection is not converted"}
        fixed:
          scale: {value: 1, reason: "Mitsuba bitmaps have no value scale"}
          mapping: {value: uv, reason: "Mitsuba textures use the uv mapping"}
      - native: checkerboard
        canonical: checkerboard
        params:
          color0: {canonical: color0, type: spectrum, default: 0.4}
          color1: {canonical: color1, type: spectrum, default: 0.2}
          uscale: {canonical: uscale, type: float, default: 1}
          vscale: {canonical: vscale, type: float, default: 1}
          uoffset: {canonical: uoffset, type: float, default: 0}
          voffset: {canonical: voffset, type: float, default: 0}
        fixed:
          dimension: {value: 2}
          mapping: {value: uv, reason: "Mitsuba textures use the uv mapping"}
      - native: scale
        canonical: scale
        params:
          value: {canonical: value, type: spectrum, default: 1}
          "@texture0": {canonical: value, type: spectrum, export: false}
          scale: {canonical: scale, type: float, default: 1}
      - native: vertexcolors
        drop: "vertex colours are not converted yet"
      - native: gridtexture
        drop: "the grid texture is not converted yet"
      - native: wireframe
        drop: "the wireframe texture is not converted yet"
      - native: curvature
        drop: "the curvature texture is not converted yet"
    fallbacks:
      band: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 0.6 has no band (colour ramp) texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      fbm: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 0.6 has no fbm texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      wrinkled: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 0.6 has no wrinkled texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      windy: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 0.6 has no windy texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      marble: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 0.6 has no marble texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      dots: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 0.6 has no dots texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      brick: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 0.6 has no brick texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
    unknown:
      reason: "this Mitsuba texture has no counterpart; parameters using it take their default (reported)"
  medium:
    rules:
      - native: homogeneous
        canonical: homogeneous
        params:
          sigmaA: {canonical: sigma_a, type: spectrum}
          sigmaS: {canonical: sigma_s, type: spectrum}
          sigmaT: {canonical: sigma_a, type: spectrum, export: false, converter: mitsuba_0_6.sigma_a_of, args: [albedo]}
          albedo: {canonical: sigma_s, type: spectrum, export: false, converter: mitsuba_0_6.sigma_t_albedo, args: [sigmaT]}
          scale: {canonical: scale, type: float, default: 1}
          "@phase0": {canonical: g, type: float, default: 0, converter: common.medium.g_of}
          material: {drop: "medium presets are not converted yet"}
          strategy: {drop: "a sampling strategy with no counterpart"}
          densityMultiplier: {drop: "refused by Mitsuba 0.6 itself"}
      - native: heterogeneous
        drop: "grid media are not converted yet"
