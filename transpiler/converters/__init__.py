"""Named value converters that rule tables refer to (`roughness.pbrt3_to_alpha`).

A converter is a small pure function registered under a dotted name, with the
name of its inverse where one exists. Forward converters run on import
(native value -> canonical value); the inverse runs on export. Extra
positional arguments are other parameter values named by the rule (`args`
on import are native names, `export_args` on export are canonical names).

A converter that cannot represent its input exactly returns `Approx(value,
reason)`; the engine records that as `approximated` in the report. It never
returns NaN or inf: out-of-domain input is clamped with an Approx, or raises
`ValueError` with a one-line message.
"""
from __future__ import annotations

import threading

from dataclasses import dataclass
from typing import Any, Callable


@dataclass(frozen=True)
class Approx:
    """A converted value that is not exact, with the reason it is not."""

    value: Any
    reason: str


@dataclass(frozen=True)
class Note:
    """A converted value that is exact, with a note the report shows (the formula that made it)."""

    value: Any
    note: str


@dataclass(frozen=True)
class Converter:
    name: str
    func: Callable[..., Any]
    inverse: str | None
    doc: str
    domain: str  # the docstring's "Domain:" paragraph: the inputs it converts, its clamps, its round trip


def _domain(doc: str) -> str:
    """The paragraph of `doc` that starts with "Domain:", joined to one line ("" when there is none)."""
    lines = [ln.strip() for ln in doc.splitlines()]
    for i, ln in enumerate(lines):
        at = ln.find("Domain:")
        if at >= 0:
            para = [ln[at + len("Domain:"):].strip()]
            for nxt in lines[i + 1:]:
                if not nxt:
                    break
                para.append(nxt)
            return " ".join(p for p in para if p)
    return ""


REGISTRY: dict[str, Converter] = {}


def converter(name: str, inverse: str | None = None) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Register `func` under `name`; `inverse` names the converter that undoes it."""

    def register(func: Callable[..., Any]) -> Callable[..., Any]:
        if name in REGISTRY:
            raise RuntimeError(f"converter {name!r} registered twice")
        doc = (func.__doc__ or "").strip()
        REGISTRY[name] = Converter(name, func, inverse, doc.split("\n")[0], _domain(doc))
        return func

    return register


def get(name: str) -> Converter:
    load_all()
    try:
        return REGISTRY[name]
    except KeyError:
        raise KeyError(f"unknown converter {name!r}") from None


def unwrap(value: Any) -> tuple[Any, str | None]:
    """Split an `Approx` into (value, reason); plain values give (value, None)."""
    if isinstance(value, Approx):
        return value.value, value.reason
    if isinstance(value, Note):
        return value.value, None
    return value, None


_LOADED = False
_LOAD_LOCK = threading.RLock()


def load_all() -> None:
    """Import every converter module so that the registry is complete.

    Thread-safe (`verify --jobs` converts scenes side by side): the flag is set only once every module
    is imported, so no thread sees a half-filled registry; the lock is re-entrant because a converter
    module may itself call get() while it is imported."""
    global _LOADED
    if _LOADED:
        return
    import importlib
    import pkgutil

    with _LOAD_LOCK:
        if _LOADED:
            return
        for info in pkgutil.iter_modules(__path__):
            importlib.import_module(f"{__name__}.{info.name}")
        _LOADED = True
