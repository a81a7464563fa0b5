"""What maps between two formats, read from the rule tables alone (`transpiler support`, docs/support.md).

For a source format F and a target T, each native type of F (per element class) is followed through F's import
rule to its canonical type, then to T's export rule for that type (rules/<format>*.yaml), and given one status,
the report's four:

- `exact`: both rules map the type and its parameters one to one (the names may differ: Kd -> reflectance).
- `converted`: nothing is lost, but some parameter goes through a named converter (a roughness remap, an IOR
  form, ...) or the type through a fallback the target table calls exact; the converters are listed.
- `approximated`: a rule says `approximate`, or T has no rule for the canonical type and its fallback replaces
  it (the fallback's converter then decides what it becomes); with the reason.
- `dropped`: F's import rule drops the type, it has no canonical counterpart, or T has neither a rule nor a
  fallback for it; with the reason.

Beside the status, `lost` names the parameters that do not arrive whatever their value: dropped by F's import
rule, or with no counterpart in T's export rule; and `if` the approximations that depend on a value (a `fixed`
parameter of T's rule with its reason: pbrt-v3's metal has no specular reflectance factor). Conditions (`when`,
`export_when`) are shown, not evaluated; a value converter that approximates only some values (a spectrum
reduced to RGB) is listed as a converter. The conversion report of an actual scene remains the authority.
"""
from __future__ import annotations

import argparse
from collections import Counter
from dataclasses import dataclass, field
from typing import Iterable

from .engine.tables import ClassRules, LineDict, RuleTable, load_table
from .formats import FORMATS, get
from .report import STATUSES

#: The element classes shown, in this order (accelerators and instances carry no appearance).
CLASSES = ("material", "shape", "light", "texture", "medium", "camera", "film", "filter", "sampler", "integrator")


@dataclass
class Row:
    """How one native type of the source reaches the target."""

    cls: str
    native: str  # the source's type
    canonical: str | None
    target: str | None  # the target's native type (None: none written)
    status: str
    reason: str = ""
    converters: list[str] = field(default_factory=list)
    lost: list[str] = field(default_factory=list)  # parameters the source's import drops: "name (why)"
    conditional: list[str] = field(default_factory=list)  # approximations that depend on a value
    when: str = ""  # the source rule's condition
    unexported: list[str] = field(default_factory=list)  # canonical parameters the target's rule has no place for
    brief_condition: str = ""  # the target rule's condition in short (the markdown's form of conditional[0])
    to: str = ""  # the target format

    def detail(self, converters: bool = True, import_losses: bool = True) -> str:
        """The reason, the converters, the conditional approximations and the lost parameters, in one line."""
        parts = [self.reason] if self.reason else []
        if converters and self.converters:
            parts.append("by " + ", ".join(self.converters))
        conditional = self.conditional
        if not converters and self.brief_condition:  # the short form: the condition's expression left out
            conditional = [self.brief_condition, *conditional[1:]]
        if conditional:
            parts.append("if " + "; ".join(conditional))
        lost = (self.lost if import_losses else []) + [f"{c} (no counterpart in {self.to})" if import_losses
                                                       else c for c in self.unexported]
        if lost:
            parts.append(("lost: " if import_losses else "no counterpart in the target: ") + "; ".join(lost))
        return "; ".join(parts)


def _canonical_names(prule: dict) -> list[str]:
    cn = prule.get("canonical")
    return list(cn) if isinstance(cn, list) else [cn] if cn else []


def _export_rules(cr: ClassRules, canonical: str) -> list[LineDict]:
    return [r for r in cr.rules if r.get("canonical") == canonical and r.get("export") is not False and "drop" not in r]


def _import_params(rule: dict) -> tuple[set[str], list[str], list[str]]:
    """(canonical parameters the import rule produces, its converters, its dropped parameters with why)."""
    produced, convs, lost = set(rule.get("fixed") or {}), [], []
    for pname, prule in (rule.get("params") or {}).items():
        if "drop" in prule:
            lost.append(f"{pname} ({prule['drop']})")
            continue
        if prule.get("import") is False or "wrap" in prule:
            continue
        produced.update(_canonical_names(prule))
        if "converter" in prule:
            convs.append(prule["converter"])
    return produced, convs, lost


def _export_params(rule: dict, produced: set[str]) -> tuple[list[str], list[str], list[str]]:
    """(the export rule's converters, the produced parameters it has no counterpart for, its conditional
    approximations) for the parameters `produced` by the source."""
    consumed = set(rule.get("fixed") or {}) | set(rule.get("ignore") or {}) | {"object"}
    if "unwrap" in rule:  # the wrapper is replaced by its inner material, which takes `merge` (exporter._build)
        consumed |= {rule["unwrap"], (rule.get("merge") or {}).get("from")}
    convs = []
    for prule in (rule.get("params") or {}).values():
        if prule.get("export") is False or "drop" in prule or "wrap" in prule:
            continue
        names = _canonical_names(prule)
        consumed.update(names)
        consumed.update(prule.get("export_args") or [])
        if "converter" in prule and (names or not prule.get("export_args")):
            convs.append(prule["converter"])
    conditional = [f"{c} differs: {f['reason']}" for c, f in (rule.get("fixed") or {}).items()
                   if f.get("reason") and c in produced]
    return convs, sorted(produced - consumed), conditional


def _follow(cls: str, rule: LineDict, src: RuleTable, dst: RuleTable) -> Row:
    """The row of one import rule of `src` exported by `dst`."""
    native, canonical = rule["native"], rule.get("canonical")
    when = rule.get("when", "")
    if "drop" in rule:
        return Row(cls, native, None, None, "dropped", rule["drop"], when=when)
    if canonical is None:
        return Row(cls, native, None, None, "dropped", rule.get("note") or "no canonical counterpart", when=when)
    produced, convs, lost = _import_params(rule)
    reasons = [rule["approximate"]] if "approximate" in rule else []
    cr = dst.cls(cls)
    rules = _export_rules(cr, canonical)
    fallback = cr.fallbacks.get(canonical)
    plain = [r for r in rules if "export_when" not in r]
    chosen = (plain or rules or [None])[0]
    status = "approximated" if reasons else "exact"
    target = None
    conditional: list[str] = []
    unexported: list[str] = []
    brief = ""
    if chosen is not None:
        target = f"(its {chosen['unwrap']})" if "unwrap" in chosen else chosen["native"]
        if "export_when" in chosen:
            conditional.append(f"not ({chosen['export_when']}): " + (
                f"fallback {fallback['converter']}" if fallback else "another rule or dropped"))
            brief = f"values outside {chosen['native']}'s condition: " + (
                f"fallback {fallback['converter']}" if fallback else "another rule or dropped")
        if "approximate" in chosen:
            status, reasons = "approximated", reasons + [chosen["approximate"]]
        econvs, unexported, econd = _export_params(chosen, produced)
        convs += econvs
        conditional += econd
    elif fallback is not None:
        convs.append(fallback["converter"])
        if not fallback.get("exact"):
            status = "approximated"
            reasons.append(fallback["reason"])
        target = "(fallback)"
    else:
        return Row(cls, native, canonical, None, "dropped",
                   "; ".join(reasons + [f"{dst.format} has no {cls} of this kind and no fallback for it"]),
                   sorted(set(convs)), lost, when=when)
    if status == "exact" and convs:
        status = "converted"
    row = Row(cls, native, canonical, target, status, "; ".join(reasons), sorted(set(convs)), lost, conditional,
              when, unexported)
    row.brief_condition, row.to = brief, dst.format
    return row


def rows(source: str, target: str) -> list[Row]:
    """Every native type of `source`, class by class (CLASSES), as `target` receives it."""
    get(source), get(target)  # unknown formats: UnknownFormat
    src, dst = load_table(source), load_table(target)
    out: list[Row] = []
    for cls in CLASSES:
        for rule in src.cls(cls).rules:
            if rule.get("import") is False:
                continue
            out.append(_follow(cls, rule, src, dst))
    return out


def counts(rs: Iterable[Row]) -> Counter:
    return Counter(r.status for r in rs)


def unknown_note(source: str, cls: str) -> str | None:
    """What the source does with a native type of `cls` that no rule names (its table's `unknown`), or None."""
    u = load_table(source).cls(cls).unknown
    if not u:
        return None
    return (f"becomes {u['canonical']}, approximated: " if u.get("canonical") else "dropped: ") + u["reason"]


# ----------------------------------------------------------------------------------------------------- text


def summary_text(sources: list[str], targets: list[str]) -> str:
    """The format-by-format counts of types: exact / converted / approximated / dropped."""
    width = max(len(t) for t in targets) + 12
    lines = ["Types exact / converted / approximated / dropped, per source (rows) and target (columns); "
             "`transpiler support --from F --to T` lists them",
             " " * 13 + "".join(f"{t:<{width}}" for t in targets)]
    for s in sources:
        cells = []
        for t in targets:
            c = counts(rows(s, t))
            cells.append(f"{' / '.join(str(c.get(k, 0)) for k in STATUSES):<{width}}")
        lines.append(f"{s:<13}" + "".join(cells))
    return "\n".join(ln.rstrip() for ln in lines)


def pair_text(source: str, target: str) -> str:
    """One pair's table as aligned text: class, source type, status, canonical -> target type, detail."""
    rs = rows(source, target)
    c = counts(rs)
    lines = [f"{source} -> {target}: " + ", ".join(f"{c.get(s, 0)} {s}" for s in STATUSES)]
    w = max([len(r.native) for r in rs] + [8])
    for cls in CLASSES:
        mine = [r for r in rs if r.cls == cls]
        if not mine:
            continue
        lines.append(f"  {cls}")
        for r in mine:
            way = f"{r.canonical or '-'} -> {r.target or '-'}"
            detail = r.detail()
            when = f" (when {r.when})" if r.when else ""
            name = r.native or '""'
            lines.append(f"    {name:<{w}} {r.status:<12} {way}{when}" + (f": {detail}" if detail else ""))
        note = unknown_note(source, cls)
        if note:
            lines.append(f"    {'(other)':<{w}} {note}")
    return "\n".join(lines)


def text(source: str | None = None, target: str | None = None) -> str:
    """`transpiler support [--from F] [--to T]`: the pair's table; every pair from F or to T; or the summary."""
    formats = list(FORMATS)
    if source is None and target is None:
        return summary_text(formats, formats)
    pairs = [(s, t) for s in ([source] if source else formats) for t in ([target] if target else formats)]
    return "\n\n".join(pair_text(s, t) for s, t in pairs)


# ------------------------------------------------------------------------------------------------- markdown


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _native(name: str) -> str:
    return f"`{name}`" if name else '`""`'


def markdown() -> str:
    """docs/support.md: the summary matrix; per source format what its import keeps, then one table per target
    (generated; tests/engine/test_support.py)."""
    formats = list(FORMATS)
    out = ["# What maps between formats", "",
           "Generated from the rule tables by `transpiler support --markdown > docs/support.md` (transpiler/support.py);",
           "`tests/engine/test_support.py` fails when this file is stale. A row follows one native type of the source through",
           "its import rule to the canonical type, then the target's export rule: **exact** (one to one), **converted**",
           "(through named converters, nothing lost; `transpiler support --from F --to T` names them), **approximated**",
           "(with the reason) or **dropped** (with the reason). *if* names the approximations that depend on a value,",
           "*no counterpart in the target* the parameters its rule has no place for; the parameters a source never",
           "reads are listed once per source. Conditions (`when`) are shown, not evaluated: the report of an actual",
           "conversion is the authority.", "",
           "## Summary", "", "Types exact / converted / approximated / dropped, source (rows) to target (columns):", "",
           "| source \\ target | " + " | ".join(formats) + " |", "|---|" + "---|" * len(formats)]
    for s in formats:
        cells = []
        for t in formats:
            c = counts(rows(s, t))
            cells.append(" / ".join(str(c.get(k, 0)) for k in STATUSES))
        out.append(f"| {s} | " + " | ".join(cells) + " |")
    for s in formats:
        out += ["", f"## From {s}", "", f"### What {s} import keeps", "",
                "| class | type | canonical | import | parameters not read |", "|---|---|---|---|---|"]
        src = load_table(s)
        for r in rows(s, s):
            rule_note = "dropped: " + r.reason if r.canonical is None else (
                "approximated: " + src_reason if (src_reason := _import_reason(src, r)) else "kept")
            when = f" (when `{_cell(r.when)}`)" if r.when else ""
            out.append(f"| {r.cls} | {_native(r.native)}{when} | {r.canonical or '-'} | {_cell(rule_note)} | "
                       f"{_cell('; '.join(r.lost))} |")
        for cls in CLASSES:
            note = unknown_note(s, cls)
            if note:
                out.append(f"| {cls} | (any other) | | {_cell(note)} | |")
        for t in formats:
            rs = rows(s, t)
            c = counts(rs)
            out += ["", f"### {s} -> {t}", "", ", ".join(f"{c.get(k, 0)} {k}" for k in STATUSES), "",
                    "| class | type | status | canonical -> target | detail |", "|---|---|---|---|---|"]
            for r in rs:
                when = f" (when `{_cell(r.when)}`)" if r.when else ""
                out.append(f"| {r.cls} | {_native(r.native)}{when} | {r.status} | {r.canonical or '-'} -> "
                           f"{r.target or '-'} | {_cell(r.detail(converters=False, import_losses=False))} |")
    return "\n".join(out) + "\n"


def _import_reason(src: RuleTable, r: Row) -> str:
    """The source import rule's own `approximate` reason for row r ("" when it keeps the type)."""
    for rule in src.cls(r.cls).rules:
        if rule["native"] == r.native and rule.get("when", "") == r.when and rule.get("import") is not False:
            return rule.get("approximate", "")
    return ""


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--from", dest="from_format", choices=list(FORMATS), metavar="FORMAT",
                   help="the source format (default: every format)")
    p.add_argument("--to", choices=list(FORMATS), metavar="FORMAT", help="the target format (default: every format)")
    p.add_argument("--markdown", action="store_true",
                   help="print docs/support.md (the summary and every pair's table) instead")

