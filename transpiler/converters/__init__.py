"""Named value converters that rule tables refer to (`common.roughness.pbrt3_to_alpha`).

A converter is a small pure function registered under its module below this
package and its own name (`common.roughness.pbrt3_to_alpha` is the function
pbrt3_to_alpha of common/roughness.py), with the name of its inverse where one
exists. The modules are grouped by owner: `common/` (what several formats
share), one module or package per format (`pbrt_v3`, `pbrt_v4`, `mitsuba_0_6`,
`mitsuba_3`, `luxrender`, `luxcore`: only that format's rules name them) and
`fallbacks/` (export fallbacks by canonical class). Forward converters run on import
(native value -> canonical value); the inverse runs on export. Extra
positional arguments are other parameter values named by the rule (`args`
on import are native names, `export_args` on export are canonical names).

A converter that cannot represent its input exactly returns `Approx(value,
reason)`; the engine records that as `approximated` in the report. It never
returns NaN or inf: out-of-domain input is clamped with an Approx, or raises
`ValueError` with a one-line message.
"""
from __future__ import annotations

import importlib
import pkgutil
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

#: The packages whose converters any format's rules may name; every other top-level module or package holds one
#: format's converters (format_module), which only that format's rules name.
SHARED = ("common", "fallbacks")


def format_module(fmt: str) -> str:
    """The module or package of format `fmt`'s converters: its id with `-` and `.` as `_` (`pbrt-v4` -> `pbrt_v4`)."""
    return fmt.replace("-", "_").replace(".", "_")


def name_of(func: Callable[..., Any]) -> str:
    """The registered name of converter function `func`: its module below this package, a dot, its name
    (`common.roughness.pbrt3_to_alpha`)."""
    module = func.__module__
    if not module.startswith(__name__ + "."):
        raise RuntimeError(f"converter {func.__name__!r} is defined outside {__name__} ({module})")
    return f"{module[len(__name__) + 1:]}.{func.__name__}"


def converter(func: Callable[..., Any] | None = None, *,
              inverse: str | Callable[..., Any] | None = None) -> Any:
    """Register `func` under `<module>.<function>` (name_of); `inverse` is the converter that undoes it: its
    function, or its full name when it is defined further down or elsewhere. Used bare (`@converter`) or with
    the inverse (`@converter(inverse=...)`)."""

    def register(f: Callable[..., Any]) -> Callable[..., Any]:
        name = name_of(f)
        if name in REGISTRY:
            raise RuntimeError(f"converter {name!r} registered twice")
        inv = inverse if inverse is None or isinstance(inverse, str) else name_of(inverse)
        doc = (f.__doc__ or "").strip()
        REGISTRY[name] = Converter(name, f, inv, doc.split("\n")[0], _domain(doc))
        return f

    return register(func) if func is not None else register


def get(name: str) -> Converter:
    """The converter registered as `name`. Its module is imported alone first (the name says which), so that
    a conversion imports the few converter modules its rules name rather than all of them. A converter is
    handed out only once its module has finished importing (import_module waits for another thread's import
    of the same module), so it never runs before the module-level names it calls exist."""
    conv = REGISTRY.get(name)
    if conv is not None and _LOADED:
        return conv
    module = name.rpartition(".")[0]
    if conv is not None and module in _READY:
        return conv
    if module:
        try:
            importlib.import_module(f"{__name__}.{module}")
        except ModuleNotFoundError:
            pass
        else:
            _READY.add(module)
        conv = REGISTRY.get(name)
    if conv is None:
        load_all()
        conv = REGISTRY.get(name)
    if conv is None:
        raise KeyError(f"unknown converter {name!r}")
    return conv


def unwrap(value: Any) -> tuple[Any, str | None]:
    """Split an `Approx` into (value, reason); plain values give (value, None)."""
    if isinstance(value, Approx):
        return value.value, value.reason
    if isinstance(value, Note):
        return value.value, None
    return value, None


_LOADED = False
_LOAD_LOCK = threading.RLock()
#: Converter modules (below this package) whose import has finished, for `get`.
_READY: set[str] = set()


def load_all() -> None:
    """Import every converter module (subpackages included) so that the registry is complete, and check that
    every inverse a converter names is registered.

    Thread-safe (`verify --jobs` converts scenes side by side): the flag is set only once every module
    is imported, so no thread sees a half-filled registry; the lock is re-entrant so that a load started while
    another is under way in the same thread returns."""
    global _LOADED
    if _LOADED:
        return
    with _LOAD_LOCK:
        if _LOADED:
            return
        for info in pkgutil.walk_packages(__path__, prefix=f"{__name__}."):
            importlib.import_module(info.name)
        missing = sorted(f"{c.name} -> {c.inverse}" for c in REGISTRY.values()
                         if c.inverse and c.inverse not in REGISTRY)
        if missing:
            raise RuntimeError(f"converters name an inverse that is not registered: {', '.join(missing)}")
        _LOADED = True
