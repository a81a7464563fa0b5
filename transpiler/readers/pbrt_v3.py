"""The pbrt-v3 dialect: its parameter types, its directive table and where it differs from the shared state.

pbrt-v3 (mmp/pbrt-v3 src/core/parser.cpp, src/core/api.cpp, src/core/paramset.cpp) is the base the other dialects
start from: LuxRender 1.x forked from its predecessor and keeps its graphics state (readers/luxrender.py), and
pbrt-v4 changed a list of things on top of it (readers/pbrt_v4.py). What is pbrt-v3's own is here: the type names
it accepts (`point`, `color`, `xyz`... beside `point3`, `rgb`), values per item (extra ones dropped with a
warning), integers truncated, the directive table, misplaced directives ignored with a warning
(VERIFY_OPTIONS / VERIFY_WORLD), LookAt with a parallel up vector giving the identity, and WorldEnd, which resets
the graphics state and takes the camera's medium from the state current there. The grammar is
readers/pbrt_grammar.py, the graphics state readers/pbrt_state.py.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .. import transforms
from ..errors import ParseError
from .pbrt_state import IDENTITY, PbrtSceneBuilder, State
from .pbrt_tokens import Token

__all__ = ["PbrtV3Reader", "TYPES", "GROUPS", "OPTIONS_ONLY", "WORLD_ONLY"]

# Declared type -> normalised Param.type (pbrt-v3 api; `normal3` accepted as
# third-party tools write it).
TYPES = {
    "integer": "integer", "float": "float",
    "point2": "point2", "vector2": "vector2",
    "point3": "point", "point": "point", "vector3": "vector", "vector": "vector",
    "normal": "normal", "normal3": "normal",
    "bool": "bool", "string": "string", "texture": "texture",
    "rgb": "rgb", "color": "rgb", "xyz": "xyz",
    "blackbody": "blackbody", "spectrum": "spectrum",
}
# Values per item; extra values are dropped with a warning, as pbrt-v3 does.
GROUPS = {"point2": 2, "vector2": 2, "point": 3, "vector": 3, "normal": 3,
          "rgb": 3, "xyz": 3, "blackbody": 2}
# Directives allowed only before WorldBegin, and only inside the world block (src/core/api.cpp
# VERIFY_OPTIONS / VERIFY_WORLD).
OPTIONS_ONLY = {"Camera", "Film", "Sampler", "PixelFilter", "Integrator",
                "Accelerator", "TransformTimes", "WorldBegin"}
WORLD_ONLY = {"AttributeBegin", "AttributeEnd", "TransformBegin", "TransformEnd",
              "Texture", "Material", "MakeNamedMaterial", "NamedMaterial",
              "LightSource", "AreaLightSource", "Shape", "ReverseOrientation",
              "ObjectBegin", "ObjectEnd", "ObjectInstance", "WorldEnd"}


class PbrtV3Reader(PbrtSceneBuilder):
    """pbrt-v3's dialect of the grammar and graphics state."""

    types = TYPES
    groups = GROUPS
    truncate_integers = True
    spectrum_texture_names: tuple[str, ...] = ("spectrum", "color")
    texture_names_hint = "float, spectrum or color"
    luxrender_escapes = False  # the string escapes of LuxRender's lexer (pbrt_tokens._LUX_ESCAPE_RE)

    def __init__(self, path: Path, dialect: str):
        super().__init__(path, dialect)
        self.handlers = {
            "Accelerator": self._options_node, "ActiveTransform": self._active_transform,
            "AreaLightSource": self._area_light, "AttributeBegin": self._attribute_begin,
            "AttributeEnd": self._attribute_end, "Camera": self._camera_directive,
            "ConcatTransform": self._concat_transform, "CoordinateSystem": self._coordinate_system,
            "CoordSysTransform": self._coord_sys_transform, "Film": self._options_node,
            "Identity": self._identity, "Include": self._include,
            "Integrator": self._options_node, "LightSource": self._light_source,
            "LookAt": self._look_at, "MakeNamedMaterial": self._make_named_material,
            "MakeNamedMedium": self._make_named_medium, "Material": self._material,
            "MediumInterface": self._medium_interface, "NamedMaterial": self._named_material,
            "ObjectBegin": self._object_begin, "ObjectEnd": self._object_end,
            "ObjectInstance": self._object_instance, "PixelFilter": self._options_node,
            "ReverseOrientation": self._reverse_orientation, "Rotate": self._rotate,
            "Sampler": self._options_node, "Scale": self._scale, "Shape": self._shape,
            "Texture": self._texture, "Transform": self._transform,
            "TransformBegin": self._transform_begin, "TransformEnd": self._transform_end,
            "TransformTimes": self._transform_times, "Translate": self._translate,
            "WorldBegin": self._world_begin, "WorldEnd": self._world_end,
        }

    def _allowed(self, tok: Token) -> bool:
        """pbrt-v3's VERIFY_OPTIONS / VERIFY_WORLD: a misplaced directive is ignored."""
        name = tok.value
        if self.in_world and name in OPTIONS_ONLY:
            self._warn(f"'{name}' is not allowed inside the world block; pbrt-v3 ignores it",
                       self._loc(tok))
            return False
        if not self.in_world and name in WORLD_ONLY:
            self._warn(f"'{name}' is only allowed inside the world block; pbrt-v3 ignores it",
                       self._loc(tok))
            return False
        return True

    def _bools(self, name: str, vtok: Token, words: list[Token]) -> Any:
        """pbrt-v3 bools: "true" or "false", quoted or not; any other value is false, with a warning
        (src/core/parser.cpp). The LuxRender reader inherits this reading."""
        out = []
        for t in words:
            if t.value == "true":
                out.append(True)
            elif t.value == "false":
                out.append(False)
            else:
                self._warn(f"value '{t.value}' unknown for bool parameter '{name}'; "
                           "using false", self.lex.loc(t))
                out.append(False)
        return out[0] if len(out) == 1 else np.array(out, dtype=bool)

    def _look_at(self, tok: Token) -> None:
        v = self._number_args(9)
        eye, target, up = np.array(v[0:3]), np.array(v[3:6]), np.array(v[6:9])
        d, un = target - eye, np.linalg.norm(up)
        dn = np.linalg.norm(d)
        if dn and (un == 0 or np.linalg.norm(np.cross(up / un, d / dn)) < 1e-12):
            # pbrt-v3 LookAt: "up" parallel to the view direction -> identity, with an error.
            self._warn("LookAt: up vector and viewing direction are parallel; "
                       "pbrt-v3 uses the identity transformation", self._loc(tok))
            return
        try:
            m = transforms.inverse(transforms.look_at_to_world(eye, target, up))
        except ValueError as e:
            raise ParseError(f"LookAt: {e}", self._loc(tok)) from None
        self._post(m)

    def _world_end(self, tok: Token) -> None:
        if not self._allowed(tok):
            return
        if self.stack:
            f = self.stack[-1]
            raise ParseError(f"{f.kind} is not closed before WorldEnd", f.loc)
        if self._camera is not None:
            cam, name = self._camera
            if self.state.outside != name:
                self._warn("pbrt-v3 gives the camera the outside medium current at WorldEnd "
                           f"('{self.state.outside}'), not the one at Camera ('{name}')",
                           self._loc(tok))
        self.world_end, self.in_world, self.after_world_end = True, False, True
        # pbrt-v3 resets the graphics state, the CTM and the named coordinate systems.
        self.state = State()
        self.ctm, self.active = (IDENTITY, IDENTITY), "All"
        self.coords = {}
