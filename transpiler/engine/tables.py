"""Load, validate and index rule tables (`rules/<format>*.yaml`).

YAML is read with a loader that remembers the line of every mapping key, so
that a schema violation or an unknown converter is reported as `file:line`.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import converters
from ..errors import Loc, RuleError
from ..resources import rules_dir, schemas_dir
from . import expr


class LineDict(dict):
    """A dict that knows the source line of itself and of each key."""

    file: str = ""
    line: int = 0
    key_lines: dict

    def loc(self, key: str | None = None) -> Loc:
        line = self.key_lines.get(key, self.line) if key is not None else self.line
        return Loc(self.file, line, 1)


if TYPE_CHECKING:
    import jsonschema
    import yaml


def _make_loader(file: str) -> type:
    import yaml

    base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml composes in C when available

    class Loader(base):  # type: ignore[misc, valid-type]
        pass

    def construct_mapping(loader: yaml.SafeLoader, node: yaml.MappingNode) -> LineDict:
        has_merge = any(k.tag == "tag:yaml.org,2002:merge" for k, _ in node.value)
        loader.flatten_mapping(node)
        d = LineDict()
        d.file, d.line, d.key_lines = file, node.start_mark.line + 1, {}
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node, deep=True)
            if key in d and not has_merge:
                raise RuleError(f"duplicate key {key!r}", Loc(file, key_node.start_mark.line + 1, key_node.start_mark.column + 1))
            d[key] = loader.construct_object(value_node, deep=True)
            d.key_lines[key] = key_node.start_mark.line + 1
        return d

    Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, construct_mapping)
    return Loader


def load_yaml(path: Path) -> Any:
    """A YAML file as LineDicts and lists; a syntax error is a located RuleError."""
    import yaml

    text = path.read_text(encoding="utf-8")
    try:
        return yaml.load(text, Loader=_make_loader(str(path)))  # noqa: S506 - SafeLoader subclass
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        raise RuleError(f"YAML syntax: {exc.problem}", Loc(str(path), mark.line + 1, mark.column + 1)) from None


@lru_cache(maxsize=1)
def rule_schema() -> dict:
    return json.loads((schemas_dir() / "rules.schema.json").read_text(encoding="utf-8"))


@lru_cache(maxsize=1)
def _validator() -> jsonschema.protocols.Validator:
    import jsonschema

    return jsonschema.Draft202012Validator(rule_schema())


def _line_of(doc: Any, path: list) -> Loc | None:
    """The location of the deepest mapping on `path` (a jsonschema error path)."""
    node, best = doc, None
    for key in path:
        if isinstance(node, LineDict):
            best = node.loc(key if key in node else None)
        try:
            node = node[key]
        except (KeyError, IndexError, TypeError):
            break
    if isinstance(node, LineDict):
        best = node.loc()
    return best


def validate_file(path: Path) -> list[tuple[Loc | None, str]]:
    """All problems of one rule file: schema violations, unknown converters, bad expressions."""
    return validate_doc(load_yaml(path), path)


def validate_doc(doc: Any, path: Path) -> list[tuple[Loc | None, str]]:
    """All problems of one loaded rule file."""
    problems: list[tuple[Loc | None, str]] = []
    for err in sorted(_validator().iter_errors(doc), key=lambda e: list(map(str, e.absolute_path))):
        where = "/".join(map(str, err.absolute_path)) or "(top)"
        problems.append((_line_of(doc, list(err.absolute_path)) or Loc(str(path)), f"{where}: {err.message}"))
    if problems:
        return problems
    converters.load_all()
    for prule in _param_rules(doc):
        name = prule.get("converter")
        if name in converters.REGISTRY and _exported_through(prule) and converters.REGISTRY[name].inverse is None:
            problems.append((prule.loc("converter"), f"converter {name!r} has no inverse, but this parameter is exported"))
    for owner, key, value in _walk(doc):
        if key == "converter" and value not in converters.REGISTRY:
            problems.append((owner.loc(key), f"unknown converter {value!r}"))
        elif key in ("converter",) and converters.REGISTRY[value].inverse and converters.REGISTRY[value].inverse not in converters.REGISTRY:
            problems.append((owner.loc(key), f"converter {value!r} names an unknown inverse"))
        elif key in ("when", "export_when", "expr", "export_expr"):
            try:
                expr.compile_expr(value)
            except RuleError as exc:
                problems.append((owner.loc(key), exc.message))
    from .. import accuracy

    users = [fb for section in (doc.get("classes") or {}).values() for fb in (section.get("fallbacks") or {}).values()]
    users += list((doc.get("values") or {}).values())
    for user in users:  # fallbacks and value rules may name the accuracy knobs they read
        for knob in user.get("accuracy") or []:
            if knob not in accuracy.KNOBS:
                problems.append((user.loc("accuracy"), f"unknown accuracy knob {knob!r} "
                                 f"(known: {', '.join(sorted(accuracy.KNOBS))}; transpiler/accuracy.py)"))
    return problems


def _param_rules(doc: Any):
    for section in (doc.get("classes") or {}).values():
        for rule in section.get("rules", []):
            if rule.get("export") is False or "drop" in rule or rule.get("canonical") is None:
                continue  # never an export rule (RuleTable.export_rule)
            yield from (rule.get("params") or {}).values()


def _exported_through(prule: LineDict) -> bool:
    """A parameter rule whose canonical value is written back through the converter's inverse."""
    return (prule.get("canonical") is not None and prule.get("export") is not False
            and "drop" not in prule and "export_value" not in prule and "wrap" not in prule)


def _walk(node: Any):
    if isinstance(node, LineDict):
        for k, v in node.items():
            if isinstance(v, str):
                yield node, k, v
            else:
                yield from _walk(v)
    elif isinstance(node, list):
        for item in node:
            yield from _walk(item)


@dataclass
class ClassRules:
    rules: list[LineDict] = field(default_factory=list)
    fallbacks: dict[str, dict] = field(default_factory=dict)
    unknown: dict | None = None
    typed: bool = False  # textures: `spectrum` operands take the texture's own data type (float or spectrum)
    absent: dict | None = None  # singletons: the native element the renderer uses when the file has none


@dataclass
class RuleTable:
    """The merged rule table of one format."""

    format: str
    files: list[Path]
    values: dict[str, dict] = field(default_factory=dict)
    classes: dict[str, ClassRules] = field(default_factory=dict)
    images: set[str] | None = None  # image formats the renderer reads (None: not stated)

    def cls(self, name: str) -> ClassRules:
        return self.classes.get(name) or ClassRules()

    def import_rule(self, kind: str, native_type: str, names: dict) -> LineDict | None:
        for rule in self.cls(kind).rules:
            if rule["native"] != native_type or rule.get("import") is False:
                continue
            if "when" in rule and not expr.evaluate(rule["when"], names):
                continue
            return rule
        return None

    def export_rule(self, kind: str, canonical_type: str, names: dict) -> LineDict | None:
        for rule in self.cls(kind).rules:
            if rule.get("canonical") != canonical_type or rule.get("export") is False or "drop" in rule:
                continue
            if "export_when" in rule and not expr.evaluate(rule["export_when"], names):
                continue
            return rule
        return None


def table_files(fmt: str, directory: Path | None = None) -> list[Path]:
    d = directory or rules_dir()
    return sorted(p for p in d.glob(f"{fmt}*.yaml") if p.stem == fmt or p.stem.startswith(fmt + "."))


def load_table(fmt: str) -> RuleTable:
    """Merge and validate every `rules/<fmt>*.yaml` of the rules folder in use (resources.rules_dir); a broken
    table is a RuleError."""
    return _load_table(fmt, rules_dir())


#: What a validated rule table depends on besides its YAML files (the disk cache's key).
_TABLE_SOURCES = ("engine/tables.py", "engine/expr.py", "accuracy.py", "converters", "schemas/rules.schema.json")


@lru_cache(maxsize=None)
def _load_table(fmt: str, directory: Path) -> RuleTable:
    files = table_files(fmt, directory)
    if not files:
        raise RuleError(f"no rule table for format {fmt!r} in {directory}")
    from ..cache import cached, source_files

    return cached(f"rules-{fmt}", [*files, *source_files(*_TABLE_SOURCES)], lambda: _build_table(fmt, files))


def _build_table(fmt: str, files: list[Path]) -> RuleTable:
    """Merge and validate the rule files of one format (what `load_table` caches in memory and on disk)."""
    table = RuleTable(fmt, files)
    for path in files:
        doc = load_yaml(path)
        problems = validate_doc(doc, path)
        if problems:
            loc, msg = problems[0]
            raise RuleError(msg, loc)
        if doc["format"] != fmt:
            raise RuleError(f"file declares format {doc['format']!r}, expected {fmt!r}", doc.loc("format"))
        table.values.update(doc.get("values", {}))
        if "images" in (doc.get("assets") or {}):
            table.images = set(doc["assets"]["images"])
        for cname, section in doc.get("classes", {}).items():
            cr = table.classes.setdefault(cname, ClassRules())
            cr.rules.extend(section.get("rules", []))
            cr.fallbacks.update(section.get("fallbacks", {}))
            if "unknown" in section:
                cr.unknown = section["unknown"]
            cr.typed = cr.typed or bool(section.get("typed"))
            if "absent" in section:
                cr.absent = section["absent"]
    return table
