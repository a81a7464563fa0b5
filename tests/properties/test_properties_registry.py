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
_SPECTRA = ("spectra, named conductors and glasses (converters/common/spectrum.py, color.py and their pbrt-v4, Mitsuba "
            "and LuxCore wrappers): issue 7 item 5, reworked by the spectra owner; tests/converters/test_converters.py "
            "and test_spectra.py test them (the blackbody conversions have property tests here)")
_PASS = "an import or export side that passes its value through unchanged (another converter does the work)"
_TEXTURE = ("Lux/LuxCore band textures and the textured-value wrappers: their values are texture definitions "
            "(offsets, texture references), tested in tests/formats/luxrender/test_luxrender_textures.py")
_ORIENTATION = ("decides a bool (mesh winding under a mirrored CTM, flat shading of a mesh without normals): no numeric "
                "domain; tested in test_pbrt_v3_reader.py and the writer tests")

_GROUPS: dict[str, tuple[str, ...]] = {
    _ELEMENT: (
        "fallbacks.materials.coating_to_base", "fallbacks.shapes.cube_to_mesh", "fallbacks.materials.difftrans_to_translucent",
        "fallbacks.settings.direct_to_path_depth1", "fallbacks.lights.envmap_to_equal_area", "fallbacks.lights.envmap_to_latlong",
        "fallbacks.shapes.file_to_obj", "fallbacks.shapes.file_to_ply_bottom", "fallbacks.shapes.file_to_ply_top", "fallbacks.materials.hair_to_diffuse",
        "fallbacks.materials.hair_to_mitsuba3", "fallbacks.settings.integrator_to_bdpt", "fallbacks.settings.integrator_to_direct",
        "fallbacks.settings.integrator_to_mitsuba3", "fallbacks.settings.integrator_to_mlt", "fallbacks.settings.integrator_to_path",
        "fallbacks.settings.integrator_to_sppm", "fallbacks.settings.integrator_to_volpath", "fallbacks.materials.layered_to_blend",
        "fallbacks.shapes.loopsubdiv_to_mesh", "fallbacks.materials.mask_to_uber", "fallbacks.shapes.mesh_to_ply_bottom",
        "fallbacks.shapes.mesh_to_obj", "fallbacks.shapes.mesh_to_ply_top", "fallbacks.materials.mixture_to_blend", "fallbacks.materials.phong_to_plastic",
        "fallbacks.materials.plastic_additive_to_plastic", "fallbacks.materials.plastic_to_glossy2", "fallbacks.materials.plastic_to_plastic_additive",
        "fallbacks.materials.plastic_to_substrate", "fallbacks.shapes.rectangle_to_mesh", "fallbacks.settings.sampler_to_halton",
        "fallbacks.settings.sampler_to_independent", "fallbacks.settings.sampler_to_lowdiscrepancy", "fallbacks.settings.sampler_to_mitsuba3",
        "fallbacks.textures.scale_texture_to_inner", "fallbacks.lights.sky_to_constant", "fallbacks.lights.sky_to_sunsky",
        "fallbacks.materials.substrate_to_plastic", "fallbacks.materials.subsurface_to_diffuse", "fallbacks.lights.sun_to_directional",
        "fallbacks.lights.sun_to_sunsky", "fallbacks.shapes.tessellate_shape", "fallbacks.textures.texture_to_constant",
        "fallbacks.materials.thin_to_dielectric", "fallbacks.materials.translucent_to_difftrans", "fallbacks.materials.uber_to_plastic",
        "fallbacks.materials.ward_to_plastic", "fallbacks.materials.coatedconductor_to_coating",
        "fallbacks.materials.coatedconductor_to_conductor", "fallbacks.materials.coating_to_coated", "fallbacks.materials.mask_to_base",
        "fallbacks.materials.measured_to_diffuse", "fallbacks.textures.float_texture_as_spectrum", "fallbacks.materials.blend_null_operand", "fallbacks.materials.plastic_additive_to_coateddiffuse",
        "fallbacks.materials.substrate_to_coateddiffuse", "fallbacks.materials.translucent_to_pbrt4_difftrans",
        "fallbacks.materials.uber_to_coateddiffuse", "fallbacks.materials.conductor_to_preset", "fallbacks.materials.mask_to_lux_base",
        "fallbacks.materials.to_diffuse", "fallbacks.materials.unwrap_bsdf", "fallbacks.settings.integrator_to_luxcore",
        "fallbacks.settings.sampler_to_luxcore", "fallbacks.shapes.mesh_to_luxcore_ply", "fallbacks.materials.wrapper_to_base",
    ),
    _NAMES: (
        "common.envmap.file_gamma_out", "common.envmap.gamma_consumed",
        "common.film.filename_to_format", "common.film.format_to_filename", "mitsuba_0_6.format_to_mitsuba", "mitsuba_3.format_to_mitsuba3",
        "pbrt_v4.core.format_to_pbrt4_filename", "mitsuba_3.mitsuba3_format", "mitsuba_0_6.mitsuba_format",
        "pbrt_v4.core.pbrt4_filename_to_format", "pbrt_v4.core.light_sampler_to_pbrt4", "pbrt_v4.core.pbrt4_light_sampler",
        "luxrender.values.eta_to_metal", "luxrender.values.exr_to_format", "luxrender.values.filter_to_type", "luxrender.values.filtertype", "luxrender.values.format_to_exr",
        "luxrender.values.metal_eta", "luxrender.values.metal_k", "luxrender.values.wrap", "luxrender.values.wrap_to_lux", "luxrender.values.unsupported", "luxcore.values.filter_mode",
        "luxcore.values.filter_out", "luxcore.values.mapping", "luxcore.values.mapping_out", "luxcore.values.metal_preset", "luxcore.values.preset_of",
        "luxcore.values.wrap_mode", "luxcore.values.wrap_out", "luxcore.textures.mapping3d", "luxcore.textures.mapping3d_out", "pbrt_v4.materials.pair_to_pbrt4",
        "pbrt_v4.materials.pbrt4_mix_pair", "common.shape.flip_to_uv_origin", "common.shape.uv_origin_to_flip", "mitsuba_3.filter_to_mitsuba3",
        "pbrt_v3.filter_to_pbrt3", "pbrt_v4.materials.filter_to_pbrt4", "mitsuba_0_6.gamma_to_mitsuba",
        "mitsuba_3.gamma_to_mitsuba3_raw", "pbrt_v3.gamma_to_pbrt3", "pbrt_v4.materials.gamma_to_pbrt4",
        "pbrt_v4.materials.gamma_to_pbrt4_ptex", "mitsuba_3.mitsuba3_filter", "mitsuba_3.mitsuba3_raw_to_gamma",
        "mitsuba_0_6.mitsuba_gamma", "mitsuba_0_6.mitsuba_wrap", "pbrt_v3.pbrt3_filter", "pbrt_v3.pbrt3_gamma",
        "pbrt_v4.materials.pbrt4_encoding", "pbrt_v4.materials.pbrt4_filter", "pbrt_v4.materials.pbrt4_ptex_encoding", "pbrt_v4.materials.pbrt4_wrap",
        "pbrt_v3.pbrt_wrap", "mitsuba_0_6.wrap_to_mitsuba", "pbrt_v3.wrap_to_pbrt", "pbrt_v4.materials.wrap_to_pbrt4",
        "common.texture.pbrt_mapping2d", "common.texture.mapping2d_to_pbrt",
    ),
    _ARRAYS: (
        "common.values.flat", "common.values.rows2", "common.values.rows3", "luxrender.values.mesh_indices", "luxcore.values.flat", "luxcore.values.rows3",
        "luxcore.values.rows3_int", "mitsuba_3.mitsuba3_ply", "pbrt_v4.core.pbrt4_bilinear_indices", "mitsuba_3.to_mitsuba3_ply",
    ),
    _SPECTRA: (
        "common.color.spectrum_to_rgb", "common.spectrum.material_to_mitsuba", "common.spectrum.mitsuba_material",
        "pbrt_v4.materials.pbrt4_reflectance", "luxrender.values.color_to_spectrum", "luxrender.values.spectrum_to_color", "luxcore.values.conductor_k",
        "luxcore.values.conductor_n", "luxcore.values.conductor_rgb_k", "luxcore.values.conductor_rgb_n", "common.spectrum.spectrum_in",
        "common.spectrum.spectrum_to_rgb", "common.spectrum.conductor_rgb", "common.spectrum.glass_rgb",
        "pbrt_v4.core.named_to_pbrt4", "pbrt_v4.core.pbrt4_named", "pbrt_v4.materials.conductor_eta_to_pbrt4",
        "pbrt_v4.materials.conductor_k_to_pbrt4", "common.spectrum.conductor_spectrum_rgb", "common.spectrum.conductor_to_mitsuba",
        "common.spectrum.mitsuba_conductor", "common.spectrum.named_conductor", "pbrt_v4.materials.pbrt4_conductor_eta", "pbrt_v4.materials.pbrt4_conductor_k",
        "pbrt_v4.materials.pbrt4_spectrum", "pbrt_v4.materials.spectrum_to_pbrt4", "pbrt_v4.materials.glass_to_pbrt4", "pbrt_v4.materials.pbrt4_glass_eta",
        "common.values.raw_rgb",
    ),
    _PASS: (
        "mitsuba_3.mitsuba3_reflectance", "mitsuba_3.to_mitsuba3_reflectance", "pbrt_v4.materials.pbrt4_gray", "pbrt_v4.materials.gray_to_pbrt4",
        "pbrt_v4.materials.pbrt4_scaled_albedo", "pbrt_v4.materials.albedo_to_pbrt4_scaled", "pbrt_v4.materials.pbrt4_texture_operand",
    ),
    _TEXTURE: (
        "luxcore.textures.band_in", "luxcore.textures.band_out", "luxrender.textures.linear_only", "luxrender.textures.linear_only_out", "luxrender.textures.lux_band_in",
        "luxrender.textures.lux_band_out",
    ),
    _ORIENTATION: ("common.shape.pbrt_mesh_orientation", "common.shape.pbrt_ply_orientation", "common.shading.pbrt_flat_shading",
                   "common.shading.pbrt_shading_out", "luxcore.values.ply_flat_shading", "luxcore.values.ply_shading_out"),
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
