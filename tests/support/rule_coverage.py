"""Which element rules of rules/*.yaml the tests exercise, and the committed lists that say so.

An element rule (one entry of a class's `rules:` in a format's table) is *exercised* in a direction when the engine
picks it during a test: `RuleTable.import_rule` returns it while reading a scene (direction `import`) or
`RuleTable.export_rule` returns it while writing one (direction `export`). A rule that reads only (`export: false`,
`drop`) or writes only (`import: false`) has one direction; every other rule has two.

Recording. With TRANSPILER_RULE_COVERAGE=FILE, tests/conftest.py calls `start(FILE)` when pytest starts: both
lookups are wrapped (the engine is not changed) and every rule they return is noted; `finish()` writes the notes to
FILE when the session ends, one `rules/<file>:<line> <direction>` a line. Only lookups made in the pytest process
count: a test that runs `python -m transpiler` in a subprocess exercises rules this recording does not see. A rule
read from a byte-identical copy of a project table (an installed package's bundled tables, a test's copy of the
folder) counts as the project's; one from an edited copy does not.

The lists. tests/data/unexercised_rules.txt names every (rule, direction) no test exercised in the recorded run,
tests/data/exercised_rules.txt every other one. tests/engine/test_rule_coverage.py checks, cheaply and on every run,
that each (rule, direction) of the current tables is on exactly one list: a rule added without running this script
fails there, and so does a list entry whose rule is gone. Whether the unexercised list is still true needs a
recorded run; this script makes one:

    python tests/support/rule_coverage.py [--check | --write] [PYTEST ARGS...]   (default args: tests -m "not slow")
    python tests/support/rule_coverage.py --check --recorded FILE                (a recording made by another run)

prints the unexercised rules by file:line; `--write` rewrites both lists; `--check` exits 1 when a rule is
unexercised that is not on the unexercised list (a new rule with no test, or a test that no longer reaches a rule).

Entries are matched by file, direction, class, native and canonical type (and the rule's rank among rules of the
same file with the same three, for `when` variants), not by line, so that editing a table above a rule does not
make its entry stale; the line is written beside each entry for the reader.
"""
from __future__ import annotations

import argparse
import os
import shlex
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
RULES = ROOT / "rules"
DATA = ROOT / "tests" / "data"
UNEXERCISED = DATA / "unexercised_rules.txt"
EXERCISED = DATA / "exercised_rules.txt"
ENV = "TRANSPILER_RULE_COVERAGE"
DEFAULT_ARGS = ["tests", "-m", "not slow"]

_seen: set[tuple[str, int, str]] = set()
_out: Path | None = None


@dataclass(frozen=True)
class Entry:
    """One (element rule, direction) of the current tables."""

    file: str  # relative to the project, e.g. rules/pbrt-v3.materials.yaml
    line: int
    direction: str  # import | export
    cls: str
    native: str
    canonical: str
    rank: int  # 1 for the first rule of its file with this class, native and canonical type, 2 for the next...

    @property
    def key(self) -> tuple:
        return (self.file, self.direction, self.cls, self.native, self.canonical, self.rank)

    def text(self) -> str:
        rank = f" #{self.rank}" if self.rank > 1 else ""
        native = self.native or '""'  # pbrt's `Material ""`
        return f"{self.file}:{self.line} {self.direction} {self.cls} {native} -> {self.canonical}{rank}"


def parse(line: str) -> tuple:
    """The key of a list line written by Entry.text (its line number is not part of it)."""
    where, direction, cls, native, _arrow, canonical, *rank = line.split()
    native = "" if native == '""' else native
    return (where.rsplit(":", 1)[0], direction, cls, native, canonical, int(rank[0][1:]) if rank else 1)


_same: dict[str, str | None] = {}


def _relative(file: str) -> str | None:
    """`rules/<name>` for a project rule file, or for a byte-identical copy of one (the tables bundled in an installed
    package, a test's copy of the folder), else None."""
    if file not in _same:
        path, own = Path(file), RULES / Path(file).name
        same = own.is_file() and (path.resolve() == own.resolve() or path.read_bytes() == own.read_bytes())
        _same[file] = f"rules/{own.name}" if same else None
    return _same[file]


def entries() -> list[Entry]:
    """Every (element rule, direction) of the tables in rules/, in file and line order."""
    from transpiler.engine.tables import load_table, load_yaml
    from transpiler.resources import using_rules

    formats = sorted({load_yaml(p).get("format") for p in RULES.glob("*.yaml")} - {None})
    out: list[Entry] = []
    with using_rules(RULES):
        for fmt in formats:
            ranks: dict[tuple, int] = {}
            for cname, cr in load_table(fmt).classes.items():
                for rule in cr.rules:
                    file = _relative(rule.file)
                    native, canonical = str(rule.get("native")), str(rule.get("canonical", "-"))
                    rank = ranks[(file, cname, native, canonical)] = ranks.get((file, cname, native, canonical), 0) + 1
                    directions = []
                    if rule.get("import") is not False:
                        directions.append("import")
                    if "canonical" in rule and rule.get("export") is not False and "drop" not in rule:
                        directions.append("export")
                    out += [Entry(file, rule.line, d, cname, native, canonical, rank) for d in directions]
    return sorted(out, key=lambda e: (e.file, e.line, e.direction))


def start(path: str | None) -> None:
    """Wrap the engine's two rule lookups so that each rule they return is noted (nothing when `path` is empty)."""
    global _out
    if not path or _out is not None:
        return
    from transpiler.engine.tables import RuleTable

    _out = Path(path)

    def wrap(lookup, direction):
        def recorded(self, *args, **kwargs):
            rule = lookup(self, *args, **kwargs)
            if rule is not None:
                _seen.add((rule.file, rule.line, direction))
            return rule
        recorded.__wrapped__ = lookup
        recorded.__doc__ = lookup.__doc__
        return recorded

    RuleTable.import_rule = wrap(RuleTable.import_rule, "import")
    RuleTable.export_rule = wrap(RuleTable.export_rule, "export")


def finish() -> None:
    """Write what was noted since `start` to its file."""
    if _out is None:
        return
    lines = sorted({f"{rel}:{line} {d}" for file, line, d in _seen if (rel := _relative(file)) is not None})
    _out.write_text("".join(ln + "\n" for ln in lines), encoding="utf-8")


def read_list(path: Path) -> list[str]:
    """The entry lines of a committed list (comments and blank lines left out)."""
    if not path.exists():
        return []
    return [ln.strip() for ln in path.read_text(encoding="utf-8").splitlines() if ln.strip() and not ln.startswith("#")]


def split(recorded: Path) -> tuple[list[Entry], list[Entry]]:
    """(exercised, unexercised) entries of the current tables according to a recording."""
    seen = set(recorded.read_text(encoding="utf-8").split("\n"))
    done, todo = [], []
    for e in entries():
        (done if f"{e.file}:{e.line} {e.direction}" in seen else todo).append(e)
    return done, todo


HEADER = {
    UNEXERCISED: "# Element rules (and directions) no test exercised in {args} (subprocess conversions are not seen):\n"
                 "# written by `python tests/support/rule_coverage.py --write`; checked by tests/engine/test_rule_coverage.py.\n",
    EXERCISED: "# Element rules (and directions) some test exercised in {args} (subprocess conversions are not seen):\n"
               "# written by `python tests/support/rule_coverage.py --write`; checked by tests/engine/test_rule_coverage.py.\n",
}


def record(pytest_args: list[str]) -> Path:
    """Run pytest with the recorder on and return the recording."""
    fd, name = tempfile.mkstemp(prefix="rule-coverage-", suffix=".txt")
    os.close(fd)
    env = dict(os.environ, **{ENV: name})
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(ROOT), env.get("PYTHONPATH")) if p)
    subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider", *pytest_args], cwd=ROOT, env=env)
    return Path(name)


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="exit 1 when a rule is unexercised and not on the list")
    mode.add_argument("--write", action="store_true", help="rewrite tests/data/{un,}exercised_rules.txt")
    ap.add_argument("--recorded", type=Path, help="a recording made with TRANSPILER_RULE_COVERAGE (no pytest run)")
    ap.add_argument("pytest_args", nargs=argparse.REMAINDER, help=f"pytest arguments (default: {' '.join(DEFAULT_ARGS)})")
    args = ap.parse_args(argv)
    pytest_args = args.pytest_args or DEFAULT_ARGS
    recorded = args.recorded or record(pytest_args)
    done, todo = split(recorded)
    print(f"{len(todo)} of {len(done) + len(todo)} (rule, direction) pairs no test exercised:")
    for e in todo:
        print("  " + e.text())
    if args.write:
        shown = f"the run recorded in {recorded}" if args.recorded else "the recorded run of `pytest " + shlex.join(pytest_args) + "`"
        for path, items in ((UNEXERCISED, todo), (EXERCISED, done)):
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(HEADER[path].format(args=shown) + "".join(e.text() + "\n" for e in items), encoding="utf-8")
    if args.check:
        listed = {parse(ln) for ln in read_list(UNEXERCISED)}
        new = [e for e in todo if e.key not in listed]
        for e in new:
            print(f"not exercised and not on {UNEXERCISED.relative_to(ROOT)}: {e.text()}", file=sys.stderr)
        return 1 if new else 0
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.exit(main(sys.argv[1:]))
