"""Converters of LuxRender 1.x (rules/luxrender*.yaml): scene values, band textures, Fresnel textures."""
