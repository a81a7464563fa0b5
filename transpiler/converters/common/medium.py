"""Participating-medium values that more than one format spells alike: Mitsuba's Henyey-Greenstein phase
node (0.6 and 3) and constant medium coefficients as RGB triples."""
from __future__ import annotations

from typing import Any

import numpy as np

from ...native import Node, Param
from .. import Approx, converter


@converter(inverse="common.medium.node_of_g")
def g_of(node: Any) -> Any:
    """A Mitsuba phase function node as Henyey-Greenstein g: isotropic 0, hg its g (default 0.8).

    Domain: a Mitsuba phase node (isotropic: 0; hg: its g, default 0.8; another type: isotropic, reported) or a
    number (passed): exact; round trip with common.medium.node_of_g exact for g in [-1, 1]."""
    if isinstance(node, Node):
        if node.type == "isotropic":
            return 0.0
        if node.type == "hg":
            p = node.params.get("g")
            return float(p.value) if p is not None else 0.8
        return Approx(0.0, f"phase function {node.type!r} became isotropic")
    return float(node)


@converter(inverse=g_of)
def node_of_g(g: Any) -> Node:
    """Henyey-Greenstein g as a Mitsuba phase node (isotropic when g = 0).

    Domain: a number g: 0 gives an isotropic node, any other an hg node with g, exact (Mitsuba itself refuses |g| >=
    1); a non-number raises."""
    if float(g) == 0.0:
        return Node(kind="phase", type="isotropic")
    return Node(kind="phase", type="hg", params={"g": Param("float", float(g))})


def coefficient_rgb(v: Any) -> np.ndarray | None:
    """A constant medium coefficient as an RGB triple (None for textures or spectra)."""
    if v is None:
        return np.zeros(3)
    if isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool):
        return np.full(3, float(v))
    if isinstance(v, dict) and "rgb" in v:
        return np.asarray(v["rgb"], dtype=np.float64).reshape(3)
    if isinstance(v, (list, tuple, np.ndarray)) and np.size(v) in (1, 3):
        return np.resize(np.asarray(v, dtype=np.float64).reshape(-1), 3)
    return None


def gray_or_rgb(a: np.ndarray) -> Any:
    """An RGB triple as a canonical value: a plain number when gray."""
    a = np.asarray(a, dtype=np.float64)
    return float(a[0]) if np.all(a == a[0]) else {"rgb": [float(c) for c in a]}
