"""Converters of pbrt-v4 (rules/pbrt-v4*.yaml): core tables, materials, textures and media, roughness."""
