"""Accuracy knobs of the approximate conversion steps: one table, three levels, per-knob overrides (issue 7).

Each knob names the setting of one approximate step; the rule tables name the knobs a fallback reads
(`accuracy:` in a table's `fallbacks`, checked by `transpiler lint`), and the report records every value
used. `--accuracy fast|default|high` picks a column of `KNOBS`; `--set NAME=VALUE` overrides one knob.
The levels sit on the error-against-time curves that `python -m transpiler.bench accuracy` measures
(benchmarks/accuracy.py): `default` at the knee, where more work stops buying much accuracy, `fast` a step
below it, `high` well past it.
"""
from __future__ import annotations

from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from typing import Any

LEVELS = ("fast", "default", "high")


@dataclass(frozen=True)
class Knob:
    """One setting of an approximate step: its values per level, the exporter option it sets, and its range."""

    name: str
    doc: str
    levels: tuple[Any, Any, Any]  # fast, default, high; None = decided by the source (e.g. its texel count)
    option: str
    kind: type
    low: float
    high: float

    def parse(self, text: Any) -> Any:
        """A value from `--set`, checked against the knob's type and range (ValueError with one line)."""
        try:
            value = self.kind(text)
        except (TypeError, ValueError):
            raise ValueError(f"--set {self.name}: expected {self.kind.__name__}, got {text!r}") from None
        if not self.low <= value <= self.high:
            raise ValueError(f"--set {self.name}: {value} is outside [{self.low:g}, {self.high:g}]")
        return value


KNOBS: dict[str, Knob] = {k.name: k for k in (
    Knob("tessellation.segments", "segments around a full circle when an analytic shape is tessellated "
         "(max deviation from the surface falls as 1/segments^2)", (32, 64, 256), "tessellation", int, 3, 65536),
    Knob("envmap.supersample", "S x S samples per texel when an environment map is resampled",
         (2, 4, 8), "envmap_supersample", int, 1, 64),
    Knob("envmap.resolution", "size of a resampled environment map (the side of pbrt-v4's square, the width of a "
         "lat-long map); unset: the source's texel count", (None, None, None), "envmap_resolution", int, 4, 65536),
    Knob("spectrum.step_nm", "wavelength step (nm) of the CIE 1931 integration that reduces named spectra and "
         "blackbodies to RGB (converters/common/spectrum.py; the error stops falling at the table's own 1 nm)",
         (5.0, 1.0, 0.5), "spectrum_step_nm", float, 0.05, 50.0),
    Knob("fit.quadrature", "node-count multiplier of the Gauss-Legendre quadrature of the plastic albedo fit "
         "(converters/common/plastic_fit.py: 64 x 96 x 48 nodes at 1)", (0.25, 0.5, 1.0), "fit_quadrature", float, 0.0625, 8.0),
)}

#: The knob values of the conversion running in this thread (api.save sets them): for converters that are
#: given values only, not the exporter's options (a spectrum's reduction to RGB).
_CURRENT: ContextVar[Mapping[str, Any] | None] = ContextVar("transpiler_accuracy", default=None)


def value(name: str) -> Any:
    """The value of knob `name` in the running conversion, or its `default` level outside one."""
    current = _CURRENT.get()
    if current is not None and current.get(name) is not None:
        return current[name]
    return KNOBS[name].levels[LEVELS.index("default")]


@contextmanager
def using(values: Mapping[str, Any]) -> Iterator[None]:
    """Make `values` the running conversion's knobs for the block (thread- and context-local)."""
    token = _CURRENT.set(dict(values))
    try:
        yield
    finally:
        _CURRENT.reset(token)


def resolve(level: str = "default", settings: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Knob name -> value for `level`, with `settings` (name -> value or text) applied on top."""
    if level not in LEVELS:
        raise ValueError(f"--accuracy must be one of {', '.join(LEVELS)}, not {level!r}")
    values = {name: knob.levels[LEVELS.index(level)] for name, knob in KNOBS.items()}
    for name, raw in (settings or {}).items():
        if name not in KNOBS:
            raise ValueError(f"--set {name}: no such accuracy knob (known: {', '.join(sorted(KNOBS))})")
        if raw is not None:
            values[name] = KNOBS[name].parse(raw)
    return values


def parse_sets(items: list[str] | None) -> dict[str, str]:
    """`--set NAME=VALUE` arguments -> {name: text}."""
    out: dict[str, str] = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep or not name or not value:
            raise ValueError(f"--set takes NAME=VALUE, got {item!r}")
        out[name.strip()] = value.strip()
    return out


def options(values: Mapping[str, Any]) -> dict[str, Any]:
    """The exporter options these knob values set (the names the fallbacks read)."""
    return {KNOBS[name].option: value for name, value in values.items()}
