"""Converters and helpers shared by several formats' rules and modules, grouped by topic: spectra and colour,
index of refraction and Fresnel, camera, lights, depth, environment maps, shading, roughness models, filters, the
plastic fit, and generic values. Rules of any format may name them."""
