"""`transpiler lint`: validate every rule table against the rule schema and
check that each converter a rule names exists (with its inverse); the canonical
domain table (rules/canonical.domains.yaml) against its own schema."""
from __future__ import annotations

from pathlib import Path

from .engine import domains
from .engine.tables import validate_file
from .errors import TranspileError


def lint(directory: Path) -> list[str]:
    """Problems as `file:line:col: message` lines; empty when every table is valid."""
    files = sorted(directory.glob("*.yaml")) + sorted(directory.glob("*.yml"))
    if not files:
        return [f"{directory}: no rule tables (*.yaml) found"]
    problems: list[str] = []
    for path in files:
        try:
            found = domains.validate_file(path) if path.name == domains.DOMAINS_FILE else validate_file(path)
        except TranspileError as exc:
            problems.append(str(exc))
            continue
        problems.extend(f"{loc or path}: {msg}" for loc, msg in found)
    return problems
