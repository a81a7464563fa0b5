"""The generic writer's groundwork (template.py): the Jinja environment over templates/, number formatting
(numpy in one call per array), the control-character replacements, and which typed value a dict is."""
from __future__ import annotations

import math
import re
from functools import lru_cache
from types import BuiltinMethodType, FunctionType, MethodType
from typing import Any

import jinja2
import numpy as np

from ..errors import ConversionError
from ..resources import templates_dir


#: Whether a function has no `jinja_pass_arg` (Jinja's mark for pass_context and its kin), by function: asking the
#: function each time costs more than the call (an AttributeError for a bound method).
_PLAIN: dict[Any, bool] = {}


class _Context(jinja2.runtime.Context):
    """Jinja's template context, with a shorter way through `call` for a plain function, bound method or built-in
    method (the writers' helpers, a dict's `get`): Jinja looks for `pass_context` and its kin on the callable and
    on its `__call__` at every call, a fifth of writing a scene of many small shapes; a callable marked
    `jinja_pass_arg`, a callable class (a macro) and anything else take Jinja's own way."""

    def call(__self, __obj: Any, *args: Any, **kwargs: Any) -> Any:  # noqa: N805 - Jinja's names, kept apart from kwargs
        kind = type(__obj)
        f = __obj.__func__ if kind is MethodType else __obj if kind is FunctionType else None
        if f is not None:
            plain = _PLAIN.get(f)
            if plain is None:
                plain = not hasattr(f, "jinja_pass_arg")
                # A closure is made per render (writers/template.py _render) and holds that render's scene: kept
                # here, it would keep the scene alive; it is asked each time instead (a few calls a render).
                if f.__closure__ is None:
                    if len(_PLAIN) > 4096:  # functions made at run time (none today): keep the table small
                        _PLAIN.clear()
                    _PLAIN[f] = plain
        else:
            plain = kind is BuiltinMethodType  # a built-in takes no attribute, so no mark
        if plain:
            if kwargs:
                kwargs.pop("_block_vars", None)
                kwargs.pop("_loop_vars", None)
            try:
                return __obj(*args, **kwargs)
            except StopIteration:  # as Jinja's call: a generator's end is no error of the template
                return __self.environment.undefined("value was undefined because a callable raised a"
                                                    " StopIteration exception")
        return super().call(__obj, *args, **kwargs)


@lru_cache(maxsize=None)
def environment() -> jinja2.Environment:
    """The Jinja environment over templates/; compiled templates are kept in the user's cache folder
    (transpiler.cache), which saves compiling them in every run (Jinja checks each template's modification
    time, so an edited template is compiled again)."""
    from ..cache import cache_dir

    folder = cache_dir()
    bytecode = None
    if folder is not None:  # the writers' syntax tables escape every value: no autoescaping
        sub = folder / f"jinja-{jinja2.__version__}-plain"
        try:
            sub.mkdir(exist_ok=True)
            bytecode = jinja2.FileSystemBytecodeCache(str(sub))
        except OSError:
            bytecode = None
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(templates_dir())),
        autoescape=False,
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        bytecode_cache=bytecode,
    )
    env.context_class = _Context
    return env


_C0 = frozenset(map(chr, range(32)))
#: Finds a C0 control character (U+0000-U+001F: a newline, a NUL); the writers' test before they escape.
has_controls = re.compile("[\x00-\x1f]").search


def controls_replaced(text: str, keep: str = "", by: str = "_") -> str:
    """`text` with its C0 control characters, except those in `keep`, as `by`: for syntax that has no way to write
    them (README, "Names")."""
    if not has_controls(text):
        return text
    return "".join(by if c in _C0 and c not in keep else c for c in text)


def comment_text(text: str) -> str:
    """Text for a one-line comment (the source's name in an output's first line): control characters as `?`, and
    no `--`, which an XML comment may not hold."""
    return controls_replaced(str(text), by="?").replace("--", "-?")


def num(v: Any) -> str:
    """One number, shortest text that reads back to the same double."""
    if isinstance(v, (bool, np.bool_)):
        raise ConversionError("a boolean where a number is expected")
    f = float(v)
    if not np.isfinite(f):
        raise ConversionError(f"refusing to write a non-finite number ({f})")
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if f == int(f) and abs(f) < 1e15:
        return str(int(f))
    return repr(f)


#: Up to this many numbers, num_texts formats them in Python: cheaper than numpy's calls for so few.
_FEW = 32


def num_texts(values: Any, integer: bool = False) -> list[str]:
    """Many numbers as texts, formatted by numpy in one call (never a Python loop per float): integers as
    integers, floats as numpy's shortest round-trip repr (an integral float keeps its `.0`), -0.0 as 0.0."""
    a = np.asarray(values)
    kind = a.dtype.kind
    if a.size <= _FEW and ((kind == "f" and not integer) or kind == "i" or (kind == "u" and a.dtype.itemsize < 8)):
        # A few numbers (a colour, a radius, a matrix): Python's repr is numpy's shortest repr of a float64
        # (tests/engine/test_writer_numbers.py compares them) without numpy's per-call cost.
        items = a.reshape(-1).tolist()
        if kind != "f":
            return [str(x) for x in items]
        if not all(map(math.isfinite, items)):
            raise ConversionError("refusing to write non-finite numbers")
        return [repr(x + 0.0) for x in items]  # + 0.0 turns -0.0 into 0.0
    if kind == "f" and not np.isfinite(a).all():
        raise ConversionError("refusing to write non-finite numbers")
    if integer or kind in "iu":
        return a.astype(np.int64).reshape(-1).astype(str).tolist()
    flat = a.astype(np.float64, copy=False).reshape(-1) + 0.0  # + 0.0 turns -0.0 into 0.0
    # astype(str) is numpy's shortest round-trip repr, done in C for the whole array.
    return flat.astype(str).tolist()


# The canonical typed-value kinds (engine/values.py), in the order a dict is tested for them.
VALUE_KINDS = ("texture", "ref", "medium", "rgb", "spectrum", "spectrum_file", "file", "blackbody", "named")


def value_kind(v: dict) -> str:
    """Which typed value a canonical dict is, so a syntax table needs only a pattern per kind."""
    for kind in VALUE_KINDS:
        if kind in v:
            return kind
    raise ConversionError(f"not a canonical typed value: {v!r}")
