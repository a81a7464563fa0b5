"""Property test of pbrt-v4's maxdepth (issue 7 item 3): every integer, negative ones included."""
from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from properties import covers, run


@covers("pbrt_v4.core.pbrt4_to_bounces")
@given(st.one_of(st.sampled_from([-1, 0, 1, -2**31, 2**31 - 1]), st.integers(-10**9, 10**9)))
def test_pbrt4_maxdepth(d: int) -> None:
    """maxdepth >= 0 is the bounce count, exactly, and comes back from bounces_to_pbrt exactly; a negative
    one is unlimited (-1, with the note that pbrt-v4 never ends such a path), never an error."""
    b = run("pbrt_v4.core.pbrt4_to_bounces", d)
    assert not b.approx
    if d >= 0:
        assert b.value == d and run("common.depth.bounces_to_pbrt", b.value).value == d
    else:
        assert b.value == -1 and "unlimited" in b.raw.note
