"""Export: canonical tree -> native tree of the target, driven by its rule table.

The rule for a canonical element is the first whose `canonical` type matches
and whose `export_when` holds. A canonical type the target lacks goes through
the table's `fallbacks` (a named canonical-to-canonical converter plus the
reason, reported as approximated). Wrapper materials the target expresses
differently are `unwrap`ped (pbrt's materials are two-sided, so a canonical
`twosided` disappears) or `merge`d into their inner material (a bump map
becomes pbrt's `bumpmap` parameter).

The tree it is given has been through the target's passes (transpiler/passes.py, run by the API): tessellation,
mesh files, environment map resampling and texture baking are done; the exporter runs no pass, and carries out the fallbacks left
(engine/fallbacks.py), those whose rule depends on how the element is used. A file a converter or fallback asks
for (transpiler/generated.py) is written by `generated.fulfil` as soon as the result comes back, before any rule
reads it.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .. import canonical, converters, generated, progress
from ..converters.common.values import equal
from ..errors import ConversionError, Loc
from ..limits import MAX_NESTING
from ..native import NativeScene, Node, Param
from ..report import Report
from . import expr, fallbacks, gc_paused
from .steps import Steps
from .tables import LineDict, RuleTable
from .values import from_literal

_MAX_FALLBACKS = 8
# Pseudo-parameters that are structure, not parameters, in the native tree.
_EXTRA_KEYS = {"reverse_orientation", "datatype"}


class Exporter:
    def __init__(self, table: RuleTable, scene: dict, report: Report, options: dict | None = None):
        self.table = table
        # Fallbacks may add helper elements; they go into a copy, never into the caller's tree.
        self.scene = dict(scene)
        for key in ("materials", "textures", "media"):
            self.scene[key] = dict(scene[key])
        # Conversion options (tessellation resolution, ...) for the fallbacks that need them.
        self.scene["options"] = dict(options or {})
        self.report = report
        self.out = NativeScene(format=table.format, source=Path(scene.get("source", {}).get("file", "")))
        self._materials: dict[tuple, str | None] = {}
        self._textures: dict[str, str | None] = {}
        # tid -> the data types it was written as (a native id given); every tid asked for is a key. Indexes of
        # _textures, so that no lookup scans it (it holds an entry per texture: a scan per texture is quadratic).
        self._texture_types: dict[str, set[str]] = {}
        self._media: dict[str, str | None] = {}
        self._names: set[str] = set()
        self._next_suffix: dict[str, int] = {}
        self._inlined: dict[str, Any] = {}  # texture id -> the constant written in its place
        self._building: list[dict] = []  # the elements being exported, outermost first (references nest)
        self._depth = 0  # references being followed (material inside material, texture inside texture)
        self.steps = Steps()  # expensive fallbacks: timed, run once per distinct element

    def run(self) -> NativeScene:
        """The target's native tree of the canonical scene (the cyclic GC paused: engine.gc_paused)."""
        with gc_paused():
            return self._run()

    def _run(self) -> NativeScene:
        for key in canonical.SINGLE:
            if self.scene.get(key):
                node = self.element(self.scene[key])
                if node is not None:
                    self.out.nodes.append(node)
        for mid in self.scene["media"]:
            self.medium(mid)
        total = len(self.scene["lights"]) + len(self.scene["shapes"])
        for i, light in enumerate(self.scene["lights"]):
            if not i & 255:
                progress.advance("export", i, total)
            node = self.element(light)
            if node is not None:
                self.out.nodes.append(node)
        for i, shape in enumerate(self.scene["shapes"], len(self.scene["lights"])):
            if not i & 63:  # a shape may write a mesh file: counted more often
                progress.advance("export", i, total)
            node = self.element(shape)
            if node is not None:
                self.out.nodes.append(node)
        progress.stage("export: materials and textures")
        # An object none of whose shapes could be written (a Mitsuba 3 shapegroup of an sdfgrid) is not in the
        # output, so no instance may name it (pbrt-v3 "Unable to find instance named", pbrt-v4 "object instance
        # not defined"): such an instance is left out, reported.
        written = {n.extra["object"] for n in self.out.nodes if n.kind == "shape" and n.extra.get("object")}
        for inst in self.scene["instances"]:
            obj = inst["params"].get("object")
            if obj is not None and obj not in written:
                self.report.add("export", canonical.describe(inst), "dropped",
                                reason=f"its object {obj!r} has no shape the {self.table.format} output holds, so it "
                                       "is not defined there", source=inst.get("loc"))
                continue
            node = self.element(inst)
            if node is not None:
                self.out.nodes.append(node)
        # Named materials and textures nothing references are kept, so that no
        # definition disappears silently; anonymous unused ones are reported.
        for mid in list(self.scene["materials"]):
            if not mid.startswith("_"):
                self.material(mid)
        referenced = {k[0] for k, v in self._materials.items() if v}
        inner = _inner_materials(self.scene["materials"])
        for mid, m in list(self.scene["materials"].items()):
            if mid.startswith("_") and mid not in referenced and mid not in inner:
                self.report.add("export", canonical.describe(m), "dropped",
                                reason="no shape or material references it", source=m.get("loc"))
        for tid, t in self.scene["textures"].items():
            if not tid.startswith("_") and tid not in self._texture_types:
                # Unreferenced: written with the data type the source declared (a Lux float constant stays float).
                self.texture(tid, (t.get("native") or {}).get("datatype") or "spectrum")
        self.out.extra["objects"] = list(self.scene.get("objects", []))
        self.report.steps.extend(self.steps.runs)
        return self.out

    # -- references ----------------------------------------------------------
    def _deeper(self, e: dict) -> None:
        """One more reference followed; refused beyond transpiler.limits.MAX_NESTING (Python's recursion limit
        would be met otherwise)."""
        if self._depth >= MAX_NESTING:
            raise ConversionError(f"{canonical.describe(e)}: materials, textures and media refer to each other more "
                                  f"than {MAX_NESTING} deep (transpiler/limits.py)", Loc.of_element(e) or self._where())
        self._depth += 1

    def material(self, mid: str, marks: frozenset = frozenset(), merges: tuple = (), name: str | None = None) -> str | None:
        key = (mid, marks, merges, name)
        if key in self._materials:
            return self._materials[key]
        self._materials[key] = None  # guards against reference cycles
        e = self.scene["materials"].get(mid)
        if e is None:
            raise ConversionError(f"reference to unknown material {mid!r}", self._where())
        self._deeper(e)
        try:
            return self._material(mid, e, key, marks, merges, name)
        finally:
            self._depth -= 1

    def _material(self, mid: str, e: dict, key: tuple, marks: frozenset, merges: tuple, name: str | None) -> str | None:
        """`material`'s body, for an element `e` found and not yet exported under `key`."""
        e, rule = self._rule(e, marks)
        if rule is None:
            return None
        if "unwrap" in rule:
            ref = e["params"].get(rule["unwrap"])
            if not isinstance(ref, dict) or "ref" not in ref:
                self.report.add("export", canonical.describe(e), "dropped", reason="wrapper without an inner material",
                                source=e.get("loc"))
                return None
            new_merges = merges
            if "merge" in rule and rule["merge"]["from"] in e["params"]:
                m = rule["merge"]
                new_merges = merges + ((m["param"], m.get("type"), _freeze(e["params"][m["from"]])),)
                self.report.add("export", canonical.describe(e), "converted", param=m["from"],
                                converter=f"merge.{m['param']}", source=e.get("loc"))
            else:
                self.report.add("export", canonical.describe(e), "exact",
                                reason=f"expressed by the {self.table.format} material itself", source=e.get("loc"))
            dropped = set(e["params"]) - {rule["unwrap"], rule.get("merge", {}).get("from")}
            for pname in sorted(dropped):
                self.report.add("export", canonical.describe(e), "dropped", param=pname,
                                reason=f"{self.table.format} has no counterpart", source=e.get("loc"))
            native_id = self.material(ref["ref"], marks | {e["type"]}, new_merges, _public(name) or _public(e.get("id") or mid))
            self._materials[key] = native_id
            return native_id
        node = self._build(e, rule, marks)
        for native_param, inner in (rule.get("requires") or {}).items():
            # A wrapper whose essential parameter could not be written (a bump map over a texture the
            # target lacks) is left out rather than written broken: its inner material stands alone.
            ref = e["params"].get(inner)
            if native_param not in node.params and isinstance(ref, dict) and "ref" in ref:
                self.report.add("export", canonical.describe(e), "dropped",
                                reason=f"{self.table.format} {rule['native']} needs {native_param!r}, which could not "
                                       f"be written; the wrapper is left out and its {inner} stands alone",
                                source=e.get("loc"))
                native_id = self.material(ref["ref"], marks, merges, _public(name) or _public(e.get("id") or mid))
                self._materials[key] = native_id
                return native_id
        for pname, ptype, value in merges:
            node.params[pname] = Param(ptype or "texture", self._deps(_thaw(value), ptype))
        node.id = self._unique(_public(name) or e.get("id") or mid)
        self.out.nodes.append(node)
        self._materials[key] = node.id
        return node.id

    def texture(self, tid: str, datatype: str = "spectrum") -> str | None:
        """Export a texture once per data type it is used as (pbrt separates float and spectrum textures)."""
        key = (tid, datatype)
        if key in self._textures:
            return self._textures[key]
        self._textures[key] = None
        written = self._texture_types.setdefault(tid, set())
        e = self.scene["textures"].get(tid)
        if e is None:
            raise ConversionError(f"reference to unknown texture {tid!r}", self._where())
        e2, rule = self._rule(e, frozenset(), inline_constant=True, datatype=datatype)
        self._deeper(e)
        try:
            node = self._build(e2, rule, frozenset(), datatype) if rule is not None else None
        finally:
            self._depth -= 1
        if rule is None and e2["type"] == "constant" and "value" in e2["params"]:
            # A constant (the source's or a fallback's) and the target has no constant texture: its value is
            # written in place.
            self._inlined[tid] = e2["params"]["value"]
            self.report.add("export", canonical.describe(e2), "converted", converter="inline.constant",
                            reason=f"{self.table.format} has no constant texture; the value is written where it is used",
                            source=e.get("loc"))
        if node is not None:
            name = e.get("id") or tid
            if written - {datatype}:  # written as another data type already (pbrt's float and spectrum)
                name = f"{name}-{datatype}"
            node.id = self._unique(name)
            node.extra["datatype"] = datatype
            self.out.nodes.append(node)
            self._textures[key] = node.id
            written.add(datatype)
        return self._textures[key]

    def medium(self, mid: str) -> str | None:
        if mid in self._media:
            return self._media[mid]
        self._media[mid] = None
        e = self.scene["media"].get(mid)
        if e is None:
            raise ConversionError(f"reference to unknown medium {mid!r}", self._where())
        self._deeper(e)
        try:
            node = self.element(e)
        finally:
            self._depth -= 1
        if node is not None:
            node.id = self._unique(e.get("id") or mid)
            self.out.nodes.append(node)
            self._media[mid] = node.id
        return self._media[mid]

    def _unique(self, name: str) -> str:
        """`name`, or `name-2`, `name-3`... when taken; the search for a base starts where its last one ended
        (names are never freed, so no lower suffix is free), keeping many equal names linear."""
        base, k = name, self._next_suffix.get(name, 1)
        if k > 1:
            name = f"{base}-{k}"
        while name in self._names:
            k += 1
            name = f"{base}-{k}"
        self._next_suffix[base] = k
        self._names.add(name)
        return name

    # -- elements --------------------------------------------------------------
    def element(self, e: dict) -> Node | None:
        e, rule = self._rule(e, frozenset())
        if rule is None:
            return None
        return self._build(e, rule, frozenset())

    def _rule(self, e: dict, marks: frozenset, inline_constant: bool = False,
              datatype: str | None = None) -> tuple[dict, LineDict | None]:
        """The export rule for e, applying the table's fallbacks until one matches. With `inline_constant`, a
        constant texture the target cannot define is returned without a rule and without a report entry. Rule
        conditions also see `datatype` (a texture's: float or spectrum) and `<param>_type`, the type of the
        material a `{"ref"}` parameter names (pbrt-v4's mix cannot hold an interface)."""
        cls = e["class"]
        for _ in range(_MAX_FALLBACKS):
            names = dict(e["params"])
            names.update({f"wrapped_{m}": True for m in marks})
            if datatype is not None:
                names["datatype"] = datatype
            names.update(self._ref_types(e))
            rule = self.table.export_rule(cls, e["type"], names)
            if rule is not None:
                return e, rule
            fb = self.table.cls(cls).fallbacks.get(e["type"])
            if fb is None:
                break
            new = fallbacks.apply(fb, e, self.scene, self.report, self.steps)
            if new is None:
                return e, None
            e = new
        if inline_constant and cls == "texture" and e["type"] == "constant" and "value" in e["params"]:
            return e, None
        self.report.add("export", canonical.describe(e), "dropped",
                        reason=f"{self.table.format} has no {cls} of this kind and no fallback for it",
                        source=e.get("loc"))
        return e, None

    def _ref_types(self, e: dict) -> dict[str, str]:
        """`<param>_type` for each parameter of e that names a material: that material's canonical type."""
        return fallbacks.ref_types(e, self.scene["materials"])

    def _build(self, e: dict, rule: LineDict, marks: frozenset, datatype: str | None = None) -> Node:
        what = canonical.describe(e)
        # A float texture of a format with typed textures takes float operands (pbrt's float scale/mix/constant).
        float_operands = datatype == "float" and e["class"] == "texture" and self.table.cls("texture").typed
        node = Node(kind=e["class"], type=rule["native"], id=e.get("id"), loc=Loc.of_element(e))
        self._building.append(e)
        try:
            return self._fill(e, rule, marks, node, what, float_operands)
        finally:
            self._building.pop()

    def _where(self) -> Loc | None:
        """The source location of the element being exported (where a reference it holds was written)."""
        return next((Loc.of_element(e) for e in reversed(self._building) if e.get("loc")), None)

    def _fill(self, e: dict, rule: LineDict, marks: frozenset, node: Node, what: str, float_operands: bool) -> Node:
        """`_build`'s body: the parameters and structure of `node` from element `e` and its rule."""
        params = e["params"]
        consumed: set[str] = set()
        names = dict(params)
        names.update({f"wrapped_{m}": True for m in marks})
        status = "approximated" if "approximate" in rule else "exact"
        self.report.add("export", what, status, reason=rule.get("approximate"), source=e.get("loc"))
        for w in rule.get("wrap", []):
            if w not in marks:
                self.report.add("export", what, "approximated",
                                reason=f"{self.table.format} {rule['native']} is always {w}; the source material was not",
                                source=e.get("loc"))
        for cname, fixed in (rule.get("fixed") or {}).items():
            consumed.add(cname)
            want = from_literal(fixed["value"], None) if "value" in fixed else expr.evaluate(fixed["expr"], names)
            have = params.get(cname, expr.MISSING)
            if have is not expr.MISSING and not equal(have, want, fixed.get("tolerance", 1e-6)):
                self.report.add("export", what, "approximated", param=cname,
                                reason=fixed.get("reason") or f"{self.table.format} {rule['native']} implies {cname} = {want}",
                                source=e.get("loc"))
        for pname, prule in (rule.get("params") or {}).items():
            if prule.get("export") is False or "drop" in prule or "wrap" in prule:
                continue
            if "export_when" in prule and not expr.evaluate(prule["export_when"], names):
                cn = prule.get("canonical")
                consumed.update(cn if isinstance(cn, list) else [cn] if cn else [])
                continue
            slot = prule.get("type")
            if float_operands and slot == "spectrum":
                slot = "float_texture"
            value = self._param_value(e, node, pname, prule, consumed, slot)
            if value is None:
                continue
            if isinstance(value, dict) and "native_params" in value:
                # A converter that writes several native parameters (LuxCore band offsetN/valueN).
                for k, v in value["native_params"].items():
                    if v is not None:
                        node.params[k] = Param(_infer(v), v)
            elif pname == "@transform":
                node.transform = np.asarray(value, dtype=np.float64)
            elif pname.startswith("@") and pname[1:] in _EXTRA_KEYS:
                node.extra[pname[1:]] = value
            else:
                node.params[pname] = Param(_slot(prule, value, slot), value)
        consumed.update(rule.get("ignore") or {})
        for cname in sorted(set(params) - consumed):
            if cname == "object":
                continue
            self.report.add("export", what, "dropped", param=cname,
                            reason=f"{self.table.format} {rule['native']} has no counterpart", source=e.get("loc"))
        self._structure(e, node)
        return node

    def _param_value(self, e: dict, node: Node, pname: str, prule: LineDict, consumed: set,
                     slot: str | None = None) -> Any:
        """The native value of one parameter (None: not written), reported; `slot` overrides the rule's type."""
        what = canonical.describe(e)
        slot = slot or prule.get("type")
        params = e["params"]
        if "export_value" in prule:
            return from_literal(prule["export_value"], prule.get("type"))
        if "export_expr" in prule or ("expr" in prule and isinstance(prule.get("canonical"), str)):
            return self._expr_value(e, pname, prule, consumed)
        cname = prule.get("canonical")
        cnames = cname if isinstance(cname, list) else ([cname] if cname else [])
        # "@textures": the scene's canonical textures, for a converter that must reduce a texture to a value
        export_args = [self.scene.get("textures", {}) if a == "@textures" else params.get(a)
                       for a in prule.get("export_args", [])]
        consumed.update(cnames)
        consumed.update(prule.get("export_args", []))
        present = [c for c in cnames if c in params]
        if cnames and not present:
            return None
        if not cnames and "converter" not in prule:
            return None  # an import-only argument of another parameter
        values = [params.get(c) for c in cnames]
        if isinstance(cname, list) and ("converter" not in prule or prule.get("broadcast")):
            if not all(equal(values[0], v, 1e-9) for v in values[1:]):
                return None  # e.g. an isotropic native parameter for anisotropic values
            values = values[:1]
        status, conv_name, reason = "exact", None, None
        # A float texture's operand is written as a float; the rule's converter is the spectrum slot's.
        operand_as_float = slot == "float_texture" and prule.get("type") == "spectrum"
        if "converter" in prule and not operand_as_float:
            conv = converters.get(prule["converter"])
            inv_name = conv.inverse if cnames else conv.name
            if inv_name is None:
                raise ConversionError(f"converter {conv.name} has no inverse for export of {pname!r}")
            inv = converters.get(inv_name)
            args = [self._native_arg(node, a) for a in prule.get("args", [])]
            try:
                result = inv.func(*values, *args, *export_args)
            except (ValueError, ArithmeticError) as exc:
                raise ConversionError(f"{what} parameter {pname!r}: {exc}", Loc.of_element(e)) from None
            value, reason = converters.unwrap(result)
            value = generated.fulfil(value)  # a file the converter asked for, written into the generated folder
            conv_name = inv.name
            status = "approximated" if reason else "converted"
        else:
            value = values[0]
        if operand_as_float and isinstance(value, dict) and "rgb" in value:
            # The operand of a float texture: a colour becomes its mean (pbrt reads "float tex", not "rgb tex").
            rgb = [float(x) for x in value["rgb"]]
            value = float(np.mean(rgb))
            if not all(x == rgb[0] for x in rgb):
                status, reason = "approximated", f"a float texture's operand takes the colour's mean {value:g}"
        if isinstance(value, Node) and value.kind == "texture":
            value = self._helper(value, e, pname)
        elif isinstance(value, dict):
            value, vconv, vreason = self._typed_out(value)
            if vconv:
                conv_name = conv_name or vconv
                if vreason:
                    status, reason = "approximated", vreason
                elif status == "exact":
                    status = "converted"
            value = self._deps(value, slot, inline=not pname.startswith("@") and e["type"] != "bumpmap")
        else:
            value = self._deps(value, slot)
        if cnames:
            self.report.add("export", what, status, param=cnames[0] if len(cnames) == 1 else ",".join(cnames),
                            converter=conv_name, reason=reason, source=e.get("loc"))
        return value

    def _expr_value(self, e: dict, pname: str, prule: LineDict, consumed: set) -> Any:
        """A native value computed by the rule: `export_expr` from the canonical values, else the import `expr`
        solved for `pname` (expr.solve: a product of invertible factors). None when its canonical value is unset."""
        params, cname = e["params"], prule.get("canonical")
        if cname:
            consumed.add(cname)
        try:
            if "export_expr" in prule:
                consumed.update(expr.names_in(prule["export_expr"]) & set(params))
                value = expr.evaluate(prule["export_expr"], params)
                how = prule["export_expr"]
            elif cname not in params:
                return None
            else:
                value = expr.solve(prule["expr"], pname, params[cname], params)
                how = f"inverse of {prule['expr']}"
        except (ValueError, ArithmeticError, TypeError, KeyError, IndexError, np.linalg.LinAlgError) as exc:
            raise ConversionError(f"{canonical.describe(e)} parameter {pname!r}: {type(exc).__name__}: {exc}",
                                  Loc.of_element(e)) from None
        if value is expr.MISSING:
            return None
        if cname:
            self.report.add("export", canonical.describe(e), "converted", param=cname, converter="expr", reason=how,
                            source=e.get("loc"))
        if isinstance(value, np.ndarray) and value.shape != (4, 4):
            value = value.tolist()
        return self._deps(value, prule.get("type"))

    def _helper(self, helper: Node, e: dict, pname: str) -> dict:
        """A native node a converter made for one parameter (metal2's fresnel texture): defined in the output
        under `<element>-<param>`, and the parameter references it."""
        base = e.get("id") or e["class"]
        if base.startswith("_"):  # an import wrapper's inner element `_<outer>.<n>`: the outer's name
            head, _, tail = base[1:].rpartition(".")
            base = head if head and tail.isdigit() else base[1:]
        helper.id = self._unique(f"{base}-{pname}")
        self.out.nodes.append(helper)
        return {"texture": helper.id}

    def _typed_out(self, value: dict) -> tuple[Any, str | None, str | None]:
        """Apply the table's value converters (e.g. pbrt-v3's peak-normalised blackbody)."""
        for native_kind, vrule in self.table.values.items():
            kind = vrule.get("canonical")
            if kind and kind in value and "converter" in vrule:
                conv = converters.get(vrule["converter"])
                if conv.inverse:
                    inv = converters.get(conv.inverse)
                    out, reason = converters.unwrap(inv.func(value))
                    return {"native": native_kind, "value": out}, inv.name, reason
        return value, None, None

    def _deps(self, value: Any, slot: str | None = None, inline: bool = True) -> Any:
        """Export what a value references and point it at the native id. A texture a fallback turned into a
        constant the target cannot define is written as its value (`inline`), except where the slot must be a
        texture element (a child role `@...`, a bump map: a constant height is no bump, the wrapper goes)."""
        if isinstance(value, dict):
            # A reference to something that could not be exported (dropped, with its own report
            # entry) is no value at all: never a reference to a missing id in the output.
            if "texture" in value:
                datatype = "float" if slot in ("float_texture", "float") else "spectrum"
                tid = self.texture(value["texture"], datatype)
                if tid is None and inline and value["texture"] in self._inlined:
                    v = self._inlined[value["texture"]]
                    if datatype == "float" and isinstance(v, dict) and "rgb" in v:
                        v = float(np.mean(v["rgb"]))  # a float slot takes the colour's mean
                    return v
                return None if tid is None else {"texture": tid}
            if "ref" in value:
                mid = self.material(value["ref"])
                return None if mid is None else {"ref": mid}
            if "medium" in value:
                med = self.medium(value["medium"])
                return None if med is None else {"medium": med}
        if isinstance(value, list) and value and all(isinstance(x, dict) and "ref" in x for x in value):
            # A list of material references (pbrt-v4 mix `materials`): each is exported, the list holds their names.
            names = [self.material(x["ref"]) for x in value]
            return None if any(n is None for n in names) else names  # never a name 'None'; the drop is reported
        return value

    def _native_arg(self, node: Node, name: str) -> Any:
        if ":" in name:
            # Another element's native parameter: read the canonical value it maps to.
            kind, pname = name.split(":", 1)
            src = self.scene.get(kind)
            if not src:
                return None
            for rule in self.table.cls(kind).rules:
                prule = (rule.get("params") or {}).get(pname)
                if prule is not None and isinstance(prule.get("canonical"), str):
                    return src["params"].get(prule["canonical"])
            return None
        if name == "@transform":
            return node.transform
        p = node.params.get(name)
        return p.value if p is not None else None

    def _structure(self, e: dict, node: Node) -> None:
        if e.get("material"):
            mid = self.material(e["material"])
            if mid:
                node.children["bsdf"] = mid
        if e.get("emitter"):
            light = self.element(e["emitter"])
            if light is not None:
                node.children["emitter"] = light
        for role in ("interior", "exterior"):
            if e.get(role):
                mid = self.medium(e[role])
                if mid:
                    node.children[role] = mid
        if e.get("object"):
            node.extra["object"] = e["object"]


def _slot(prule: LineDict, value: Any, slot: str | None = None) -> str:
    """The native slot a value is written in: a value converter's own, else `slot` or the rule's type, else inferred."""
    if isinstance(value, dict) and "native" in value:
        return value["native"]
    return slot or prule.get("type") or _infer(value)


def _infer(value: Any) -> str:
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int):
        return "integer"
    if isinstance(value, float):
        return "float"
    if isinstance(value, str):
        return "string"
    if isinstance(value, dict):
        if "texture" in value:
            return "texture"
        if "ref" in value:
            return "material"
        return "spectrum"
    if isinstance(value, np.ndarray) and value.shape == (4, 4):
        return "matrix"
    if isinstance(value, Node):
        return "node"
    return "floats"


def _freeze(v: Any) -> Any:
    if isinstance(v, dict):
        return tuple(sorted((k, _freeze(x)) for k, x in v.items()))
    if isinstance(v, list):
        return ("__list__",) + tuple(_freeze(x) for x in v)
    return v


def _thaw(v: Any) -> Any:
    if isinstance(v, tuple) and v and v[0] == "__list__":
        return [_thaw(x) for x in v[1:]]
    if isinstance(v, tuple):
        return {k: _thaw(x) for k, x in v}
    return v


def _public(name: str | None) -> str | None:
    """A name worth keeping in the output: not one the importer generated."""
    return name if name and not name.startswith("_") else None


def _inner_materials(materials: dict) -> set[str]:
    """The materials some material refers to (so they were written through that material), in one pass."""
    return {v["ref"] for m in materials.values() for v in m["params"].values() if isinstance(v, dict) and "ref" in v}
