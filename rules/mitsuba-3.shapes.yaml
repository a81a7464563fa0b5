# Mitsuba 3 shapes, textures and media (mitsuba-renderer/mitsuba3 src/shapes, src/textures, src/media).
format: mitsuba-3
classes:
  shape:
    rules:
      - native: sphere
        canonical: sphere
        export_when: "(not has_phi_max or phi_max >= 360) and (not has_z_min or z_min <= 0 - radius) and (not has_z_max or z_max >= radius)"
        params:
          center: {canonical: ~, type: point, export_value: [0, 0, 0]}
          to_world: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                     converter: common.shape.mitsuba_sphere_to_world, args: [center]}
          radius: {canonical: radius, type: float, default: 1}
          flip_normals: {canonical: flip_normals, type: bool, default: false}
        fixed:
          z_min: {expr: "0 - radius", reason: "Mitsuba spheres are whole"}
          z_max: {expr: "radius", reason: "Mitsuba spheres are whole"}
          phi_max: {value: 360, reason: "Mitsuba spheres are whole"}
      - native: cylinder
        canonical: cylinder
        export_when: "not has_phi_max or phi_max >= 360"
        params:
          to_world: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], import: false}
          p0: {canonical: [to_world, z_min, z_max], type: point, default: [0, 0, 0], converter: common.shape.mitsuba_cylinder, args: [p1, to_world]}
          p1: {canonical: z_max, type: point, import: false, converter: common.shape.cylinder_p1}
          radius: {canonical: radius, type: float, default: 1}
          flip_normals: {canonical: flip_normals, type: bool, default: false}
        fixed:
          phi_max: {value: 360, reason: "Mitsuba cylinders are whole"}
      - native: disk
        canonical: disk
        export_when: "(not has_phi_max or phi_max >= 360) and (not has_inner_radius or inner_radius == 0)"
        params:
          to_world: {canonical: [to_world, radius, height], type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
                     converter: common.shape.mitsuba_disk}
          flip_normals: {canonical: flip_normals, type: bool, default: false}
        fixed:
          inner_radius: {value: 0, reason: "Mitsuba disks have no hole"}
          phi_max: {value: 360, reason: "Mitsuba disks are whole"}
      - native: rectangle
        canonical: rectangle
        params: &common
          to_world: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          flip_normals: {canonical: flip_normals, type: bool, default: false}
      - {native: cube, canonical: cube, params: *common}
      - native: ply
        canonical: plymesh
        export_when: "uv_origin == 'top' or not has_uv_origin"
        params:
          <<: *common
          filename: {canonical: filename, type: file, converter: mitsuba_3.mitsuba3_ply,
                     note: "Mitsuba 3 reads triangle PLYs only; polygon files are triangulated on export"}
          face_normals: {canonical: face_normals, type: bool, default: false}
          flip_tex_coords: {canonical: uv_origin, type: bool, default: false, converter: common.shape.flip_to_uv_origin,
                            note: "Mitsuba 3's ply does not flip v by default (src/shapes/ply.cpp)"}
      - native: obj
        canonical: objmesh
        params:
          <<: *common
          filename: {canonical: filename, type: file}
          face_normals: {canonical: face_normals, type: bool, default: false}
          flip_tex_coords: {canonical: uv_origin, type: bool, default: true, converter: common.shape.flip_to_uv_origin}
      - native: serialized
        canonical: serialized
        export_when: "uv_origin == 'top' or not has_uv_origin"
        fixed:
          uv_origin: {value: top}
        params:
          <<: *common
          filename: {canonical: filename, type: file}
          shape_index: {canonical: shape_index, type: integer, default: 0}
          face_normals: {canonical: face_normals, type: bool, default: false}
      - native: bsplinecurve
        canonical: bspline_curves
        params:
          to_world: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          filename: {canonical: filename, type: file,
                     note: "a text file of control points and radii, one per line (src/shapes/bsplinecurve.cpp)"}
          silhouette_sampling_weight: {drop: "a differentiable-rendering option"}
      - native: linearcurve
        canonical: linear_curves
        params:
          to_world: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          filename: {canonical: filename, type: file}
          silhouette_sampling_weight: {drop: "a differentiable-rendering option"}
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
    unknown:
      reason: "this Mitsuba 3 shape is not converted yet"
  instance:
    rules:
      - native: instance
        canonical: instance
        params:
          to_world: {canonical: to_world, type: matrix, default: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}
          object: {canonical: object, type: object}
  texture:
    rules:
      - native: bitmap
        canonical: bitmap
        params:
          filename: {canonical: filename, type: image}
          wrap_mode: {canonical: wrap, type: string, default: repeat}
          raw: {canonical: gamma, type: bool, default: false, converter: mitsuba_3.mitsuba3_raw_to_gamma, args: [filename],
                note: "no gamma in Mitsuba 3: raw=false decodes sRGB for 8-bit images (src/textures/bitmap.cpp)"}
          filter_type: {canonical: filter, type: string, default: bilinear, converter: mitsuba_3.mitsuba3_filter}
          to_uv: {canonical: [uscale, vscale, uoffset, voffset], type: matrix, converter: mitsuba_3.to_uv_params}
        fixed:
          scale: {value: 1, reason: "Mitsuba bitmaps have no value scale"}
          mapping: {value: uv, reason: "Mitsuba textures use the uv mapping"}
      - native: checkerboard
        canonical: checkerboard
        params:
          color0: {canonical: color0, type: spectrum, default: 0.4, converter: mitsuba_3.mitsuba3_reflectance}
          color1: {canonical: color1, type: spectrum, default: 0.2, converter: mitsuba_3.mitsuba3_reflectance}
          to_uv: {canonical: [uscale, vscale, uoffset, voffset], type: matrix, converter: mitsuba_3.to_uv_params}
        fixed:
          dimension: {value: 2}
          mapping: {value: uv, reason: "Mitsuba textures use the uv mapping"}
    fallbacks:
      scale: {converter: fallbacks.textures.scale_texture_to_inner, reason: "Mitsuba 3 has no scale texture (none in src/textures); the scaled texture with the factor in its own scale"}
      band: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 3 has no band (colour ramp) texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      fbm: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 3 has no fbm texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      wrinkled: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 3 has no wrinkled texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      windy: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 3 has no windy texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      marble: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 3 has no marble texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      dots: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 3 has no dots texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
      brick: {converter: fallbacks.textures.texture_to_constant, reason: "Mitsuba 3 has no brick texture; a constant of its representative value (fallbacks.textures.texture_to_constant states it)"}
    unknown:
      reason: "this Mitsuba 3 texture has no counterpart; parameters using it take their default (reported)"
  medium:
    rules:
      - native: homogeneous
        canonical: homogeneous
        params:
          sigma_t: {canonical: [sigma_a, sigma_s, scale], type: spectrum, default: 1, converter: mitsuba_3.mitsuba3_sigma,
                    args: [albedo, scale],
                    note: "sigma_t = sigma_a + sigma_s, over its largest component when above 1 (RGB above 1 is refused: src/spectra/srgb.cpp)"}
          albedo: {canonical: [sigma_a, sigma_s], type: spectrum, import: false, converter: mitsuba_3.mitsuba3_albedo}
          scale: {canonical: [sigma_a, sigma_s, scale], type: float, import: false, converter: mitsuba_3.mitsuba3_scale}
          "@phase0": {canonical: g, type: float, default: 0, converter: common.medium.g_of}
          sample_emitters: {drop: "a sampling option"}
      - native: heterogeneous
        drop: "grid media are not converted yet"
