"""Import: native tree -> canonical tree, driven by one format's rule table.

For each native node the table gives a rule (by kind, native type and an
optional `when` condition on its parameters). The rule renames parameters,
applies named converters, makes the format's defaults explicit and says what
is dropped; this module only applies it and records every decision in the
report, with the source location.
"""
from __future__ import annotations

import re
from typing import Any

import numpy as np

from .. import canonical, converters, progress
from ..errors import ConversionError
from ..limits import MAX_NESTING
from ..native import NativeScene, Node, Param
from ..report import Report
from . import domains, expr, gc_paused
from .tables import LineDict, RuleTable
from .values import from_literal, plain

_LOCATED = re.compile(r"^(.+?:\d+:\d+): (.*)$", re.S)
_MATERIAL_CLASSES = {"material": "materials", "texture": "textures", "medium": "media"}
_REF_KIND = {"material": "ref", "texture": "texture", "medium": "medium"}


class Importer:
    def __init__(self, table: RuleTable, native: NativeScene, report: Report, options: dict | None = None):
        self.options = dict(options or {})
        self.table = table
        self.native = native
        self.report = report
        self.scene = canonical.new_scene({"file": str(native.source), "format": native.format})
        self._resolved: dict[tuple[str | None, str], str] = {}  # (naming file, name) -> the file (_resolve)
        self.by_id: dict[str, Node] = {n.id: n for n in native.nodes if n.id}
        # Ids of nested elements too (a Mitsuba bsdf with an id inside a bumpmap).
        for key, node in (native.extra.get("ids") or {}).items():
            if isinstance(node, Node):
                self.by_id.setdefault(key, node)
        self.first: dict[str, Node] = {}
        for n in native.nodes:
            self.first.setdefault(n.kind, n)
        self._counter = 0
        self._depth = 0  # references being followed (register inside register)
        self._imported: dict[int, str] = {}  # id(Node) -> canonical id of nested nodes
        self._domains = domains.current_table()  # rules/canonical.domains.yaml of the rules in use
        self._bounded: dict[tuple[str, str], dict] = {}  # (class, type) -> its bounded parameters (domains.bounded)
        self._plans: dict[int, tuple] = {}  # id(rule) -> (rule, what element does with its parameters: _plan)

    # -- entry point -------------------------------------------------------
    def run(self) -> dict:
        """The canonical tree of the native scene (the cyclic GC paused: engine.gc_paused)."""
        with gc_paused():
            return self._run()

    def _run(self) -> dict:
        seen_single: set[str] = set()
        total = len(self.native.nodes)
        for i, node in enumerate(self.native.nodes):
            if not i & 255:
                progress.advance("import", i, total)
            kind = node.kind
            if kind in canonical.SINGLE:
                if kind in seen_single:
                    self.report.add("import", f"{kind} ({node.type})", "dropped",
                                    reason=f"a scene has one {kind}; the first one is used", source=_loc(node))
                    continue
                seen_single.add(kind)
                e = self.element(node)
                if e is not None:
                    self.scene[kind] = e
            elif kind in _MATERIAL_CLASSES:
                self.register(node)
            elif kind in ("light", "shape", "instance"):
                e = self.element(node)
                if e is not None:
                    self.scene[canonical.LISTED[kind]].append(e)
            else:
                self.report.add("import", f"{kind} ({node.type})", "dropped",
                                reason=f"{self.table.format} {kind} elements have no canonical counterpart",
                                source=_loc(node))
        self._absent_singletons(seen_single)
        self._check_mesh_files()
        self._reader_warnings()
        objects = sorted({s["object"] for s in self.scene["shapes"] if "object" in s})
        self.scene["objects"] = objects
        return self.scene

    def _absent_singletons(self, seen: set[str]) -> None:
        """A singleton the file does not give is the renderer's own default when the table states one (`absent`:
        pbrt-v4's volpath integrator), imported with the rule's defaults so that every target is told of it."""
        for kind in canonical.SINGLE:
            absent = self.table.cls(kind).absent
            if not absent or kind in seen:
                continue
            e = self.element(Node(kind, absent["native"], {}))
            if e is not None:
                self.scene[kind] = e
                self.report.add("import", canonical.describe(e), "exact", reason=absent["reason"],
                                source=str(self.native.source))

    def _check_mesh_files(self) -> None:
        """Every mesh file a shape references is read once (transpiler.meshes.check_file): a malformed one is a
        located error, at the mesh file's line when it has one (a PLY header, an ascii body, an OBJ line), else at
        the shape. A vertex whose position, uv or colour is not finite is dropped with the triangles that use it,
        into a rewritten PLY, reported (no NaN or inf reaches an output); a shape left with no triangle is dropped.
        Non-finite normals are recomputed later (transpiler.passes.finite_normals).
        A missing file is left to the asset rules (--missing-assets)."""
        from pathlib import Path

        from .. import meshes
        from ..errors import Loc
        from ..meshio.mesh import MeshError

        kept = []
        sound: set[tuple[str, str, int]] = set()  # (kind, file, index) checked sound: thousands of shapes share a file
        for e in self.scene["shapes"]:
            kept.append(e)
            f = e["params"].get("filename")
            if e["type"] not in ("plymesh", "objmesh", "serialized", "wo3mesh") or not isinstance(f, dict) \
                    or not isinstance(f.get("file"), str):
                continue
            index = e["params"].get("shape_index", 0)
            index = index if isinstance(index, int) else 0
            if (e["type"], f["file"], index) in sound or not Path(f["file"]).is_file():
                continue
            name = Path(f["file"]).name
            try:
                problem = meshes.check_file(e["type"], f["file"], index)
                if problem is None:
                    sound.add((e["type"], f["file"], index))
                    continue
                mesh, triangles, vertices = meshes.finite_part(meshes.read_file(e["type"], f["file"], index))
            except MeshError as exc:
                detail = str(exc)
                if exc.path and detail.startswith(exc.path + ": "):
                    detail = detail[len(exc.path) + 2:]
                if exc.line:
                    detail = re.sub(r"^(?:header )?line \d+: ", "", detail)
                    raise ConversionError(f"mesh file: {detail}", Loc(exc.path, exc.line)) from None
                raise ConversionError(f"{canonical.describe(e)}: mesh file {name!r}: {detail}",
                                      Loc.parse(e.get("loc"))) from None
            why = (f"mesh file {name!r}: {problem}: the {vertices} vertices with a non-finite position, uv or colour "
                   f"and the {triangles} triangles that use them are left out")
            if not mesh.n_triangles:
                kept.pop()
                self.report.add("import", canonical.describe(e), "dropped", reason=why + ", which leaves no triangle",
                                source=e.get("loc"))
                continue
            e["type"] = "plymesh"
            e["params"].pop("shape_index", None)
            e["params"]["filename"] = {"file": str(meshes.write_generated(mesh, Path(name).stem))}
            self.report.add("import", canonical.describe(e), "approximated", param="filename",
                            reason=why + " (a rewritten PLY)", source=e.get("loc"))
        self.scene["shapes"][:] = kept

    def _reader_warnings(self) -> None:
        """What a reader skipped or simplified (a misplaced directive, a motion key) goes into the report."""
        messages = list(self.native.extra.get("warnings") or [])
        for n in self.native.nodes:
            messages += [m if _LOCATED.match(m) else f"{n.loc}: {m}" for m in n.extra.get("warnings", [])]
        seen: set[str] = set()
        for m in messages:
            found = _LOCATED.match(m)
            where, text = (found.group(1), found.group(2)) if found else (None, m)
            if (where, text) in seen:
                continue
            seen.add((where, text))
            self.report.add("import", "scene", "dropped", reason=f"reader: {text}", source=where)

    # -- elements ------------------------------------------------------------
    def register(self, node: Node) -> str | None:
        """Import a material/texture/medium once and return its canonical id."""
        key = id(node)
        if key in self._imported:
            return self._imported[key]
        cid = node.id or self._new_id(node.kind)
        self._imported[key] = cid
        if self._depth >= MAX_NESTING:
            raise ConversionError(f"{node.kind} {node.id or node.type!r}: materials, textures and media refer to each "
                                  f"other more than {MAX_NESTING} deep (transpiler/limits.py)", node.loc)
        self._depth += 1
        try:
            e = self.element(node, cid)
        finally:
            self._depth -= 1
        if e is None:
            self._imported[key] = None
            return None
        self.scene[_MATERIAL_CLASSES[node.kind]][cid] = e
        return e.get("id", cid)

    def _new_id(self, kind: str) -> str:
        self._counter += 1
        return f"_{kind}{self._counter}"

    def element(self, node: Node, cid: str | None = None, parent: dict | None = None) -> dict | None:
        """One native node -> a canonical element; `parent` is the canonical element that holds it (the
        shape of an emitter), which its rule's converters may take as the argument `@parent`."""
        names = self._names(node)
        rule = self.table.import_rule(node.kind, node.type, names)
        what = f"{node.kind}{' ' + repr(node.id) if node.id and not node.id.startswith('_') else ''} ({node.type})"
        if rule is None:
            unknown = self.table.cls(node.kind).unknown
            if unknown and unknown.get("canonical"):
                self.report.add("import", what, "approximated", reason=unknown["reason"], source=_loc(node))
                e = canonical.element(node.kind, unknown["canonical"],
                                      {k: from_literal(v, None) for k, v in (unknown.get("params") or {}).items()},
                                      _loc(node), id=cid, native=_native_of(self.table.format, node))
                self._structure(node, e)
                return e
            reason = (unknown or {}).get("reason") or f"no {self.table.format} rule for {node.kind} type {node.type!r}"
            self.report.add("import", what, "dropped", reason=reason, source=_loc(node))
            return None
        if "drop" in rule:
            self.report.add("import", what, "dropped", reason=rule["drop"], source=_loc(node))
            return None
        e = canonical.element(node.kind, rule["canonical"], {}, _loc(node), id=cid, native=_native_of(self.table.format, node))
        if "approximate" in rule:
            self.report.add("import", what, "approximated", reason=rule["approximate"], source=_loc(node))
        else:
            self.report.add("import", what, "exact", source=_loc(node))
        for cname, fixed in (rule.get("fixed") or {}).items():
            if "value" in fixed:
                e["params"][cname] = from_literal(fixed["value"], None)
        wraps: list[tuple[str, str | None, Any]] = [(w, None, None) for w in rule.get("wrap", [])]
        checked, imported, covered = self._plan(rule)
        present = node.params
        for pname, prule in checked:
            # Every value's count first, so that no converter (nor one that reads it as an argument) meets a
            # list where one number belongs.
            if pname in present:
                present[pname] = _check_count(present[pname], prule, f"{what} parameter {pname!r}", node.loc)
        cwhat = canonical.describe(e)  # what the parameters' report entries name (e's id and type do not change)
        for pname, prule, unless_absent in imported:
            if unless_absent and pname not in present:
                continue
            self._param(node, e, pname, prule, wraps, parent, cwhat)
        for cname, fixed in (rule.get("fixed") or {}).items():
            if "expr" in fixed and cname not in e["params"]:
                value = expr.evaluate(fixed["expr"], e["params"])
                if value is not expr.MISSING:
                    e["params"][cname] = plain(value)
        for pname, p in node.params.items():
            if pname not in covered:
                self.report.add("import", what, "dropped", param=pname,
                                reason=f"no rule for this {self.table.format} {node.type} parameter",
                                source=str(p.loc) if p.loc else _loc(node))
        self._structure(node, e)
        if wraps and node.kind == "material":
            e = self._wrap(e, wraps)
        return e

    def _plan(self, rule: LineDict) -> tuple[list, list, frozenset]:
        """What `element` does with a rule's parameters, worked out once per rule: those whose value count is
        checked, those imported in the rule's order (each with whether a node that lacks it is skipped: no
        default, no expression and no `@` source can give it a value, so `_param` would do nothing), and the
        names the rule covers."""
        plan = self._plans.get(id(rule))
        if plan is None or plan[0] is not rule:
            params = rule.get("params") or {}
            checked = [(n, r) for n, r in params.items() if "drop" not in r]
            imported = [(n, r, not n.startswith("@") and not (("expr" in r or "default" in r)
                                                               and r.get("canonical") is not None))
                        for n, r in params.items() if r.get("import") is not False]
            plan = self._plans[id(rule)] = (rule, checked, imported, frozenset(params))
        return plan[1], plan[2], plan[3]

    def _param(self, node: Node, e: dict, pname: str, prule: LineDict, wraps: list, parent: dict | None = None,
               what: str | None = None) -> None:
        """One parameter of `node` into canonical element `e` by its rule, reported; `what` is
        `canonical.describe(e)`, when the caller has it."""
        p = self._native_param(node, pname)
        if what is None:
            what = canonical.describe(e)
        if "expr" in prule and prule.get("canonical") is not None:
            self._expr_param(node, e, pname, prule, p)
            return
        if p is None:
            if "default" not in prule or prule.get("canonical") is None:
                return
            value, source, explicit = from_literal(prule["default"], prule.get("type")), None, False
        else:
            value, source, explicit = None, (str(p.loc) if p.loc else _loc(node)), True
        if "drop" in prule:
            if explicit:
                self.report.add("import", what, "dropped", param=pname, reason=prule["drop"], source=source)
            return
        cname = prule.get("canonical")
        if cname is None and "wrap" not in prule:
            return  # consumed as an argument of another parameter's converter
        status, conv_name, reason = "exact", None, None
        # A reference to a texture that is not defined or could not be imported is no fatal error: the
        # parameter takes the rule's default, as pbrt does for an unknown texture name (or is dropped). A
        # converter sees the reference first (a Lux light reads a blackbody texture itself).
        lost = self._lost_texture(p) if explicit else None
        if lost and "converter" not in prule:
            if "default" not in prule:
                self.report.add("import", what, "dropped", param=pname, reason=lost, source=source)
                return
            value = from_literal(prule["default"], prule.get("type"))
            status, reason = "approximated", f"{lost}; the default {_show(value)} instead"
        elif explicit:
            value, vconv, vreason = self.value(p, prule.get("type"), node, pname)
            if value is None:  # it referenced an element this table dropped (reported there)
                self.report.add("import", what, "dropped", param=pname,
                                reason="it references an element that was dropped", source=source)
                return
            if vconv:
                status, conv_name, reason = ("approximated" if vreason else "converted"), vconv, vreason
            if "converter" not in prule:
                value = _one_value(value, prule.get("type"), f"{what} parameter {pname!r}", p.loc or node.loc)
        if "wrap" in prule:
            wraps.append((prule["wrap"], cname, value))
            if explicit:
                self.report.add("import", what, "converted", param=pname, converter=f"wrap.{prule['wrap']}",
                                source=source)
            return
        if "converter" in prule:
            conv = converters.get(prule["converter"])
            args = [parent if a == "@parent" else self._arg(node, a) for a in prule.get("args", [])]
            try:
                result = conv.func(value, *args)
                if lost and isinstance(converters.unwrap(result)[0], dict) and "texture" in converters.unwrap(result)[0]:
                    if "default" not in prule:
                        self.report.add("import", what, "dropped", param=pname, reason=lost, source=source)
                        return
                    default = from_literal(prule["default"], prule.get("type"))
                    status, reason = "approximated", f"{lost}; the default {_show(default)} instead"
                    result = conv.func(default, *args)
            except (ValueError, ArithmeticError) as exc:
                raise ConversionError(f"{what} parameter {pname!r}: {exc}", p.loc if p else node.loc) from None
            except (TypeError, KeyError, IndexError, AttributeError) as exc:
                # A value of a shape the converter does not take (its domain, stated in its docstring): bad input
                # reaching past the count checks above, still one located line rather than an internal error.
                raise ConversionError(f"{what} parameter {pname!r}: {_describe_value(value)} is not a value "
                                      f"{conv.name} converts ({type(exc).__name__}: {exc})",
                                      p.loc if p else node.loc) from None
            value, areason = converters.unwrap(result)
            conv_name = conv.name
            if areason:
                status, reason = "approximated", "; ".join(r for r in (reason if lost else None, areason) if r)
            elif status == "exact":
                status = "converted"
            if isinstance(result, converters.Note) and status == "converted":
                reason = result.note
        # A converter's None is no canonical value: the native one is what the canonical default means
        # (an environment map's gamma 1 on a float image).
        clamped: list[str] = []
        if isinstance(cname, list):
            parts = list(value) if isinstance(value, (tuple, list)) and len(value) == len(cname) and "converter" in prule else [value] * len(cname)
            for cn, v in zip(cname, parts):
                if v is not None or "converter" not in prule:
                    e["params"][cn] = self._in_domain(e, cn, plain(v), clamped)
        elif value is not None or "converter" not in prule:
            e["params"][cname] = self._in_domain(e, cname, plain(value), clamped)
        if clamped:
            status, reason = "approximated", "; ".join(([reason] if reason else []) + clamped)
        if explicit:
            self.report.add("import", what, status, param=pname, converter=conv_name, reason=reason, source=source)

    def _expr_param(self, node: Node, e: dict, pname: str, prule: LineDict, p: Param | None) -> None:
        """A canonical value the rule computes from the node's native values (`expr`; engine/expr.py), evaluated
        whether or not the node sets `pname` (a missing name is for the expression's `or` defaults)."""
        names = {k: _expr_value(q) for k, q in node.params.items()}
        try:
            value = expr.evaluate(prule["expr"], names)
        except (ValueError, ArithmeticError, TypeError, KeyError, IndexError, np.linalg.LinAlgError) as exc:
            raise ConversionError(f"{canonical.describe(e)} parameter {pname!r}: {prule['expr']!r} does not "
                                  f"evaluate ({type(exc).__name__}: {exc})",
                                  (p.loc if p else None) or node.loc) from None
        if value is expr.MISSING:
            if "default" not in prule:
                return
            value = from_literal(prule["default"], prule.get("type"))
        e["params"][prule["canonical"]] = plain(np.asarray(value, dtype=np.float64)
                                                if isinstance(value, list) and prule.get("type") == "matrix" else value)
        if p is not None:
            self.report.add("import", canonical.describe(e), "converted", param=pname, converter="expr",
                            reason=prule["expr"], source=str(p.loc) if p.loc else _loc(node))

    def _lost_texture(self, p: Param) -> str | None:
        """Why a parameter's texture reference has no canonical texture (a name no texture has, or a texture
        this table dropped: reported there), or None when it has one or is no texture reference."""
        if p.type == "node" and isinstance(p.value, Node) and p.value.kind == "texture":
            if self.register(p.value) is None:
                return f"its {p.value.type} texture could not be imported"
            return None
        if p.type != "texture" or not isinstance(p.value, str):
            return None
        target = self.by_id.get(p.value)
        if target is None or target.kind != "texture":
            return f"texture {p.value!r} is not defined"
        if self._imported.get(id(target), "") is None:
            return f"texture {p.value!r} ({target.type}) could not be imported"
        return None

    def _in_domain(self, e: dict, cname: str, value: Any, notes: list[str]) -> Any:
        """`value` clamped into the domain of canonical `cname` (rules/canonical.domains.yaml); a clamp's
        reason goes into `notes`."""
        key = (e["class"], e["type"])
        bounded = self._bounded.get(key)
        if bounded is None:
            bounded = self._bounded[key] = domains.bounded(key[0], key[1], self._domains)
        if cname not in bounded:
            return value
        fixed, why = domains.clamp(key[0], key[1], cname, value, self._domains)
        if why:
            notes.append(why)
        return fixed

    def _wrap(self, inner: dict, wraps: list[tuple[str, str | None, Any]]) -> dict:
        """Wrap a material in canonical wrappers (twosided, bumpmap); the outermost keeps the id."""
        outer_id = inner.get("id") or self._new_id("material")
        current = inner
        for n, (wtype, cname, value) in enumerate(wraps, 1):
            inner_id = f"_{outer_id.lstrip('_')}.{n}"
            current["id"] = inner_id
            self.scene["materials"][inner_id] = current
            params = {"bsdf": {"ref": inner_id}}
            if cname is not None:
                params[cname] = value
            current = canonical.element("material", wtype, params, current.get("loc"), id=outer_id)
        return current

    # -- structure: the roles every format has ----------------------------------
    def _structure(self, node: Node, e: dict) -> None:
        for role, child in node.children.items():
            if role == "bsdf":
                mid = self._ref_id(child, "material", node)
                if mid:
                    e["material"] = mid
            elif role == "emitter" and isinstance(child, Node):
                light = self.element(child, parent=e)
                if light is not None:
                    e["emitter"] = light
            elif role in ("interior", "exterior"):
                mid = self._ref_id(child, "medium", node)
                if mid:
                    e[role] = mid
            elif role == "object" and isinstance(child, str):
                e["params"]["object"] = child
            else:
                self.report.add("import", canonical.describe(e), "dropped", param=role,
                                reason=f"no canonical counterpart for a {self.table.format} {role} child",
                                source=_loc(child) if isinstance(child, Node) else _loc(node))
        if "object" in node.extra:
            e["object"] = str(node.extra["object"])

    def _ref_id(self, child: Node | str, kind: str, node: Node | None = None) -> str | None:
        if isinstance(child, Node):
            return self.register(child)
        target = self.by_id.get(child)
        if target is None:
            raise ConversionError(f"reference to unknown {kind} {child!r}", node.loc if node is not None else None)
        return self.register(target)

    # -- values ------------------------------------------------------------------
    def value(self, p: Param, slot: str | None, node: Node, pname: str = "") -> tuple[Any, str | None, str | None]:
        """Native Param -> (canonical value, converter name or None, approximation reason)."""
        t, v = p.type, p.value
        if t == "node":
            if v.kind in _MATERIAL_CLASSES:
                cid = self.register(v)
                return ({_REF_KIND[v.kind]: cid} if cid else None), None, None
            return v, None, None  # phase/volume nodes go to a converter as they are
        if t == "ref":
            target = self.by_id.get(v)
            if target is None:
                raise ConversionError(f"reference to unknown id {v!r}", p.loc)
            cid = self.register(target) if target.kind in _MATERIAL_CLASSES else v
            return {_REF_KIND.get(target.kind, "ref"): cid}, None, None
        if t == "texture":
            target = self.by_id.get(v)
            if target is not None and target.kind == "texture" and p.extra.get("untyped"):
                cid = self.register(target)  # a texture this table drops is no reference (LuxCore names)
                return ({"texture": cid} if cid else None), None, None
            return {"texture": v}, None, None
        if slot in ("file", "image") and isinstance(v, str):
            return {"file": self._resolve(v, node, p.loc)}, None, None
        if slot == "material" and isinstance(v, str):
            target = self.by_id.get(v)
            return {"ref": self.register(target) if target else v}, None, None
        if p.extra.get("untyped"):
            # LuxCore SDL values carry no type (LuxCore src/luxrays/utils/properties.cpp): the rule's slot says what the numbers are.
            if slot == "spectrum" and np.size(v) == 3:
                return {"rgb": [float(x) for x in np.asarray(v, dtype=float).reshape(-1)]}, None, None
            if slot in ("float", "float_texture", "spectrum") and np.size(v) == 1:
                try:
                    return float(v), None, None
                except (TypeError, ValueError):  # one word that names no texture (they are references by now)
                    raise ConversionError(f"{node.kind} {node.id or node.type!r} parameter {pname!r}: expected a number or "
                                          f"a texture's name, got {_describe_value(v)}", p.loc or node.loc) from None
            if slot == "bool" and np.size(v) == 1:
                return (str(v).strip().lower() in ("1", "true")) if isinstance(v, str) else bool(v), None, None
        vrule = self.table.values.get(_value_kind(p))
        if vrule and "converter" in vrule:
            conv = converters.get(vrule["converter"])
            out, reason = converters.unwrap(conv.func(v))
            return _typed(vrule.get("canonical"), out), conv.name, reason
        if t == "rgb" and slot == "rgb" and np.size(v) > 3:
            # An array of colours (pbrt-v4 rgbgrid sigma_a/sigma_s/Le): all of them, 3 per voxel.
            return plain(np.asarray(v, dtype=float).reshape(-1)), None, None
        if t == "rgb":
            return {"rgb": [float(x) for x in np.asarray(v, dtype=float).reshape(-1)[:3]]}, None, None
        if t == "spectrum":
            if p.extra.get("file"):
                return {"spectrum_file": self._resolve(str(v), node)}, None, None
            if isinstance(v, np.ndarray):
                return {"spectrum": np.asarray(v, dtype=float).reshape(-1, 2).tolist()}, None, None
            return float(v), None, None
        if t == "matrix":
            return np.asarray(v, dtype=np.float64), None, None
        if slot == "spectrum" and isinstance(v, (int, float)) and not isinstance(v, bool):
            return float(v), None, None
        return plain(v), None, None

    def _resolve(self, name: str, node: Node, loc=None) -> str:
        """A referenced file: relative to the file that names it, then to the main scene file, the
        format's search paths and (as some scenes assume) a few ancestors of the scene's folder.
        A file outside the scene's folder is refused unless outside assets are allowed."""
        from pathlib import Path

        if "\x00" in name or not name.strip():
            raise ConversionError(f"file name {name!r} is empty or holds a NUL character", loc or node.loc)
        here = node.loc.file if node.loc is not None and node.loc.file else None
        memo = self._resolved  # thousands of shapes name the same few files
        known = memo.get((here, name))
        if known is not None:
            return known
        p = Path(name)
        top = Path(self.native.source).resolve().parent
        bases = [] if p.is_absolute() else [Path(here).parent] if here else []
        bases += [top] + [top / d for d in self.native.extra.get("paths") or []]
        bases += list(top.parents)[:3]
        found = next((b / p for b in ([Path("/")] if p.is_absolute() else bases) if (b / p).exists()), None)
        path = (found or ((bases[0] if bases else top) / p)).resolve()
        if not self.options.get("allow_outside_assets") and not path.is_relative_to(top):
            raise ConversionError(f"referenced file {name!r} lies outside the scene's folder {top} "
                                  "(use --allow-outside-assets to accept it)", loc or node.loc)
        memo[(here, name)] = str(path)
        return str(path)

    def _native_param(self, node: Node, pname: str) -> Param | None:
        if pname == "@transform":
            return Param("matrix", node.transform, node.loc) if node.transform is not None else None
        if pname.startswith("@") and pname[1:] in node.extra:
            return Param("extra", node.extra[pname[1:]], node.loc)
        return node.params.get(pname)

    def _arg(self, node: Node, name: str) -> Any:
        """The native value of a converter argument: `param`, `@transform`, or `kind:param`."""
        if ":" in name:
            kind, pname = name.split(":", 1)
            other = self.first.get(kind)
            if other is None:
                return self._default_of(kind, None, pname)
            return self._arg(other, pname)
        p = self._native_param(node, name)
        if p is not None:
            if p.type == "matrix":
                return np.asarray(p.value, dtype=np.float64)
            prule = self._prule_of(node, name)
            slot = prule.get("type")
            if prule and "drop" not in prule:
                # An argument read from another element (the film's size for a camera's fov) is checked as that
                # element's own rule checks it, before any converter meets it.
                what = f"{node.kind} ({node.type}) parameter {name!r}"
                p = _check_count(p, prule, what, node.loc)
            if isinstance(p.value, str) and slot in ("file", "image"):
                return {"file": self._resolve(p.value, node, p.loc)}
            if prule and "drop" not in prule and "converter" not in prule:
                return plain(_one_value(plain(p.value), slot, what, p.loc or node.loc))
            return plain(p.value)
        return self._default_of(node.kind, node, name)

    def _prule_of(self, node: Node, pname: str) -> LineDict | dict:
        """The import rule of one native parameter of `node` ({} when there is none)."""
        rule = self.table.import_rule(node.kind, node.type, self._names(node))
        return ((rule or {}).get("params") or {}).get(pname) or {}

    def _slot_of(self, node: Node, pname: str) -> str | None:
        return self._prule_of(node, pname).get("type")

    def _default_of(self, kind: str, node: Node | None, pname: str) -> Any:
        names = self._names(node) if node else {}
        for rule in self.table.cls(kind).rules:
            if node is not None and rule["native"] != node.type:
                continue
            if node is not None and "when" in rule and not expr.evaluate(rule["when"], names):
                continue
            prule = (rule.get("params") or {}).get(pname)
            if prule is not None and "default" in prule:
                return from_literal(prule["default"], prule.get("type"))
            if node is not None:
                break
        if pname == "@transform":
            return np.eye(4)
        return None

    @staticmethod
    def _names(node: Node) -> dict:
        names = {}
        for k, p in node.params.items():
            v = p.value
            # A texture reference is {"texture": name} (so `is_texture(x)` holds in `when`), not its bare name.
            if p.type == "texture":
                names[k] = {"texture": v}
            elif isinstance(v, Node) and v.kind == "texture":  # an inline texture object is a texture too
                names[k] = {"texture": v.type}
            else:
                names[k] = v if isinstance(v, (int, float, str, bool)) else True
        return names


def _expr_value(p: Param) -> Any:
    """A native value as an expression name sees it: numbers, lists, and objects as dicts of those."""
    v = p.value
    if isinstance(v, np.ndarray):
        return v.tolist() if v.shape != (4, 4) else v
    return v


def _value_kind(p: Param) -> str:
    if p.type == "spectrum":
        if p.extra.get("file"):
            return "spectrum_file"
        if p.extra.get("raw"):
            return "spectrum_raw"
    return p.type


def _typed(kind: str | None, out: Any) -> Any:
    if kind == "rgb":
        return {"rgb": [float(x) for x in np.asarray(out, dtype=float).reshape(-1)[:3]]}
    return plain(out)


def _show(value: Any) -> str:
    """A canonical value as a report shows it (an rgb as its three numbers)."""
    if isinstance(value, dict) and "rgb" in value:
        return "rgb(" + ", ".join(f"{x:g}" for x in value["rgb"]) + ")"
    return f"{value:g}" if isinstance(value, float) else repr(value) if isinstance(value, str) else str(value)


def _loc(node: Node) -> str | None:
    return str(node.loc) if node.loc else None


#: A native texture's data type (pbrt `Texture "name" "float"|"spectrum"`, Lux "float"|"color") as the exporter names it.
_DATATYPES = {"float": "float", "spectrum": "spectrum", "color": "spectrum"}


def _native_of(fmt: str, node: Node) -> dict:
    """Where a canonical element came from: the format and native type, and a texture's data type when the format
    declares one, so that a texture nothing references is written back with the type it had (exporter.run)."""
    native = {"format": fmt, "type": node.type}
    datatype = _DATATYPES.get(str(node.extra.get("datatype"))) if node.kind == "texture" else None
    if datatype:
        native["datatype"] = datatype
    return native


#: Rule slot types that hold one value; a list there is structurally wrong input (docs/canonical.md section 3).
_SCALAR_SLOTS = {"integer", "float", "bool", "string"}


def _one_value(value: Any, slot: str | None, what: str, loc: Any) -> Any:
    """The one value a scalar slot holds (a list of one is its item), so that no writer meets a list where a number
    belongs (LuxCore's untyped `batch.haltspp = 0 0` read as a sample count); a longer list is a one-line error."""
    if slot == "integer" and isinstance(value, float):
        # An integer slot given a float (LuxCore `film.width = 3.5e38`, untyped): an integral value in 64 bits is
        # that integer; anything else is refused, as LuxCore's Property::Get<int> and pbrt-v4 refuse it.
        if not (value.is_integer() and -2.0**63 <= value < 2.0**63):
            raise ConversionError(f"{what}: expected an integer, got {value!r}", loc)
        return int(value)
    if slot not in _SCALAR_SLOTS or not isinstance(value, (list, tuple, np.ndarray)):
        return value
    items = list(np.asarray(value).reshape(-1)) if isinstance(value, np.ndarray) else list(value)
    if len(items) != 1:
        raise ConversionError(f"{what}: expected 1 {slot} value, got {len(items)}", loc)
    return plain(items[0]) if isinstance(items[0], np.generic) else items[0]


#: Values per item of a vector slot. A slot whose converter reads rows (common.values.rows3, common.values.rows2: mesh arrays) takes
#: any whole, nonzero number of items; any other takes one.
_VECTOR_SLOTS = {"point": 3, "vector": 3, "normal": 3, "point2": 2}
_ROWS = {"common.values.rows3", "common.values.rows2"}
_NUMBER_SLOTS = {"integer", "float", "point", "vector", "normal", "point2", "rgb", "matrix", "floats", "integers"}
_NUMERIC_TYPES = {"integer", "float", "rgb", "srgb", "xyz", "point", "vector", "normal", "point2", "vector2",
                  "blackbody"}
#: Slots that name one thing: a file, a material, an object.
_ONE_NAME_SLOTS = {"file", "image", "material", "object"}


def _size(v: Any) -> int:
    """How many values a native parameter holds."""
    if isinstance(v, np.ndarray):
        return int(v.size)
    if isinstance(v, (list, tuple)):
        return len(v)
    return 1


def _describe_value(v: Any) -> str:
    """A value as an error message names it: short."""
    if isinstance(v, np.ndarray) or isinstance(v, (list, tuple)) and len(v) > 4:
        return f"a list of {_size(v)} values"
    text = repr(v)
    return text if len(text) <= 60 else text[:57] + "..."


def _check_count(p: Param, prule: LineDict, what: str, loc: Any) -> Param:
    """The native parameter `p` checked against the value count its rule slot takes (docs/canonical.md section 3:
    a point is 3 numbers, a colour 3, a transform 16, a spectrum value 1 or 3 numbers or wavelength pairs), so that
    no writer meets a list of 10^6 numbers where a colour belongs; a wrong count is a located one-line error, as in
    pbrt-v4 (paramdict.cpp lookupSingle "More than one value provided") and LuxCore (Property::Get). A one-item list
    where one name belongs is its item."""
    slot = prule.get("type")
    t, v = p.type, p.value
    if slot is None or t in ("node", "ref", "texture", "extra", "matrix") or isinstance(v, (Node, dict)):
        return p
    where = p.loc or loc
    n = _size(v)
    strings = isinstance(v, str) or isinstance(v, (list, tuple)) and (not v or any(isinstance(x, str) for x in v))
    untyped = bool(p.extra.get("untyped"))
    if untyped and strings and (slot in _NUMBER_SLOTS or slot in ("spectrum", "float_texture", "bool")
                                and not isinstance(v, str)):
        # LuxCore text where numbers belong (`index =`, `depth == 12`, `absorption = 0 0\x00 0`); one word in a
        # texture slot may be a texture's name and is left to the texture rules.
        shown = " ".join(map(str, v)) if isinstance(v, (list, tuple)) else v
        raise ConversionError(f"{what}: no value" if not shown.strip() else
                              f"{what}: expected {'a number' if slot in _SCALAR_SLOTS else 'numbers'}, got "
                              f"{_describe_value(shown)}", where)
    if slot in _ONE_NAME_SLOTS | {"string"} and "converter" not in prule:
        if isinstance(v, (list, tuple)):
            if len(v) != 1:
                raise ConversionError(f"{what}: expected one name, got {len(v)}", where)
            return Param(t, v[0], p.loc, p.extra)
        return p
    if t not in _NUMERIC_TYPES and not (t == "spectrum" and not p.extra.get("file")):
        return p
    if n == 0 and slot not in ("floats", "integers"):
        raise ConversionError(f"{what}: no value", where)
    if slot in _VECTOR_SLOTS:
        k = _VECTOR_SLOTS[slot]
        if prule.get("converter") in _ROWS:
            if n == 0 or n % k:
                raise ConversionError(f"{what}: expected a whole number of {slot}s ({k} values each), got {n} values",
                                      where)
        elif n != k:
            raise ConversionError(f"{what}: expected one {slot} ({k} values), got {n} values", where)
    elif slot == "rgb":
        if n == 0 or n % 3:
            raise ConversionError(f"{what}: expected colours (3 values each), got {n} values", where)
    elif slot == "matrix":
        if n != 16:
            raise ConversionError(f"{what}: expected a 4x4 transform (16 values), got {n} values", where)
    elif slot in ("spectrum", "float_texture"):
        if t == "spectrum":
            ok = n >= 2 if isinstance(v, np.ndarray) and v.ndim == 2 else n >= 1
            need = "at least one wavelength:value pair"
        elif t == "blackbody":
            ok, need = n in (1, 2), "a temperature (and a scale)"
        elif t in ("rgb", "srgb", "xyz"):
            ok, need = n == 3, "3 values"
        elif untyped and slot == "spectrum":
            ok, need = n in (1, 3), "1 or 3 numbers"  # LuxCore: a grey or an RGB
        else:
            # One number (pbrt-v3 src/core/paramset.cpp FindOneFloat matches a single value only; pbrt-v4 refuses
            # more); a converter of a LuxCore slot may take more (gains of 3 numbers, luxcore.values.mean).
            ok = n == 1 or untyped and "converter" in prule
            need = "1 number" if slot == "float_texture" else "1 number or a colour"
        if not ok:
            raise ConversionError(f"{what}: expected {need}, got {n} values", where)
    elif slot in ("integer", "float") and t in ("integer", "float") and n != 1 and "converter" in prule \
            and not untyped:
        # One number before a converter meets it, as pbrt-v4 requires (src/pbrt/paramdict.cpp lookupSingle: "More
        # than one value provided"; pbrt-v3 falls back to the default, src/core/paramset.cpp FindOneFloat); a slot
        # without a converter is checked where its value is taken (_one_value), in the same words.
        raise ConversionError(f"{what}: expected 1 {slot} value, got {n}", where)
    return p
