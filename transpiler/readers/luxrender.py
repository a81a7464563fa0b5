"""The LuxRender 1.x dialect (`.lxs`, and the `.lxm`/`.lxo`/`.lxv` fragments) on the shared grammar and pbrt-v3 state.

LuxRender 1.x parses pbrt's syntax with its own yacc grammar (LuxRender/Lux core/luxparse.y, descended from pbrt-v1)
and keeps pbrt's graphics state in core/context.cpp (Context), so this reader is pbrt-v3's (readers/pbrt_v3.py)
with what LuxRender does differently: its parameter types (core/paramset.cpp), the texture helper, its string
escapes, Includes relative to the .lxs folder (console/luxconsole.cpp), `fresnel` textures, volumes in place of
media, light groups, portals, integrators and pbrt-v1 motion blocks, constant textures inlined, and LookAt with
LuxRender's handedness. The grammar is readers/pbrt_grammar.py, the graphics state readers/pbrt_state.py.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .. import transforms
from ..errors import Loc, ParseError
from ..native import NativeScene, Node, Param
from .pbrt_grammar import describe
from .pbrt_tokens import BODY, LBRACKET, STRING, WORD, Token, is_number
from .pbrt_v3 import PbrtV3Reader

__all__ = ["LuxRenderReader", "TYPES", "GROUPS"]

# Declared type -> normalised Param.type: Lux 1.x accepts exactly these (LuxRender/Lux core/paramset.cpp).
# `color` is read as the rgb Param type; there is no rgb, spectrum, blackbody or point2/point3.
TYPES = {
    "integer": "integer", "float": "float", "point": "point", "vector": "vector", "normal": "normal",
    "bool": "bool", "string": "string", "texture": "texture", "color": "rgb",
}
GROUPS = {"point": 3, "vector": 3, "normal": 3, "rgb": 3}
# Lux material parameters naming other materials (Lux materials/: mix, layered, glossycoating, doubleside).
_MATERIAL_REFS = ("namedmaterial1", "namedmaterial2", "namedmaterial3", "namedmaterial4",
                  "basematerial", "frontnamedmaterial", "backnamedmaterial")
_FRAGMENTS = (".lxm", ".lxo", ".lxv")  # include fragments: no header, world-block content


class LuxRenderReader(PbrtV3Reader):
    """LuxRender 1.x syntax on the shared tokenizer and the pbrt-v3 graphics state (LuxRender/Lux
    core/luxparse.y, core/context.cpp).

    Differences from pbrt-v3: the `color` type only; the "texture helper" (a single unbracketed string
    given to a numeric parameter is a texture reference); Includes relative to the .lxs folder; `fresnel`
    textures; `MakeNamedVolume` + `Interior`/`Exterior` in place of media; `LightGroup`; `PortalShape`
    (recorded, not converted); `Renderer`, `SurfaceIntegrator`, `VolumeIntegrator` (merged into the
    integrator node as its `volumeintegrator` parameter); pbrt-v1 `MotionBegin`/`MotionEnd` (the first
    transform kept, reported); and LookAt with Lux's handedness (camera x = cross(dir, up), core/context.cpp Context::LookAt)."""

    types = TYPES
    groups = GROUPS
    truncate_integers = True  # Lux reads every number as a float; integers are truncated (core/luxparse.y)
    spectrum_texture_names = ("color",)
    texture_names_hint = "float, color or fresnel"
    luxrender_escapes = True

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
        if path.suffix.lower() in _FRAGMENTS:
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
        if self.path.suffix.lower() in _FRAGMENTS:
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
            for pname in _MATERIAL_REFS[2:]:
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
            raise self.lex.error(f"'{self.dtok.value}' expects numbers, got {describe(tok)}", tok)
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
        count = len(self.nodes)
        super()._shape(tok)
        if len(self.nodes) == count:
            return  # not a shape here (before WorldBegin: skipped with a warning)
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
