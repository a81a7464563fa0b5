"""Mitsuba XML reader (0.5/0.6 now, Mitsuba 3 files later): XML -> native tree.

The reader knows syntax and structure, not semantics: it parses safely with
lxml, applies `$name` substitution, `<default>`, `<include>`, `<alias>`,
resolves ids and refs, types every property tag, and normalises Mitsuba's
nesting (sensor/film/sampler/rfilter, shape/bsdf/emitter/media,
shapegroup/instance) into the one shape described in transpiler/native.py.
It never opens mesh, image, volume or spectrum files: names stay strings.
"""
from __future__ import annotations

import gc
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
from lxml import etree

from .. import transforms
from ..errors import Loc, ParseError
from ..inputs import check_inside, excerpt, read_bytes
from ..limits import MAX_NESTING
from ..native import NativeScene, Node, Param

__all__ = ["read_mitsuba", "OBJECT_KINDS", "PROPERTY_TAGS", "MAX_INCLUDE_DEPTH"]

# XML tag of an object -> native node kind.
OBJECT_KINDS: dict[str, str] = {
    "sensor": "camera",
    "film": "film",
    "sampler": "sampler",
    "rfilter": "filter",
    "integrator": "integrator",
    "bsdf": "material",
    "texture": "texture",
    "medium": "medium",
    "emitter": "light",
    "shape": "shape",
    "phase": "phase",
    "volume": "volume",
    "subsurface": "subsurface",
}

PROPERTY_TAGS = frozenset({
    "integer", "float", "boolean", "string", "rgb", "srgb", "spectrum",
    "blackbody", "point", "vector", "transform", "animation",
})

# Mitsuba 3 (src/core/parser.cpp) allows at most 15 nested includes.
MAX_INCLUDE_DEPTH = 15

_VERSION = re.compile(r"(\d+)\.(\d+)\.(\d+)")
_SPLIT = re.compile(r"[\s,]+")
_INT = re.compile(r"[+-]?\d+")
_HEX = re.compile(r"#([0-9a-fA-F]{2})([0-9a-fA-F]{2})([0-9a-fA-F]{2})")
_COLON = re.compile(r"\s*:\s*")
_LXML_POS = re.compile(r",\s*line \d+,\s*column \d+\s*$")
_SUBST_06 = re.compile(r"\$([A-Za-z_][A-Za-z0-9_]*)")
_SUBST_3 = re.compile(r"\\\$|\$([A-Za-z_][A-Za-z0-9_]*)")


def _xml_parser() -> etree.XMLParser:
    """A parser that never expands external entities, loads DTDs or uses the network."""
    return etree.XMLParser(
        resolve_entities=False, no_network=True, load_dtd=False,
        dtd_validation=False, huge_tree=True, remove_comments=True,
    )


class _File:
    """One XML file being read: its path, the name used in locations, its version."""

    __slots__ = ("path", "display", "version", "v3")

    def __init__(self, path: Path, display: str, version: str):
        self.path = path
        self.display = display
        self.version = version
        self.v3 = int(version.split(".")[0]) >= 2


class _Target:
    """What an id names: the tag and kind of the object, its Node (None for a shapegroup)."""

    __slots__ = ("tag", "kind", "node", "loc")

    def __init__(self, tag: str, kind: str, node: Node | None, loc: Loc):
        self.tag, self.kind, self.node, self.loc = tag, kind, node, loc


class _Entry:
    """One child of an object element, before it is placed into params/children.

    what: "prop" (value = Param), "node" (value = Node or None for a
    shapegroup, flat = nodes to hoist to the top level after it) or "ref"
    (value = the id as written).
    """

    __slots__ = ("what", "name", "tag", "value", "loc", "flat")

    def __init__(self, what: str, name: str | None, tag: str | None, value: Any,
                 loc: Loc, flat: list[Node] | None = None):
        self.what, self.name, self.tag, self.value, self.loc = what, name, tag, value, loc
        self.flat = flat


def read_mitsuba(path: str | Path, defines: dict[str, str] | None = None) -> NativeScene:
    """Read a Mitsuba scene file into a NativeScene.

    `defines` play the role of Mitsuba's `-D name=value`: they win over the
    file's `<default>`s. The format is "mitsuba-0.6" for versions < 2.0.0 and
    "mitsuba-3" otherwise; the version string is in `scene.extra["version"]`.
    Any syntax or structure error raises a located ParseError.
    """
    # The reader allocates many small objects and no cycles; pausing the
    # cyclic GC makes a 30k-shape file read about a quarter faster.
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        return _Reader(defines).read(Path(path))
    finally:
        if was_enabled:
            gc.enable()


class _Reader:
    """State of one read: substitution values, the id table, pending refs."""

    def __init__(self, defines: dict[str, str] | None):
        self.defines: dict[str, str] = {str(k): str(v) for k, v in (defines or {}).items()}
        self.defaults: dict[str, str] = {}
        self.ids: dict[str, _Target] = {}
        self.aliases: dict[str, str] = {}
        self.files: list[Path] = []
        self._seen_files: set[Path] = set()
        self.pending: list[tuple[Node, str, list[_Entry]]] = []
        self.objects: list[str] = []
        self.scene_params: dict[str, Param] = {}
        self.paths: list[str] = []
        self._path_dirs: list[Path] = []  # the folders <path> added, latest first (a file resolver's order)
        self._chain: list[Path] = []  # the files being read, the main scene first, the innermost include last
        self._main_v3 = False  # the main file's version decides how includes are resolved
        self._anon_groups = 0
        self._nesting = 0  # object elements open (an object inside an object)
        self._ancestors: list[str] = []

    # ------------------------------------------------------------------ files
    def read(self, path: Path) -> NativeScene:
        if not path.is_file():
            raise ParseError(f"cannot read scene file: {path} does not exist", Loc(str(path)))
        root, ctx = self._load(path, None)
        scene = NativeScene(format="mitsuba-3" if ctx.v3 else "mitsuba-0.6", source=path)
        scene.extra["version"] = ctx.version
        self._main_v3 = ctx.v3
        self._chain = [path]
        entries = self._collect(root, ctx, (path.resolve(),), "scene")
        nodes = scene.nodes
        for e in entries:
            if e.what == "node":
                if e.value is not None:
                    nodes.append(e.value)
                nodes.extend(e.flat or ())
            elif e.what == "prop":
                self._put(self.scene_params, e.name, e.value, e.loc)
            else:
                raise ParseError("<ref> is not allowed directly inside <scene>", e.loc)
        self._resolve_pending()
        scene.files = self.files
        scene.extra["objects"] = self.objects
        scene.extra["ids"] = {k: t.node for k, t in self.ids.items() if t.node is not None}
        if self.aliases:
            scene.extra["aliases"] = dict(self.aliases)
        if self.scene_params:
            scene.extra["params"] = self.scene_params
        if self.paths:
            scene.extra["paths"] = self.paths
        return scene

    def _load(self, path: Path, at: Loc | None) -> tuple[Any, _File]:
        """Parse one file; check that its root is <scene version="X.Y.Z">."""
        display = str(path)
        if at is None:
            self._top = path.parent
        else:  # an included file follows the assets' folder rule, checked before it is read
            check_inside(path, self._top, at)
        try:
            data = read_bytes(path, at)
        except OSError as exc:
            raise ParseError(f"cannot read {path}: {exc.strerror or exc}", at or Loc(display)) from None
        try:
            root = etree.fromstring(data, _xml_parser())
        except etree.XMLSyntaxError as exc:
            line, col = exc.position if exc.position else (exc.lineno or 0, 0)
            raw = (exc.msg or str(exc) or "syntax error").strip() or "syntax error"
            msg = _LXML_POS.sub("", raw.splitlines()[0])
            raise ParseError(f"malformed XML: {msg}", Loc(display, line or 0, col or 0)) from None
        rloc = Loc(display, root.sourceline or 0, 0)
        if root.tag != "scene":
            raise ParseError(f"root element must be <scene>, found <{excerpt(str(root.tag))}>", rloc)
        version = root.get("version")
        if version is None:
            raise ParseError("<scene> needs a version attribute (e.g. version=\"0.6.0\")", rloc)
        if not _VERSION.fullmatch(version):
            raise ParseError(f"invalid version number '{version}' (need X.Y.Z)", rloc)
        rp = path.resolve()
        if rp not in self._seen_files:
            self._seen_files.add(rp)
            self.files.append(path)
        return root, _File(path, display, version)

    def _include(self, el: Any, ctx: _File, stack: tuple[Path, ...], parent: str) -> list[_Entry]:
        """<include filename>: the included <scene>'s children, merged at this point."""
        loc = self._loc(el, ctx)
        fn = self._req(el, "filename", ctx, loc)
        if len(stack) > MAX_INCLUDE_DEPTH:
            raise ParseError(f"include depth exceeds {MAX_INCLUDE_DEPTH} (including {fn})", loc)
        p = self._find_include(fn, loc)
        rp = p.resolve()
        if rp in stack:
            raise ParseError(f"include cycle: {fn} is already being read", loc)
        root, sub = self._load(p, loc)
        self._chain.append(p)
        try:
            return self._collect(root, sub, stack + (rp,), parent)
        finally:
            self._chain.pop()

    def _include_dirs(self) -> list[Path]:
        """The folders an include's relative filename is looked up in, in order. Both renderers resolve it
        with their global file resolver: the folders of <path> tags (latest first), then the main scene's folder
        (Mitsuba 0.6 src/librender/scenehandler.cpp EInclude with the resolver of src/mitsuba/mitsuba.cpp;
        Mitsuba 3 up to 3.6 src/core/xml.cpp TagType::Include; the resolver gets the scene's folder in
        load_file). Mitsuba 3.7 and later (src/core/parser.cpp TagType::Include) first prepend the folder of
        the including file, and of each file that included it, innermost first."""
        dirs = [f.parent for f in reversed(self._chain)] if self._main_v3 else []
        dirs += self._path_dirs + [self._chain[0].parent]
        return list(dict.fromkeys(dirs))

    def _find_include(self, fn: str, loc: Loc) -> Path:
        """The file an <include filename> names, looked up as the renderer does (`_include_dirs`)."""
        p = Path(fn)
        if p.is_absolute():
            if not p.is_file():
                raise ParseError(f"included file not found: {p}", loc)
            return p
        dirs = self._include_dirs()
        for d in dirs:
            if (d / p).is_file():
                return d / p
        others = f" (nor in {', '.join(map(str, dirs[1:]))})" if len(dirs) > 1 else ""
        raise ParseError(f"included file not found: {dirs[0] / p}{others}", loc)

    # ------------------------------------------------------------ attributes
    @staticmethod
    def _loc(el: Any, ctx: _File) -> Loc:
        return Loc(ctx.display, el.sourceline or 0, 0)

    def _attr(self, el: Any, name: str, ctx: _File) -> str | None:
        """An attribute value after `$name` substitution (None if absent)."""
        v = el.get(name)
        if v is None or "$" not in v:
            return v
        return self._subst(v, el, ctx)

    def _req(self, el: Any, name: str, ctx: _File, loc: Loc) -> str:
        v = self._attr(el, name, ctx)
        if v is None:
            raise ParseError(f"<{el.tag}> needs a '{name}' attribute", loc)
        return v

    def _subst(self, value: str, el: Any, ctx: _File) -> str:
        def repl(m: re.Match) -> str:
            key = m.group(1)
            if key is None:  # "\$" escape (Mitsuba 3 only)
                return "$"
            # Mitsuba replaces the substring "$" + name (0.6 scenehandler.cpp tries
            # longer names first), so "$res_2" with only `res` defined reads "256_2".
            for n in range(len(key), 0, -1):
                k = key[:n]
                if k in self.defines:
                    return self.defines[k] + key[n:]
                if k in self.defaults:
                    return self.defaults[k] + key[n:]
            raise ParseError(f"undefined parameter ${key} (no <default> and not defined by the caller)",
                             self._loc(el, ctx))
        return (_SUBST_3 if ctx.v3 else _SUBST_06).sub(repl, value)

    # ----------------------------------------------------------------- walk
    def _collect(self, el: Any, ctx: _File, stack: tuple[Path, ...], parent: str) -> list[_Entry]:
        """Turn the children of one element into entries (includes merged in place)."""
        out: list[_Entry] = []
        for child in el:
            tag = child.tag
            if not isinstance(tag, str):  # processing instruction, entity reference
                continue
            if tag == "spectrum" and child.get("type") == "blackbody":
                # Mitsuba 3's blackbody is a spectrum plugin with one temperature: read it as the
                # typed value it stands for, like 0.6's <blackbody> tag (src/librender/scenehandler.cpp)
                loc = self._loc(child, ctx)
                name = self._req(child, "name", ctx, loc)
                out.append(_Entry("prop", name, "blackbody", self._blackbody_plugin(child, ctx, loc), loc))
            elif tag in OBJECT_KINDS or (tag == "spectrum" and child.get("type") is not None):
                node, flat = self._object(child, ctx, stack, parent)
                name = self._attr(child, "name", ctx)
                out.append(_Entry("node", name, tag, node, node.loc if node else self._loc(child, ctx), flat))
            elif tag in PROPERTY_TAGS:
                loc = self._loc(child, ctx)
                name = self._req(child, "name", ctx, loc)
                out.append(_Entry("prop", name, tag, self._property(child, tag, ctx, loc), loc))
            elif tag == "ref":
                loc = self._loc(child, ctx)
                rid = self._req(child, "id", ctx, loc)
                if rid in self._ancestors:
                    raise ParseError(f"reference cycle: '{rid}' refers to itself", loc)
                out.append(_Entry("ref", self._attr(child, "name", ctx), None, rid, loc))
            elif tag == "include":
                out.extend(self._include(child, ctx, stack, parent))
            elif tag == "default":
                loc = self._loc(child, ctx)
                name = self._req(child, "name", ctx, loc)
                value = self._req(child, "value", ctx, loc)
                self.defaults.setdefault(name, value)
            elif tag == "alias":
                self._alias(child, ctx)
            elif tag == "null":
                # 0.6: a placeholder id; refs to it add nothing (scenehandler.cpp ENull)
                nid = self._attr(child, "id", ctx)
                if nid is not None:
                    self._register(nid, _Target("null", "null", None, self._loc(child, ctx)))
            elif tag == "path" and parent == "scene":
                value = self._req(child, "value", ctx, self._loc(child, ctx))
                self.paths.append(value)
                # Relative to the file that names it, else to the main scene's folder (Mitsuba 3
                # src/core/parser.cpp TagType::Resource); prepended, so the latest is searched first.
                d = Path(value) if Path(value).is_absolute() else ctx.path.parent / value
                if not d.is_dir() and not Path(value).is_absolute():
                    d = self._chain[0].parent / value
                self._path_dirs.insert(0, d)
            else:
                raise ParseError(f"unknown element <{tag}>", self._loc(child, ctx))
        return out

    def _alias(self, el: Any, ctx: _File) -> None:
        loc = self._loc(el, ctx)
        src = self._req(el, "id", ctx, loc)
        dst = self._req(el, "as", ctx, loc)
        canon = self.aliases.get(src, src)
        if canon not in self.ids:
            raise ParseError(f"<alias>: unknown id '{src}'", loc)
        if dst in self.ids or dst in self.aliases:
            raise ParseError(f"<alias>: id '{dst}' is already defined", loc)
        self.aliases[dst] = canon

    def _register(self, oid: str, target: _Target) -> None:
        prev = self.ids.get(oid)
        if prev is not None:
            raise ParseError(f"duplicate id '{oid}' (first defined at {prev.loc})", target.loc)
        if oid in self.aliases:
            raise ParseError(f"duplicate id '{oid}' (already an alias)", target.loc)
        self.ids[oid] = target

    def _object(self, el: Any, ctx: _File, stack: tuple[Path, ...],
                parent: str) -> tuple[Node | None, list[Node]]:
        """Build one object element; return its node and the nodes hoisted after it."""
        tag = el.tag
        loc = self._loc(el, ctx)
        if self._nesting >= MAX_NESTING:
            raise ParseError(f"<{tag}>: objects nest more than {MAX_NESTING} deep (transpiler/limits.py)", loc)
        self._nesting += 1
        try:
            return self._object_body(el, ctx, stack, parent, tag, loc)
        finally:
            self._nesting -= 1

    def _object_body(self, el: Any, ctx: _File, stack: tuple[Path, ...], parent: str, tag: str,
                     loc: Loc) -> tuple[Node | None, list[Node]]:
        """`_object` for an element within the nesting bound."""
        typ = self._req(el, "type", ctx, loc)
        oid = self._attr(el, "id", ctx)
        if tag == "shape" and typ == "shapegroup":
            return None, self._shapegroup(el, ctx, stack, parent, oid, loc)
        kind = "instance" if (tag == "shape" and typ == "instance") else OBJECT_KINDS.get(tag, "texture")
        node = Node(kind=kind, type=typ, loc=loc, id=oid)
        if tag == "spectrum":
            node.extra["tag"] = "spectrum"
        if parent == "scene":
            name = self._attr(el, "name", ctx)
            if name is not None:
                node.extra["name"] = name
        if oid is not None:
            self._register(oid, _Target(tag, kind, node, loc))
            self._ancestors.append(oid)
        try:
            entries = self._collect(el, ctx, stack, tag)
        finally:
            if oid is not None:
                self._ancestors.pop()
        flat = self._hoist(node, tag, entries)
        self._place(node, tag, entries)
        return node, flat

    def _shapegroup(self, el: Any, ctx: _File, stack: tuple[Path, ...], parent: str,
                    oid: str | None, loc: Loc) -> list[Node]:
        """A shapegroup is no node: its shapes go to the top level, tagged with the group id."""
        if parent != "scene":
            raise ParseError("a shapegroup must be declared at the top level of the scene", loc)
        if oid is None:
            oid = f"_shapegroup{self._anon_groups}"
            self._anon_groups += 1
        self._register(oid, _Target("shape", "object", None, loc))
        self.objects.append(oid)
        flat: list[Node] = []
        for e in self._collect(el, ctx, stack, "shapegroup"):
            if e.what != "node" or e.tag != "shape" or e.value is None:
                raise ParseError("a shapegroup may contain only shapes", e.loc)
            e.value.extra["object"] = oid
            flat.append(e.value)
            flat.extend(e.flat or ())
        return flat

    def _hoist(self, node: Node, tag: str, entries: list[_Entry]) -> list[Node]:
        """Take out the children that become top-level nodes (film, sampler, rfilter, ...).

        Removes them from `entries` (except a shape's sensor, which also stays a
        child) and returns them with the nodes they hoisted in turn, in order.
        """
        flat: list[Node] = []
        keep: list[_Entry] = []
        seen: dict[str, Loc] = {}
        for e in entries:
            if e.what == "node":
                child = e.value
                hoisted = (
                    (tag == "sensor" and e.tag in ("film", "sampler"))
                    or (tag == "film" and e.tag == "rfilter")
                )
                if hoisted and child is not None:
                    if e.tag in seen:
                        raise ParseError(f"<{tag}> has more than one <{e.tag}> (first at {seen[e.tag]})", e.loc)
                    seen[e.tag] = e.loc
                    child.extra["parent"] = "camera" if tag == "sensor" else "film"
                    if e.name is not None:
                        child.extra["name"] = e.name
                    flat.append(child)
                    flat.extend(e.flat or ())
                    continue
                if tag == "shape" and e.tag == "sensor" and child is not None:
                    child.extra["parent"] = "shape"
                    flat.append(child)
                    flat.extend(e.flat or ())
                    e.flat = None
                elif e.flat:
                    flat.extend(e.flat)
                    e.flat = None
            keep.append(e)
        entries[:] = keep
        return flat

    # ------------------------------------------------------------ placement
    def _canon(self, rid: str) -> str:
        return self.aliases.get(rid, rid)

    def _place(self, node: Node, tag: str, entries: list[_Entry]) -> None:
        """Put the entries into node.params / node.children, or defer on a forward ref."""
        for e in entries:
            if e.what == "ref" and self._canon(e.value) not in self.ids:
                self.pending.append((node, tag, entries))
                return
        self._place_now(node, tag, entries)

    def _resolve_pending(self) -> None:
        for node, tag, entries in self.pending:
            for e in entries:
                if e.what == "ref" and self._canon(e.value) not in self.ids:
                    raise ParseError(f"reference to unknown id '{e.value}'", e.loc)
            self._place_now(node, tag, entries)
        self.pending.clear()

    @staticmethod
    def _role(node: Node, tag: str, kind: str, name: str | None) -> str | None:
        """The children role a nested/referenced object of `kind` takes in `node`, if any."""
        if tag == "shape":
            if kind == "material":
                return "bsdf"
            if kind == "light":
                return "emitter"
            if kind == "medium" and name in ("interior", "exterior"):
                return name
            if kind == "subsurface":
                return "subsurface"
            if kind == "camera":
                return "sensor"
            if kind == "object" and node.kind == "instance":
                return "object"
            return None
        if tag in ("sensor", "emitter") and kind == "medium" and name in (None, "exterior"):
            return "exterior"
        return None

    def _place_now(self, node: Node, tag: str, entries: list[_Entry]) -> None:
        counters: dict[str, int] = {}
        params = node.params
        children = node.children
        role_locs: dict[str, Loc] = {}
        for e in entries:
            if e.what == "prop":
                p = e.value
                if p.extra.pop("animated", None):
                    node.extra.setdefault("warnings", []).append(
                        f"{e.loc}: animated transform '{e.name}': only the first keyframe is kept")
                self._put(params, e.name, p, e.loc)
                continue
            if e.what == "node":
                child = e.value
                ctag, ckind, value = e.tag, child.kind, child
            else:
                canon = self._canon(e.value)
                t = self.ids[canon]
                if t.kind == "null":
                    continue
                ctag, ckind, value = t.tag, t.kind, canon
            role = self._role(node, tag, ckind, e.name)
            if role is not None:
                if role in role_locs:
                    raise ParseError(f"<{tag}> has more than one {role} (first at {role_locs[role]})", e.loc)
                role_locs[role] = e.loc
                children[role] = value
                continue
            if ckind == "object":
                raise ParseError(f"shapegroup '{value}' can only be referenced by an instance shape", e.loc)
            key = e.name
            if key is None:
                i = counters.get(ctag, 0)
                counters[ctag] = i + 1
                key = f"@{ctag}{i}"
            if e.what == "node":
                self._put(params, key, Param("node", child, e.loc), e.loc)
            else:
                self._put(params, key, Param("ref", value, e.loc, {"tag": ctag}), e.loc)
        if node.kind == "instance" and "object" not in children:
            raise ParseError("an instance shape needs a reference to a shapegroup", node.loc)

    @staticmethod
    def _put(params: dict[str, Param], key: str, p: Param, loc: Loc) -> None:
        prev = params.get(key)
        if prev is not None:
            raise ParseError(f"duplicate property '{key}' (first at {prev.loc})", loc)
        params[key] = p

    # ------------------------------------------------------------ properties
    def _property(self, el: Any, tag: str, ctx: _File, loc: Loc) -> Param:
        """One typed property element -> Param (see the module docstring of native.py)."""
        if tag == "string":
            return Param("string", self._req(el, "value", ctx, loc), loc)
        if tag == "float":
            return Param("float", _num(self._req(el, "value", ctx, loc), loc, "<float>"), loc)
        if tag == "integer":
            v = self._req(el, "value", ctx, loc).strip()
            if not _INT.fullmatch(v):
                raise ParseError(f"<integer>: '{_short(v)}' is not an integer", loc)
            if len(v.lstrip("+-0")) > 19 or not -2**63 <= int(v) < 2**63:
                # Mitsuba stores integers in 64 bits (Mitsuba 3 src/core/properties.cpp, int64_t)
                raise ParseError(f"<integer>: '{_short(v)}' is out of range", loc)
            return Param("integer", int(v), loc)
        if tag == "boolean":
            v = self._req(el, "value", ctx, loc).strip().lower()
            if v not in ("true", "false"):
                raise ParseError(f"<boolean>: '{v}' is not true or false", loc)
            return Param("bool", v == "true", loc)
        if tag in ("rgb", "srgb"):
            p = Param(tag, self._color(self._req(el, "value", ctx, loc), loc, tag), loc)
            intent = self._attr(el, "intent", ctx)
            if intent is not None:
                p.extra["intent"] = intent
            return p
        if tag == "spectrum":
            return self._spectrum(el, ctx, loc)
        if tag == "blackbody":
            t = self._req(el, "temperature", ctx, loc).strip()
            if t[-1:] in ("k", "K"):
                t = t[:-1]
            temp = _num(t, loc, "<blackbody> temperature")
            s = self._attr(el, "scale", ctx)
            sc = 1.0 if s is None else _num(s, loc, "<blackbody> scale")
            return Param("blackbody", np.array([temp, sc], dtype=np.float64), loc)
        if tag in ("point", "vector"):
            return Param(tag, self._xyz(el, ctx, loc, 0.0), loc)
        if tag == "transform":
            return Param("matrix", self._transform(el, ctx, loc), loc)
        if tag == "animation":
            return self._animation(el, ctx, loc)
        raise ParseError(f"unknown property <{tag}>", loc)  # pragma: no cover

    @staticmethod
    def _color(value: str, loc: Loc, tag: str) -> np.ndarray:
        v = value.strip()
        if v.startswith("#"):
            m = _HEX.fullmatch(v)
            if not m:
                raise ParseError(f"<{tag}>: invalid hex colour '{v}' (need #rrggbb)", loc)
            return np.array([int(g, 16) / 255.0 for g in m.groups()], dtype=np.float64)
        nums = _nums(v, loc, f"<{tag}>")
        if len(nums) == 1:
            nums = nums * 3
        elif len(nums) != 3:
            raise ParseError(f"<{tag}>: need 1 or 3 numbers, got {len(nums)}", loc)
        return np.array(nums, dtype=np.float64)

    def _blackbody_plugin(self, el: Any, ctx: _File, loc: Loc) -> Param:
        """`<spectrum type="blackbody"><float name="temperature" .../></spectrum>` as a blackbody
        value of scale 1 (Mitsuba 3's plugin has no scale; src/spectra/blackbody.cpp)."""
        temp = None
        for child in el:
            if not isinstance(child.tag, str):
                continue
            cloc = self._loc(child, ctx)
            if child.tag == "float" and self._attr(child, "name", ctx) == "temperature":
                temp = _num(self._req(child, "value", ctx, cloc), cloc, "blackbody temperature")
            elif child.tag in PROPERTY_TAGS and self._attr(child, "name", ctx) in ("wavelength_min", "wavelength_max"):
                continue
            else:
                raise ParseError(f"<spectrum type=\"blackbody\">: unexpected <{child.tag}>", cloc)
        if temp is None:
            raise ParseError('<spectrum type="blackbody"> needs <float name="temperature">', loc)
        return Param("blackbody", np.array([temp, 1.0], dtype=np.float64), loc)

    def _spectrum(self, el: Any, ctx: _File, loc: Loc) -> Param:
        value = self._attr(el, "value", ctx)
        fn = self._attr(el, "filename", ctx)
        if (value is None) == (fn is None):
            raise ParseError("<spectrum> needs exactly one of 'value' or 'filename'", loc)
        if fn is not None:
            p = Param("spectrum", fn, loc, {"file": True})
        else:
            v = value.strip()
            if ":" in v:
                toks = [t for t in _SPLIT.split(_COLON.sub(":", v)) if t]
                pairs = []
                for t in toks:
                    parts = t.split(":")
                    if len(parts) != 2:
                        raise ParseError(f"<spectrum>: '{t}' is not a wavelength:value pair", loc)
                    pairs.append((_num(parts[0], loc, "<spectrum> wavelength"),
                                  _num(parts[1], loc, "<spectrum> value")))
                p = Param("spectrum", np.array(pairs, dtype=np.float64).reshape(-1, 2), loc)
            else:
                nums = _nums(v, loc, "<spectrum>")
                if not nums:
                    raise ParseError("<spectrum>: empty value", loc)
                if len(nums) == 1 and ctx.v3:
                    # Mitsuba 3's one-number spectrum is equal-energy (uniform over all wavelengths),
                    # not 0.6's D65-times-v white: on an emitter it renders v (1.2048, 0.9483, 0.9089)
                    # in RGB (src/core/properties.cpp). As a flat sampled
                    # spectrum it keeps that meaning in every target.
                    p = Param("spectrum", np.array([[360.0, nums[0]], [830.0, nums[0]]]), loc, {"uniform": True})
                elif len(nums) == 1:
                    p = Param("spectrum", nums[0], loc)
                else:
                    p = Param("spectrum", np.array(nums, dtype=np.float64), loc, {"raw": True})
        intent = self._attr(el, "intent", ctx)
        if intent is not None:
            p.extra["intent"] = intent
        return p

    def _xyz(self, el: Any, ctx: _File, loc: Loc, default: float) -> np.ndarray:
        """x/y/z attributes (missing = default) or value="x, y, z" (1 number = replicated)."""
        return np.array(self._xyz_values(el, ctx, loc, default), dtype=np.float64)

    def _xyz_values(self, el: Any, ctx: _File, loc: Loc, default: float) -> list[float]:
        """`_xyz` as three floats (a transform's operands: no array to make and take apart)."""
        value = self._attr(el, "value", ctx)
        x, y, z = (self._attr(el, a, ctx) for a in ("x", "y", "z"))
        what = f"<{el.tag}>"
        if value is not None:
            if x is not None or y is not None or z is not None:
                raise ParseError(f"{what}: give either 'value' or x/y/z, not both", loc)
            nums = _nums(value, loc, what)
            if len(nums) == 1:
                nums = nums * 3
            elif len(nums) != 3:
                raise ParseError(f"{what}: need 1 or 3 numbers, got {len(nums)}", loc)
            return nums
        return [default if a is None else _num(a, loc, what) for a in (x, y, z)]

    def _triple(self, el: Any, name: str, ctx: _File, loc: Loc, required: bool) -> np.ndarray | None:
        v = self._attr(el, name, ctx)
        if v is None:
            if required:
                raise ParseError(f"<{el.tag}> needs a '{name}' attribute", loc)
            return None
        nums = _nums(v, loc, f"<{el.tag}> {name}")
        if len(nums) != 3:
            raise ParseError(f"<{el.tag}> {name}: need 3 numbers, got {len(nums)}", loc)
        return np.array(nums, dtype=np.float64)

    def _transform(self, el: Any, ctx: _File, loc: Loc) -> np.ndarray:
        """Compose the children of <transform>; each is left-multiplied (first listed acts first)."""
        m: np.ndarray | None = None
        for c in el:
            t = c.tag
            if not isinstance(t, str):
                continue
            cl = self._loc(c, ctx)
            if t == "matrix":
                nums = _nums(self._req(c, "value", ctx, cl), cl, "<matrix>")
                if len(nums) not in (16, 9):
                    raise ParseError(f"<matrix>: need 16 (or 9) numbers, got {len(nums)}", cl)
                op = transforms.from_row_major(nums)
            elif t == "translate":
                op = transforms.translate(*self._xyz_values(c, ctx, cl, 0.0))
            elif t == "scale":
                op = transforms.scale(*self._xyz_values(c, ctx, cl, 1.0))
            elif t == "rotate":
                axis = self._xyz_values(c, ctx, cl, 0.0)
                angle = _num(self._req(c, "angle", ctx, cl), cl, "<rotate> angle")
                try:
                    op = transforms.rotate(angle, axis)
                except ValueError:
                    raise ParseError("<rotate>: rotation axis has zero length", cl) from None
            elif t in ("lookat", "lookAt"):
                origin = self._triple(c, "origin", ctx, cl, True)
                target = self._triple(c, "target", ctx, cl, True)
                up = self._triple(c, "up", ctx, cl, False)
                try:
                    op = transforms.look_at_to_world(origin, target, np.zeros(3) if up is None else up)
                except ValueError as exc:
                    raise ParseError(f"<{t}>: {exc}", cl) from None
            else:
                raise ParseError(f"unknown transform element <{t}>", cl)
            m = op if m is None else transforms.compose(op, m)
        return np.eye(4) if m is None else m

    def _animation(self, el: Any, ctx: _File, loc: Loc) -> Param:
        keys = [c for c in el if isinstance(c.tag, str)]
        for c in keys:
            if c.tag != "transform":
                raise ParseError(f"<animation> may contain only <transform> keys, found <{c.tag}>",
                                 self._loc(c, ctx))
        if not keys:
            raise ParseError("<animation> has no <transform> keyframe", loc)
        first = keys[0]
        p = Param("matrix", self._transform(first, ctx, self._loc(first, ctx)), loc,
                  {"animated": True, "keyframes": len(keys)})
        time = self._attr(first, "time", ctx)
        if time is not None:
            p.extra["time"] = _num(time, loc, "<transform> time")
        return p


def _num(s: str, loc: Loc, what: str) -> float:
    """One finite number as Mitsuba's strtod reads it (no Python-only forms such as 1_0); nan, inf and numbers
    beyond the float range (1e309) are refused, since no NaN or inf may reach an output (README)."""
    try:
        if "_" in s:
            raise ValueError(s)
        v = float(s)
    except ValueError:
        raise ParseError(f"{what}: '{_short(s.strip())}' is not a number", loc) from None
    if not math.isfinite(v):
        raise ParseError(f"{what}: '{_short(s.strip())}' is not finite", loc)
    return v


def _nums(s: str, loc: Loc, what: str) -> list[float]:
    """Finite numbers separated by commas and/or whitespace."""
    toks = s.replace(",", " ").split()
    try:
        if "_" in s:
            raise ValueError(s)
        out = [float(t) for t in toks]
    except ValueError:
        bad = next((t for t in toks if not _is_num(t)), s)
        raise ParseError(f"{what}: '{_short(bad)}' is not a number", loc) from None
    if not all(map(math.isfinite, out)):
        bad = next(t for t, v in zip(toks, out) if not math.isfinite(v))
        raise ParseError(f"{what}: '{_short(bad)}' is not finite", loc)
    return out


def _short(text: str) -> str:
    """A value as an error message quotes it: at most 40 characters."""
    return text if len(text) <= 40 else text[:37] + "..."


def _is_num(t: str) -> bool:
    try:
        float(t)
        return "_" not in t
    except ValueError:
        return False
