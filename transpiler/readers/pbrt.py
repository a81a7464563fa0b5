"""pbrt scene reader: syntax plus the graphics-state stack, to a NativeScene.

The reader resolves the *structure* of the file the way pbrt-v3 does
(src/core/api.cpp): the CTM stack, named coordinate systems, the current
material / area light / media, copy-on-write scoping of named materials and
textures, object definitions and includes. What the parameters *mean* is left
to the rule tables. Because pbrt scopes names, one name can denote several
definitions; each distinct definition gets a unique id (`name`, `name#2`, ...)
and every reference is rewritten to the id visible where it is made.
"""
from __future__ import annotations

import gc
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .. import transforms
from ..errors import Loc, ParseError
from ..inputs import check_inside, excerpt
from ..native import NativeScene, Node, Param
from .pbrt_tokens import (
    BODY, LBRACKET, RBRACKET, STRING, WORD, Lexer, Token,
    find_bad_number, is_integer, is_number, parse_numbers, read_text,
)

__all__ = ["read_pbrt", "NAMED_SPECTRA_V4"]

# Declared type -> normalised Param.type (pbrt-v3 api; `normal3` accepted as
# third-party tools write it).
_TYPES_V3 = {
    "integer": "integer", "float": "float",
    "point2": "point2", "vector2": "vector2",
    "point3": "point", "point": "point", "vector3": "vector", "vector": "vector",
    "normal": "normal", "normal3": "normal",
    "bool": "bool", "string": "string", "texture": "texture",
    "rgb": "rgb", "color": "rgb", "xyz": "xyz",
    "blackbody": "blackbody", "spectrum": "spectrum",
}
_NUMERIC = {"integer", "float", "point2", "vector2", "point", "vector", "normal",
            "rgb", "xyz", "blackbody"}
# Values per item; extra values are dropped with a warning, as pbrt-v3 does.
_GROUP_V3 = {"point2": 2, "vector2": 2, "point": 3, "vector": 3, "normal": 3,
             "rgb": 3, "xyz": 3, "blackbody": 2}
# Material parameters that are float textures in pbrt-v3; used only when a
# texture name exists both as a float and a spectrum texture.
_FLOAT_MATERIAL_TEXTURES = {"bumpmap", "roughness", "uroughness", "vroughness",
                            "sigma", "index", "thickness"}
_MIX_REFS = ("namedmaterial1", "namedmaterial2")

_OPTIONS_ONLY = {"Camera", "Film", "Sampler", "PixelFilter", "Integrator",
                 "Accelerator", "TransformTimes", "WorldBegin"}
_WORLD_ONLY = {"AttributeBegin", "AttributeEnd", "TransformBegin", "TransformEnd",
               "Texture", "Material", "MakeNamedMaterial", "NamedMaterial",
               "LightSource", "AreaLightSource", "Shape", "ReverseOrientation",
               "ObjectBegin", "ObjectEnd", "ObjectInstance", "WorldEnd"}
_FOREIGN = {
    "SurfaceIntegrator": "LuxRender", "VolumeIntegrator": "LuxRender",
    "Renderer": "LuxRender", "LightGroup": "LuxRender", "MakeNamedVolume": "LuxRender",
    "Interior": "LuxRender", "Exterior": "LuxRender", "PortalShape": "LuxRender",
    "PortalInstance": "LuxRender", "MotionBegin": "LuxRender", "MotionEnd": "LuxRender",
    "MotionInstance": "LuxRender", "Volume": "LuxRender",
    "ColorSpace": "pbrt-v4", "Option": "pbrt-v4", "Attribute": "pbrt-v4", "Import": "pbrt-v4",
}


_INT64_MAX = int(np.iinfo(np.int64).max)
#: Arrays up to this size are range-checked in Python (a Translate, an rgb), larger ones by numpy.
_SMALL = 16


def _beyond_int64(word: str) -> bool:
    """An integer literal outside int64, decided without int() of a 5000-digit word (Python refuses those)."""
    digits = word.lstrip("+-").lstrip("0")
    if len(digits) != 19:
        return len(digits) > 19
    return not -_INT64_MAX - 1 <= int(word) <= _INT64_MAX


def _short(text: str) -> str:
    """A token as an error message quotes it: at most 40 characters."""
    return text if len(text) <= 40 else text[:37] + "..."


def _frozen(m: np.ndarray) -> np.ndarray:
    m.flags.writeable = False
    return m


_IDENTITY = _frozen(np.eye(4))


def read_pbrt(path: str | Path, dialect: str = "pbrt-v3") -> NativeScene:
    """Read a pbrt scene file (and its Includes) into a NativeScene.

    Raises ParseError, located at file:line:col, on any syntax error, a
    truncated file, a missing include or an unclosed block.
    """
    cls = _DIALECTS.get(dialect)
    if cls is None:
        raise ValueError(f"unsupported pbrt dialect {dialect!r} (known: {', '.join(_DIALECTS)})")
    enabled = gc.isenabled()
    gc.disable()  # many small containers; cyclic GC nearly doubles parse time
    try:
        return cls(Path(path), dialect).read()
    finally:
        if enabled:
            gc.enable()


class _State:
    """The part of pbrt-v3's GraphicsState that AttributeBegin saves."""

    __slots__ = ("reverse", "anon_material", "named_material", "area_light",
                 "inside", "outside", "materials", "ftex", "stex", "owned")

    def __init__(self) -> None:
        self.reverse = False
        self.anon_material: str | None = None    # id of the last Material; None = default matte
        self.named_material: str | None = None   # name given to NamedMaterial (resolved at Shape)
        self.area_light: tuple[str, dict[str, Param], Loc] | None = None
        self.inside = ""
        self.outside = ""
        self.materials: dict[str, str] = {}      # visible name -> id (copy-on-write)
        self.ftex: dict[str, str] = {}
        self.stex: dict[str, str] = {}
        self.owned: set[str] = {"materials", "ftex", "stex"}

    def child(self) -> "_State":
        s = _State.__new__(_State)
        for k in _State.__slots__:
            setattr(s, k, getattr(self, k))
        s.owned = set()
        return s

    def writable(self, which: str) -> dict[str, str]:
        if which not in self.owned:
            setattr(self, which, dict(getattr(self, which)))
            self.owned.add(which)
        return getattr(self, which)


@dataclass
class _Frame:
    kind: str                 # AttributeBegin | TransformBegin | ObjectBegin
    loc: Loc
    state: _State | None      # None for TransformBegin (only the CTM is saved)
    ctm: tuple[np.ndarray, np.ndarray]
    active: str


def _describe(tok: Token) -> str:
    """A token for an error message, quoting at most a short token of the file (inputs.excerpt)."""
    if tok.kind == STRING:
        return f'string "{excerpt(tok.value)}"'
    if tok.kind in (BODY, LBRACKET):
        return "'['"
    return f"'{excerpt(tok.value)}'"


def _same_value(a: Any, b: Any) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (isinstance(a, np.ndarray) and isinstance(b, np.ndarray)
                and a.dtype == b.dtype and np.array_equal(a, b))
    return type(a) is type(b) and a == b


def _same_definition(a: Node, b: Node) -> bool:
    """Two definitions of one name that say exactly the same thing."""
    if a.type != b.type or a.extra.get("datatype") != b.extra.get("datatype"):
        return False
    if (a.transform is None) != (b.transform is None):
        return False
    if a.transform is not None and not np.array_equal(a.transform, b.transform):
        return False
    if a.params.keys() != b.params.keys():
        return False
    for k, p in a.params.items():
        q = b.params[k]
        if p.type != q.type or p.extra != q.extra or not _same_value(p.value, q.value):
            return False
    return True


class _PbrtV3Reader:
    """One pass over the token stream, keeping pbrt-v3's graphics state."""

    types = _TYPES_V3
    groups = _GROUP_V3
    truncate_integers = True
    spectrum_texture_names: tuple[str, ...] = ("spectrum", "color")
    texture_names_hint = "float, spectrum or color"
    lux_escapes = False  # the string escapes of LuxRender's lexer (pbrt_tokens._LUX_ESCAPE_RE)

    def __init__(self, path: Path, dialect: str):
        self.path = path
        self.main_dir = path.parent
        self.scene = NativeScene(format=dialect, source=path)
        self.nodes = self.scene.nodes
        self.warnings: list[str] = []
        self._warned: set[Any] = set()
        self.lexers: list[tuple[Lexer, Path]] = []
        self.lex: Lexer = None  # type: ignore[assignment]  # the file being read
        self.dtok: Token = None  # type: ignore[assignment]  # the directive being read
        self.in_world = False
        self.world_begin = False
        self.world_end = False
        self.after_world_end = False
        self.ctm: tuple[np.ndarray, np.ndarray] = (_IDENTITY, _IDENTITY)
        self.active = "All"
        self.state = _State()
        self.stack: list[_Frame] = []
        self.coords: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        self.media: dict[str, str] = {}           # name -> id (global in pbrt-v3)
        self.objects: dict[str, str] = {}         # name -> id
        self.object: str | None = None            # id of the object being defined
        self.object_loc: Loc | None = None
        self._defs: dict[tuple[str, str], list[tuple[str, Node]]] = {}
        self._used: set[str] = set()  # every id given out
        self._anon = 0
        self._matrices: dict[tuple, np.ndarray] = {}
        self._default_material: str | None = None
        self._camera: tuple[Node, str] | None = None  # camera and its outside medium name
        self.handlers: dict[str, Callable[[Token], None]] = {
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

    # ------------------------------------------------------------------ driver
    def read(self) -> NativeScene:
        self._open(self.path, None)
        handlers = self.handlers
        while self.lexers:
            lex = self.lex
            tok = lex.next()
            if tok is None:
                self.lexers.pop()
                if self.lexers:
                    self.lex = self.lexers[-1][0]
                continue
            if tok.kind != WORD:
                raise lex.error(f"expected a directive, got {_describe(tok)}", tok)
            handler = handlers.get(tok.value)
            if handler is None:
                hint = _FOREIGN.get(tok.value)
                msg = f"unknown directive '{excerpt(tok.value)}'"
                raise lex.error(msg + (f" (a {hint} directive)" if hint else ""), tok)
            self.dtok = tok
            if self.after_world_end:
                self.after_world_end = False
                self._warn("directives after WorldEnd (a second scene for pbrt-v3) "
                           "are read into the same scene", lex.loc(tok))
            handler(tok)
        if self.stack:
            f = self.stack[-1]
            raise ParseError(f"{f.kind} is not closed (end of file reached)", f.loc)
        self._finish_camera()
        if not self.world_end:
            self._warn("no WorldEnd", Loc.of(self.path))
        self.scene.extra.update(world_begin=self.world_begin, world_end=self.world_end,
                                warnings=self.warnings)
        return self.scene

    def _open(self, path: Path, at: Loc | None) -> None:
        resolved = path.resolve()
        chain = [r for _, r in self.lexers]
        if resolved in chain:
            names = " -> ".join(str(lx.file) for lx, _ in self.lexers) + f" -> {path}"
            raise ParseError(f"include cycle: {names}", at)
        if at is not None:  # an included file follows the assets' folder rule, checked before it is read
            check_inside(path, self.main_dir, at)
        try:
            text = read_text(path, at)
        except OSError:
            if at is None:
                raise ParseError(f"cannot open scene file '{path}'", Loc.of(path)) from None
            raise ParseError(f"cannot open included file '{path}'", at) from None
        if path not in self.scene.files:
            self.scene.files.append(path)
        self.lex = Lexer(text, path, lux_escapes=self.lux_escapes)
        self.lexers.append((self.lex, resolved))

    def _warn(self, message: str, loc: Loc | None = None, key: Any = None) -> None:
        if key is not None:
            if key in self._warned:
                return
            self._warned.add(key)
        self.warnings.append(f"{loc}: {message}" if loc else message)

    def _loc(self, tok: Token) -> Loc:
        return self.lex.loc(tok)

    def _allowed(self, tok: Token) -> bool:
        """pbrt-v3's VERIFY_OPTIONS / VERIFY_WORLD: a misplaced directive is ignored."""
        name = tok.value
        if self.in_world and name in _OPTIONS_ONLY:
            self._warn(f"'{name}' is not allowed inside the world block; pbrt-v3 ignores it",
                       self._loc(tok))
            return False
        if not self.in_world and name in _WORLD_ONLY:
            self._warn(f"'{name}' is only allowed inside the world block; pbrt-v3 ignores it",
                       self._loc(tok))
            return False
        return True

    # ------------------------------------------------------------ arguments
    def _need(self, what: str) -> Token:
        tok = self.lex.next()
        if tok is None:
            raise ParseError(f"unexpected end of file in '{self.dtok.value}' ({what} expected)",
                             self._loc(self.dtok))
        return tok

    def _string_arg(self) -> Token:
        tok = self._need("a quoted string")
        if tok.kind != STRING:
            raise self.lex.error(
                f"'{self.dtok.value}' expects a quoted string, got {_describe(tok)}", tok)
        return tok

    def _number_args(self, n: int) -> list[float]:
        """n numbers, written bare (`Translate 1 2 3`) or in brackets."""
        tok = self._need(f"{n} numbers")
        if tok.kind in (BODY, LBRACKET):
            arr = self._numeric(tok, self._bracket_items(tok), False)
            if arr.size != n:
                raise self.lex.error(
                    f"'{self.dtok.value}' needs {n} numbers, got {arr.size}", tok)
            return arr.tolist()
        out = []
        for i in range(n):
            if i:
                tok = self._need(f"{n} numbers")
            if tok.kind != WORD or not is_number(tok.value):
                raise self.lex.error(
                    f"'{self.dtok.value}' needs {n} numbers, got {_describe(tok)}", tok)
            v = float(tok.value)
            if not math.isfinite(v):
                raise self.lex.error(f"number '{_short(tok.value)}' is not finite", tok)
            out.append(v)
        return out

    def _params(self) -> dict[str, Param]:
        """The `"type name" value` list that follows a directive's fixed arguments."""
        lex = self.lex
        params: dict[str, Param] = {}
        while True:
            tok = lex.peek()
            if tok is None or tok.kind != STRING:
                return params
            lex.next()
            parts = tok.value.split()
            if len(parts) < 2:
                what = "has no type" if not parts else "has no name"
                raise lex.error(f'parameter declaration "{tok.value}" {what}', tok)
            ptype = self.types.get(parts[0])
            if ptype is None:
                raise lex.error(f"unknown parameter type '{parts[0]}' in \"{tok.value}\"", tok)
            name = parts[1]
            vtok = lex.next()
            if vtok is None:
                raise lex.error(f'unexpected end of file: parameter "{tok.value}" has no value',
                                tok)
            if vtok.kind == RBRACKET:
                raise lex.error("unexpected ']'", vtok)
            items = self._bracket_items(vtok) if vtok.kind == LBRACKET else None
            loc = lex.loc(tok)
            extra: dict[str, Any] = {}
            value = self._convert(ptype, name, vtok, items, loc, extra)
            params.pop(name, None)  # the last duplicate wins, as in pbrt
            params[name] = Param(ptype, value, loc, extra)

    def _bracket_items(self, tok: Token) -> list[Token] | None:
        """Tokens inside a `[` that could not take the BODY fast path."""
        if tok.kind != LBRACKET:
            return None
        lex = self.lex
        items = []
        while True:
            t = lex.next()
            if t is None:
                raise lex.error("missing ']' (end of file reached)", tok)
            if t.kind == RBRACKET:
                return items
            if t.kind in (BODY, LBRACKET):
                raise lex.error("unexpected '[' inside brackets", t)
            items.append(t)

    def _words(self, vtok: Token, items: list[Token] | None) -> list[Token]:
        if vtok.kind == BODY:
            return self.lex.body_words(vtok)
        return items if items is not None else [vtok]

    def _numeric(self, vtok: Token, items: list[Token] | None, integer: bool) -> np.ndarray:
        """A numeric value list as one numpy array (int64 when `integer`)."""
        lex = self.lex
        if vtok.kind == BODY or items is not None:
            if vtok.kind == BODY:
                body = vtok.value
            else:
                for t in items:  # type: ignore[union-attr]
                    if t.kind != WORD:
                        raise lex.error(f"expected a number, got {_describe(t)}", t)
                body = " ".join(t.value for t in items)  # type: ignore[union-attr]
            try:
                arr = parse_numbers(body, integer)
            except ValueError:
                bad = find_bad_number(self._words(vtok, items))
                raise lex.error(f"expected a number, got '{bad.value}'" if bad
                                else "malformed number list", bad or vtok) from None
            if integer and arr.dtype != np.int64:
                arr = self._truncate(arr, self._words(vtok, items))
            self._check_range(arr, lambda: self._words(vtok, items))
            return arr
        if vtok.kind != WORD:
            raise lex.error(f"expected a number, got {_describe(vtok)}", vtok)
        w = vtok.value
        if integer and is_integer(w):
            arr = np.array([-_INT64_MAX - 1 if w.startswith("-") else _INT64_MAX], dtype=np.int64) \
                if _beyond_int64(w) else np.array([int(w)], dtype=np.int64)
            self._check_range(arr, lambda: [vtok])
            return arr
        if not is_number(w):
            raise lex.error(f"expected a number, got '{w}'", vtok)
        arr = np.array([float(w)])
        self._check_range(arr, lambda: [vtok])
        return self._truncate(arr, [vtok]) if integer else arr

    def _check_range(self, arr: np.ndarray, words: Callable[[], list[Token]]) -> None:
        """Refuse a number that is not finite (nan, inf, or beyond the float range, 1e309) or an integer beyond
        64 bits (numpy saturates those): no renderer reads them, and no NaN may reach an output (README)."""
        small = arr.size <= _SMALL  # a few numbers: Python's own comparisons cost less than numpy's calls
        if arr.dtype == np.int64:
            if not arr.size:
                return
            if small:
                values = arr.tolist()
                hi, lo = max(values), min(values)
            else:
                hi, lo = arr.max(), arr.min()
            if hi == _INT64_MAX or lo == -_INT64_MAX - 1:
                bad = next((t for t in words() if is_integer(t.value) and _beyond_int64(t.value)), None)
                if bad is not None:
                    raise self.lex.error(f"integer '{_short(bad.value)}' is out of range", bad)
            return
        if not (all(map(math.isfinite, arr.tolist())) if small else np.isfinite(arr).all()):
            bad = next((t for t in words() if is_number(t.value) and not np.isfinite(float(t.value))), None)
            where = bad or (words() or [self.dtok])[0]
            raise self.lex.error(f"number '{_short(where.value)}' is not finite", where)

    def _truncate(self, arr: np.ndarray, words: list[Token]) -> np.ndarray:
        """A non-integer value for an `integer` parameter: pbrt-v3 truncates it."""
        if not self.truncate_integers or not np.all(np.isfinite(arr)):
            bad = find_bad_number(words, integer=True)
            raise self.lex.error(f"expected an integer, got '{_short(bad.value) if bad else '?'}'",
                                 bad or words[0])
        if np.any(np.abs(arr) >= 2.0**63):
            bad = next((t for t in words if is_number(t.value) and abs(float(t.value)) >= 2.0**63), words[0])
            raise self.lex.error(f"integer '{_short(bad.value)}' is out of range", bad)
        return np.trunc(arr).astype(np.int64)

    def _convert(self, ptype: str, name: str, vtok: Token, items: list[Token] | None,
                 loc: Loc, extra: dict[str, Any]) -> Any:
        lex = self.lex
        if ptype in _NUMERIC:
            arr = self._numeric(vtok, items, ptype == "integer")
            g = self.groups.get(ptype)
            if g and arr.size % g:
                self._warn(f"excess values given with {ptype} parameter '{name}'; "
                           f"ignoring the last {arr.size % g}", loc)
                arr = arr[: arr.size - arr.size % g]
            if arr.size == 1 and ptype in ("integer", "float"):
                return arr.item()
            return arr
        if ptype == "spectrum":
            words = [vtok] if vtok.kind == STRING else (items or [])  # a BODY has no strings
            if words and all(t.kind == STRING for t in words):
                extra["file"] = True
                return words[0].value if len(words) == 1 else [t.value for t in words]
            arr = self._numeric(vtok, items, False)
            if arr.size % 2:
                self._warn(f"odd number of values for spectrum parameter '{name}'; "
                           "ignoring the last one", loc)
                arr = arr[:-1]
            return arr.reshape(-1, 2)
        words = self._words(vtok, items)
        if ptype == "bool":
            out = []
            for t in words:
                if t.value == "true":
                    out.append(True)
                elif t.value == "false":
                    out.append(False)
                else:
                    self._warn(f"value '{t.value}' unknown for bool parameter '{name}'; "
                               "using false", lex.loc(t))
                    out.append(False)
            return out[0] if len(out) == 1 else np.array(out, dtype=bool)
        # string, texture
        for t in words:
            if t.kind != STRING:
                raise lex.error(f"expected a quoted string for {ptype} parameter '{name}', "
                                f"got {_describe(t)}", t)
        if ptype == "texture" and len(words) != 1:
            raise lex.error(f"texture parameter '{name}' takes exactly one name", vtok)
        return words[0].value if len(words) == 1 else [t.value for t in words]

    # ----------------------------------------------------------- transforms
    def _apply(self, fn: Callable[[np.ndarray], np.ndarray]) -> None:
        s, e = self.ctm
        if self.active == "All":
            ns = _frozen(fn(s))
            ne = ns if e is s else _frozen(fn(e))
        elif self.active == "StartTime":
            ns, ne = _frozen(fn(s)), e
        else:
            ns, ne = s, _frozen(fn(e))
        self.ctm = (ns, ne)

    def _post(self, m: np.ndarray) -> None:
        self._apply(lambda c: c @ m)

    def _cached(self, key: tuple, make: Callable[[], np.ndarray]) -> np.ndarray:
        """Scenes repeat the same Rotate/Translate/Scale; build each matrix once."""
        m = self._matrices.get(key)
        if m is None:
            if len(self._matrices) > 4096:
                self._matrices.clear()
            m = self._matrices[key] = _frozen(make())
        return m

    def _identity(self, tok: Token) -> None:
        self._apply(lambda c: _IDENTITY)

    def _translate(self, tok: Token) -> None:
        v = self._number_args(3)
        self._post(self._cached(("T", *v), lambda: transforms.translate(*v)))

    def _scale(self, tok: Token) -> None:
        v = self._number_args(3)
        self._post(self._cached(("S", *v), lambda: transforms.scale(*v)))

    def _rotate(self, tok: Token) -> None:
        a, x, y, z = self._number_args(4)
        try:
            self._post(self._cached(("R", a, x, y, z), lambda: transforms.rotate(a, (x, y, z))))
        except ValueError as e:
            raise ParseError(f"Rotate: {e}", self._loc(tok)) from None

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

    def _matrix_arg(self) -> np.ndarray:
        return transforms.from_column_major(self._number_args(16))

    def _transform(self, tok: Token) -> None:
        m = _frozen(self._matrix_arg())
        self._apply(lambda c: m)

    def _concat_transform(self, tok: Token) -> None:
        self._post(self._matrix_arg())

    def _coordinate_system(self, tok: Token) -> None:
        self.coords[self._string_arg().value] = self.ctm

    def _coord_sys_transform(self, tok: Token) -> None:
        ntok = self._string_arg()
        if ntok.value in self.coords:
            self.ctm = self.coords[ntok.value]
        else:
            self._warn(f"couldn't find named coordinate system '{ntok.value}'", self._loc(ntok))

    def _active_transform(self, tok: Token) -> None:
        t = self._need("StartTime, EndTime or All")
        if t.kind != WORD or t.value not in ("StartTime", "EndTime", "All"):
            raise self.lex.error(
                f"ActiveTransform expects StartTime, EndTime or All, got {_describe(t)}", t)
        self.active = t.value

    def _transform_times(self, tok: Token) -> None:
        t0, t1 = self._number_args(2)
        if self._allowed(tok):
            self.scene.extra["transform_times"] = (t0, t1)

    def _motion(self, node: Node) -> None:
        """Keep the start transform of an animated CTM, and say so."""
        s, e = self.ctm
        if s is not e and not np.array_equal(s, e):
            msg = "animated transform: only the start transform is kept"
            node.extra.setdefault("warnings", []).append(msg)
            node.extra["transform_end"] = e
            self._warn(f"{msg} ({node.kind} '{node.type}')", node.loc)

    # --------------------------------------------------------------- blocks
    def _push(self, tok: Token, kind: str, save_state: bool) -> None:
        self.stack.append(_Frame(kind, self._loc(tok), self.state if save_state else None,
                                 self.ctm, self.active))
        if save_state:
            self.state = self.state.child()

    def _pop(self, tok: Token, kind: str) -> _Frame:
        if not self.stack:
            raise self.lex.error(f"{tok.value} without a matching {kind}", tok)
        f = self.stack[-1]
        if f.kind != kind:
            raise self.lex.error(f"{tok.value} does not match {f.kind} at {f.loc}", tok)
        self.stack.pop()
        if f.state is not None:
            self.state = f.state
        self.ctm, self.active = f.ctm, f.active
        return f

    def _attribute_begin(self, tok: Token) -> None:
        if self._allowed(tok):
            self._push(tok, "AttributeBegin", True)

    def _attribute_end(self, tok: Token) -> None:
        if self._allowed(tok):
            self._pop(tok, "AttributeBegin")

    def _transform_begin(self, tok: Token) -> None:
        if self._allowed(tok):
            self._push(tok, "TransformBegin", False)

    def _transform_end(self, tok: Token) -> None:
        if self._allowed(tok):
            self._pop(tok, "TransformBegin")

    def _world_begin(self, tok: Token) -> None:
        if not self._allowed(tok):
            return
        self.in_world = self.world_begin = True
        self.ctm, self.active = (_IDENTITY, _IDENTITY), "All"
        self.coords["world"] = self.ctm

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
        self.state = _State()
        self.ctm, self.active = (_IDENTITY, _IDENTITY), "All"
        self.coords = {}

    def _include(self, tok: Token) -> None:
        ftok = self._string_arg()
        name = Path(ftok.value)
        here = Path(self.lex.file).parent
        candidates = [name] if name.is_absolute() else [here / name, self.main_dir / name]
        for c in candidates:
            if c.is_file():
                break
        else:
            raise ParseError(f"cannot open included file '{ftok.value}'", self._loc(tok))
        self._open(c, self._loc(tok))

    # ---------------------------------------------------------------- names
    def _define(self, ns: str, name: str, node: Node) -> tuple[str, bool]:
        """Id for a definition of `name`: reused when an identical definition was
        seen, else `name`, then `name#2`, `name#3`...; True when the node is new.
        Ids are unique across all kinds (materials, textures, media, objects)."""
        prev = self._defs.setdefault((ns, name), [])
        for id_, other in prev:
            if _same_definition(node, other):
                return id_, False
        used = self._used
        id_, k = name, max(2, len(prev) + 1)
        if prev or id_ in used:
            id_ = f"{name}#{k}"
            while id_ in used:
                k += 1
                id_ = f"{name}#{k}"
        used.add(id_)
        if prev:
            # pbrt-v4 refuses a redefinition (scene.cpp "redefined"), so writers keep the new id.
            node.extra.setdefault("warnings", []).append(
                f"{ns} '{name}' is defined again with different parameters; this definition "
                f"is renamed '{id_}' (pbrt-v4 refuses redefinitions)")
        prev.append((id_, node))
        node.id = id_
        return id_, True

    def _anon_id(self) -> str:
        used = self._used
        while True:
            self._anon += 1
            id_ = f"_mat{self._anon}"
            if id_ not in used:
                used.add(id_)
                return id_

    def _texture_ref(self, pname: str, p: Param, prefer: str) -> None:
        name = p.value
        f, s = self.state.ftex.get(name), self.state.stex.get(name)
        if f is None and s is None:
            p.extra["unresolved"] = True
            self._warn(f"texture '{name}' (parameter '{pname}') is not defined", p.loc)
        elif f is None or s is None:
            p.value = f if s is None else s
        elif f != s:
            p.value = f if prefer == "float" else s
            p.extra["alternatives"] = {"float": f, "spectrum": s}
            self._warn(f"texture name '{name}' is both a float and a spectrum texture; "
                       f"parameter '{pname}' takes the {prefer} one", p.loc)

    def _material_ref(self, pname: str, p: Param) -> None:
        mid = self.state.materials.get(p.value) if isinstance(p.value, str) else None
        if mid is None:
            p.extra["unresolved"] = True
            self._warn(f"named material '{p.value}' (parameter '{pname}') is not defined", p.loc)
        else:
            p.value = mid

    def _resolve(self, params: dict[str, Param], context: str, datatype: str = "") -> None:
        """Rewrite texture (and mix material) references to visible ids."""
        for pname, p in params.items():
            if p.type == "texture":
                if context == "texture":
                    prefer = datatype
                elif context == "shape":
                    prefer = "float"
                else:
                    prefer = "float" if pname in _FLOAT_MATERIAL_TEXTURES else "spectrum"
                self._texture_ref(pname, p, prefer)
            elif context == "material" and p.type == "string" and pname in _MIX_REFS:
                self._material_ref(pname, p)

    def _medium(self, name: str, loc: Loc) -> str | None:
        if not name:
            return None
        mid = self.media.get(name)
        if mid is None:
            self._warn(f"named medium '{name}' is not defined", loc, key=("medium", name))
            return name
        return mid

    # ------------------------------------------------------------ directives
    def _options_node(self, tok: Token) -> None:
        kind = {"Film": "film", "Sampler": "sampler", "PixelFilter": "filter",
                "Integrator": "integrator", "Accelerator": "accelerator"}[tok.value]
        type_ = self._string_arg().value
        params = self._params()
        if self._allowed(tok):
            self.nodes.append(Node(kind, type_, params, self._loc(tok)))

    def _camera_directive(self, tok: Token) -> None:
        type_ = self._string_arg().value
        params = self._params()
        if not self._allowed(tok):
            return
        loc = self._loc(tok)
        node = Node("camera", type_, params, loc, transform=self.ctm[0])
        self._motion(node)
        try:
            inv = transforms.inverse(self.ctm[0])
            self.coords["camera"] = (_frozen(inv), _frozen(transforms.inverse(self.ctm[1])))
        except ValueError:
            self._warn("camera transform is singular; no 'camera' coordinate system", loc)
        if self.state.outside:
            self._camera = (node, self.state.outside)
            if self.state.outside in self.media:
                node.children["exterior"] = self.media[self.state.outside]
        else:
            self._camera = (node, "")
        self.nodes.append(node)

    def _finish_camera(self) -> None:
        if self._camera is None:
            return
        node, name = self._camera
        if name and "exterior" not in node.children:
            node.children["exterior"] = self._medium(name, node.loc) or name

    def _make_named_medium(self, tok: Token) -> None:
        ntok = self._string_arg()
        params = self._params()
        loc = self._loc(tok)
        t = params.pop("type", None)
        if t is None or t.type != "string" or not isinstance(t.value, str) or not t.value:
            raise ParseError(f"MakeNamedMedium '{ntok.value}' has no \"string type\"", loc)
        node = Node("medium", t.value, params, loc, transform=self.ctm[0])
        self._motion(node)
        id_, new = self._define("medium", ntok.value, node)
        if new:
            self.nodes.append(node)
        self.media[ntok.value] = id_

    def _medium_interface(self, tok: Token) -> None:
        inside = self._string_arg().value
        nxt = self.lex.peek()
        outside = inside
        if nxt is not None and nxt.kind == STRING:
            outside = self.lex.next().value  # type: ignore[union-attr]
        self.state.inside, self.state.outside = inside, outside

    def _material(self, tok: Token) -> None:
        type_ = self._string_arg().value
        params = self._params()
        if not self._allowed(tok):
            return
        self._resolve(params, "material")
        node = Node("material", type_ if type_ not in ("", "none") else "none", params,
                    self._loc(tok), id=self._anon_id(), extra={"anonymous": True})
        self.nodes.append(node)
        self.state.anon_material, self.state.named_material = node.id, None

    def _make_named_material(self, tok: Token) -> None:
        ntok = self._string_arg()
        params = self._params()
        if not self._allowed(tok):
            return
        loc = self._loc(tok)
        t = params.pop("type", None)
        if t is None or t.type != "string" or not isinstance(t.value, str) or not t.value:
            raise ParseError(f"MakeNamedMaterial '{ntok.value}' has no \"string type\"", loc)
        self._resolve(params, "material")
        node = Node("material", t.value, params, loc)
        id_, new = self._define("material", ntok.value, node)
        if new:
            self.nodes.append(node)
        self.state.writable("materials")[ntok.value] = id_

    def _named_material(self, tok: Token) -> None:
        name = self._string_arg().value
        if self._allowed(tok):
            # pbrt-v3 looks the name up when a Shape is created, not here.
            self.state.named_material = name or None

    def _texture(self, tok: Token) -> None:
        ntok = self._string_arg()
        dtok = self._string_arg()
        ctok = self._string_arg()
        params = self._params()
        if not self._allowed(tok):
            return
        if dtok.value == "float":
            datatype, which = "float", "ftex"
        elif dtok.value in self.spectrum_texture_names:
            datatype, which = "spectrum", "stex"
        else:
            raise self.lex.error(f"texture type '{dtok.value}' unknown "
                                 f"({self.texture_names_hint} expected)", dtok)
        self._resolve(params, "texture", datatype)
        node = Node("texture", ctok.value, params, self._loc(tok), transform=self.ctm[0],
                    extra={"datatype": datatype})
        self._motion(node)
        id_, new = self._define("texture", ntok.value, node)
        if new:
            self.nodes.append(node)
        self.state.writable(which)[ntok.value] = id_

    def _light_source(self, tok: Token) -> None:
        type_ = self._string_arg().value
        params = self._params()
        if not self._allowed(tok):
            return
        loc = self._loc(tok)
        node = Node("light", type_, params, loc, transform=self.ctm[0])
        self._motion(node)
        ext = self._medium(self.state.outside, loc)
        if ext:
            node.children["exterior"] = ext
        self.nodes.append(node)

    def _area_light(self, tok: Token) -> None:
        type_ = self._string_arg().value
        params = self._params()
        if self._allowed(tok):
            self.state.area_light = (type_, params, self._loc(tok))

    def _reverse_orientation(self, tok: Token) -> None:
        if self._allowed(tok):
            self.state.reverse = not self.state.reverse

    def _shape_material(self, loc: Loc) -> tuple[str, bool]:
        st = self.state
        if st.named_material is not None:
            mid = st.materials.get(st.named_material)
            if mid is not None:
                return mid, True
            self._warn(f"named material '{st.named_material}' is not defined; "
                       "using the current Material", loc, key=("material", st.named_material))
        if st.anon_material is not None:
            return st.anon_material, False
        if self._default_material is None:
            node = Node("material", "matte", {}, loc, id="_default_material",
                        extra={"anonymous": True, "default": True})
            self._used.add("_default_material")
            self.nodes.append(node)
            self._default_material = node.id
        return self._default_material, False

    def _shape(self, tok: Token) -> None:
        type_ = self._string_arg().value
        params = self._params()
        if not self._allowed(tok):
            return
        loc = self._loc(tok)
        st = self.state
        self._resolve(params, "shape")
        bsdf, named = self._shape_material(loc)
        node = Node("shape", type_, params, loc, transform=self.ctm[0],
                    extra={"reverse_orientation": st.reverse})
        node.children["bsdf"] = bsdf
        if named:
            node.extra["named_material"] = True
        if st.area_light is not None:
            atype, aparams, aloc = st.area_light
            node.children["emitter"] = Node("light", atype, dict(aparams), aloc)
            if self.object is not None:
                self._warn("area lights inside ObjectBegin are ignored by pbrt-v3", loc,
                           key=("object-area", self.object))
        inside = self._medium(st.inside, loc)
        outside = self._medium(st.outside, loc)
        if inside:
            node.children["interior"] = inside
        if outside:
            node.children["exterior"] = outside
        if self.object is not None:
            node.extra["object"] = self.object
        self._motion(node)
        self.nodes.append(node)

    def _object_begin(self, tok: Token) -> None:
        ntok = self._string_arg()
        if not self._allowed(tok):
            return
        if self.object is not None:
            raise self.lex.error(f"ObjectBegin inside the definition of object "
                                 f"'{self.object}' (opened at {self.object_loc})", tok)
        self._push(tok, "ObjectBegin", True)
        used = self._used
        id_, k = ntok.value, 1
        while id_ in used:
            k += 1
            id_ = f"{ntok.value}#{k}"
        used.add(id_)
        if ntok.value in self.objects:
            self._warn(f"object '{ntok.value}' is defined again; this definition is renamed '{id_}' "
                       "(pbrt-v4 refuses redefinitions)", self._loc(tok))
        self.objects[ntok.value] = id_
        self.object, self.object_loc = id_, self._loc(tok)

    def _object_end(self, tok: Token) -> None:
        if not self._allowed(tok):
            return
        if self.object is None:
            raise self.lex.error("ObjectEnd without a matching ObjectBegin", tok)
        self._pop(tok, "ObjectBegin")
        self.object = self.object_loc = None

    def _object_instance(self, tok: Token) -> None:
        ntok = self._string_arg()
        if not self._allowed(tok):
            return
        if self.object is not None:
            raise self.lex.error(f"ObjectInstance inside the definition of object "
                                 f"'{self.object}'; instances cannot nest", tok)
        id_ = self.objects.get(ntok.value)
        if id_ is None:
            raise self.lex.error(f"unknown object '{ntok.value}' in ObjectInstance", ntok)
        loc = self._loc(tok)
        node = Node("instance", "instance", {"name": Param("string", id_, self._loc(ntok))},
                    loc, transform=self.ctm[0])
        self._motion(node)
        self.nodes.append(node)


# --------------------------------------------------------------------- pbrt-v4
# Declared type -> normalised Param.type. pbrt-v4 accepts exactly these names
# (src/pbrt/paramdict.cpp ParameterTypeTraits); `normal3` is refused by pbrt-v4
# but written by third-party tools, so it is read with a warning.
_TYPES_V4 = {
    "integer": "integer", "float": "float",
    "point2": "point2", "vector2": "vector2",
    "point3": "point", "vector3": "vector",
    "normal": "normal", "normal3": "normal3",  # normal3: read as normal, with a warning
    "bool": "bool", "string": "string", "texture": "texture",
    "rgb": "rgb", "blackbody": "blackbody", "spectrum": "spectrum",
}
# pbrt-v4 blackbody takes one temperature (src/pbrt/paramdict.cpp GetOneSpectrum).
_GROUP_V4 = {"point2": 2, "vector2": 2, "point": 3, "vector": 3, "normal": 3,
             "rgb": 3, "blackbody": 1}
# pbrt-v4 GetNamedSpectrum (src/pbrt/util/spectrum.cpp); any other string is a file name.
_SENSORS = ("canon_eos_100d", "canon_eos_1dx_mkii", "canon_eos_200d", "canon_eos_200d_mkii",
            "canon_eos_5d", "canon_eos_5d_mkii", "canon_eos_5d_mkiii", "canon_eos_5d_mkiv",
            "canon_eos_5ds", "canon_eos_m", "hasselblad_l1d_20c", "nikon_d810", "nikon_d850",
            "sony_ilce_6400", "sony_ilce_7m3", "sony_ilce_7rm3", "sony_ilce_9")
NAMED_SPECTRA_V4 = frozenset(
    [f"glass-{g}" for g in ("BK7", "BAF10", "FK51A", "LASF9", "F5", "F10", "F11")]
    + [f"metal-{m}-{q}" for m in ("Ag", "Al", "Au", "Cu", "CuZn", "MgO", "TiO2") for q in ("eta", "k")]
    + ["stdillum-A", "stdillum-D50", "stdillum-D65", "illum-acesD60"]
    + [f"stdillum-F{i}" for i in range(1, 13)]
    + [f"{s}_{c}" for s in _SENSORS for c in "rgb"])
# `Option` names pbrt-v4 knows (src/pbrt/scene.cpp BasicSceneBuilder::Option); others are fatal.
_OPTIONS_V4 = {"disablepixeljitter": "bool", "disabletexturefiltering": "bool",
               "disablewavelengthjitter": "bool", "displacementedgescale": "float",
               "msereferenceimage": "string", "msereferenceout": "string",
               "rendercoordsys": "string", "seed": "integer", "forcediffuse": "bool",
               "pixelstats": "bool", "wavefront": "bool"}
_COLOR_SPACES_V4 = {"srgb", "rec2020", "aces2065-1", "dci-p3"}
# Directive -> `Attribute` target whose defaults it takes (src/pbrt/scene.cpp Attribute).
_ATTRIBUTE_KIND = {"Shape": "shape", "LightSource": "light", "AreaLightSource": "light",
                   "Material": "material", "MakeNamedMaterial": "material",
                   "MakeNamedMedium": "medium", "Texture": "texture"}
# src/pbrt/scene.cpp VERIFY_WORLD / VERIFY_OPTIONS (fatal in pbrt-v4).
_WORLD_ONLY_V4 = (_WORLD_ONLY - {"TransformBegin", "TransformEnd", "WorldEnd"}) | {"Import"}


_IMPORT_END = "\x00ImportEnd"  # a token no file can contain: the end of an Import-ed file


class _ImportLexer(Lexer):
    """The lexer of an `Import`ed file: at its end it hands out one `_IMPORT_END` word, so the
    reader restores the graphics state the file started from (pbrt-v4 scene.cpp Import)."""

    _ended = False

    def next(self) -> Token | None:
        tok = super().next()
        if tok is None and not self._ended:
            self._ended = True
            return Token(WORD, _IMPORT_END, len(self.text))
        return tok


class _PbrtV4Reader(_PbrtV3Reader):
    """pbrt-v4 syntax on top of the v3 graphics state (mmp/pbrt-v4 src/pbrt/parser.cpp, scene.cpp).

    Differences from v3: bare `true`/`false` bools (a quoted one is fatal in v4), the v4 type
    names, one-value `blackbody`, named spectra, `integer` values that must be integer
    literals, `Import`, `ColorSpace`, `Option`, `Attribute`, no `WorldEnd`, TransformBegin
    saving the whole graphics state, global (unscoped) named materials and textures with
    forward references to named materials, and misplaced directives as errors."""

    types = _TYPES_V4
    groups = _GROUP_V4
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
        if self.in_world and name in _OPTIONS_ONLY:
            raise self.lex.error(f"'{name}' is not allowed inside the world block", tok)
        if not self.in_world and name in _WORLD_ONLY_V4:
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

    def _convert(self, ptype: str, name: str, vtok: Token, items: list[Token] | None,
                 loc: Loc, extra: dict[str, Any]) -> Any:
        lex = self.lex
        if ptype == "normal3":
            ptype = "normal"
        if ptype == "bool":
            out = []
            for t in self._words(vtok, items):
                if t.kind != WORD or t.value not in ("true", "false"):
                    raise lex.error(f"bool parameter '{name}' takes bare true or false in pbrt-v4, "
                                    f"got {_describe(t)}", t)
                out.append(t.value == "true")
            if not out:
                raise lex.error(f"bool parameter '{name}' has no value", vtok)
            return out[0] if len(out) == 1 else np.array(out, dtype=bool)
        if ptype == "blackbody":
            arr = self._numeric(vtok, items, False)
            if arr.size != 1:
                raise lex.error(f"blackbody parameter '{name}' takes one temperature in pbrt-v4, "
                                f"got {arr.size} values", vtok)
            return arr
        if ptype == "spectrum":
            words = [vtok] if vtok.kind == STRING else (items or [])
            if len(words) == 1 and words[0].kind == STRING and words[0].value in NAMED_SPECTRA_V4:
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

    def _pop(self, tok: Token, kind: str) -> _Frame:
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
        if name not in _COLOR_SPACES_V4:
            raise self.lex.error(f"color space '{ntok.value}' unknown "
                                 f"({', '.join(sorted(_COLOR_SPACES_V4))} expected)", ntok)
        self.scene.extra["color_spaces"].append((name, str(self._loc(tok))))
        if name != "srgb":
            self._warn(f"ColorSpace '{ntok.value}': RGB values that follow are read as sRGB; "
                       "other colour spaces are not converted", self._loc(tok), key=("colorspace", name))

    def _option(self, tok: Token) -> None:
        ntok = self._string_arg()
        vtok = self._need("an option value")
        parts = ntok.value.split()
        name = parts[-1] if parts else ""
        kind = _OPTIONS_V4.get(name.lower())
        if kind is None:
            raise self.lex.error(f"unknown option '{ntok.value}'", ntok)
        v = vtok.value
        if kind == "bool":
            if vtok.kind == STRING or v not in ("true", "false"):
                raise self.lex.error(f"option '{name}' expects true or false, got {_describe(vtok)}", vtok)
            value: Any = v == "true"
        elif kind == "string":
            value = v
        elif vtok.kind != WORD or not (is_integer(v) if kind == "integer" else is_number(v)):
            raise self.lex.error(f"option '{name}' expects a{'n integer' if kind == 'integer' else ' number'}, "
                                 f"got {_describe(vtok)}", vtok)
        else:
            value = int(v) if kind == "integer" else float(v)
        self.scene.extra["options"][name.lower()] = value


# ------------------------------------------------------------------ LuxRender 1.x
# Declared type -> normalised Param.type: Lux 1.x accepts exactly these (LuxRender/Lux core/paramset.cpp).
# `color` is read as the rgb Param type; there is no rgb, spectrum, blackbody or point2/point3.
_TYPES_LUX = {
    "integer": "integer", "float": "float", "point": "point", "vector": "vector", "normal": "normal",
    "bool": "bool", "string": "string", "texture": "texture", "color": "rgb",
}
_GROUP_LUX = {"point": 3, "vector": 3, "normal": 3, "rgb": 3}
# Lux material parameters naming other materials (Lux materials/: mix, layered, glossycoating, doubleside).
_LUX_MATERIAL_REFS = ("namedmaterial1", "namedmaterial2", "namedmaterial3", "namedmaterial4",
                      "basematerial", "frontnamedmaterial", "backnamedmaterial")
_LUX_FRAGMENTS = (".lxm", ".lxo", ".lxv")  # include fragments: no header, world-block content


class _LuxReader(_PbrtV3Reader):
    """LuxRender 1.x syntax on the shared tokenizer and the pbrt-v3 graphics state (Lux core/luxparse.y, core/context.cpp;
    Lux core/luxparse.y, core/context.cpp).

    Differences from pbrt-v3: the `color` type only; the "texture helper" (a single unbracketed string
    given to a numeric parameter is a texture reference); Includes relative to the .lxs folder; `fresnel`
    textures; `MakeNamedVolume` + `Interior`/`Exterior` in place of media; `LightGroup`; `PortalShape`
    (recorded, not converted); `Renderer`, `SurfaceIntegrator`, `VolumeIntegrator` (merged into the
    integrator node as its `volumeintegrator` parameter); pbrt-v1 `MotionBegin`/`MotionEnd` (the first
    transform kept, reported); and LookAt with Lux's handedness (camera x = cross(dir, up), core/context.cpp Context::LookAt)."""

    types = _TYPES_LUX
    groups = _GROUP_LUX
    truncate_integers = True  # Lux reads every number as a float; integers are truncated (core/luxparse.y)
    spectrum_texture_names = ("color",)
    texture_names_hint = "float, color or fresnel"
    lux_escapes = True

    def __init__(self, path: Path, dialect: str):
        super().__init__(path, dialect)
        self.light_group = ""
        self._volume_integrator: tuple[str, dict[str, Param], Loc] | None = None
        self._motion_depth = 0
        self._motion_first = False
        self._by_id: dict[str, Node] = {}  # texture id -> its definition
        self._inlined: set[int] = set()  # fresnel textures a material took inline
        self.handlers.update({
            "SurfaceIntegrator": self._surface_integrator, "VolumeIntegrator": self._volume_integrator_directive,
            "Renderer": self._renderer, "LightGroup": self._light_group,
            "MakeNamedVolume": self._make_named_volume, "Interior": self._interior, "Exterior": self._exterior,
            "PortalShape": self._portal_shape, "PortalInstance": self._ignored_with_name,
            "MotionBegin": self._motion_begin, "MotionEnd": self._motion_end,
            "MotionInstance": self._motion_instance, "Volume": self._volume_region,
            "SearchPath": self._ignored_with_name,
        })
        for name in ("Integrator", "MakeNamedMedium", "MediumInterface", "ActiveTransform", "TransformTimes"):
            self.handlers.pop(name, None)
        if path.suffix.lower() in _LUX_FRAGMENTS:
            # A .lxm/.lxo read on its own is a fragment of the world block (core/luxparse.y).
            self.in_world = self.world_begin = True

    def _finish_camera(self) -> None:
        # The camera's volume is the Exterior current at Camera (set there, when defined); an undefined
        # name is no volume, as for shapes.
        if self._camera is not None:
            node, name = self._camera
            if name and "exterior" not in node.children:
                mid = self._medium(name, node.loc)
                if mid:
                    node.children["exterior"] = mid

    def _world_end(self, tok: Token) -> None:
        n = len(self.warnings)
        super()._world_end(tok)
        # pbrt-v3's rule for the camera's medium does not apply: Lux takes the Exterior current at Camera.
        self.warnings[n:] = [w for w in self.warnings[n:] if "gives the camera the outside medium" not in w]

    def read(self) -> NativeScene:
        scene = super().read()
        scene.nodes[:] = [n for n in scene.nodes if id(n) not in self._inlined]
        if self.path.suffix.lower() in _LUX_FRAGMENTS:
            self.warnings[:] = [w for w in self.warnings if not w.endswith("no WorldEnd")]
        return scene

    # -- parameters --------------------------------------------------------------
    def _convert(self, ptype: str, name: str, vtok: Token, items: list[Token] | None,
                 loc: Loc, extra: dict[str, Any]) -> Any:
        if vtok.kind == STRING and ptype not in ("string", "texture", "bool"):
            # The texture helper (Lux core/paramset.cpp): `"color Kd" "tex"` names a texture.
            extra["helper"] = ptype
            return vtok.value
        return super()._convert(ptype, name, vtok, items, loc, extra)

    def _params(self) -> dict[str, Param]:
        params = super()._params()
        for p in params.values():
            if "helper" in p.extra:
                p.type = "texture"
        return params

    def _include(self, tok: Token) -> None:
        # luxconsole chdirs to the .lxs folder, so includes are relative to it first (Lux console/luxconsole.cpp).
        ftok = self._string_arg()
        name = Path(ftok.value)
        here = Path(self.lex.file).parent
        candidates = [name] if name.is_absolute() else [self.main_dir / name, here / name]
        for c in candidates:
            if c.is_file():
                self._open(c, self._loc(tok))
                return
        raise ParseError(f"cannot open included file '{ftok.value}'", self._loc(tok))

    def _resolve(self, params: dict[str, Param], context: str, datatype: str = "") -> None:
        super()._resolve(params, context, datatype)
        self._inline_constants(params)
        if context == "material":
            for pname in _LUX_MATERIAL_REFS[2:]:
                p = params.get(pname)
                if p is not None and p.type == "string":
                    self._material_ref(pname, p)
            for pname, p in list(params.items()):
                inlined = self._by_id.get(p.extra.get("inlined_texture", ""))
                if inlined is not None and inlined.kind == "fresnel":
                    self._inlined.add(id(inlined))  # a constant fresnel, already inlined as its IOR
                target = self._by_id.get(p.value) if p.type == "texture" and isinstance(p.value, str) else None
                if target is not None and target.kind == "fresnel":
                    # A fresnel texture is a complex IOR, not a colour: the material takes its definition
                    # inline (metal2 `fresnel`, Lux materials/metal2.cpp), and it leaves the list of textures.
                    params[pname] = Param("node", target, p.loc, {"fresnel_texture": target.id})
                    self._inlined.add(id(target))

    def _inline_constants(self, params: dict[str, Param]) -> None:
        """A reference to a `constant` texture becomes its value (LuxBlend wraps every value in one; Lux
        evaluates both alike). A constant `bumpmap` is no bump at all (a flat height field), so it goes."""
        for pname in list(params):
            p = params[pname]
            if p.type != "texture" or p.extra.get("unresolved"):
                continue
            node = self._by_id.get(p.value)
            if node is None or node.type != "constant" or "value" not in node.params:
                continue
            if pname == "bumpmap":
                del params[pname]
                continue
            v = node.params["value"]
            if v.type not in ("float", "rgb"):
                continue
            params[pname] = Param(v.type, v.value, p.loc, {"inlined_texture": node.id})

    # -- transforms ----------------------------------------------------------------
    def _post(self, m: np.ndarray) -> None:
        if self._motion_depth:
            if not self._motion_first:
                return  # later keys of a MotionBegin block: only the first is kept (reported)
            self._motion_first = False
        super()._post(m)

    def _look_at(self, tok: Token) -> None:
        """Lux's LookAt (LuxRays transform.cpp): camera x = cross(dir, up), pbrt's is cross(up, dir);
        the world-to-camera matrix is therefore Scale(-1, 1, 1) times pbrt's (core/context.cpp Context::LookAt)."""
        v = self._number_args(9)
        eye, target, up = np.array(v[0:3]), np.array(v[3:6]), np.array(v[6:9])
        d, un, dn = target - eye, np.linalg.norm(up), np.linalg.norm(target - eye)
        if dn == 0 or un == 0 or np.linalg.norm(np.cross(up / un, d / dn)) < 1e-12:
            raise ParseError("LookAt: the up vector is parallel to the viewing direction (or zero)", self._loc(tok))
        m = transforms.scale(-1.0, 1.0, 1.0) @ transforms.inverse(transforms.look_at_to_world(eye, target, up))
        self._post(m)

    # -- Lux directives --------------------------------------------------------------
    def _surface_integrator(self, tok: Token) -> None:
        type_ = self._string_arg().value
        params = self._params()
        if not self._allowed(tok):
            return
        node = Node("integrator", type_, params, self._loc(tok))
        if self._volume_integrator is not None:
            vtype, _, vloc = self._volume_integrator
            node.params["volumeintegrator"] = Param("string", vtype, vloc)
        self.nodes.append(node)

    def _volume_integrator_directive(self, tok: Token) -> None:
        """VolumeIntegrator: kept as the `volumeintegrator` parameter of the (surface) integrator,
        since the canonical tree has one integrator (path + a scattering volume integrator = volpath)."""
        ttok = self._string_arg()
        params = self._params()
        if not self._allowed(tok):
            return
        loc = self._loc(tok)
        self._volume_integrator = (ttok.value, params, loc)
        for n in self.nodes:
            if n.kind == "integrator":
                n.params["volumeintegrator"] = Param("string", ttok.value, loc)
                break
        for k in params:
            self._warn(f"VolumeIntegrator parameter '{k}' is not converted", params[k].loc)

    def _renderer(self, tok: Token) -> None:
        ttok = self._string_arg()
        params = self._params()
        self.nodes.append(Node("renderer", ttok.value, params, self._loc(tok)))

    def _light_group(self, tok: Token) -> None:
        self.light_group = self._string_arg().value
        self._params()

    def _ignored_with_name(self, tok: Token) -> None:
        self._string_arg()
        self._params()
        self._warn(f"'{tok.value}' is not converted", self._loc(tok))

    def _motion_begin(self, tok: Token) -> None:
        self._number_list()
        self._motion_depth += 1
        self._motion_first = True
        self._warn("MotionBegin: motion blur is not converted; the first transform of the block is kept",
                   self._loc(tok))

    def _motion_end(self, tok: Token) -> None:
        if not self._motion_depth:
            raise self.lex.error("MotionEnd without a matching MotionBegin", tok)
        self._motion_depth -= 1

    def _motion_instance(self, tok: Token) -> None:
        self._string_arg()
        self._number_args(2)
        self._string_arg()
        self._warn("MotionInstance is not converted", self._loc(tok))

    def _number_list(self) -> list[float]:
        tok = self._need("a list of numbers")
        if tok.kind in (BODY, LBRACKET):
            return self._numeric(tok, self._bracket_items(tok), False).tolist()
        if tok.kind != WORD or not is_number(tok.value):
            raise self.lex.error(f"'{self.dtok.value}' expects numbers, got {_describe(tok)}", tok)
        return [float(tok.value)]

    def _volume_region(self, tok: Token) -> None:
        ttok = self._string_arg()
        params = self._params()
        if self._allowed(tok):
            self.nodes.append(Node("volume", ttok.value, params, self._loc(tok), transform=self.ctm[0]))

    def _portal_shape(self, tok: Token) -> None:
        ttok = self._string_arg()
        params = self._params()
        if self._allowed(tok):
            # Recorded so that the report says it was not converted (a sampling portal, core/context.cpp).
            self.nodes.append(Node("portal", ttok.value, params, self._loc(tok), transform=self.ctm[0]))

    def _make_named_volume(self, tok: Token) -> None:
        ntok = self._string_arg()
        ttok = self._string_arg()
        params = self._params()
        loc = self._loc(tok)
        self._resolve(params, "texture", "float")
        node = Node("medium", ttok.value, params, loc, transform=self.ctm[0])
        id_, new = self._define("medium", ntok.value, node)
        if new:
            self.nodes.append(node)
        self.media[ntok.value] = id_

    def _interior(self, tok: Token) -> None:
        self.state.inside = self._string_arg().value

    def _exterior(self, tok: Token) -> None:
        self.state.outside = self._string_arg().value

    def _medium(self, name: str, loc: Loc) -> str | None:
        if not name:
            return None
        mid = self.media.get(name)
        if mid is None:
            # Lux warns and uses no volume for an undefined name (core/context.cpp); so do we.
            self._warn(f"volume '{name}' is not defined; no volume is used", loc, key=("volume", name))
        return mid

    def _texture(self, tok: Token) -> None:
        """Texture "name" "float"|"color"|"fresnel" "class": fresnel (IOR) textures are Lux-only and share
        the float namespace (metal2 `fresnel`, volume `fresnel`)."""
        ntok = self._string_arg()
        dtok = self._string_arg()
        ctok = self._string_arg()
        params = self._params()
        if not self._allowed(tok):
            return
        kinds = {"float": ("float", "ftex"), "color": ("spectrum", "stex"), "fresnel": ("fresnel", "ftex")}
        if dtok.value not in kinds:
            raise self.lex.error(f"texture type '{dtok.value}' unknown ({self.texture_names_hint} expected)", dtok)
        datatype, which = kinds[dtok.value]
        self._resolve(params, "texture", "float" if datatype == "fresnel" else datatype)
        # A fresnel texture is a complex-IOR source, not a colour or float: its own node kind, so that no
        # texture rule takes it for a colour (the import reports it as not converted).
        node = Node("fresnel" if datatype == "fresnel" else "texture", ctok.value, params, self._loc(tok),
                    transform=self.ctm[0], extra={"datatype": datatype})
        id_, new = self._define("texture", ntok.value, node)
        if new:
            self.nodes.append(node)
            self._by_id[id_] = node
        self.state.writable(which)[ntok.value] = id_

    def _light_source(self, tok: Token) -> None:
        super()._light_source(tok)
        node = self.nodes[-1] if self.nodes and self.nodes[-1].kind == "light" else None
        if node is not None:
            self._light_extras(node)

    def _shape(self, tok: Token) -> None:
        super()._shape(tok)
        node = self.nodes[-1]
        em = node.children.get("emitter")
        if isinstance(em, Node):
            # The area light's radiance depends on the area of the shape it is attached to (Lux lights/area.cpp).
            em.extra["shape"] = node
            self._light_extras(em)

    def _light_extras(self, node: Node) -> None:
        """What a light's rule converters need besides its parameters: the definitions of the textures
        it names (a blackbody L) and its light group."""
        textures = {}
        for pname, p in node.params.items():
            if p.type == "texture":
                tid = self.state.stex.get(p.value) or self.state.ftex.get(p.value)
                target = self._by_id.get(tid) if tid else self._by_id.get(p.value)
                if target is not None:
                    textures[pname] = target
                    p.value = target.id
        node.extra["textures"] = textures
        if self.light_group:
            node.extra["lightgroup"] = self.light_group


_DIALECTS: dict[str, type[_PbrtV3Reader]] = {"pbrt-v3": _PbrtV3Reader, "pbrt-v4": _PbrtV4Reader, "luxrender": _LuxReader}
