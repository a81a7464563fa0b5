"""Typed values between native parameters and the canonical tree.

Canonical typed values: numbers/bools/strings, {"rgb": [r,g,b]} (linear
Rec.709), {"spectrum": [[nm, v], ...]}, {"spectrum_file": path},
{"blackbody": T, "scale": s} (absolute Planck radiance x s), {"named": name},
{"texture": id}, {"ref": material id}, {"medium": id}, {"file": path}, 4x4 or
bulk numpy arrays. Format-specific meanings (pbrt-v3's peak-normalised
blackbody, Mitsuba's srgb) are named converters in the table's `values`.
"""
from __future__ import annotations

from typing import Any

import numpy as np

SMALL = 16  # numeric arrays up to this size become lists in the tree


def plain(value: Any) -> Any:
    """Numpy scalars to Python, small arrays to lists, big arrays kept as arrays."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        if value.ndim == 2 and value.shape == (4, 4):
            return value.astype(np.float64)
        if value.size <= SMALL and value.ndim == 1:
            return value.tolist()  # each item as .item() gives it
        return value
    return value


def from_literal(value: Any, slot: str | None) -> Any:
    """A default written in a rule table, as a canonical value for a slot type."""
    if slot in ("spectrum",) and isinstance(value, list) and len(value) == 3:
        return {"rgb": [float(v) for v in value]}
    if isinstance(value, dict):
        return dict(value)
    if slot == "matrix" and value is not None:
        return np.asarray(value, dtype=np.float64).reshape(4, 4)
    return value
