"""What `transpiler lint` checks beyond the rule schema: the mistakes a rule author makes that load without error
and then silently lose values or never match.

Each check returns `(Loc, message)` pairs located at the key that is wrong (the rule loader remembers the line of
every mapping key: engine.tables.LineDict):

- canonical names (element types and parameters) that the canonical vocabulary does not hold
  (`transpiler/schemas/canonical.names.json`, the names docs/canonical.md explains): a misspelt
  `reflectanse` would otherwise be written into the tree and dropped by every exporter;
- names in `when`, `export_when` and `fixed.expr` expressions that no parameter provides: the name is always
  missing, so the condition never holds (or always does, negated);
- a `format:` line that does not match the file's name (the loader picks files by name and then refuses it);
- a converter of another format's module (transpiler/converters/<format module>): only that format's rules name it,
  shared ones live in converters/common and converters/fallbacks;
- converter arguments (`args`) that name no parameter: the converter silently gets nothing;
- parameter order on export: the exporter fills a native node in rule order and a converter's `args` read native
  values already written, so an argument written by a later parameter is read as nothing;
- rules that can never match: an element rule after an earlier one of the same native (import) or canonical
  (export) type with no condition, or with the same condition; a condition no value can satisfy, or one of a
  direction the rule is not used in; `children`, which no code reads; a fallback for a type an unconditional
  export rule already takes;
- `syntax.param` patterns that name a field the generic writer does not fill, or whose braces do not pair: the
  pattern would fail only when a scene first writes a parameter through it.
"""
from __future__ import annotations

import ast
import difflib
import inspect
import json
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterator

from . import converters
from .errors import Loc, RuleError
from .engine import expr
from .engine.tables import LineDict
from .resources import schemas_dir

Problem = tuple[Loc, str]

#: The vocabulary file, next to canonical.schema.json: class -> canonical type -> its parameter names.
NAMES_FILE = "canonical.names.json"
#: Names every expression sees whatever the element holds (engine/expr.py `_eval`).
_CONSTANTS = {"true", "True", "false", "False", "none", "None", "missing"}
#: Canonical material types that wrap another material in their `bsdf` parameter (importer._wrap).
_WRAPPER_PARAM = "bsdf"


@lru_cache(maxsize=1)
def vocabulary() -> dict[str, dict[str, frozenset[str]]]:
    """The canonical vocabulary: class -> type -> parameter names (transpiler/schemas/canonical.names.json)."""
    data = json.loads((schemas_dir() / NAMES_FILE).read_text(encoding="utf-8"))
    return {cls: {t: frozenset(ps) for t, ps in types.items()} for cls, types in data["classes"].items()}


# -- what a rule file names -------------------------------------------------------------------------------------

@dataclass
class Use:
    """One canonical name a rule file uses: a type (`param` None) or a parameter of a type, and where."""

    cls: str
    type: str
    param: str | None
    loc: Loc
    fallback: bool = False  # the key of a `fallbacks` table: used only for an element of that type


def canonical_uses(doc: LineDict) -> Iterator[Use]:
    """Every canonical type and parameter name a (schema-valid) rule file names, with the key's location."""
    for cls, section in (doc.get("classes") or {}).items():
        for rule in section.get("rules") or []:
            ctype = rule.get("canonical")
            if ctype is not None:
                yield Use(cls, ctype, None, rule.loc("canonical"))
            for wtype in rule.get("wrap") or []:
                yield Use(cls, wtype, None, rule.loc("wrap"))
                yield Use(cls, wtype, _WRAPPER_PARAM, rule.loc("wrap"))
            if ctype is None:
                continue
            for key in ("fixed", "ignore"):
                table = rule.get(key) or {}
                for name in table:
                    yield Use(cls, ctype, name, table.loc(name))
            for name in (rule.get("requires") or {}).values():
                yield Use(cls, ctype, name, rule.loc("requires"))
            if "unwrap" in rule:
                yield Use(cls, ctype, rule["unwrap"], rule.loc("unwrap"))
            if "merge" in rule:
                yield Use(cls, ctype, rule["merge"]["from"], rule["merge"].loc("from"))
            for prule in (rule.get("params") or {}).values():
                owner = prule.get("wrap") or ctype
                if "wrap" in prule:
                    yield Use(cls, owner, None, prule.loc("wrap"))
                    yield Use(cls, owner, _WRAPPER_PARAM, prule.loc("wrap"))
                for name in _names_of(prule.get("canonical")):
                    yield Use(cls, owner, name, prule.loc("canonical"))
                for name in prule.get("export_args") or []:
                    if not name.startswith("@"):
                        yield Use(cls, ctype, name, prule.loc("export_args"))
        for ftype in section.get("fallbacks") or {}:
            yield Use(cls, ftype, None, section["fallbacks"].loc(ftype), fallback=True)
        unknown = section.get("unknown") or {}
        if unknown.get("canonical"):
            yield Use(cls, unknown["canonical"], None, unknown.loc("canonical"))
            for name in unknown.get("params") or {}:
                yield Use(cls, unknown["canonical"], name, unknown["params"].loc(name))


def domain_uses(doc: LineDict) -> Iterator[Use]:
    """The canonical names of the domain table (rules/canonical.domains.yaml: class -> type or `*` -> parameter)."""
    for cls, types in doc.items():
        if not isinstance(types, LineDict):
            continue
        for ctype, params in types.items():
            if ctype != "*":
                yield Use(cls, ctype, None, types.loc(ctype))
            for name in params if isinstance(params, LineDict) else {}:
                yield Use(cls, ctype, name, params.loc(name))


def _names_of(canonical: Any) -> list[str]:
    if isinstance(canonical, list):
        return list(canonical)
    return [canonical] if isinstance(canonical, str) else []


def build_vocabulary(docs: list[LineDict], domain_docs: list[LineDict] = ()) -> dict[str, dict[str, list[str]]]:
    """The vocabulary the given rule files name (how canonical.names.json was first made from rules/): class ->
    type -> sorted parameter names."""
    out: dict[str, dict[str, set[str]]] = {}
    uses = [u for d in docs for u in canonical_uses(d)] + [u for d in domain_docs for u in domain_uses(d)]
    for u in uses:
        if u.type == "*":
            continue
        params = out.setdefault(u.cls, {}).setdefault(u.type, set())
        if u.param is not None:
            params.add(u.param)
    return {c: {t: sorted(ps) for t, ps in sorted(ts.items())} for c, ts in sorted(out.items())}


# -- the checks -------------------------------------------------------------------------------------------------

def _hint(name: str, known: Any) -> str:
    close = difflib.get_close_matches(name, list(known), n=1, cutoff=0.75)
    return f"; did you mean {close[0]!r}?" if close else ""


def check_canonical_names(uses: Iterator[Use]) -> list[Problem]:
    """Each canonical type and parameter a rule names is in the vocabulary; a name outside it is written into the
    tree and no other format's rule reads it."""
    vocab = vocabulary()
    problems: list[Problem] = []
    where = f"transpiler/schemas/{NAMES_FILE}, explained in docs/canonical.md"
    for u in uses:
        types = vocab.get(u.cls, {})
        if u.type == "*":
            known = set().union(*types.values()) if types else set()
            if u.param is not None and u.param not in known:
                problems.append((u.loc, f"{u.param!r} is no canonical {u.cls} parameter ({where}){_hint(u.param, known)}"))
            continue
        if u.type not in types:
            if u.fallback:
                problems.append((u.loc, f"fallback for {u.type!r}, which is no canonical {u.cls} type ({where}): no "
                                        f"import makes one, so it is never used{_hint(u.type, types)}"))
            elif u.param is None:
                problems.append((u.loc, f"{u.type!r} is no canonical {u.cls} type ({where}){_hint(u.type, types)}"))
            continue
        if u.param is not None and u.param not in types[u.type]:
            problems.append((u.loc, f"{u.param!r} is no parameter of canonical {u.cls} {u.type!r} ({where})"
                                    f"{_hint(u.param, types[u.type])}"))
    return problems


def expression_names(text: str) -> set[str]:
    """The names an expression reads (`has_x` reads x), without constants and function names."""
    try:
        tree = expr.compile_expr(text)
    except RuleError:
        return set()  # reported by the schema pass (engine.tables.validate_doc)
    funcs = {id(n.func) for n in ast.walk(tree) if isinstance(n, ast.Call)}
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and id(node) not in funcs and node.id not in _CONSTANTS:
            names.add(node.id[4:] if node.id.startswith("has_") else node.id)
    return names


@dataclass
class _Rule:
    """An element rule with its class, its position among the class's rules of the merged table, and the native
    parameter names it lists."""

    cls: str
    rule: LineDict
    index: int
    params: list[str] = field(default_factory=list)


def _rules_of(docs: list[LineDict]) -> dict[str, list[_Rule]]:
    """A format's element rules per class, in the order the merged table holds them (files by name)."""
    out: dict[str, list[_Rule]] = {}
    for doc in docs:
        for cls, section in (doc.get("classes") or {}).items():
            for rule in section.get("rules") or []:
                rules = out.setdefault(cls, [])
                rules.append(_Rule(cls, rule, len(rules), list(rule.get("params") or {})))
    return out


def _imports(rule: LineDict) -> bool:
    return rule.get("import") is not False


def _exports(rule: LineDict) -> bool:
    return rule.get("canonical") is not None and rule.get("export") is not False and "drop" not in rule


def check_expression_names(fmt_docs: list[LineDict]) -> list[Problem]:
    """Every name an expression of the format's rules reads is one the engine gives it. An import `when` sees the
    native parameters of the node (any parameter a rule of the same native type lists); an element's
    `export_when` the element's canonical parameters, `wrapped_<type>` for the wrappers around a material,
    `datatype` (textures) and `<param>_type` (the type of a referenced material); a parameter's `export_when` and
    a `fixed.expr` the canonical parameters and `wrapped_<type>` (engine/importer.py, engine/exporter.py)."""
    vocab = vocabulary()
    wrapped = {f"wrapped_{t}" for t in vocab.get("material", {})}
    problems: list[Problem] = []
    by_class = _rules_of(fmt_docs)
    for cls, rules in by_class.items():
        native_names: dict[str, set[str]] = {}
        for r in rules:
            native_names.setdefault(r.rule["native"], set()).update(r.params)
        for r in rules:
            rule, ctype = r.rule, r.rule.get("canonical")
            canon = set(vocab.get(cls, {}).get(ctype, ())) if ctype else set()
            seen = {"when": (native_names[rule["native"]], f"native {rule['native']!r} parameter")}
            if ctype and ctype in vocab.get(cls, {}):
                element = canon | wrapped | {f"{p}_type" for p in canon} | ({"datatype"} if cls == "texture" else set())
                seen["export_when"] = (element, f"canonical {cls} {ctype!r} parameter")
            for key, (known, what) in seen.items():
                if key in rule:
                    problems += _unknown_names(rule[key], known, rule.loc(key), key, what)
            if not ctype or ctype not in vocab.get(cls, {}):
                continue
            for pname, prule in (rule.get("params") or {}).items():
                if "export_when" in prule:
                    problems += _unknown_names(prule["export_when"], canon | wrapped, prule.loc("export_when"),
                                               "export_when", f"canonical {cls} {ctype!r} parameter")
            for cname, fixed in (rule.get("fixed") or {}).items():
                if "expr" in fixed:
                    problems += _unknown_names(fixed["expr"], canon | wrapped, fixed.loc("expr"), "expr",
                                               f"canonical {cls} {ctype!r} parameter")
    return problems


def check_argument_names(fmt_docs: list[LineDict]) -> list[Problem]:
    """Every converter argument a rule names exists: `name` is a parameter the same rule lists (the importer reads
    the file's value or that parameter's default; the exporter the value written), `kind:name` a parameter some
    rule of that class lists (the first such element's value: the film's size for a camera's fov). A misspelt
    argument is no error anywhere else: the converter just gets nothing. `@...` names are structure the readers
    and the engine give (`@transform`, `@parent`, `@textures`, ...) and are not checked."""
    problems: list[Problem] = []
    by_class = _rules_of(fmt_docs)
    listed = {cls: {p for r in rules for p in r.params} for cls, rules in by_class.items()}
    for rules in by_class.values():
        for r in rules:
            for pname, prule in (r.rule.get("params") or {}).items():
                for arg in prule.get("args") or []:
                    if arg.startswith("@"):
                        continue
                    if ":" in arg:
                        kind, name = arg.split(":", 1)
                        if name not in listed.get(kind, ()):
                            problems.append((prule.loc("args"), f"parameter {pname!r} reads {arg!r}, but no {kind} "
                                             f"rule lists a parameter {name!r}: the converter always gets nothing "
                                             f"there{_hint(name, listed.get(kind, ()))}"))
                    elif arg not in r.params:
                        problems.append((prule.loc("args"), f"parameter {pname!r} reads {arg!r}, which this rule "
                                         f"lists no parameter for: the converter always gets nothing there (list it, "
                                         f"with `canonical: ~` when it maps to nothing){_hint(arg, r.params)}"))
    return problems


def _converter_names(node: Any) -> Iterator[tuple[str, Loc]]:
    """Every converter a rule file names (a `converter:` key anywhere: parameters, values, fallbacks), with the
    key's location."""
    if isinstance(node, dict):
        for key, value in node.items():
            if key == "converter" and isinstance(value, str) and isinstance(node, LineDict):
                yield value, node.loc(key)
            else:
                yield from _converter_names(value)
    elif isinstance(node, list):
        for item in node:
            yield from _converter_names(item)


def check_converter_owner(doc: LineDict, path: Path, known_formats: set[str]) -> list[Problem]:
    """A format's converters (transpiler/converters/<format module>, `pbrt_v4.core.pbrt4_normalized`) are named
    only by that format's rules (rules/<format>.yaml, rules/<format>.*.yaml, by the file's name); `common.*` and
    `fallbacks.*` by any. A converter that several formats need belongs in converters/common (or
    converters/fallbacks)."""
    fmt = format_of_file(path, known_formats)
    owners = {converters.format_module(f): f for f in known_formats}
    problems: list[Problem] = []
    for name, loc in _converter_names(doc):
        top = name.split(".", 1)[0]
        if top in converters.SHARED or top not in owners or owners[top] == fmt:
            continue
        problems.append((loc, f"converter {name!r} is {owners[top]}'s (transpiler/converters/{top}), which only "
                              f"{owners[top]}'s rules may name; a converter that {fmt} shares belongs in "
                              "converters/common"))
    return problems


def _unknown_names(text: str, known: set[str], loc: Loc, key: str, what: str) -> list[Problem]:
    out = []
    for name in sorted(expression_names(text) - known):
        out.append((loc, f"{key} reads {name!r}, which is no {what}: it is always missing, so the condition "
                         f"never sees a value{_hint(name, known)}"))
    return out


def format_of_file(path: Path, known_formats: set[str]) -> str:
    """The format whose table a rule file is by its name: `<format>.yaml` or `<format>.<part>.yaml` (the longest
    known format the name starts with)."""
    stem = path.stem
    candidates = sorted((f for f in known_formats if f and (stem == f or stem.startswith(f + "."))), key=len)
    return candidates[-1] if candidates else stem.split(".")[0]


def check_syntax_patterns(doc: LineDict) -> list[Problem]:
    """Every pattern of the `syntax.param` table (writers/template.py) parses and names only fields the writer
    fills."""
    from .writers.template import pattern_problem

    param = (doc.get("syntax") or {}).get("param") or {}
    out: list[Problem] = []
    for table in ("values", "slots"):
        entries = param.get(table) or {}
        for key, entry in entries.items():
            if key == "note":
                continue
            if isinstance(entry, dict):  # texts per value kind, or a typed value's pattern with its fixed values
                items = [(k, v, entry) for k, v in entry.items() if k not in ("note", "fixed")]
            else:
                items = [(key, entry, entries)]
            for k, text, holder in items:
                problem = pattern_problem(text) if isinstance(text, str) else None
                if problem:
                    out.append((holder.loc(k), f"syntax.param.{table}.{key}: {problem}"))
    return out


def check_format_line(doc: LineDict, path: Path, known_formats: set[str]) -> list[Problem]:
    """The `format:` line names the format of the file's name (`<format>.yaml` or `<format>.<part>.yaml`): the
    loader picks a format's files by name and refuses one that declares another format."""
    declared = doc.get("format")
    expected = format_of_file(path, known_formats | {declared})
    if declared == expected:
        return []
    return [(doc.loc("format"), f"format {declared!r} does not match the file name {path.name!r}, which makes it a "
                                f"{expected!r} table (rules/<format>.yaml or rules/<format>.<part>.yaml)")]


def _export_writes(prule: LineDict) -> bool:
    """A parameter rule that writes its native parameter on export (exporter._fill)."""
    if prule.get("export") is False or "drop" in prule or "wrap" in prule:
        return False
    return "export_value" in prule or prule.get("canonical") is not None or "converter" in prule


def _inverse_reads(prule: LineDict, position: int) -> bool:
    """Whether the converter the exporter calls for `prule` reads its argument at `position` of `args`; a
    parameter named with a leading underscore (or a `*_` catch-all) is one it takes and ignores."""
    conv = converters.REGISTRY.get(prule.get("converter"))
    if conv is None:
        return True
    cnames = _names_of(prule.get("canonical"))
    func_name = conv.inverse if cnames else conv.name
    func = converters.REGISTRY[func_name].func if func_name in converters.REGISTRY else None
    if func is None:
        return True
    nvalues = 1 if isinstance(prule.get("canonical"), str) or prule.get("broadcast") else len(cnames)
    at = nvalues + position
    try:
        params = list(inspect.signature(func).parameters.values())
    except (TypeError, ValueError):
        return True
    positional = [p for p in params if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    if at < len(positional):
        return not positional[at].name.startswith("_")
    rest = [p for p in params if p.kind == p.VAR_POSITIONAL]
    return bool(rest) and not rest[0].name.startswith("_")


def check_parameter_order(fmt_docs: list[LineDict]) -> list[Problem]:
    """On export a converter's `args` read the native node being filled, in rule order (exporter._native_arg);
    an argument that a later parameter of the same rule writes is read as nothing. (On import every native value
    is there before the first parameter is converted, so the order does not matter there.)"""
    converters.load_all()
    problems: list[Problem] = []
    for rules in _rules_of(fmt_docs).values():
        for r in rules:
            rule = r.rule
            if not _exports(rule):
                continue
            params = rule.get("params") or {}
            order = {name: i for i, name in enumerate(params)}
            for i, (pname, prule) in enumerate(params.items()):
                if not _export_writes(prule) or "converter" not in prule or "export_value" in prule:
                    continue
                for k, arg in enumerate(prule.get("args") or []):
                    if ":" in arg or arg == "@parent" or arg not in order or order[arg] <= i:
                        continue
                    if not _export_writes(params[arg]) or not _inverse_reads(prule, k):
                        continue
                    problems.append((prule.loc("args"), f"parameter {pname!r} reads {arg!r} on export, which "
                                     f"parameter {arg!r} (line {params.loc(arg).line}) writes after it: the exporter "
                                     f"fills native parameters in rule order, so list {arg!r} before {pname!r}"))
    return problems


def _conjuncts(node: ast.AST) -> list[ast.AST]:
    if isinstance(node, ast.BoolOp) and isinstance(node.op, ast.And):
        return [c for v in node.values for c in _conjuncts(v)]
    return [node]


def impossible(text: str) -> str | None:
    """Why the condition `text` can never hold, or None: a constant false, `has_x and not has_x`, or two
    different constants required of one name."""
    try:
        tree = expr.compile_expr(text)
    except RuleError:
        return None
    if not expression_names(text) and not any(isinstance(n, ast.Name) and n.id.startswith("has_")
                                              for n in ast.walk(tree)):
        value = expr.evaluate(text, {})
        if value is expr.MISSING or not value:
            return "it is false whatever the element holds"
        return None
    has, has_not, equals = set(), set(), {}
    for c in _conjuncts(tree.body):
        if isinstance(c, ast.Name) and c.id.startswith("has_"):
            has.add(c.id[4:])
        elif isinstance(c, ast.UnaryOp) and isinstance(c.op, ast.Not) and isinstance(c.operand, ast.Name) \
                and c.operand.id.startswith("has_"):
            has_not.add(c.operand.id[4:])
        elif isinstance(c, ast.Compare) and len(c.ops) == 1 and isinstance(c.ops[0], ast.Eq) \
                and isinstance(c.left, ast.Name) and isinstance(c.comparators[0], ast.Constant):
            value = c.comparators[0].value
            if c.left.id in equals and equals[c.left.id] != value:
                return f"{c.left.id} cannot equal both {equals[c.left.id]!r} and {value!r}"
            equals[c.left.id] = value
    both = sorted(has & has_not)
    if both:
        return f"has_{both[0]} and not has_{both[0]} cannot both hold"
    return None


def check_unreachable(fmt_docs: list[LineDict]) -> list[Problem]:
    """Rules that can never match. Import takes the first rule of the node's native type whose `when` holds, export
    the first of the element's canonical type whose `export_when` holds (engine.tables.RuleTable); a later rule is
    shadowed by an earlier one with no condition or the same condition. A condition no value satisfies never
    holds, a condition of a direction the rule is not used in is never evaluated, `children` is read by no code,
    and a fallback for a canonical type that an unconditional export rule takes is never used."""
    problems: list[Problem] = []
    for cls, rules in _rules_of(fmt_docs).items():
        for r in rules:
            rule = r.rule
            directions = []
            if _imports(rule):
                directions.append(("import", "native", rule["native"], "when"))
            if _exports(rule):
                directions.append(("export", "canonical", rule["canonical"], "export_when"))
            for direction, key, value, cond in directions:
                shadow = _shadowed_by(rules[:r.index], direction, key, value, cond, rule.get(cond))
                if shadow is not None:
                    why = "no condition" if cond not in shadow.rule else f"the same {cond}"
                    other = shadow.rule.loc(key)
                    fix = f"; give it `{direction}: false`" if len(directions) > 1 else ""
                    problems.append((rule.loc(key), f"{cls} rule for {key} {value!r} is never used for {direction}: "
                                     f"the rule at {Path(other.file).name}:{other.line} takes every {value!r} first "
                                     f"({why}; the first matching rule wins){fix}"))
            if "when" in rule and not _imports(rule):
                problems.append((rule.loc("when"), "when is never evaluated: the rule says `import: false`"))
            if "export_when" in rule and not _exports(rule):
                problems.append((rule.loc("export_when"), "export_when is never evaluated: the rule is not used for "
                                 "export (`export: false`, `drop` or no canonical type)"))
            if "children" in rule:
                problems.append((rule.loc("children"), "children has no effect: the child roles (bsdf, emitter, "
                                 "interior, exterior, object) are the same for every format (importer._structure)"))
            for cond in ("when", "export_when"):
                why = impossible(rule[cond]) if cond in rule else None
                if why:
                    problems.append((rule.loc(cond), f"{cond} {rule[cond]!r} can never hold: {why}"))
            for pname, prule in (rule.get("params") or {}).items():
                why = impossible(prule["export_when"]) if "export_when" in prule else None
                if why:
                    problems.append((prule.loc("export_when"), f"parameter {pname!r} export_when "
                                     f"{prule['export_when']!r} can never hold: {why}"))
        takes = {r.rule["canonical"]: r.rule for r in reversed(rules) if _exports(r.rule) and "export_when" not in r.rule}
        for doc in fmt_docs:
            fallbacks = ((doc.get("classes") or {}).get(cls) or {}).get("fallbacks") or {}
            for ftype in fallbacks:
                if ftype in takes:
                    other = takes[ftype].loc("canonical")
                    problems.append((fallbacks.loc(ftype), f"fallback for {cls} {ftype!r} is never used: the export "
                                     f"rule at {Path(other.file).name}:{other.line} takes every {ftype!r}"))
    return problems


def _shadowed_by(earlier: list[_Rule], direction: str, key: str, value: str, cond: str, text: str | None) -> _Rule | None:
    for e in earlier:
        rule = e.rule
        if direction == "import" and (rule["native"] != value or not _imports(rule)):
            continue
        if direction == "export" and (rule.get("canonical") != value or not _exports(rule)):
            continue
        if cond not in rule or (text is not None and rule[cond].strip() == text.strip()):
            return e
    return None
