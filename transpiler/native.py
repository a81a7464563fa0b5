"""The native tree: what a reader produces and a writer consumes.

A native tree knows syntax, not semantics: every node is one directive or XML
element of its format, with its parameters typed as the file typed them and
with the source location of each. Readers resolve the format's *structure*
(pbrt's graphics-state stack, Mitsuba's nesting, includes, `$name`
substitution) so that every format arrives here in the same shape; the rule
engine then maps nodes to the canonical tree by (kind, type).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Union

import numpy as np

from .errors import Loc

# Node kinds shared by every format.
KINDS = (
    "camera", "film", "sampler", "filter", "integrator", "accelerator",
    "material", "texture", "medium", "light", "shape", "instance",
)


@dataclass
class Param:
    """One parameter as written in the file.

    `type` is the format's own type name after reader normalisation:
    integer, float, bool, string, rgb, srgb, spectrum, blackbody, point, vector,
    normal, point2, texture (a reference to a texture by name), ref (a reference
    to any other node by id), node (an inline nested Node).
    `value`: a Python scalar for one number/bool/string, a numpy array (float64,
    or int64 for integer) for several numbers, a list of str for several
    strings, a Node for `node`, an id for `texture`/`ref`. Spectrum pairs are an
    (N, 2) float64 array; a spectrum file is a str (path as written) with
    `extra["file"]=True`; blackbody is np.array([T, scale]).
    """

    type: str
    value: Any
    loc: Loc | None = None
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass
class Node:
    """One scene element in its native form.

    kind: one of KINDS. type: the plugin/directive type (`matte`, `roughplastic`).
    id: the name a file gives it (MakeNamedMaterial name, Mitsuba id), if any.
    transform: 4x4 float64, column-vector convention (p' = M @ p), object to
      world, except for pbrt cameras where it is the CTM at `Camera`
      (world to camera), as the file defines it.
    children: role -> Node or id string: 'bsdf' (the material of a shape),
      'emitter' (area light of a shape), 'interior'/'exterior' (media),
      'bsdf_0..n' (nested materials of a material), 'texture' etc.
    extra: format-specific facts the reader keeps for the rules
      (e.g. pbrt texture data type 'float'/'spectrum', 'object' name for shapes
      inside ObjectBegin, 'reverse_orientation').
    """

    kind: str
    type: str
    params: dict[str, Param] = field(default_factory=dict)
    loc: Loc | None = None
    id: str | None = None
    transform: np.ndarray | None = None
    children: dict[str, Union["Node", str]] = field(default_factory=dict)
    extra: dict[str, Any] = field(default_factory=dict)


@dataclass
class NativeScene:
    """All nodes of one scene, in document order, plus the files it was read from."""

    format: str
    source: Path
    nodes: list[Node] = field(default_factory=list)
    files: list[Path] = field(default_factory=list)
    # Scene-level facts (Mitsuba version string, pbrt WorldBegin seen, ...).
    extra: dict[str, Any] = field(default_factory=dict)

    def of_kind(self, kind: str) -> list[Node]:
        return [n for n in self.nodes if n.kind == kind]
