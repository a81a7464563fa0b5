"""Bounds the converter states instead of meeting Python's recursion limit (README, "What bad input gets").

Materials, textures and media refer to each other (a mix of a mix, a scale of a scale, a twosided around a bump
map); importing and exporting one follows those references depth first. A chain longer than MAX_NESTING, or
elements nested deeper than that in a Mitsuba file, is refused with a located one-line error. Real scenes stay far
below it: the deepest chain in the corpus is 7 (a LuxCore scene's mix of mixes)."""
from __future__ import annotations

#: The longest chain of references between materials, textures and media, and the deepest XML element nesting.
MAX_NESTING = 100
