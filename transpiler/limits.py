"""Bounds the converter states instead of meeting Python's recursion limit (README, "What bad input gets").

Materials, textures and media refer to each other (a mix of a mix, a scale of a scale, a twosided around a bump
map); importing and exporting one follows those references depth first. A chain longer than MAX_NESTING, or
elements nested deeper than that in a Mitsuba file, is refused with a located one-line error
(tests/api/test_hardening.py, test_a_chain_of_1000_is_refused_where_it_passes_the_bound). Real scenes stay far below
it: among the published scenes tests/verify/test_acceptance.py converts, the deepest chain the importer follows is 3
(mitsuba-renderer/mitsuba data/tests/test_bsdf.xml)."""
from __future__ import annotations

#: The longest chain of references between materials, textures and media, and the deepest XML element nesting.
MAX_NESTING = 100
