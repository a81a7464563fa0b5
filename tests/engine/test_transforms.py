"""The 4x4 transforms every reader composes: the compiled product is a fused multiply-add chain, rounded exactly
as such; without it numpy's product stands in; Translate, Scale and Rotate build the matrices the formulas say."""
from __future__ import annotations

import math
import os
import subprocess
import sys
from fractions import Fraction

import numpy as np
import pytest

from transpiler import transforms

if os.environ.get("TRANSPILER_REQUIRE_EXT"):  # CI: the extension must have been built
    from transpiler import _affine
else:
    _affine = pytest.importorskip("transpiler._affine", reason="the C extension is not built (no C compiler at "
                                  "install); transpiler/transforms.py uses numpy's product alone")


def fma_chain(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a @ b with every entry acc = round(a[i][k] * b[k][j] + acc) over k from +0.0, in exact arithmetic."""
    out = np.empty((4, 4))
    for i in range(4):
        for j in range(4):
            acc = 0.0
            for k in range(4):
                acc = float(Fraction(float(a[i, k])) * Fraction(float(b[k, j])) + Fraction(acc)) + 0.0
            out[i, j] = acc
    return out


def test_compose_is_the_fused_multiply_add_chain_exactly():
    rng = np.random.default_rng(3)
    for _ in range(300):
        a = rng.standard_normal((4, 4)) * 10.0 ** rng.integers(-8, 8, (4, 4))
        b = rng.standard_normal((4, 4)) * 10.0 ** rng.integers(-8, 8, (4, 4))
        a[3] = b[3] = (0.0, 0.0, 0.0, 1.0)
        a[rng.integers(0, 3), rng.integers(0, 4)] = -0.0
        got = transforms.compose(a, b)
        assert got.tobytes() == fma_chain(a, b).tobytes()
        assert np.allclose(got, a @ b, rtol=1e-12, atol=1e-300)


def test_compose_takes_frozen_and_strided_matrices_and_leaves_its_operands_alone():
    a = transforms.rotate(30.0, (1.0, 2.0, 3.0))
    b = transforms.translate(1.0, -2.0, 0.5)
    a.setflags(write=False)
    before = a.copy()
    assert transforms.compose(a, b).tobytes() == fma_chain(a, b).tobytes()
    assert a.tobytes() == before.tobytes()
    strided = np.asfortranarray(a)  # not C-contiguous: numpy's product
    assert np.allclose(transforms.compose(strided, b), a @ b)
    with pytest.raises(TypeError):
        _affine.mul4(np.eye(3), b, np.empty((4, 4)))


def test_without_the_extension_compose_is_numpys_product():
    code = ("import numpy as np; from transpiler import transforms; assert transforms._affine is None; "
            "a = transforms.rotate(10, (0, 0, 1)); b = transforms.scale(2, 3, 4); "
            "print(np.array_equal(transforms.compose(a, b), a @ b))")
    env = dict(os.environ, TRANSPILER_PURE_PYTHON="1")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert out.strip() == "True"


def test_translate_scale_and_rotate_are_the_formulas_matrices():
    assert transforms.translate(1, -2, 3.5).tolist() == [[1, 0, 0, 1], [0, 1, 0, -2], [0, 0, 1, 3.5], [0, 0, 0, 1]]
    assert transforms.scale(2, 3, -1).tolist() == np.diag([2.0, 3.0, -1.0, 1.0]).tolist()
    r = transforms.rotate(90.0, (0.0, 0.0, 2.0))  # about +z: x -> y, y -> -x
    assert np.allclose(r @ [1, 0, 0, 1], [0, 1, 0, 1], atol=1e-15) and np.allclose(r @ [0, 1, 0, 1], [-1, 0, 0, 1])
    rng = np.random.default_rng(5)
    for _ in range(200):
        axis = rng.standard_normal(3)
        r = transforms.rotate(float(rng.uniform(-720, 720)), axis)
        assert np.allclose(r[:3, :3] @ r[:3, :3].T, np.eye(3), atol=1e-14)
        assert np.allclose(r[:3, :3] @ axis, axis, atol=1e-13) and math.isclose(np.linalg.det(r), 1.0)
        assert r[3].tolist() == [0, 0, 0, 1] and r[:3, 3].tolist() == [0, 0, 0]


@pytest.mark.parametrize("axis", [(0, 0, 0), (0.0, -0.0, 0.0), (1e-200, 0, 0), (1e200, 1e200, 0), (math.inf, 0, 0),
                                  (math.nan, 1, 0)])
def test_an_axis_of_no_usable_length_is_refused(axis):
    with pytest.raises(ValueError, match="zero length"):
        transforms.rotate(45.0, axis)
