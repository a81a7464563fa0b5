"""The pbrt-v4 dialect: what pbrt-v4 reads differently from pbrt-v3, on the shared grammar and graphics state.

pbrt-v4's parser (mmp/pbrt-v4 src/pbrt/parser.cpp) and scene builder (src/pbrt/scene.cpp BasicSceneBuilder) keep
pbrt-v3's syntax and change these: the type names (src/pbrt/paramdict.cpp ParameterTypeTraits), bare
`true`/`false` bools, one-value `blackbody`, named spectra (src/pbrt/util/spectrum.cpp GetNamedSpectrum),
`integer` values that must be integer literals, the directives `Import`, `ColorSpace`, `Option` and `Attribute`,
no `WorldEnd`, `TransformBegin` saving the whole graphics state, global named materials and textures with
forward references to named materials, the default `diffuse` material, and misplaced directives as errors.
The rest is pbrt-v3's (readers/pbrt_v3.py).
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ..errors import Loc, ParseError
from ..native import NativeScene, Node, Param
from .pbrt_grammar import describe
from .pbrt_state import Frame
from .pbrt_tokens import STRING, WORD, Lexer, Token, is_integer, is_number
from .pbrt_v3 import OPTIONS_ONLY, WORLD_ONLY, PbrtV3Reader

__all__ = ["PbrtV4Reader", "TYPES", "GROUPS", "NAMED_SPECTRA"]

# Declared type -> normalised Param.type. pbrt-v4 accepts exactly these names
# (src/pbrt/paramdict.cpp ParameterTypeTraits); `normal3` is refused by pbrt-v4
# but written by third-party tools, so it is read with a warning.
TYPES = {
    "integer": "integer", "float": "float",
    "point2": "point2", "vector2": "vector2",
    "point3": "point", "vector3": "vector",
    "normal": "normal", "normal3": "normal3",  # normal3: read as normal, with a warning
    "bool": "bool", "string": "string", "texture": "texture",
    "rgb": "rgb", "blackbody": "blackbody", "spectrum": "spectrum",
}
# pbrt-v4 blackbody takes one temperature (src/pbrt/paramdict.cpp GetOneSpectrum).
GROUPS = {"point2": 2, "vector2": 2, "point": 3, "vector": 3, "normal": 3,
          "rgb": 3, "blackbody": 1}
# pbrt-v4 GetNamedSpectrum (src/pbrt/util/spectrum.cpp); any other string is a file name.
_SENSORS = ("canon_eos_100d", "canon_eos_1dx_mkii", "canon_eos_200d", "canon_eos_200d_mkii",
            "canon_eos_5d", "canon_eos_5d_mkii", "canon_eos_5d_mkiii", "canon_eos_5d_mkiv",
            "canon_eos_5ds", "canon_eos_m", "hasselblad_l1d_20c", "nikon_d810", "nikon_d850",
            "sony_ilce_6400", "sony_ilce_7m3", "sony_ilce_7rm3", "sony_ilce_9")
NAMED_SPECTRA = frozenset(
    [f"glass-{g}" for g in ("BK7", "BAF10", "FK51A", "LASF9", "F5", "F10", "F11")]
    + [f"metal-{m}-{q}" for m in ("Ag", "Al", "Au", "Cu", "CuZn", "MgO", "TiO2") for q in ("eta", "k")]
    + ["stdillum-A", "stdillum-D50", "stdillum-D65", "illum-acesD60"]
    + [f"stdillum-F{i}" for i in range(1, 13)]
    + [f"{s}_{c}" for s in _SENSORS for c in "rgb"])
# `Option` names pbrt-v4 knows (src/pbrt/scene.cpp BasicSceneBuilder::Option); others are fatal.
_OPTIONS = {"disablepixeljitter": "bool", "disabletexturefiltering": "bool",
            "disablewavelengthjitter": "bool", "displacementedgescale": "float",
            "msereferenceimage": "string", "msereferenceout": "string",
            "rendercoordsys": "string", "seed": "integer", "forcediffuse": "bool",
            "pixelstats": "bool", "wavefront": "bool"}
_COLOR_SPACES = {"srgb", "rec2020", "aces2065-1", "dci-p3"}
# Directive -> `Attribute` target whose defaults it takes (src/pbrt/scene.cpp Attribute).
_ATTRIBUTE_KIND = {"Shape": "shape", "LightSource": "light", "AreaLightSource": "light",
                   "Material": "material", "MakeNamedMaterial": "material",
                   "MakeNamedMedium": "medium", "Texture": "texture"}
# src/pbrt/scene.cpp VERIFY_WORLD / VERIFY_OPTIONS (fatal in pbrt-v4).
_WORLD_ONLY = (WORLD_ONLY - {"TransformBegin", "TransformEnd", "WorldEnd"}) | {"Import"}


_IMPORT_END = "\x00ImportEnd"  # a token no file can contain: the end of an Import-ed file


class _ImportLexer(Lexer):
    """The lexer of an `Import`ed file: at its end it hands out one `_IMPORT_END` word, so the
    reader restores the graphics state the file started from (pbrt-v4 scene.cpp Import)."""

    _ended = False

    def next(self) -> Token | None:
        tok = super().next()
        if tok is None and not self._ended:
            self._ended = True
            return Token(WORD, _IMPORT_END, self.end)
        return tok


class PbrtV4Reader(PbrtV3Reader):
    """pbrt-v4 syntax on top of the v3 graphics state (mmp/pbrt-v4 src/pbrt/parser.cpp, scene.cpp).

    Differences from v3: bare `true`/`false` bools (a quoted one is fatal in v4), the v4 type
    names, one-value `blackbody`, named spectra, `integer` values that must be integer
    literals, `Import`, `ColorSpace`, `Option`, `Attribute`, no `WorldEnd`, TransformBegin
    saving the whole graphics state, global (unscoped) named materials and textures with
    forward references to named materials, and misplaced directives as errors."""

    types = TYPES
    groups = GROUPS
    truncate_integers = False
    spectrum_texture_names = ("spectrum",)  # "color" is fatal in pbrt-v4 (scene.cpp Texture)
    texture_names_hint = "float or spectrum"

    def __init__(self, path: Path, dialect: str):
        super().__init__(path, dialect)
        self.attrs: dict[str, dict[str, Param]] = {}
        self._attr_stack: list[dict[str, dict[str, Param]]] = []
        self._pending_materials: list[tuple[Node, str]] = []
        self.scene.extra["options"] = {}
        self.scene.extra["color_spaces"] = []
        self.handlers.update({
            "Import": self._import, _IMPORT_END: self._import_end,
            "ColorSpace": self._color_space, "Option": self._option,
            "Attribute": self._attribute,
        })

    def read(self) -> NativeScene:
        scene = super().read()
        # pbrt-v4 has no WorldEnd: the world block runs to the end of the input.
        self.warnings[:] = [w for w in self.warnings if not w.endswith("no WorldEnd")]
        for node, name in self._pending_materials:
            mid = self.state.materials.get(name)
            if mid is None:
                raise ParseError(f"named material '{name}' is not defined", node.loc)
            node.children["bsdf"] = mid
        return scene

    def _allowed(self, tok: Token) -> bool:
        name = tok.value
        if self.in_world and name in OPTIONS_ONLY:
            raise self.lex.error(f"'{name}' is not allowed inside the world block", tok)
        if not self.in_world and name in _WORLD_ONLY:
            raise self.lex.error(f"'{name}' is only allowed inside the world block", tok)
        return True

    # -- parameters ------------------------------------------------------------
    def _params(self) -> dict[str, Param]:
        params = super()._params()
        for name, p in params.items():
            if p.type == "normal3":
                p.type = "normal"
                self._warn(f"parameter type 'normal3' of '{name}': pbrt-v4 accepts only 'normal' "
                           "(paramdict.cpp); read as normal", p.loc, key=("normal3", name))
            if p.extra.pop("named", False):
                p.type = "named"
        kind = _ATTRIBUTE_KIND.get(self.dtok.value) if self.dtok is not None else None
        defaults = self.attrs.get(kind) if kind else None
        if defaults:
            merged = {k: Param(p.type, p.value, p.loc, {**p.extra, "attribute": True})
                      for k, p in defaults.items()}
            merged.update(params)  # the directive's own parameters take precedence
            return merged
        return params

    def _bools(self, name: str, vtok: Token, words: list[Token]) -> Any:
        """pbrt-v4 bools: bare true or false; a quoted one, or any other word, is fatal (parser.cpp)."""
        lex = self.lex
        out = []
        for t in words:
            if t.kind != WORD or t.value not in ("true", "false"):
                raise lex.error(f"bool parameter '{name}' takes bare true or false in pbrt-v4, "
                                f"got {describe(t)}", t)
            out.append(t.value == "true")
        if not out:
            raise lex.error(f"bool parameter '{name}' has no value", vtok)
        return out[0] if len(out) == 1 else np.array(out, dtype=bool)

    def _convert(self, ptype: str, name: str, vtok: Token, items: list[Token] | None,
                 loc: Loc, extra: dict[str, Any]) -> Any:
        lex = self.lex
        if ptype == "normal3":
            ptype = "normal"
        if ptype == "blackbody":
            arr = self._numeric(vtok, items, False)
            if arr.size != 1:
                raise lex.error(f"blackbody parameter '{name}' takes one temperature in pbrt-v4, "
                                f"got {arr.size} values", vtok)
            return arr
        if ptype == "spectrum":
            words = [vtok] if vtok.kind == STRING else (items or [])
            if len(words) == 1 and words[0].kind == STRING and words[0].value in NAMED_SPECTRA:
                extra["named"] = True
                return words[0].value
            if words and all(t.kind == STRING for t in words) and len(words) > 1:
                raise lex.error(f"spectrum parameter '{name}' takes one named spectrum or file", vtok)
            value = super()._convert(ptype, name, vtok, items, loc, extra)
            if isinstance(value, np.ndarray) and value.size and np.any(np.diff(value[:, 0]) <= 0):
                raise lex.error(f"spectrum parameter '{name}': wavelengths must increase", vtok)
            return value
        return super()._convert(ptype, name, vtok, items, loc, extra)

    # -- state -------------------------------------------------------------------
    def _push(self, tok: Token, kind: str, save_state: bool) -> None:
        super()._push(tok, kind, save_state)
        self._attr_stack.append(self.attrs)
        # Named materials and textures are global in pbrt-v4 (scene.cpp): the child shares them.
        self.state.owned = {"materials", "ftex", "stex"}

    def _pop(self, tok: Token, kind: str) -> Frame:
        f = super()._pop(tok, kind)
        self.attrs = self._attr_stack.pop()
        return f

    def _transform_begin(self, tok: Token) -> None:
        # pbrt-v4 reads TransformBegin as AttributeBegin (parser.cpp): the whole state is saved.
        self._warn("TransformBegin is deprecated in pbrt-v4 and saves the whole graphics state",
                   self._loc(tok), key="transformbegin")
        self._push(tok, "TransformBegin", True)

    def _world_end(self, tok: Token) -> None:
        self._warn("WorldEnd is not a pbrt-v4 directive (pbrt-v4 refuses it); ignored", self._loc(tok))

    def _shape_material(self, loc: Loc) -> tuple[str, bool]:
        st = self.state
        if st.named_material is not None and st.named_material not in st.materials:
            # pbrt-v4 allows NamedMaterial before MakeNamedMaterial; resolved at the end.
            return st.named_material, True
        had_default = self._default_material is not None
        result = super()._shape_material(loc)
        if not had_default and self._default_material is not None:
            # pbrt-v4's default material is diffuse 0.5 (scene.cpp GraphicsState), not v3's matte.
            next(n for n in reversed(self.nodes) if n.id == self._default_material).type = "diffuse"
        return result

    def _shape(self, tok: Token) -> None:
        super()._shape(tok)
        node = self.nodes[-1]
        name = self.state.named_material
        if name is not None and node.children.get("bsdf") == name and name not in self.state.materials:
            self._pending_materials.append((node, name))

    # -- v4 directives -------------------------------------------------------------
    def _import(self, tok: Token) -> None:
        """Import: the file starts from a copy of the graphics state and its changes do not come back
        (like Include inside AttributeBegin/End); names it defines are global (src/pbrt/scene.cpp BasicSceneBuilder)."""
        self._allowed(tok)
        self._push(tok, "Import", True)
        self._include(tok)
        self.lex.__class__ = _ImportLexer

    def _import_end(self, tok: Token) -> None:
        f = self.stack[-1] if self.stack else None
        if f is not None and f.kind != "Import":
            raise ParseError(f"{f.kind} is not closed at the end of the imported file", f.loc)
        self._pop(tok, "Import")

    def _attribute(self, tok: Token) -> None:
        ttok = self._string_arg()
        target = ttok.value
        params = self._params()
        if target not in ("shape", "light", "material", "medium", "texture"):
            raise self.lex.error(f"Attribute target '{target}' unknown "
                                 "(shape, light, material, medium or texture expected)", ttok)
        self.attrs = {**self.attrs, target: {**self.attrs.get(target, {}), **params}}

    def _color_space(self, tok: Token) -> None:
        ntok = self._string_arg()
        name = ntok.value.lower()
        if name not in _COLOR_SPACES:
            raise self.lex.error(f"color space '{ntok.value}' unknown "
                                 f"({', '.join(sorted(_COLOR_SPACES))} expected)", ntok)
        self.scene.extra["color_spaces"].append((name, str(self._loc(tok))))
        if name != "srgb":
            self._warn(f"ColorSpace '{ntok.value}': RGB values that follow are read as sRGB; "
                       "other colour spaces are not converted", self._loc(tok), key=("colorspace", name))

    def _option(self, tok: Token) -> None:
        ntok = self._string_arg()
        vtok = self._need("an option value")
        parts = ntok.value.split()
        name = parts[-1] if parts else ""
        kind = _OPTIONS.get(name.lower())
        if kind is None:
            raise self.lex.error(f"unknown option '{ntok.value}'", ntok)
        v = vtok.value
        if kind == "bool":
            if vtok.kind == STRING or v not in ("true", "false"):
                raise self.lex.error(f"option '{name}' expects true or false, got {describe(vtok)}", vtok)
            value: Any = v == "true"
        elif kind == "string":
            value = v
        elif vtok.kind != WORD or not (is_integer(v) if kind == "integer" else is_number(v)):
            raise self.lex.error(f"option '{name}' expects a{'n integer' if kind == 'integer' else ' number'}, "
                                 f"got {describe(vtok)}", vtok)
        else:
            value = int(v) if kind == "integer" else float(v)
        self.scene.extra["options"][name.lower()] = value
