"""Converters of LuxCoreRender 2.x SDL (rules/luxcore*.yaml): scene values, sky and sun frames, textures,
Fresnel textures."""
