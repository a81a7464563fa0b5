"""`transpiler lint`: validate every rule table against the rule schema and check that each converter a rule
names exists (with its inverse where export needs one); the canonical domain table
(rules/canonical.domains.yaml) against its own schema; then the mistakes that load without error
(transpiler/lint_checks.py): canonical names outside the vocabulary, expression and argument names nothing
provides, a `format:` line that contradicts the file name, a converter of another format's module, parameter order
on export, rules that can never match and writer patterns (`syntax.param`) that name a field the writer does not fill."""
from __future__ import annotations

from pathlib import Path

from . import formats, lint_checks
from .engine import domains
from .engine.tables import LineDict, load_yaml, validate_doc
from .errors import Loc, TranspileError


def lint(directory: Path) -> list[str]:
    """Problems as `file:line:col: message` lines, in file and line order; empty when every table is valid."""
    files = sorted(directory.glob("*.yaml")) + sorted(directory.glob("*.yml"))
    if not files:
        return [f"{directory}: no rule tables (*.yaml) found"]
    found: list[tuple[Loc | None, str, Path]] = []
    valid: list[tuple[Path, LineDict]] = []
    for path in files:
        try:
            if path.name == domains.DOMAINS_FILE:
                problems = domains.validate_file(path)
                if not problems:
                    found.extend((loc, msg, path) for loc, msg in
                                 lint_checks.check_canonical_names(lint_checks.domain_uses(load_yaml(path))))
            else:
                doc = load_yaml(path)
                problems = validate_doc(doc, path)
                if not problems:
                    valid.append((path, doc))
        except TranspileError as exc:
            found.append((None, str(exc), path))
            continue
        found.extend((loc, msg, path) for loc, msg in problems)
    found.extend((loc, msg, Path(loc.file)) for loc, msg in _semantic(valid))
    found.sort(key=lambda f: (str(f[2]), f[0].line if f[0] is not None and f[0].line else 0))
    # A YAML alias shares its anchor's mappings, so a mistake there is found once per rule using it: shown once.
    return list(dict.fromkeys(msg if loc is None else f"{loc or path}: {msg}" for loc, msg, path in found))


def _semantic(valid: list[tuple[Path, LineDict]]) -> list[tuple[Loc, str]]:
    """The checks of transpiler/lint_checks.py over the schema-valid files, per file and per format (the files
    of one format merged in name order, as engine.tables.load_table merges them)."""
    problems: list[tuple[Loc, str]] = []
    known = set(formats.FORMATS)
    by_format: dict[str, list[LineDict]] = {}
    for path, doc in valid:
        problems += lint_checks.check_format_line(doc, path, known)
        problems += lint_checks.check_converter_owner(doc, path, known)
        problems += lint_checks.check_canonical_names(lint_checks.canonical_uses(doc))
        problems += lint_checks.check_syntax_patterns(doc)
        by_format.setdefault(doc["format"], []).append(doc)
    for docs in by_format.values():
        problems += lint_checks.check_expression_names(docs)
        problems += lint_checks.check_argument_names(docs)
        problems += lint_checks.check_parameter_order(docs)
        problems += lint_checks.check_unreachable(docs)
    return problems
