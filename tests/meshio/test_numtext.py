"""The compiled number parser gives exactly numpy's values, or hands the text back to numpy."""
import os

import numpy as np
import pytest

from transpiler import numtext

if os.environ.get("TRANSPILER_REQUIRE_EXT"):  # CI: the extension must have been built
    from transpiler import _numtext as compiled
else:
    compiled = pytest.importorskip("transpiler._numtext", reason="the C extension is not built (no C compiler "
                                   "at install); transpiler/numtext.py uses numpy alone")


def _compiled(text, integer=False):
    got = compiled.parse(text, integer)
    if got is None:
        return None
    code, buf = got
    return code, np.frombuffer(buf, dtype=np.int64 if code == "q" else np.float64)


def _numpy(text, dtype):
    try:
        return np.fromstring(text, dtype=dtype, sep=" ")
    except ValueError:
        return None


@pytest.mark.parametrize("fmt", ["%.6g", "%.9g", "%.17g", "%.3f", "%e", "%.20e", "%.0f", "%a"])
def test_floats_are_bit_identical_to_numpy(fmt):
    rng = np.random.default_rng(11)
    for scale in (1e-320, 1e-300, 1e-30, 1e-8, 1.0, 1e8, 1e22, 1e23, 1e30, 1e300):
        values = rng.standard_normal(300) * scale
        text = " ".join(fmt % v for v in values)
        got = _compiled(text)
        want = _numpy(text, np.float64)
        if fmt == "%a":  # hex floats are not plain decimals: numpy parses them
            assert got is None
            continue
        assert got is not None and got[0] == "d"
        assert got[1].tobytes() == want.tobytes()


def test_random_bit_patterns_round_trip_through_17_digits():
    values = np.frombuffer(np.random.default_rng(5).bytes(8 * 4000), dtype=np.float64)
    values = values[np.isfinite(values)]
    text = "\n".join("%.17g" % v for v in values)
    assert _compiled(text)[1].tobytes() == values.tobytes() == _numpy(text, np.float64).tobytes()


def test_halfway_and_long_mantissas_match_numpy():
    # 2^53 + 1 is halfway between two doubles; 9007199254740993 and longer mantissas leave the fast path
    words = ["9007199254740993", "9007199254740992.5", "0.1000000000000000055511151231257827",
             "1.7976931348623157e308", "4.9e-324", "2.4703282292062327e-324", "123456789012345678901234567890",
             "-0.0", "0e400", "1e-400", "00000000000000000000000000012.5e-1"]
    text = " ".join(words)
    assert _compiled(text)[1].tobytes() == _numpy(text, np.float64).tobytes()


def test_integers_and_the_switch_to_floats():
    assert _compiled("+5 -3 007 -0", True)[0] == "q"
    assert _compiled("+5 -3 007 -0", True)[1].tolist() == [5, -3, 7, 0]
    assert _compiled("999999999999999999 -999999999999999999", True)[1].tolist() == \
        [999999999999999999, -999999999999999999]
    # one non-integer makes the whole text float64, as numpy's int64 parse fails and float64 succeeds
    code, arr = _compiled("1 2 3.5 1e2", True)
    assert code == "d" and arr.tolist() == [1.0, 2.0, 3.5, 100.0]
    # beyond 18 digits numpy saturates: the text goes back to it
    assert _compiled("9223372036854775808 1", True) is None


@pytest.mark.parametrize("text", ["1 2 nan", "inf", "1 1e309", "-1e309", "1.8e308", "1 0x10", "1e", "1e+ 2", "--1", "1..2", "1.2.3", "2e3x",
                                  ". 1", "1\x002", "1,2", "\u00e91"])
def test_anything_else_goes_back_to_numpy(text):
    """Not plain decimals, or beyond the double range: numpy parses them (to inf, which the readers refuse),
    so every array the C parser returns is finite."""
    assert _compiled(text) is None and _compiled(text, True) is None


def test_every_c_locale_whitespace_separates():
    assert _compiled("1\x0b2\x0c3\r4\t5\n6  7")[1].tolist() == [1, 2, 3, 4, 5, 6, 7]
    assert _compiled("   ")[1].size == 0 and _compiled("")[1].size == 0
    # numpy alone reads whitespace as one number (-1.0); numtext's numpy path gives none, as the C path does
    assert numtext._numpy(" \n ", np.float64).size == 0 and numtext._numpy("\t", np.int64).size == 0


def test_items_are_counted_across_every_run_of_whitespace():
    """The items are counted 16 bytes at a time: runs of every whitespace byte, of any length, at every offset
    of a block, with the text's start and end inside a run or not, give each number once."""
    rng = np.random.default_rng(8)
    blanks = [" ", "\t", "\n", "\r", "\x0b", "\x0c"]
    for _ in range(400):
        values = rng.integers(-999, 999, rng.integers(0, 60))
        parts = ["".join(rng.choice(blanks, rng.integers(1, 20))) for _ in range(len(values) + 1)]
        if rng.random() < 0.5:
            parts[0] = ""
        if rng.random() < 0.5:
            parts[-1] = ""
        text = parts[0] + "".join(f"{v}{p}" for v, p in zip(values, parts[1:]))
        if not values.size:
            text = text or " "
        got = _compiled(text, True)
        assert got is not None and got[1].tolist() == values.tolist(), repr(text)


def test_bytes_and_results_are_writable():
    arr = numtext.fromstring(b"1 2 3 " * 20, np.float64)
    arr[0] = 7.0
    assert arr[:4].tolist() == [7.0, 2.0, 3.0, 1.0]


def test_numbers_errors_as_numpy_does():
    with pytest.raises(ValueError):
        numtext.fromstring("1 2 x " * 20, np.float64)
    with pytest.raises(ValueError):
        numtext.fromstring("1 2 3.5 " * 20, np.int64)
    assert numtext.numbers("1 2 3.5 " * 20, integer=True).dtype == np.float64
    assert numtext.numbers("1 2 nan " * 20).size == 60  # numpy's path: nan is a number to it


def test_the_numpy_path_alone_gives_the_same_values():
    import subprocess
    import sys

    code = ("from transpiler import numtext; import numpy as np; assert not numtext.compiled(); "
            "a = numtext.numbers('1 -2.5 3e2 7', integer=False); b = numtext.numbers('4 5 6', integer=True); "
            "print(a.tolist(), b.dtype, b.tolist())")
    env = dict(os.environ, TRANSPILER_PURE_PYTHON="1")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[1.0, -2.5, 300.0, 7.0] int64 [4, 5, 6]"
    assert numtext.numbers("1 -2.5 3e2 7").tolist() == [1.0, -2.5, 300.0, 7.0]


def test_random_texts_either_match_numpy_or_go_back_to_it():
    """Texts of number-like characters, most of them malformed: whatever the C parser accepts, numpy parses to
    the same values; whatever numpy refuses, the C parser hands back."""
    rng = np.random.default_rng(21)
    alphabet = np.array(list("0123456789+-.eE \n\t\rnaifx,"))
    weights = np.array([3.0] * 10 + [0.6, 0.6, 1.5, 0.6, 0.3, 3.0, 0.5, 0.3, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1])
    weights /= weights.sum()
    accepted = 0
    for _ in range(4000):
        text = "".join(rng.choice(alphabet, size=int(rng.integers(1, 40)), p=weights))
        if text.isspace():  # numpy reads whitespace alone as [-1.0]; numtext gives no number either way
            continue
        for integer, dtype in ((False, np.float64), (True, np.int64)):
            got = _compiled(text, integer)
            want = _numpy(text, dtype)
            if got is None:
                continue
            accepted += 1
            code, arr = got
            if integer and code == "d":  # the numpy path: int64 fails, float64 parses
                assert want is None
                want = _numpy(text, np.float64)
            assert want is not None, repr(text)
            assert arr.dtype == want.dtype and arr.tobytes() == want.tobytes(), repr(text)
    assert accepted > 1000


def test_checked_numbers_says_when_the_values_need_no_range_check():
    arr, checked = numtext.checked_numbers("1 2.5 -3")
    assert arr.tolist() == [1.0, 2.5, -3.0] and checked is True  # the C parser returns finite values only
    arr, checked = numtext.checked_numbers("1 1e309")
    assert arr[1] == np.inf and checked is False  # numpy's path: the reader checks the range itself
