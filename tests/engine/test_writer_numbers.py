"""Numbers as the writers print them: a few in Python, many through numpy, the same text either way."""
import numpy as np
import pytest

from transpiler.errors import ConversionError
from transpiler.writers import common
from transpiler.writers.common import num_texts


def _numpy_texts(a, integer=False):
    """num_texts' numpy path, forced (arrays longer than its Python cut-off)."""
    reps = common._FEW + 1
    out = num_texts(np.tile(np.asarray(a).reshape(-1), reps), integer)
    return out[: np.asarray(a).size]


def test_few_floats_print_as_numpy_prints_them():
    rng = np.random.default_rng(9)
    values = np.concatenate([rng.standard_normal(3000) * 10.0 ** rng.integers(-30, 30, 3000),
                             np.frombuffer(rng.bytes(8 * 3000), np.float64),
                             [0.0, -0.0, 1.0, 1e16, 1e15, 9999999999999998.0, 1e-4, 1e-5, 5e-324,
                              1.7976931348623157e308, 123456789012345678.0]])
    values = values[np.isfinite(values)]
    for chunk in np.array_split(values, len(values) // 16):
        assert num_texts(chunk) == _numpy_texts(chunk)


def test_exact_texts():
    assert num_texts([0.5, -0.0, 1.0, 1e16, 1e-5, 2]) == ["0.5", "0.0", "1.0", "1e+16", "1e-05", "2.0"]
    assert num_texts(np.array([1, -2, 3], dtype=np.int32)) == ["1", "-2", "3"]
    assert num_texts(np.array([1.9, -1.9]), integer=True) == ["1", "-1"]
    assert num_texts(np.float32([0.1])) == ["0.10000000149011612"]
    assert num_texts(np.eye(2)) == ["1.0", "0.0", "0.0", "1.0"]


@pytest.mark.parametrize("bad", [[1.0, float("nan")], [float("inf")], np.full(100, np.nan)])
def test_non_finite_numbers_are_refused(bad):
    with pytest.raises(ConversionError, match="non-finite"):
        num_texts(bad)
