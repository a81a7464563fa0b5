"""LuxCoreRender 2.x SDL reader (.cfg + .scn property files) -> native tree.

Syntax (LuxCoreRender/LuxCore src/luxrays/utils/properties.cpp): one `a.b.c = v1 v2 "str"` property per
line, split at the first `=`; a line whose first non-blank character is `#` is a comment; there are no
trailing comments and no line continuations; values are whitespace-separated, strings may be quoted with
`"` or `'`; a later definition of a key replaces the earlier one, keeping the first one's position.

Structure (src/slg/renderconfig.cpp, src/slg/scene/scene.cpp, parseshapes.cpp, parseobjects.cpp): a `.cfg` holds the render settings and names the scene with `scene.file`
(relative to the cfg's folder or, as LuxCore's own scenes assume, to the folder LuxCore runs in: an
ancestor of the cfg); its other `scene.*` keys are added to the scene's. A `.scn` may be read alone.
The reader gives one Node per camera, texture, volume, material, light and object; an object is a
`shape` node that gathers its shape definition (a `mesh` PLY, an `inlinedmesh`, or a derived shape
followed to its source mesh), its material (`bsdf` child), its transformation (16 numbers,
column-major, local to world; a shape's own transformation is baked first) and, from its material,
the emission (an `emitter` child of type `area` with the material's `emission*` keys) and the volumes
(`interior`/`exterior` children). Values are untyped text in LuxCore: numbers are typed integer/float
and flagged `untyped` so that the rules decide whether three of them are a colour or a point; a single
word naming a texture, material or volume becomes a reference. Mesh and image files stay names.
"""
from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import Loc, ParseError
from ..inputs import check_inside, excerpt, read_bytes
from ..native import NativeScene, Node, Param

__all__ = ["read_luxcore", "parse_properties"]

_INT = re.compile(r"[+-]?\d+\Z")
_FLOAT = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\Z")
_LEGACY_LIGHTS = {"skylight": "sky2", "infinitelight": "infinite", "sunlight": "sun"}
_CATEGORIES = {"textures": "texture", "volumes": "medium", "materials": "material", "lights": "light",
               "shapes": "_shape", "objects": "_object"}
# Material keys that name another material / texture slots that may name a texture (src/slg/scene/parsematerials.cpp).
_MATERIAL_REFS = ("material1", "material2", "base", "frontmaterial", "backmaterial")
# cfg key prefixes -> the native node they belong to (src/slg/renderconfig.cpp, src/slg/film/filmparse.cpp).
_CFG_NODES = (("film.filter.", "filter"), ("film.", "film"), ("sampler.", "sampler"), ("batch.", "sampler"),
              ("renderengine.", "integrator"), ("path.", "integrator"), ("light.", "integrator"))
# cfg keys that are display, device or output settings with no scene meaning (reported once per prefix).
_CFG_SKIP = ("film.imagepipeline", "film.outputs", "film.noiseestimation", "film.opencl", "film.subregion",
             "film.hw", "film.safesave", "screen.", "opencl.", "native.", "accelerator.", "lightstrategy.",
             "periodicsave.", "resume.", "scene.epsilon.", "tile.", "tilepath.", "rtpath.", "bidirvm.",
             "context.", "debug.", "images.", "batch.periodicsave", "batch.haltthreshold")


class _Prop:
    __slots__ = ("key", "tokens", "quoted", "loc", "vloc")

    def __init__(self, key: str, tokens: list[str], quoted: list[bool], loc: Loc, vloc: Loc):
        self.key, self.tokens, self.quoted, self.loc, self.vloc = key, tokens, quoted, loc, vloc


def _split_values(text: str, file: str, line: int, col0: int) -> tuple[list[str], list[bool]]:
    """Whitespace-separated values; `"..."`/`'...'` are one value each (backslash escapes the quote)."""
    tokens: list[str] = []
    quoted: list[bool] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c.isspace():
            i += 1
            continue
        if c in "\"'":
            j, buf = i + 1, []
            while j < n and text[j] != c:
                if text[j] == "\\" and j + 1 < n:
                    j += 1
                buf.append(text[j])
                j += 1
            if j >= n:
                raise ParseError("unterminated quoted string", Loc(file, line, col0 + i))
            tokens.append("".join(buf))
            quoted.append(True)
            i = j + 1
            continue
        j = i
        while j < n and not text[j].isspace():
            j += 1
        tokens.append(text[i:j])
        quoted.append(False)
        i = j
    return tokens, quoted


def parse_properties(path: Path, display: str | None = None, at: Loc | None = None) -> dict[str, _Prop]:
    """All properties of one file, key -> last definition, in first-definition order; `at`: where the
    file is named (scene.file), for an error about the file as a whole."""
    display = display or str(path)
    try:
        raw = read_bytes(path, at)
    except OSError as exc:
        raise ParseError(f"cannot read {path}: {exc.strerror or exc}", Loc(display)) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise ParseError("the file is not UTF-8 text", Loc(display, line, 1)) from None
    props: dict[str, _Prop] = {}
    for lineno, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        col = len(line) - len(line.lstrip()) + 1
        eq = line.find("=")
        if eq < 0:
            raise ParseError(f"expected 'name = value', found '{excerpt(stripped)}'", Loc(display, lineno, col))
        key = line[:eq].strip()
        if not key:
            raise ParseError("property without a name before '='", Loc(display, lineno, col))
        if any(c.isspace() for c in key) or key.startswith(".") or key.endswith(".") or ".." in key:
            raise ParseError(f"malformed property name '{excerpt(key)}'", Loc(display, lineno, col))
        value = line[eq + 1:]
        vcol = eq + 2 + (len(value) - len(value.lstrip()))
        tokens, quoted = _split_values(value, display, lineno, eq + 2)
        prop = _Prop(key, tokens, quoted, Loc(display, lineno, col), Loc(display, lineno, vcol))
        if key in props:
            props[key].tokens, props[key].quoted, props[key].vloc = tokens, quoted, prop.vloc
            props[key].loc = prop.loc
        else:
            props[key] = prop
    return props


def _value(p: _Prop) -> Param:
    """Untyped text as a typed Param: numbers (integer or float), else string(s)."""
    toks, quoted = p.tokens, p.quoted
    if any(quoted) and all(all(_INT.match(x) or _FLOAT.match(x) for x in t.split()) and t.split()
                           for t in toks):
        # A quoted list of numbers ("1 1 1") is read as numbers by LuxCore too (scenes/glossycoating).
        toks = [x for t in toks for x in t.split()]
        quoted = [False] * len(toks)
    if len(toks) >= 4 and toks[0] in ("opencolorio", "luxcore", "nop") and \
            all(_INT.match(t) or _FLOAT.match(t) for t in toks[-3:]):
        # A colour with its colour space (`opencolorio "" space r g b`): the numbers; the space is not kept.
        return Param("float", np.array([float(t) for t in toks[-3:]]), p.vloc,
                     {"untyped": True, "colorspace": toks[:-3]})
    if toks and not any(quoted):
        if all(_INT.match(t) for t in toks):
            for t in toks:
                if len(t.lstrip("+-0")) > 19 or not -2**63 <= int(t) < 2**63:
                    # LuxCore reads integers as 64-bit at most (Property::Get<long long>, properties.cpp)
                    raise ParseError(f"{p.key}: integer '{_short(t)}' is out of range", p.vloc)
            v: Any = int(toks[0]) if len(toks) == 1 else np.array([int(t) for t in toks], dtype=np.int64)
            return Param("integer", v, p.vloc, {"untyped": True})
        if all(_INT.match(t) or _FLOAT.match(t) for t in toks):
            floats = [float(t) for t in toks]
            bad = next((t for t, x in zip(toks, floats) if not math.isfinite(x)), None)
            if bad is not None:
                raise ParseError(f"{p.key}: number '{_short(bad)}' is not finite", p.vloc)
            v = floats[0] if len(toks) == 1 else np.array(floats, dtype=np.float64)
            return Param("float", v, p.vloc, {"untyped": True})
    if len(toks) == 1:
        return Param("string", toks[0], p.vloc, {"untyped": True})
    return Param("string", list(toks), p.vloc, {"untyped": True})


def _type_of(tp: "_Prop | None", default: str | None = None) -> str | None:
    """The plugin type a `.type` property names; `default` when there is none; an empty value is a located error
    (LuxCore's Property::Get<string> of a property without values throws)."""
    if tp is None:
        return default
    if not tp.tokens or not tp.tokens[0].strip():
        raise ParseError(f"{tp.key} has no value", tp.vloc)
    return tp.tokens[0]


def _short(text: str) -> str:
    """A value as an error message quotes it: at most 40 characters."""
    return text if len(text) <= 40 else text[:37] + "..."


def _matrix(p: _Prop) -> np.ndarray:
    """16 numbers, column-major (translation at 12, 13, 14; src/luxrays/utils/properties.cpp Property::Get<Matrix4x4>) -> a 4x4 with column vectors."""
    try:
        vals = [float(t) for t in p.tokens]
    except ValueError:
        raise ParseError(f"{p.key}: a transformation is 16 numbers", p.vloc) from None
    if len(vals) != 16 or not np.all(np.isfinite(vals)):
        raise ParseError(f"{p.key}: a transformation is 16 finite numbers, found {len(vals)}", p.vloc)
    return np.asarray(vals, dtype=np.float64).reshape(4, 4).T.copy()


def _find_scene_file(name: str, cfg: Path, loc: Loc) -> Path:
    p = Path(name)
    if p.is_absolute():
        bases = [Path("/")]
    else:
        here = cfg.resolve().parent
        bases = [here, Path.cwd(), *list(here.parents)[:4]]
    for b in bases:
        if (b / p).is_file():
            return (b / p).resolve()
    raise ParseError(f"scene.file {name!r} not found next to the cfg or in its parent folders", loc)


def read_luxcore(path: str | Path) -> NativeScene:
    """Read a LuxCore .cfg (with the .scn it names) or a .scn alone into a NativeScene (the cyclic GC paused, as the
    other readers pause it: many small objects, no cycles)."""
    from ..engine import gc_paused

    with gc_paused():
        return _read_luxcore(Path(path))


def _read_luxcore(path: Path) -> NativeScene:
    """`read_luxcore`'s body."""
    if not path.is_file():
        raise ParseError(f"cannot read scene file: {path} does not exist", Loc(str(path)))
    native = NativeScene(format="luxcore", source=path, files=[path])
    warnings: list[str] = []
    native.extra["warnings"] = warnings
    first = parse_properties(path)
    cfg: dict[str, _Prop] = {}
    scene: dict[str, _Prop] = {}
    if "scene.file" in first or path.suffix.lower() == ".cfg":
        cfg = first
        sf = cfg.get("scene.file")
        if sf is not None:
            if len(sf.tokens) != 1:
                raise ParseError("scene.file names one file", sf.vloc)
            scn = _find_scene_file(sf.tokens[0], path, sf.vloc)
            check_inside(scn, path.parent, sf.vloc, "scene.file")  # the assets' folder rule, before it is read
            native.files.append(scn)
            native.extra["scene_file"] = str(scn)
            scene.update(parse_properties(scn, at=sf.vloc))
        for k, p in cfg.items():
            if k.startswith("scene.") and k != "scene.file" and not k.startswith("scene.epsilon."):
                scene[k] = p
    else:
        scene = first
    _Builder(native, scene, warnings).run()
    _cfg_nodes(native, cfg, warnings)
    return native


def _cfg_nodes(native: NativeScene, cfg: dict[str, _Prop], warnings: list[str]) -> None:
    """film, filter, sampler and integrator nodes from the render configuration."""
    if not cfg:
        return
    nodes: dict[str, Node] = {}
    types = {"filter": ("film.filter.type", None), "sampler": ("sampler.type", "SOBOL"),
             "integrator": ("renderengine.type", "PATHCPU"), "film": (None, "film")}
    skipped: set[str] = set()
    for key, p in cfg.items():
        if key.startswith("scene.") or any(key.startswith(s) for s in _CFG_SKIP):
            prefix = next((s for s in _CFG_SKIP if key.startswith(s)), None)
            if prefix and prefix not in skipped:
                skipped.add(prefix)
                warnings.append(f"{p.loc}: {prefix}* settings are not converted")
            continue
        kind = next((k for pre, k in _CFG_NODES if key.startswith(pre)), None)
        if kind is None:
            warnings.append(f"{p.loc}: render setting {key!r} is not converted")
            continue
        if key == types[kind][0]:
            continue
        node = nodes.get(kind)
        if node is None:
            tkey, default = types[kind]
            tp = cfg.get(tkey) if tkey else None
            ntype = _type_of(tp, default)
            node = nodes[kind] = Node(kind, ntype, loc=(tp.loc if tp is not None else p.loc))
        node.params[key] = _value(p)
    for kind, (tkey, default) in types.items():
        if kind not in nodes and default is not None and kind != "film":
            tp = cfg.get(tkey)
            nodes[kind] = Node(kind, _type_of(tp, default),
                               loc=tp.loc if tp is not None else Loc(str(native.source)))
        elif kind == "filter" and kind not in nodes and cfg.get(tkey) is not None:
            tp = cfg[tkey]
            nodes[kind] = Node(kind, _type_of(tp), loc=tp.loc)
    if "film" not in nodes:
        nodes["film"] = Node("film", "film", loc=Loc(str(native.source)))
    integ = nodes.get("integrator")
    if integ is not None and not integ.type.startswith("BIDIR") and "path.maxdepth" in integ.params and \
            not any(k.startswith("path.pathdepth.") for k in integ.params):
        # The legacy path.maxdepth sets all four path depths when none is given (src/slg/engines/pathtracer.cpp).
        legacy = integ.params.pop("path.maxdepth")
        for lobe in ("total", "diffuse", "glossy", "specular"):
            integ.params[f"path.pathdepth.{lobe}"] = Param(legacy.type, legacy.value, legacy.loc, dict(legacy.extra))
    for kind in ("film", "filter", "sampler", "integrator"):
        if kind in nodes:
            native.nodes.append(nodes[kind])


class _Builder:
    """Groups `scene.*` keys by element and builds the nodes (structure only, no semantics)."""

    def __init__(self, native: NativeScene, props: dict[str, _Prop], warnings: list[str]):
        self.native, self.props, self.warnings = native, props, warnings
        self.camera: dict[str, _Prop] = {}
        self.groups: dict[str, dict[str, dict[str, _Prop]]] = {c: {} for c in _CATEGORIES}
        self.first_loc: dict[tuple[str, str], Loc] = {}

    def run(self) -> None:
        for key, p in self.props.items():
            parts = key.split(".")
            if parts[0] != "scene" or len(parts) < 2:
                self.warnings.append(f"{p.loc}: {key!r} is not a scene property")
                continue
            if parts[1] == "camera" and len(parts) >= 3:
                self.camera[".".join(parts[2:])] = p
            elif parts[1] in _CATEGORIES and len(parts) >= 4:
                cat, name = parts[1], parts[2]
                self.groups[cat].setdefault(name, {})[".".join(parts[3:])] = p
                self.first_loc.setdefault((cat, name), p.loc)
            elif parts[1] in _LEGACY_LIGHTS and len(parts) >= 3:
                # Deprecated top-level lights, still parsed by LuxCore (src/slg/scene/parselights.cpp).
                self.groups["lights"].setdefault(parts[1], {})[".".join(parts[2:])] = p
                self.first_loc.setdefault(("lights", parts[1]), p.loc)
            elif parts[1] == "world" and key == "scene.world.volume.default":
                self.native.extra["world_volume"] = p.tokens[0] if p.tokens else None
                self.warnings.append(f"{p.loc}: the world's default volume is not converted")
            else:
                self.warnings.append(f"{p.loc}: scene property {key!r} is not converted")
        names = {c: set(g) for c, g in self.groups.items()}
        self.textures, self.materials, self.volumes = names["textures"], names["materials"], names["volumes"]
        # Ids are shared by every kind in the native tree; LuxCore's kinds have separate namespaces.
        self.ids = {"textures": {}, "materials": {}, "volumes": {}}
        taken: set[str] = set()
        self.ids["lights"], self.ids["objects"] = {}, {}
        for cat in ("materials", "textures", "volumes", "lights", "objects"):
            for n in self.groups[cat]:
                nid = n if n not in taken else f"{n}.{cat[:-1]}"  # '.' is never in a LuxCore name
                taken.add(nid)
                self.ids[cat][n] = nid
        self._camera()
        self.constants: dict[str, Param] = {}
        self.texture_nodes: dict[str, Node] = {}
        self.inlined: set[int] = set()  # fresnel textures a material took inline
        for name, ps in self.groups["textures"].items():
            node = self._element("texture", "textures", name, ps)
            self.texture_nodes[name] = node
            value = node.params.get("value")
            if node.type in ("constfloat1", "constfloat3") and value is not None and value.type in ("integer", "float"):
                self.constants[name] = value
                if name.startswith("Implicit-"):
                    continue  # an exporter's stand-in for an inline constant: not a texture of the scene
            self.native.nodes.append(node)
        for name, ps in self.groups["volumes"].items():
            self.native.nodes.append(self._element("medium", "volumes", name, ps))
        self.material_nodes: dict[str, Node] = {}
        self.emission: dict[str, dict[str, Param]] = {}
        self.material_volumes: dict[str, dict[str, str]] = {}
        for name, ps in self.groups["materials"].items():
            node = self._element("material", "materials", name, ps)
            emit = {k: node.params.pop(k) for k in list(node.params) if k == "emission" or k.startswith("emission.")}
            if emit:
                self.emission[name] = emit
            vols = {}
            for role in ("interior", "exterior"):
                vp = node.params.pop(f"volume.{role}", None)
                if vp is not None and isinstance(vp.value, str):
                    vols[role] = self.ids["volumes"].get(vp.value, vp.value)
                    if vp.value not in self.volumes:
                        raise ParseError(f"material {name!r}: volume.{role} names an undefined volume {vp.value!r}",
                                         vp.loc)
            self.material_volumes[name] = vols
            for legacy, key in (("iorinside", "interiorior"), ("ioroutside", "exteriorior")):
                if legacy in node.params and key not in node.params:  # LuxCore's legacy names (parsematerials.cpp)
                    node.params[key] = node.params.pop(legacy)
            vol = self.groups["volumes"].get(next((v for v, i in self.ids["volumes"].items()
                                                   if i == vols.get("interior")), ""), {})
            if node.type in ("glass", "roughglass", "archglass") and "interiorior" not in node.params and "ior" in vol:
                # LuxCore takes a glass's IOR from its interior volume when the material has none (src/slg/materials/material.cpp ExtractInteriorIors).
                node.params["interiorior"] = _value(vol["ior"])
            self.material_nodes[name] = node
            self.native.nodes.append(node)
        self.native.nodes[:] = [n for n in self.native.nodes if id(n) not in self.inlined]
        for name, ps in self.groups["lights"].items():
            self.native.nodes.append(self._element("light", "lights", name, ps))
        for name, ps in self.groups["objects"].items():
            node = self._object(name, ps)
            if node is not None:
                self.native.nodes.append(node)

    # -- elements ----------------------------------------------------------------------------
    def _typed(self, cat: str, key: str, p: _Prop) -> Param:
        param = _value(p)
        if param.type == "string" and isinstance(param.value, str) and key != "type":
            v = param.value
            if cat == "materials" and key in _MATERIAL_REFS and v in self.materials:
                return Param("ref", self.ids["materials"][v], param.loc)
            if cat == "materials" and key == "fresnel" and v in self.texture_nodes:
                # metal2's `fresnel` names a fresnel texture, a complex IOR rather than a colour
                # (parsematerials.cpp): the material takes its definition inline, as its own node kind.
                tex = self.texture_nodes[v]
                self.inlined.add(id(tex))
                return Param("node", Node("fresnel", tex.type, dict(tex.params), tex.loc, id=tex.id,
                                          extra=dict(tex.extra)), param.loc)
            const = self.constants.get(v)
            if const is not None:
                # A constant texture where LuxCore also takes an inline constant (parsetextures.cpp): its value.
                return Param(const.type, const.value, param.loc, dict(const.extra))
            if v in self.textures and cat in ("materials", "textures", "lights", "volumes"):
                return Param("texture", self.ids["textures"][v], param.loc, {"untyped": True})
        return param

    def _element(self, kind: str, cat: str, name: str, ps: dict[str, _Prop]) -> Node:
        tp = ps.get("type")
        loc = self.first_loc[(cat, name)]
        # LuxCore's parsers' default types (parsematerials/parselights/parsetextures/parsevolumes.cpp).
        default = {"materials": "matte", "lights": "point", "volumes": "homogenous", "textures": "imagemap"}.get(cat)
        if tp is None and default is None:
            raise ParseError(f"{cat[:-1]} {name!r} has no type", loc)
        if cat == "lights" and name in _LEGACY_LIGHTS and tp is None:
            default = _LEGACY_LIGHTS[name]
        if cat == "lights" and name in _LEGACY_LIGHTS and tp is None:
            default = _LEGACY_LIGHTS[name]
        ntype = _type_of(tp, default)
        node = Node(kind, ntype, loc=tp.loc if tp is not None else loc, id=self.ids.get(cat, {}).get(name, name))
        for key, p in ps.items():
            if key == "type":
                continue
            if key.endswith("efficency") and key[:-len("efficency")] + "efficiency" not in ps:
                # The legacy spelling, read only when the right one is absent (Properties::Get with an
                # alternative name, src/luxrays/utils/properties.cpp).
                key = key[:-len("efficency")] + "efficiency"
            if key == "transformation" and kind in ("light", "texture"):
                node.transform = _matrix(p)
                continue
            node.params[key] = self._typed(cat, key, p)
        node.extra["name"] = name
        return node

    def _camera(self) -> None:
        if not self.camera:
            return
        tp = self.camera.get("type")
        loc = tp.loc if tp is not None else next(iter(self.camera.values())).loc
        node = Node("camera", _type_of(tp, "perspective"), loc=loc)
        for key, p in self.camera.items():
            if key != "type":
                node.params[key] = _value(p)
        legacy = node.params.get("lookat")
        if legacy is not None and np.size(legacy.value) == 6 and legacy.type in ("integer", "float"):
            # Deprecated `lookat` = orig and target, with up forced to +z (src/slg/scene/parsecamera.cpp).
            v = np.asarray(legacy.value, dtype=np.float64)
            del node.params["lookat"]
            node.params["lookat.orig"] = Param("float", v[:3], legacy.loc, {"untyped": True})
            node.params["lookat.target"] = Param("float", v[3:], legacy.loc, {"untyped": True})
            node.params["up"] = Param("float", np.array([0.0, 0.0, 1.0]), legacy.loc, {"untyped": True})
        self.native.nodes.append(node)

    def _object(self, name: str, ps: dict[str, _Prop]) -> Node | None:
        loc = self.first_loc[("objects", name)]
        mat = ps.get("material")
        if mat is None or not mat.tokens:
            raise ParseError(f"object {name!r} has no material", loc)
        mname = mat.tokens[0]
        if mname not in self.materials:
            raise ParseError(f"object {name!r}: undefined material {mname!r}", mat.vloc)
        geometry = {k: p for k, p in ps.items() if k not in ("material", "transformation", "shape")}
        transform = np.eye(4)
        ntype = None
        sp = ps.get("shape")
        legacy = ps.get("ply")
        if sp is None and legacy is not None and legacy.tokens and legacy.tokens[0] in self.groups["shapes"]:
            sp = legacy  # `objects.O.ply = S` naming a defined shape is LuxCore's legacy spelling of `.shape`
            geometry.pop("ply", None)
        if sp is not None:
            sname = sp.tokens[0] if sp.tokens else ""
            chain, seen = [], set()
            while True:
                shape = self.groups["shapes"].get(sname)
                if shape is None:
                    raise ParseError(f"object {name!r}: undefined shape {sname!r}", sp.vloc)
                if sname in seen:
                    raise ParseError(f"shape {sname!r}: its source chain loops", sp.vloc)
                seen.add(sname)
                stype = _type_of(shape.get("type"), "mesh")
                if "transformation" in shape:
                    transform = transform @ _matrix(shape["transformation"])
                if "source" in shape and stype not in ("mesh", "inlinedmesh"):
                    chain.append(f"{stype} {sname!r}")
                    sname = shape["source"].tokens[0] if shape["source"].tokens else ""
                    continue
                break
            if chain:
                self.warnings.append(f"{sp.loc}: object {name!r}: shape modifiers {', '.join(chain)} are dropped; "
                                     f"the source mesh {sname!r} is used")
            ntype = stype
            geometry = {k: p for k, p in shape.items() if k not in ("type", "transformation")} | geometry
        elif "ply" in ps:
            ntype = "mesh"
        elif "vertices" in ps:
            ntype = "inlinedmesh"
        if ntype is None:
            raise ParseError(f"object {name!r} names no shape, ply or vertices", loc)
        node = Node("shape", ntype, loc=loc, id=self.ids["objects"][name])
        for key, p in geometry.items():
            node.params[key] = _value(p)
        if "transformation" in ps:
            transform = _matrix(ps["transformation"]) @ transform
        node.transform = transform
        node.children["bsdf"] = self.ids["materials"][mname]
        for role, vid in self.material_volumes.get(mname, {}).items():
            node.children[role] = vid
        emit = self.emission.get(mname)
        if emit:
            e = Node("light", "area", loc=emit.get("emission", next(iter(emit.values()))).loc)
            for k, p in emit.items():
                e.params[k] = p
            node.children["emitter"] = e
        node.extra["name"] = name
        return node
