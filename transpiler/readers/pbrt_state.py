"""The pbrt graphics state: the transform stack, attributes, named things, and the handlers that build nodes.

This is the part of a pbrt reader that pbrt-v4 keeps in its scene builder (mmp/pbrt-v4 src/pbrt/scene.cpp
BasicSceneBuilder, the ParserTarget the parser calls): the current transformation matrix (two, for the start
and end of the shutter, with `ActiveTransform`), named coordinate systems, `AttributeBegin`/`TransformBegin`
blocks and what they save, the current material, area light, media and reverse-orientation flag, named
materials, textures, media and object definitions, and a method per directive that turns the arguments the
grammar (readers/pbrt_grammar.py) read into `Node`s of the NativeScene. pbrt-v3 holds the same state in
src/core/api.cpp (GraphicsState, TransformSet, pbrtAttributeBegin...), whose semantics are the defaults here:
copy-on-write scoping of named materials and textures, media that are global, the default `matte` material.

What the parameters *mean* is left to the rule tables. Because pbrt-v3 scopes names, one name can denote several
definitions; each distinct definition gets a unique id (`name`, `name#2`, ...) and every reference is rewritten
to the id visible where it is made.

The dialects (readers/pbrt_v3.py, pbrt_v4.py, luxrender.py) supply the directive table, `_allowed` (where a
directive may appear), `_look_at` and `_world_end`, and override what their renderer does differently.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .. import transforms
from ..errors import Loc, ParseError
from ..native import Node, Param
from .pbrt_grammar import PbrtGrammar, describe
from .pbrt_tokens import STRING, WORD, Token

__all__ = ["PbrtSceneBuilder", "State", "Frame", "frozen", "IDENTITY"]

# Material parameters that are float textures in pbrt-v3; used only when a
# texture name exists both as a float and a spectrum texture.
_FLOAT_MATERIAL_TEXTURES = {"bumpmap", "roughness", "uroughness", "vroughness",
                            "sigma", "index", "thickness"}
_MIX_REFS = ("namedmaterial1", "namedmaterial2")


def frozen(m: np.ndarray) -> np.ndarray:
    """A matrix made read-only, so that the CTM and the nodes can share it."""
    m.flags.writeable = False
    return m


IDENTITY = frozen(np.eye(4))


class State:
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

    def child(self) -> "State":
        s = State.__new__(State)
        for k in State.__slots__:
            setattr(s, k, getattr(self, k))
        s.owned = set()
        return s

    def writable(self, which: str) -> dict[str, str]:
        if which not in self.owned:
            setattr(self, which, dict(getattr(self, which)))
            self.owned.add(which)
        return getattr(self, which)


@dataclass
class Frame:
    kind: str                 # AttributeBegin | TransformBegin | ObjectBegin
    loc: Loc
    state: State | None      # None for TransformBegin (only the CTM is saved)
    ctm: tuple[np.ndarray, np.ndarray]
    active: str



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



class PbrtSceneBuilder(PbrtGrammar):
    """One pass over the token stream, keeping the graphics state (pbrt-v4 BasicSceneBuilder, pbrt-v3 api.cpp)."""

    spectrum_texture_names: tuple[str, ...]
    texture_names_hint: str

    def __init__(self, path: Path, dialect: str):
        super().__init__(path, dialect)
        self.in_world = False
        self.world_begin = False
        self.world_end = False
        self.ctm: tuple[np.ndarray, np.ndarray] = (IDENTITY, IDENTITY)
        self.active = "All"
        self.state = State()
        self.stack: list[Frame] = []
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

    def _allowed(self, tok: Token) -> bool:
        """Whether a directive may appear where it does (the dialect's VERIFY_OPTIONS / VERIFY_WORLD)."""
        raise NotImplementedError

    def _end_of_input(self) -> None:
        if self.stack:
            f = self.stack[-1]
            raise ParseError(f"{f.kind} is not closed (end of file reached)", f.loc)
        self._finish_camera()
        if not self.world_end:
            self._warn("no WorldEnd", Loc.of(self.path))
        self.scene.extra.update(world_begin=self.world_begin, world_end=self.world_end,
                                warnings=self.warnings)

    # ----------------------------------------------------------- transforms
    def _apply(self, fn: Callable[[np.ndarray], np.ndarray]) -> None:
        s, e = self.ctm
        if self.active == "All":
            ns = frozen(fn(s))
            ne = ns if e is s else frozen(fn(e))
        elif self.active == "StartTime":
            ns, ne = frozen(fn(s)), e
        else:
            ns, ne = s, frozen(fn(e))
        self.ctm = (ns, ne)

    def _post(self, m: np.ndarray) -> None:
        self._apply(lambda c: transforms.compose(c, m))

    def _cached(self, key: tuple, make: Callable[[], np.ndarray]) -> np.ndarray:
        """Scenes repeat the same Rotate/Translate/Scale; build each matrix once."""
        m = self._matrices.get(key)
        if m is None:
            if len(self._matrices) > 4096:
                self._matrices.clear()
            m = self._matrices[key] = frozen(make())
        return m

    def _identity(self, tok: Token) -> None:
        self._apply(lambda c: IDENTITY)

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

    def _matrix_arg(self) -> np.ndarray:
        return transforms.from_column_major(self._number_args(16))

    def _transform(self, tok: Token) -> None:
        m = frozen(self._matrix_arg())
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
                f"ActiveTransform expects StartTime, EndTime or All, got {describe(t)}", t)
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
        self.stack.append(Frame(kind, self._loc(tok), self.state if save_state else None,
                                 self.ctm, self.active))
        if save_state:
            self.state = self.state.child()

    def _pop(self, tok: Token, kind: str) -> Frame:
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
        self.ctm, self.active = (IDENTITY, IDENTITY), "All"
        self.coords["world"] = self.ctm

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
            self.coords["camera"] = (frozen(inv), frozen(transforms.inverse(self.ctm[1])))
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

