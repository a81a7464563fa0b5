"""Numbers of a whitespace-separated text as one numpy array, for scene readers and ASCII mesh files.

The compiled module `transpiler._numtext` (built from `_numtext.c` when a C compiler is present at install)
parses plain decimal numbers six to ten times faster than `np.fromstring`, to the same bits; any text it
does not take (`nan`, hex floats, integers of more than 18 digits, numbers beyond the double range,
malformed items), and every text when it is not built, goes to `np.fromstring`. TRANSPILER_PURE_PYTHON=1
turns the compiled path off.
"""
from __future__ import annotations

import os
import warnings

import numpy as np

try:
    from . import _numtext as _compiled
except ImportError:  # built without a C compiler: numpy alone
    _compiled = None
if os.environ.get("TRANSPILER_PURE_PYTHON"):
    _compiled = None


def compiled() -> bool:
    """Whether the compiled parser is in use."""
    return _compiled is not None


def _numpy_raises() -> bool:
    """Whether np.fromstring raises on unparsed text (numpy >= 2) rather than warning."""
    try:
        np.fromstring("1 x", sep=" ")
    except ValueError:
        return True
    return False


_NUMPY_RAISES = _numpy_raises()


def _numpy(text: str | bytes, dtype) -> np.ndarray:
    if text.isspace():  # numpy reads a text of whitespace alone as one number, -1.0 (or 0): it holds none
        return np.empty(0, dtype=dtype)
    if _NUMPY_RAISES:
        return np.fromstring(text, dtype=dtype, sep=" ")
    with warnings.catch_warnings():  # pragma: no cover - numpy < 2 only warned and returned a prefix
        warnings.simplefilter("error", DeprecationWarning)
        try:
            return np.fromstring(text, dtype=dtype, sep=" ")
        except DeprecationWarning as e:
            raise ValueError(str(e)) from None


def _parse(text: str | bytes, integer: bool) -> np.ndarray | None:
    """The compiled parser's array (int64 when `integer` and every item is an integer literal, else float64;
    every value finite), or None when it is not built or hands the text back."""
    if _compiled is None:
        return None
    got = _compiled.parse(text, integer)
    if got is None:
        return None
    code, buf = got
    return np.frombuffer(buf, dtype=np.int64 if code == "q" else np.float64)


def fromstring(text: str | bytes, dtype) -> np.ndarray:
    """`np.fromstring(text, dtype, sep=" ")` for float64 or int64, raising ValueError on any unparsed text.
    An int64 request for a text with a non-integer number raises ValueError, as numpy does."""
    integer = dtype is np.int64 or np.dtype(dtype) == np.int64
    arr = _parse(text, integer)
    if arr is None:
        return _numpy(text, dtype)
    if integer and arr.dtype != np.int64:
        raise ValueError("a number of the text is not an integer")
    return arr


def numbers(text: str | bytes, integer: bool = False) -> np.ndarray:
    """All numbers of `text`: int64 when `integer` and every item is an integer literal, else float64."""
    return checked_numbers(text, integer)[0]


def checked_numbers(text: str | bytes, integer: bool = False) -> tuple[np.ndarray, bool]:
    """`numbers(text, integer)` and whether every value is known to be finite and within int64 (true of
    what the compiled parser returns), so the caller can skip its own check."""
    arr = _parse(text, integer)
    if arr is not None:
        return arr, True
    if integer:
        try:
            return _numpy(text, np.int64), False
        except ValueError:
            pass
    return _numpy(text, np.float64), False
