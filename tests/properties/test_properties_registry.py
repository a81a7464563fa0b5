"""Every registered converter has a property test (tests/properties/test_properties*.py, marked with
`properties.covers`) or an exemption below with its reason, so that a new converter cannot skip the
edge-case tests of issue 7 item 3. To exempt one, add its name to a group whose reason fits, or a new group."""
from __future__ import annotations

import importlib
from pathlib import Path

from properties import COVERED
from transpiler.converters import REGISTRY, load_all

_ELEMENT = ("an element fallback: it rewrites a whole element (material, shape, light, integrator, sampler), "
            "not a value; tested on elements in tests/converters/test_fallbacks.py, test_passes.py, the writer and "
            "format-pair tests")
_NAMES = ("maps names or flags to names (file formats, wraps, filters, mappings, gammas and encodings, "
          "presets): a finite table with no numeric domain; tested entry by entry in test_param_converters.py "
          "and the reader/writer tests")
_ARRAYS = ("reshapes or re-indexes mesh arrays, or passes a mesh file through: no arithmetic that could lose "
           "digits; tested by the meshio and writer tests")
_SPECTRA = ("spectra, named conductors and glasses (converters/spectrum.py, color.py and their pbrt-v4, Mitsuba "
            "and LuxCore wrappers): issue 7 item 5, reworked by the spectra owner; tests/converters/test_converters.py "
            "and test_spectra.py test them (the blackbody conversions have property tests here)")
_PASS = "an import or export side that passes its value through unchanged (another converter does the work)"
_TEXTURE = ("Lux/LuxCore band textures and the textured-value wrappers: their values are texture definitions "
            "(offsets, texture references), tested in tests/formats/luxrender/test_luxrender_textures.py")
_ORIENTATION = ("decides a bool (mesh winding under a mirrored CTM, flat shading of a mesh without normals): no numeric "
                "domain; tested in test_pbrt_v3_reader.py and the writer tests")

_GROUPS: dict[str, tuple[str, ...]] = {
    _ELEMENT: (
        "fallback.coating_to_base", "fallback.cube_to_mesh", "fallback.difftrans_to_translucent",
        "fallback.direct_to_path_depth1", "fallback.envmap_to_equal_area", "fallback.envmap_to_latlong",
        "fallback.file_to_obj", "fallback.file_to_ply_bottom", "fallback.file_to_ply_top", "fallback.hair_to_diffuse",
        "fallback.hair_to_mitsuba3", "fallback.integrator_to_bdpt", "fallback.integrator_to_direct",
        "fallback.integrator_to_mitsuba3", "fallback.integrator_to_mlt", "fallback.integrator_to_path",
        "fallback.integrator_to_sppm", "fallback.integrator_to_volpath", "fallback.layered_to_blend",
        "fallback.loopsubdiv_to_mesh", "fallback.mask_to_uber", "fallback.mesh_to_ply_bottom",
        "fallback.mesh_to_obj", "fallback.mesh_to_ply_top", "fallback.mixture_to_blend", "fallback.phong_to_plastic",
        "fallback.plastic_additive_to_plastic", "fallback.plastic_to_glossy2", "fallback.plastic_to_plastic_additive",
        "fallback.plastic_to_substrate", "fallback.rectangle_to_mesh", "fallback.sampler_to_halton",
        "fallback.sampler_to_independent", "fallback.sampler_to_lowdiscrepancy", "fallback.sampler_to_mitsuba3",
        "fallback.scale_texture_to_inner", "fallback.sky_to_constant", "fallback.sky_to_sunsky",
        "fallback.substrate_to_plastic", "fallback.subsurface_to_diffuse", "fallback.sun_to_directional",
        "fallback.sun_to_sunsky", "fallback.tessellate", "fallback.texture_to_constant",
        "fallback.thin_to_dielectric", "fallback.translucent_to_difftrans", "fallback.uber_to_plastic",
        "fallback.ward_to_plastic", "fallback_v4.coatedconductor_to_coating",
        "fallback_v4.coatedconductor_to_conductor", "fallback_v4.coating_to_coated", "fallback_v4.mask_to_base",
        "fallback_v4.measured_to_diffuse", "fallback_v4.float_texture_as_spectrum", "fallback.blend_null_operand", "fallback_v4.plastic_additive_to_coateddiffuse",
        "fallback_v4.substrate_to_coateddiffuse", "fallback_v4.translucent_to_difftrans",
        "fallback_v4.uber_to_coateddiffuse", "lux_fallback.conductor_to_preset", "lux_fallback.mask_to_base",
        "lux_fallback.to_diffuse", "lux_fallback.unwrap_bsdf", "luxcore.fallback_integrator",
        "luxcore.fallback_sampler", "luxcore.mesh_to_ply", "luxcore.wrapper_to_base",
    ),
    _NAMES: (
        "envmap.file_gamma_out", "envmap.gamma_consumed",
        "film.filename_to_format", "film.format_to_filename", "film.format_to_mitsuba", "film.format_to_mitsuba3",
        "film.format_to_pbrt4_filename", "film.mitsuba3_format", "film.mitsuba_format",
        "film.pbrt4_filename_to_format", "integrator.light_sampler_to_pbrt4", "integrator.pbrt4_light_sampler",
        "lux.eta_to_metal", "lux.exr_to_format", "lux.filter_to_type", "lux.filtertype", "lux.format_to_exr",
        "lux.metal_eta", "lux.metal_k", "lux.wrap", "lux.wrap_to_lux", "lux.unsupported", "luxcore.filter",
        "luxcore.filter_out", "luxcore.mapping", "luxcore.mapping_out", "luxcore.metal_preset", "luxcore.preset_of",
        "luxcore.wrap", "luxcore.wrap_out", "luxtex.mapping3d", "luxtex.mapping3d_out", "material.pair_to_pbrt4",
        "material.pbrt4_mix_pair", "mesh.flip_to_uv_origin", "mesh.uv_origin_to_flip", "texture.filter_to_mitsuba3",
        "texture.filter_to_pbrt3", "texture.filter_to_pbrt4", "texture.gamma_to_mitsuba",
        "texture.gamma_to_mitsuba3_raw", "texture.gamma_to_pbrt3", "texture.gamma_to_pbrt4",
        "texture.gamma_to_pbrt4_ptex", "texture.mitsuba3_filter", "texture.mitsuba3_raw_to_gamma",
        "texture.mitsuba_gamma", "texture.mitsuba_wrap", "texture.pbrt3_filter", "texture.pbrt3_gamma",
        "texture.pbrt4_encoding", "texture.pbrt4_filter", "texture.pbrt4_ptex_encoding", "texture.pbrt4_wrap",
        "texture.pbrt_wrap", "texture.wrap_to_mitsuba", "texture.wrap_to_pbrt", "texture.wrap_to_pbrt4",
        "texture.pbrt_mapping2d", "texture.mapping2d_to_pbrt",
    ),
    _ARRAYS: (
        "array.flat", "array.rows2", "array.rows3", "lux.mesh_indices", "luxcore.flat", "luxcore.rows3",
        "luxcore.rows3_int", "mesh.mitsuba3_ply", "mesh.pbrt4_bilinear_indices", "mesh.to_mitsuba3_ply",
    ),
    _SPECTRA: (
        "color.spectrum_to_rgb", "conductor.material_to_mitsuba", "conductor.mitsuba_material",
        "conductor.pbrt4_reflectance", "lux.color_to_spectrum", "lux.spectrum_to_color", "luxcore.conductor_k",
        "luxcore.conductor_n", "luxcore.conductor_rgb_k", "luxcore.conductor_rgb_n", "luxcore.spectrum_in",
        "luxcore.spectrum_to_rgb", "spectrum.conductor_rgb", "spectrum.glass_rgb",
        "spectrum.named_to_pbrt4", "spectrum.pbrt4_named", "value.conductor_eta_to_pbrt4",
        "value.conductor_k_to_pbrt4", "value.conductor_spectrum_rgb", "value.conductor_to_mitsuba",
        "value.mitsuba_conductor", "value.named_conductor", "value.pbrt4_conductor_eta", "value.pbrt4_conductor_k",
        "value.pbrt4_spectrum", "value.spectrum_to_pbrt4", "value.glass_to_pbrt4", "value.pbrt4_glass_eta",
        "value.raw_rgb",
    ),
    _PASS: (
        "value.mitsuba3_reflectance", "value.to_mitsuba3_reflectance", "value.pbrt4_gray", "value.gray_to_pbrt4",
        "value.pbrt4_scaled_albedo", "value.albedo_to_pbrt4_scaled", "value.pbrt4_texture_operand",
    ),
    _TEXTURE: (
        "luxtex.band_in", "luxtex.band_out", "luxtex.linear_only", "luxtex.linear_only_out", "luxtex.lux_band_in",
        "luxtex.lux_band_out",
    ),
    _ORIENTATION: ("shape.pbrt_mesh_orientation", "shape.pbrt_ply_orientation", "shape.pbrt_flat_shading",
                   "shape.pbrt_shading_out", "shape.ply_flat_shading", "shape.ply_shading_out"),
}

EXEMPT: dict[str, str] = {name: reason for reason, names in _GROUPS.items() for name in names}


def _import_property_tests() -> None:
    """Import every tests/properties/test_properties_*.py so that their `covers` marks are recorded."""
    here = Path(__file__).parent
    for path in sorted(here.glob("test_properties*.py")):
        if path.stem != Path(__file__).stem:
            importlib.import_module(path.stem)


def test_every_converter_has_a_property_test_or_an_exemption() -> None:
    load_all()
    _import_property_tests()
    missing = sorted(n for n in REGISTRY if n not in COVERED and n not in EXEMPT)
    assert not missing, ("converters with neither a property test (properties.covers in tests/properties/test_properties*.py) "
                         f"nor an exemption in {Path(__file__).name}: {', '.join(missing)}")


def test_exemptions_are_not_also_covered_and_have_reasons() -> None:
    """An exempted converter that gained a property test should leave the list; every reason says why."""
    load_all()
    _import_property_tests()
    both = sorted(set(EXEMPT) & COVERED)
    assert not both, f"covered by a property test, remove the exemption: {', '.join(both)}"
    assert all(len(r) > 40 for r in EXEMPT.values())
