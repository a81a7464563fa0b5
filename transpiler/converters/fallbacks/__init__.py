"""Canonical-to-canonical fallbacks, by the canonical class they apply to: how an element whose type a target
lacks becomes the nearest type it has. Rule tables name them in `fallbacks`, with the reason, and the report records
each use as approximated; rules of any format may name them.

Each takes (element, scene) and returns the replacement element, or (element, detail) where the detail states in
figures what was lost; it may add helper elements (inner materials) to the scene. A fallback that needs a new file
(a mesh as PLY or OBJ, a resampled environment map) asks for it with a generated.MeshFile or ImageFile request in
the file's value; it writes none (transpiler/generated.py)."""
